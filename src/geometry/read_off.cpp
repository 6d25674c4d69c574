// Reader of OFF surfaces (Geomview's Object File Format, design §9): a header, points, polygons.
#include <cstdint>
#include <limits>
#include <string_view>

#include "geometry/limits.hpp"
#include "geometry/soup_builder.hpp"

namespace crossblock {

namespace {

using ll = long long;
constexpr int64_t kAnyInteger = std::numeric_limits<int64_t>::max();

class OffReader {
public:
    OffReader(TriangleSoup& soup, const char* data, std::size_t length)
        : out_(soup), in_(out_.name(), data, length, Comments::hash), refs_(out_.memory()) {}

    void read() {
        read_header();
        for (int64_t i = 0; i < vertices_; ++i) {
            need_line("vertices", i, vertices_);
            vertex();
        }
        for (int64_t i = 0; i < faces_; ++i) {
            need_line("faces", i, faces_);
            face();
        }
        if (in_.next_statement()) {
            Token t = in_.next();
            in_.fail_at(Status::parse, t.where, "unexpected '%s' after the last of the %lld faces the header declares",
                        Quoted(t.text).text, ll(faces_));
        }
        out_.finish(in_.end_of_input(), "the header declares 0 faces");
    }

private:
    // [ST][C][N]OFF: the prefixes add texture coordinates, colours and normals to a vertex.
    void read_header() {
        if (!in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(), "empty input: expected the header 'OFF'");
        Token t = in_.next();
        std::string_view k = t.text;
        std::size_t prefix = k.size() >= 3 && k.substr(k.size() - 3) == "OFF" ? k.size() - 3 : k.npos;
        if (prefix == k.npos)
            in_.fail_at(Status::parse, t.where, "expected the header 'OFF', found '%s'", Quoted(k).text);
        std::string_view p = k.substr(0, prefix);
        if (p.find_first_of("4n") != p.npos)
            in_.fail_at(Status::parse, t.where,
                        "'%s' is not supported: only 3-D points are read (OFF, COFF, NOFF, STOFF, ...)",
                        Quoted(k).text);
        for (std::size_t i = 0; i < p.size(); ++i) {
            bool st = p.compare(i, 2, "ST") == 0;
            if (!st && p[i] != 'C' && p[i] != 'N')
                in_.fail_at(Status::parse, t.where, "expected the header 'OFF', found '%s'", Quoted(k).text);
            if (st) ++i;
        }
        vertex_extras_ = !p.empty();
        Token binary = in_.peek();
        if (binary.text == "BINARY")
            in_.fail_at(Status::parse, binary.where, "binary OFF is not supported: write it as text");
        // The counts follow on the same line or on the next.
        if (in_.at_line_end() && !in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(),
                        "the file ends where the counts '<#vertices> <#faces> <#edges>' were expected");
        vertices_ = count("the number of vertices", kMaxInputVertices);
        faces_ = count("the number of faces", kMaxInputTriangles);
        if (!in_.at_line_end()) count("the number of edges", kAnyInteger);
        in_.expect_line_end("the counts '<#vertices> <#faces> <#edges>'");
    }

    int64_t count(const char* what, int64_t max) {
        SourceLocation at = in_.here();
        int64_t n = in_.integer(what, -kAnyInteger, kAnyInteger);
        if (n < 0) in_.fail_at(Status::parse, at, "%s must be >= 0, found %lld", what, ll(n));
        if (n > max) in_.fail_at(Status::limit, at, "%s %lld is over the limit of %lld", what, ll(n), ll(max));
        return n;
    }

    void need_line(const char* what, int64_t read, int64_t declared) {
        if (!in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(),
                        "the file ends after %lld of the %lld %s the header declares", ll(read), ll(declared), what);
    }

    void vertex() {
        SourceLocation at = in_.here();
        Vec3 p;
        p.x = out_.read_coordinate(in_, "x");
        p.y = out_.read_coordinate(in_, "y");
        p.z = out_.read_coordinate(in_, "z");
        if (vertex_extras_)
            while (!in_.at_line_end()) in_.number("a vertex's normal, colour or texture coordinate");
        in_.expect_line_end("the vertex 'x y z'");
        out_.add_point(p, at);
    }

    // n i1 ... in [colour]: 0-based indices, then up to 4 colour numbers, which are ignored.
    void face() {
        SourceLocation at = in_.here();
        int64_t n = in_.integer("the face's number of vertices", -kAnyInteger, kAnyInteger);
        if (n < 3) in_.fail_at(Status::parse, at, "a face needs at least 3 vertices, found %lld", ll(n));
        refs_.clear();
        for (int64_t i = 0; i < n; ++i) {
            SourceLocation v_at = in_.here();
            if (in_.at_line_end())
                in_.fail_at(Status::parse, v_at, "expected vertex %lld of the face's %lld (an integer)", ll(i + 1),
                            ll(n));
            int64_t v = in_.integer("a vertex index", -kAnyInteger, kAnyInteger);
            if (v < 0 || v >= vertices_)
                in_.fail_at(Status::parse, v_at,
                            "vertex index %lld is out of range: the vertices are numbered 0 to %lld",
                            ll(v), ll(vertices_ - 1));
            refs_.push_back(int32_t(v));
        }
        for (int colour = 0; colour < 4 && !in_.at_line_end(); ++colour) in_.number("a colour component");
        in_.expect_line_end("the face's indices and colour");
        out_.add_face(refs_.data(), refs_.size(), at);
    }

    SoupBuilder out_;
    LineReader in_;
    Vector<int32_t> refs_;
    int64_t vertices_ = 0, faces_ = 0;
    bool vertex_extras_ = false;
};

}  // namespace

void read_off(TriangleSoup& soup, const char* data, std::size_t length) {
    OffReader(soup, data, length).read();
}

}  // namespace crossblock
