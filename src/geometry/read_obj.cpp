// Reader of Wavefront OBJ surfaces (design §9): 'v' points, 'f' polygons, 'l' polylines.
#include <charconv>
#include <cstdint>
#include <initializer_list>
#include <string_view>

#include "geometry/soup_builder.hpp"

namespace crossblock {

namespace {

using ll = long long;

bool is_one_of(std::string_view word, std::initializer_list<std::string_view> words) {
    for (std::string_view w : words)
        if (word == w) return true;
    return false;
}

// A place inside a token: its column and offset moved on by `skip` bytes.
SourceLocation inside(SourceLocation where, std::size_t skip) {
    where.column += int32_t(skip);
    where.offset += int64_t(skip);
    return where;
}

class ObjReader {
public:
    ObjReader(TriangleSoup& soup, const char* data, std::size_t length)
        : out_(soup), in_(out_.name(), data, length, Comments::hash), refs_(out_.memory()) {}

    void read() {
        while (in_.next_statement()) statement();
        out_.finish(in_.end_of_input(), "an OBJ surface needs at least one 'f' statement");
    }

private:
    void statement() {
        Token t = in_.next();
        std::string_view k = t.text;
        if (k == "v") return vertex(t);
        if (k == "f") return face(t);
        if (k == "l") return polyline(t);
        // Names, groups, materials, texture coordinates and normals say nothing of the shape.
        if (is_one_of(k, {"vt", "vn", "g", "o", "s", "mg", "usemtl", "mtllib", "usemap", "maplib", "lod",
                          "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj", "ctech", "stech", "p"})) {
            in_.rest_of_line();
            return;
        }
        if (is_one_of(k, {"vp", "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim",
                          "hole", "scrv", "sp", "end", "con"}))
            in_.fail_at(Status::parse, t.where,
                        "free-form geometry ('%s') is not supported: export the surface as polygons",
                        Quoted(k).text);
        in_.fail_at(Status::parse, t.where, "unknown statement '%s'", Quoted(k).text);
    }

    // v x y z [w], or v x y z r g b (a common extension): the weight or colour is ignored.
    void vertex(const Token& t) {
        Vec3 p;
        p.x = out_.read_coordinate(in_, "x");
        p.y = out_.read_coordinate(in_, "y");
        p.z = out_.read_coordinate(in_, "z");
        int extra = 0;
        while (!in_.at_line_end()) {
            if (extra == 3) in_.expect_line_end("'v x y z r g b'");
            in_.number(extra == 0 ? "w (or the red colour component)" : "a colour component");
            ++extra;
        }
        if (extra == 2) in_.fail_at(Status::parse, in_.here(), "expected the blue colour component (a number)");
        out_.add_point(p, t.where);
    }

    // One index of a reference: 1-based, or negative, counting back from the last one read.
    int64_t index(std::string_view text, SourceLocation where, const char* what, int64_t count) {
        int64_t value = 0;
        auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error == std::errc::result_out_of_range)
            in_.fail_at(Status::parse, where, "%s '%s' is out of range", what, Quoted(text).text);
        if (error != std::errc() || end != text.data() + text.size() || text.empty())
            in_.fail_at(Status::parse, where, "expected a %s (an integer), found '%s'", what,
                        Quoted(text).text);
        if (value == 0)
            in_.fail_at(Status::parse, where,
                        "%s 0: OBJ indices start at 1 (negative ones count back from the last)", what);
        if (count < 0) return 0;  // not resolved: texture and normal indices are not used
        if (value > count)
            in_.fail_at(Status::parse, where, "%s %lld refers to no vertex: %lld vertices so far", what,
                        ll(value), ll(count));
        if (value < -count)
            in_.fail_at(Status::parse, where,
                        "relative %s %lld reaches before the first vertex: %lld vertices so far", what,
                        ll(value), ll(count));
        return value > 0 ? value - 1 : count + value;
    }

    // v, v/vt, v//vn or v/vt/vn; only v is kept, but all must be well-formed.
    int32_t reference(const Token& t, bool normals_allowed) {
        std::string_view text = t.text;
        std::size_t first = text.find('/');
        int64_t v = index(text.substr(0, first), t.where, "vertex index", out_.point_count());
        if (first == std::string_view::npos) return int32_t(v);
        std::size_t second = text.find('/', first + 1);
        std::string_view vt = text.substr(first + 1, second == std::string_view::npos ? second : second - first - 1);
        if (!vt.empty() || second == std::string_view::npos)
            index(vt, inside(t.where, first + 1), "texture coordinate index", -1);
        if (second == std::string_view::npos) return int32_t(v);
        if (!normals_allowed)
            in_.fail_at(Status::parse, inside(t.where, second), "a line's point is 'v' or 'v/vt', found '%s'",
                        Quoted(text).text);
        std::string_view vn = text.substr(second + 1);
        if (vn.find('/') != std::string_view::npos)
            in_.fail_at(Status::parse, inside(t.where, second + 1 + vn.find('/')),
                        "a face's vertex is 'v', 'v/vt', 'v//vn' or 'v/vt/vn', found '%s'", Quoted(text).text);
        index(vn, inside(t.where, second + 1), "normal index", -1);
        return int32_t(v);
    }

    void face(const Token& t) {
        refs_.clear();
        while (!in_.at_line_end()) refs_.push_back(reference(in_.next(), true));
        if (refs_.size() < 3)
            in_.fail_at(Status::parse, t.where, "a face needs at least 3 vertices, found %zu", refs_.size());
        out_.add_face(refs_.data(), refs_.size(), t.where);
    }

    void polyline(const Token& t) {
        refs_.clear();
        while (!in_.at_line_end()) refs_.push_back(reference(in_.next(), false));
        if (refs_.size() < 2)
            in_.fail_at(Status::parse, t.where, "a line needs at least 2 points, found %zu", refs_.size());
        out_.add_line(refs_.data(), refs_.size(), t.where, {});
    }

    SoupBuilder out_;
    LineReader in_;
    Vector<int32_t> refs_;  // the current statement's points
};

}  // namespace

void read_obj(TriangleSoup& soup, const char* data, std::size_t length) {
    ObjReader(soup, data, length).read();
}

}  // namespace crossblock
