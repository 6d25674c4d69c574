// Reader of Gmsh MSH surfaces, versions 2.2 and 4.1 in ASCII (design §9): triangles and
// quadrangles become faces, chains of line elements features named by their physical group.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <string_view>

#include "geometry/limits.hpp"
#include "geometry/soup_builder.hpp"

namespace crossblock {

namespace {

using ll = long long;
constexpr int64_t kAnyInteger = std::numeric_limits<int64_t>::max();

// Gmsh element types read here; any other is refused.
constexpr int64_t kLine = 1, kTriangle = 2, kQuadrangle = 3, kPoint = 15;

int node_count(int64_t type) {
    switch (type) {
    case kLine: return 2;
    case kTriangle: return 3;
    case kQuadrangle: return 4;
    case kPoint: return 1;
    default: return 0;
    }
}

// Tetrahedra, hexahedra, prisms, pyramids of any order (Gmsh's numbering).
bool is_volume(int64_t type) {
    static const int64_t kVolumes[] = {4, 5, 6, 7, 11, 12, 13, 14, 17, 18, 19, 29, 30, 31, 92, 93};
    return std::find(std::begin(kVolumes), std::end(kVolumes), type) != std::end(kVolumes);
}

struct NodeTag {
    int64_t tag;
    int32_t index;  // into the soup's points
    SourceLocation where;
};

struct PhysicalName {
    int64_t dim, tag;
    std::string_view name;  // in the file's text
    SourceLocation where;
};

struct CurveGroup {
    int64_t curve;     // an entity of dimension 1
    int64_t physical;  // its first physical group, 0 for none
};

// What a chain of line elements keeps of its elements: the same group on every one.
struct LineGroup {
    int64_t physical = 0;  // 2.2: the element's first tag
    int64_t entity = 0;    // 2.2: its second tag; 4.1: its block's entity
    bool operator==(const LineGroup& o) const { return physical == o.physical && entity == o.entity; }
};

class MshReader {
public:
    MshReader(TriangleSoup& soup, const char* data, std::size_t length)
        : soup_(soup), out_(soup), in_(out_.name(), data, length, Comments::none), nodes_(out_.memory()),
          names_(out_.memory()), curves_(out_.memory()), chain_(out_.memory()), line_groups_(out_.memory()),
          refs_(out_.memory()) {}

    void read() {
        read_format();
        while (in_.next_statement()) {
            Token t = in_.next();
            section_ = t;
            if (t.text == "$PhysicalNames") physical_names();
            else if (t.text == "$Entities" && version4_) entities();
            else if (t.text == "$Nodes") nodes();
            else if (t.text == "$Elements") elements();
            else if (!t.text.empty() && t.text[0] == '$') skip_section();
            else unexpected(t, "a section such as '$Nodes' or '$Elements'");
        }
        name_lines();
        out_.finish(in_.end_of_input(), "the file has no triangle or quadrangle element (types 2 and 3)");
    }

private:
    [[noreturn]] void unexpected(const Token& t, const char* expected) {
        in_.fail_at(Status::parse, t.where, "expected %s, found '%s'", expected, Quoted(t.text).text);
    }

    void need_line(const char* what) {
        if (!in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(),
                        "the file ends inside the %s section started at line %d: expected %s",
                        Quoted(section_.text).text, int(section_.where.line), what);
    }

    void end_section(const char* end) {
        need_line(end);
        Token t = in_.next();
        char shown[64];
        std::snprintf(shown, sizeof shown, "'%s'", end);
        if (t.text != end) unexpected(t, shown);
        in_.expect_line_end(shown);
    }

    int64_t integer(const char* what) { return in_.integer(what, -kAnyInteger, kAnyInteger); }

    int64_t count(const char* what, int64_t max) {
        SourceLocation at = in_.here();
        int64_t n = integer(what);
        if (n < 0) in_.fail_at(Status::parse, at, "%s must be >= 0, found %lld", what, ll(n));
        if (n > max) in_.fail_at(Status::limit, at, "%s %lld is over the limit of %lld", what, ll(n), ll(max));
        return n;
    }

    // ---- $MeshFormat ------------------------------------------------------------------

    void read_format() {
        if (!in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(), "empty input: expected '$MeshFormat'");
        Token t = in_.next();
        section_ = t;
        if (t.text != "$MeshFormat") unexpected(t, "'$MeshFormat' as the first line");
        in_.expect_line_end("'$MeshFormat'");
        need_line("the version line '<version> <file type> <data size>'");
        Token version = in_.next();
        if (version.text == "4.1") version4_ = true;
        else if (version.text != "2.2" && version.text != "2.1" && version.text != "2" && version.text != "2.0")
            in_.fail_at(Status::parse, version.where, "MSH version '%s' is not supported (2.2 and 4.1 are)",
                        Quoted(version.text).text);
        SourceLocation at = in_.here();
        int64_t file_type = integer("the file type");
        if (file_type == 1)
            in_.fail_at(Status::parse, at,
                        "binary MSH is not supported: write it as ASCII (Gmsh option Mesh.Binary = 0)");
        if (file_type != 0)
            in_.fail_at(Status::parse, at, "the file type must be 0 (ASCII), found %lld", ll(file_type));
        integer("the data size");
        in_.expect_line_end("the version line '<version> <file type> <data size>'");
        end_section("$EndMeshFormat");
    }

    // Any section not read here (and its data) up to its $End line.
    void skip_section() {
        std::string_view name = section_.text.substr(1);
        for (;;) {
            need_line("its end");
            Token t = in_.next();
            if (t.text.size() == name.size() + 4 && t.text.compare(0, 4, "$End") == 0 && t.text.substr(4) == name) {
                in_.expect_line_end("the section's end");
                return;
            }
            in_.rest_of_line();
        }
    }

    // ---- $PhysicalNames, $Entities -----------------------------------------------------

    void physical_names() {
        need_line("the number of names");
        int64_t n = count("the number of names", kAnyInteger);
        in_.expect_line_end("the number of names");
        for (int64_t i = 0; i < n; ++i) {
            need_line("a physical name '<dimension> <tag> \"<name>\"'");
            PhysicalName p;
            p.where = in_.here();
            p.dim = integer("the physical group's dimension");
            p.tag = integer("the physical group's tag");
            SourceLocation at = in_.here();
            std::string_view rest = in_.rest_of_line();
            if (rest.empty() || rest[0] != '"')
                in_.fail_at(Status::parse, at, "expected the physical group's name in double quotes");
            std::size_t close = rest.find('"', 1);
            if (close == rest.npos)
                in_.fail_at(Status::parse, at, "the physical group's name has no closing '\"'");
            std::size_t after = rest.find_first_not_of(" \t", close + 1);
            if (after != rest.npos) {
                at.column += int32_t(after);
                at.offset += int64_t(after);
                in_.fail_at(Status::parse, at, "unexpected text after the physical group's name");
            }
            p.name = rest.substr(1, close - 1);
            names_.push_back(p);
        }
        end_section("$EndPhysicalNames");
    }

    // 4.1: which physical groups each curve belongs to, for the names of line elements.
    void entities() {
        need_line("the entity counts '<#points> <#curves> <#surfaces> <#volumes>'");
        int64_t counts[4];
        for (int64_t& c : counts) c = count("an entity count", kAnyInteger);
        in_.expect_line_end("the entity counts");
        for (int dim = 0; dim < 4; ++dim)
            for (int64_t i = 0; i < counts[dim]; ++i) {
                need_line("an entity");
                int64_t tag = integer("the entity's tag");
                for (int k = 0; k < (dim == 0 ? 3 : 6); ++k)
                    in_.number(dim == 0 ? "a coordinate" : "a bounding box value");
                int64_t physical = 0;
                int64_t groups = count("the number of physical tags", kAnyInteger);
                for (int64_t k = 0; k < groups; ++k) {
                    int64_t p = integer("a physical tag");
                    if (k == 0) physical = p;
                }
                if (dim > 0) {
                    int64_t bounds = count("the number of bounding entities", kAnyInteger);
                    for (int64_t k = 0; k < bounds; ++k) integer("a bounding entity's tag");
                }
                in_.expect_line_end("the entity");
                if (dim == 1) curves_.push_back({tag, physical});
            }
        end_section("$EndEntities");
        std::sort(curves_.begin(), curves_.end(), [](const CurveGroup& a, const CurveGroup& b) {
            return a.curve != b.curve ? a.curve < b.curve : a.physical < b.physical;
        });
    }

    // ---- $Nodes -----------------------------------------------------------------------

    void node_tag(int32_t index) {
        SourceLocation at = in_.here();
        int64_t tag = integer("the node tag");
        if (tag < 1) in_.fail_at(Status::parse, at, "a node tag must be >= 1, found %lld", ll(tag));
        nodes_.push_back({tag, index, at});
    }

    void node_position() {
        SourceLocation at = in_.here();
        Vec3 p;
        p.x = out_.read_coordinate(in_, "x");
        p.y = out_.read_coordinate(in_, "y");
        p.z = out_.read_coordinate(in_, "z");
        out_.add_point(p, at);
    }

    void nodes() {
        if (nodes_read_) in_.fail_at(Status::parse, section_.where, "a second $Nodes section");
        nodes_read_ = true;
        need_line("the node counts");
        if (version4_) return nodes4();
        int64_t n = count("the number of nodes", kMaxInputVertices);
        in_.expect_line_end("the number of nodes");
        for (int64_t i = 0; i < n; ++i) {
            need_line("a node '<tag> <x> <y> <z>'");
            node_tag(out_.point_count());
            node_position();
            in_.expect_line_end("the node '<tag> <x> <y> <z>'");
        }
        end_section("$EndNodes");
        sort_nodes();
    }

    void nodes4() {
        int64_t blocks = count("the number of entity blocks", kAnyInteger);
        SourceLocation total_at = in_.here();
        int64_t total = count("the number of nodes", kMaxInputVertices);
        integer("the least node tag");
        integer("the greatest node tag");
        in_.expect_line_end("the node counts");
        int64_t read = 0;
        for (int64_t b = 0; b < blocks; ++b) {
            need_line("a node block '<entity dimension> <entity tag> <parametric> <#nodes>'");
            SourceLocation block_at = in_.here();
            SourceLocation at = in_.here();
            int64_t dim = integer("the entity dimension");
            if (dim < 0 || dim > 3)
                in_.fail_at(Status::parse, at, "the entity dimension must be 0 to 3, found %lld", ll(dim));
            integer("the entity tag");
            at = in_.here();
            int64_t parametric = integer("the parametric flag");
            if (parametric != 0 && parametric != 1)
                in_.fail_at(Status::parse, at, "the parametric flag must be 0 or 1, found %lld", ll(parametric));
            int64_t n = count("the number of nodes in the block", kMaxInputVertices);
            in_.expect_line_end("the node block header");
            if (n > total - read)
                in_.fail_at(Status::parse, block_at,
                            "the node blocks hold more than the %lld nodes the section declares", ll(total));
            int32_t first = out_.point_count();
            for (int64_t i = 0; i < n; ++i) {
                need_line("a node tag");
                node_tag(first + int32_t(i));
                in_.expect_line_end("the node tag");
            }
            for (int64_t i = 0; i < n; ++i) {
                need_line("a node's coordinates");
                node_position();
                for (int64_t k = 0; k < parametric * dim; ++k) in_.number("a parametric coordinate");
                in_.expect_line_end("the node's coordinates");
            }
            read += n;
        }
        if (read != total)
            in_.fail_at(Status::parse, total_at, "the section declares %lld nodes, its blocks hold %lld", ll(total),
                        ll(read));
        end_section("$EndNodes");
        sort_nodes();
    }

    // Tags may be sparse and in any order; a tag given twice is refused at its second node.
    void sort_nodes() {
        // std::sort, not stable_sort, which may take a buffer from the heap.
        std::sort(nodes_.begin(), nodes_.end(), [](const NodeTag& a, const NodeTag& b) {
            return a.tag != b.tag ? a.tag < b.tag : a.index < b.index;
        });
        for (std::size_t i = 1; i < nodes_.size(); ++i)
            if (nodes_[i].tag == nodes_[i - 1].tag)
                in_.fail_at(Status::parse, nodes_[i].where, "node tag %lld is given twice (first at line %d)",
                            ll(nodes_[i].tag), int(nodes_[i - 1].where.line));
    }

    int32_t node(const char* what) {
        SourceLocation at = in_.here();
        int64_t tag = integer(what);
        auto it = std::lower_bound(nodes_.begin(), nodes_.end(), tag,
                                   [](const NodeTag& n, int64_t t) { return n.tag < t; });
        if (it == nodes_.end() || it->tag != tag)
            in_.fail_at(Status::parse, at, "node %lld is not in the $Nodes section", ll(tag));
        return it->index;
    }

    // ---- $Elements --------------------------------------------------------------------

    // An element of `type` after its tags: its nodes, then what it becomes.
    void element(int64_t type, SourceLocation type_at, SourceLocation where, LineGroup group) {
        int n = node_count(type);
        if (n == 0 && is_volume(type))
            in_.fail_at(Status::parse, type_at,
                        "a volume element (type %lld): a surface mesh has triangles (type 2), quadrangles (3) "
                        "and lines (1)",
                        ll(type));
        if (n == 0)
            in_.fail_at(Status::parse, type_at,
                        "element type %lld is not supported: only points (15), lines (1), triangles (2) and "
                        "quadrangles (3) are read",
                        ll(type));
        refs_.clear();
        for (int k = 0; k < n; ++k) refs_.push_back(node("a node tag"));
        in_.expect_line_end("the element's nodes");
        if (type == kLine) return extend_chain(refs_[0], refs_[1], where, group);
        end_chain();
        if (type == kTriangle || type == kQuadrangle) out_.add_face(refs_.data(), refs_.size(), where);
    }

    void elements() {
        if (!nodes_read_) in_.fail_at(Status::parse, section_.where, "the $Elements section comes before $Nodes");
        if (elements_read_) in_.fail_at(Status::parse, section_.where, "a second $Elements section");
        elements_read_ = true;
        need_line("the element counts");
        if (version4_) return elements4();
        int64_t n = count("the number of elements", kAnyInteger);
        in_.expect_line_end("the number of elements");
        for (int64_t i = 0; i < n; ++i) {
            need_line("an element '<tag> <type> <#tags> <tags> <nodes>'");
            SourceLocation where = in_.here();
            integer("the element tag");
            SourceLocation type_at = in_.here();
            int64_t type = integer("the element type");
            int64_t tags = count("the number of tags", kAnyInteger);
            LineGroup group;
            for (int64_t k = 0; k < tags; ++k) {
                int64_t tag = integer("a tag");
                if (k == 0) group.physical = tag;
                if (k == 1) group.entity = tag;
            }
            element(type, type_at, where, group);
        }
        end_chain();
        end_section("$EndElements");
    }

    void elements4() {
        int64_t blocks = count("the number of entity blocks", kAnyInteger);
        SourceLocation total_at = in_.here();
        int64_t total = count("the number of elements", kAnyInteger);
        integer("the least element tag");
        integer("the greatest element tag");
        in_.expect_line_end("the element counts");
        int64_t read = 0;
        for (int64_t b = 0; b < blocks; ++b) {
            need_line("an element block '<entity dimension> <entity tag> <element type> <#elements>'");
            SourceLocation block_at = in_.here();
            integer("the entity dimension");
            LineGroup group;
            group.entity = integer("the entity tag");
            SourceLocation type_at = in_.here();
            int64_t type = integer("the element type");
            int64_t n = count("the number of elements in the block", kAnyInteger);
            in_.expect_line_end("the element block header");
            if (n > total - read)
                in_.fail_at(Status::parse, block_at,
                            "the element blocks hold more than the %lld elements the section declares", ll(total));
            for (int64_t i = 0; i < n; ++i) {
                need_line("an element '<tag> <nodes>'");
                SourceLocation where = in_.here();
                integer("the element tag");
                element(type, type_at, where, group);
            }
            end_chain();  // a chain never runs on into another block
            read += n;
        }
        if (read != total)
            in_.fail_at(Status::parse, total_at, "the section declares %lld elements, its blocks hold %lld",
                        ll(total), ll(read));
        end_section("$EndElements");
    }

    // ---- lines ------------------------------------------------------------------------

    // Consecutive line elements of one group, each starting where the one before ends, make
    // one polyline.
    void extend_chain(int32_t a, int32_t b, SourceLocation where, LineGroup group) {
        if (!chain_.empty() && group == chain_group_ && chain_.back() == a) {
            chain_.push_back(b);
            return;
        }
        end_chain();
        chain_.push_back(a);
        chain_.push_back(b);
        chain_where_ = where;
        chain_group_ = group;
    }

    void end_chain() {
        if (chain_.empty()) return;
        out_.add_line(chain_.data(), chain_.size(), chain_where_, {});
        line_groups_.push_back(chain_group_);
        chain_.clear();
    }

    // The names come last: $PhysicalNames and $Entities may follow $Elements.
    void name_lines() {
        // The first of a group's names counts.
        std::sort(names_.begin(), names_.end(), [](const PhysicalName& a, const PhysicalName& b) {
            if (a.dim != b.dim) return a.dim < b.dim;
            return a.tag != b.tag ? a.tag < b.tag : a.where.offset < b.where.offset;
        });
        for (std::size_t i = 0; i < soup_.lines.size(); ++i) {
            int64_t physical = line_groups_[i].physical;
            if (version4_) {
                auto c = std::lower_bound(curves_.begin(), curves_.end(), line_groups_[i].entity,
                                          [](const CurveGroup& g, int64_t t) { return g.curve < t; });
                physical = c != curves_.end() && c->curve == line_groups_[i].entity ? c->physical : 0;
            }
            auto n = std::lower_bound(names_.begin(), names_.end(), physical, [](const PhysicalName& p, int64_t t) {
                return p.dim != 1 ? p.dim < 1 : p.tag < t;
            });
            if (physical != 0 && n != names_.end() && n->dim == 1 && n->tag == physical)
                soup_.lines[i].name.assign(n->name.data(), n->name.size());
        }
    }

    TriangleSoup& soup_;
    SoupBuilder out_;
    LineReader in_;
    Token section_;  // the section being read, for messages
    bool version4_ = false, nodes_read_ = false, elements_read_ = false;
    Vector<NodeTag> nodes_;  // sorted by tag once $Nodes is read
    Vector<PhysicalName> names_;
    Vector<CurveGroup> curves_;
    Vector<int32_t> chain_;  // the polyline being joined
    SourceLocation chain_where_;
    LineGroup chain_group_;
    Vector<LineGroup> line_groups_;  // of each soup line
    Vector<int32_t> refs_;
};

}  // namespace

void read_msh(TriangleSoup& soup, const char* data, std::size_t length) {
    MshReader(soup, data, length).read();
}

}  // namespace crossblock
