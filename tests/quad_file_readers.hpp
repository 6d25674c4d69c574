// Test helper: strict little readers of Gmsh MSH 4.1 ASCII, legacy VTK unstructured grids and SU2 native meshes, and an SVG tag balance check, to read the writers' files back.
//
// They know only what the formats say (not the writers' code), and they refuse whatever
// they do not understand: a wrong count, a number that is not one, a missing end marker,
// trailing text. Each returns an empty string on success, else what was wrong and where.
#pragma once
#include <array>
#include <charconv>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cbtest {

// --- tokens -------------------------------------------------------------------------------

// Whitespace-separated words of a text, with the line each is on, for the messages and for
// the formats' line-bound parts (a physical name runs to the end of its line).
class Words {
public:
    explicit Words(std::string_view text) : text_(text) {}

    bool at_end() {
        skip_space();
        return at_ >= text_.size();
    }
    int32_t line() const { return line_; }

    // The next word, or empty at the end.
    std::string_view next() {
        skip_space();
        std::size_t start = at_;
        while (at_ < text_.size() && !is_space(text_[at_])) ++at_;
        return text_.substr(start, at_ - start);
    }
    // The rest of the current line, leading blanks dropped, the line break consumed.
    std::string_view rest_of_line() {
        while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\t')) ++at_;
        std::size_t start = at_;
        while (at_ < text_.size() && text_[at_] != '\n') ++at_;
        std::string_view rest = text_.substr(start, at_ - start);
        if (at_ < text_.size()) {
            ++at_;
            ++line_;
        }
        if (!rest.empty() && rest.back() == '\r') rest.remove_suffix(1);
        return rest;
    }

    template <class Int>
    bool integer(Int& v) {
        std::string_view w = next();
        auto r = std::from_chars(w.data(), w.data() + w.size(), v);
        return !w.empty() && r.ec == std::errc() && r.ptr == w.data() + w.size();
    }
    bool number(double& v) {
        std::string_view w = next();
        auto r = std::from_chars(w.data(), w.data() + w.size(), v);
        return !w.empty() && r.ec == std::errc() && r.ptr == w.data() + w.size();
    }
    std::string where() const { return " (line " + std::to_string(line_) + ")"; }

private:
    static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
    void skip_space() {
        while (at_ < text_.size() && is_space(text_[at_])) {
            if (text_[at_] == '\n') ++line_;
            ++at_;
        }
    }
    std::string_view text_;
    std::size_t at_ = 0;
    int32_t line_ = 1;
};

// --- MSH 4.1 ------------------------------------------------------------------------------

struct MshElement {
    int64_t tag = 0;
    int32_t type = 0;                    // 1 line, 2 triangle, 3 quad, 15 point
    int32_t entity_dim = 0, entity_tag = 0;
    std::vector<int64_t> nodes;
};

struct MshFile {
    std::map<int64_t, std::array<double, 3>> nodes;                   // by node tag
    std::vector<MshElement> elements;                                 // in file order
    std::map<std::string, std::pair<int32_t, int32_t>> physical_names;  // name -> (dim, tag)
    std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> entity_physicals;  // (dim, tag) -> physical tags

    // The name of the one physical group of an entity, or empty.
    std::string physical_of(int32_t dim, int32_t entity) const {
        auto e = entity_physicals.find({dim, entity});
        if (e == entity_physicals.end() || e->second.size() != 1) return {};
        for (const auto& [name, key] : physical_names)
            if (key.first == dim && key.second == e->second[0]) return name;
        return {};
    }
};

inline int32_t msh_nodes_of_type(int32_t type) {
    switch (type) {
        case 1: return 2;
        case 2: return 3;
        case 3: return 4;
        case 15: return 1;
        default: return -1;
    }
}

namespace detail {

inline std::string read_msh_entities(Words& w, MshFile& f) {
    int64_t count[4];
    for (int64_t& c : count)
        if (!w.integer(c) || c < 0) return "$Entities: bad counts" + w.where();
    for (int32_t dim = 0; dim < 4; ++dim)
        for (int64_t i = 0; i < count[dim]; ++i) {
            int32_t tag = 0;
            if (!w.integer(tag) || tag <= 0) return "$Entities: bad entity tag" + w.where();
            double box[6];
            for (int k = 0; k < (dim == 0 ? 3 : 6); ++k)
                if (!w.number(box[k])) return "$Entities: bad coordinate" + w.where();
            int64_t physicals = 0;
            if (!w.integer(physicals) || physicals < 0) return "$Entities: bad physical count" + w.where();
            std::vector<int32_t> tags;
            for (int64_t k = 0; k < physicals; ++k) {
                int32_t p = 0;
                if (!w.integer(p)) return "$Entities: bad physical tag" + w.where();
                tags.push_back(p);
            }
            if (!f.entity_physicals.emplace(std::make_pair(dim, tag), tags).second)
                return "$Entities: entity (" + std::to_string(dim) + ", " + std::to_string(tag) + ") twice" + w.where();
            if (dim == 0) continue;
            int64_t bounding = 0;
            if (!w.integer(bounding) || bounding < 0) return "$Entities: bad bounding count" + w.where();
            for (int64_t k = 0; k < bounding; ++k) {
                int32_t b = 0;
                if (!w.integer(b) || b == 0) return "$Entities: bad bounding tag" + w.where();
            }
        }
    return {};
}

inline std::string read_msh_nodes(Words& w, MshFile& f) {
    int64_t blocks = 0, total = 0, lo = 0, hi = 0;
    if (!w.integer(blocks) || !w.integer(total) || !w.integer(lo) || !w.integer(hi) || blocks < 0 || total < 0)
        return "$Nodes: bad header" + w.where();
    int64_t seen = 0;
    for (int64_t b = 0; b < blocks; ++b) {
        int32_t dim = 0, entity = 0, parametric = 0;
        int64_t n = 0;
        if (!w.integer(dim) || !w.integer(entity) || !w.integer(parametric) || !w.integer(n) || n < 0)
            return "$Nodes: bad block header" + w.where();
        if (parametric != 0) return "$Nodes: parametric nodes are not read" + w.where();
        if (!f.entity_physicals.count({dim, entity})) return "$Nodes: block on an undeclared entity" + w.where();
        std::vector<int64_t> tags(std::size_t(n), 0);
        for (int64_t& t : tags)
            if (!w.integer(t) || t < lo || t > hi) return "$Nodes: bad node tag" + w.where();
        for (int64_t t : tags) {
            std::array<double, 3> p{};
            for (double& c : p)
                if (!w.number(c)) return "$Nodes: bad coordinate" + w.where();
            if (!f.nodes.emplace(t, p).second) return "$Nodes: node " + std::to_string(t) + " twice" + w.where();
        }
        seen += n;
    }
    if (seen != total) return "$Nodes: " + std::to_string(seen) + " nodes, the header says " + std::to_string(total);
    if (total > 0 && (f.nodes.begin()->first != lo || f.nodes.rbegin()->first != hi))
        return "$Nodes: the header's least and greatest tags are not the nodes'";
    return {};
}

inline std::string read_msh_elements(Words& w, MshFile& f) {
    int64_t blocks = 0, total = 0, lo = 0, hi = 0;
    if (!w.integer(blocks) || !w.integer(total) || !w.integer(lo) || !w.integer(hi) || blocks < 0 || total < 0)
        return "$Elements: bad header" + w.where();
    std::set<int64_t> tags;
    for (int64_t b = 0; b < blocks; ++b) {
        int32_t dim = 0, entity = 0, type = 0;
        int64_t n = 0;
        if (!w.integer(dim) || !w.integer(entity) || !w.integer(type) || !w.integer(n) || n < 0)
            return "$Elements: bad block header" + w.where();
        if (!f.entity_physicals.count({dim, entity})) return "$Elements: block on an undeclared entity" + w.where();
        const int32_t per = msh_nodes_of_type(type);
        if (per < 0) return "$Elements: unknown element type " + std::to_string(type) + w.where();
        for (int64_t i = 0; i < n; ++i) {
            MshElement e;
            e.type = type;
            e.entity_dim = dim;
            e.entity_tag = entity;
            if (!w.integer(e.tag) || e.tag < lo || e.tag > hi || !tags.insert(e.tag).second)
                return "$Elements: bad or repeated element tag" + w.where();
            e.nodes.assign(std::size_t(per), 0);
            for (int64_t& v : e.nodes)
                if (!w.integer(v) || !f.nodes.count(v)) return "$Elements: bad node or node not in $Nodes" + w.where();
            f.elements.push_back(std::move(e));
        }
    }
    if (int64_t(f.elements.size()) != total)
        return "$Elements: " + std::to_string(f.elements.size()) + " elements, the header says " + std::to_string(total);
    return {};
}

}  // namespace detail

// $MeshFormat (4.1, ASCII) first, then $PhysicalNames, $Entities, $Nodes, $Elements, each
// at most once and in that order (the order Gmsh writes), nothing else.
inline std::string read_msh(const std::string& text, MshFile& f) {
    Words w(text);
    if (w.next() != "$MeshFormat") return "no $MeshFormat first";
    if (w.next() != "4.1") return "not version 4.1" + w.where();
    int32_t file_type = -1, data_size = 0;
    if (!w.integer(file_type) || file_type != 0 || !w.integer(data_size) || data_size != 8)
        return "$MeshFormat: not ASCII with 8-byte data" + w.where();
    if (w.next() != "$EndMeshFormat") return "no $EndMeshFormat" + w.where();
    const std::string sections[] = {"PhysicalNames", "Entities", "Nodes", "Elements"};
    std::size_t next_section = 0;
    bool have_elements = false;
    while (!w.at_end()) {
        std::string_view opening = w.next();
        std::size_t s = next_section;
        while (s < 4 && opening != "$" + sections[s]) ++s;
        if (s == 4) return "unexpected " + std::string(opening) + w.where();
        next_section = s + 1;
        std::string problem;
        if (s == 0) {
            int64_t n = 0;
            if (!w.integer(n) || n < 0) return "$PhysicalNames: bad count" + w.where();
            w.rest_of_line();
            for (int64_t i = 0; i < n; ++i) {
                int32_t dim = 0, tag = 0;
                if (!w.integer(dim) || dim < 0 || dim > 3 || !w.integer(tag) || tag <= 0)
                    return "$PhysicalNames: bad dimension or tag" + w.where();
                std::string_view name = w.rest_of_line();
                if (name.size() < 2 || name.front() != '"' || name.back() != '"' ||
                    name.substr(1, name.size() - 2).find('"') != std::string_view::npos)
                    return "$PhysicalNames: a name not in quotes" + w.where();
                if (!f.physical_names.emplace(std::string(name.substr(1, name.size() - 2)), std::make_pair(dim, tag)).second)
                    return "$PhysicalNames: a name twice" + w.where();
            }
        } else if (s == 1) {
            problem = detail::read_msh_entities(w, f);
        } else if (s == 2) {
            problem = detail::read_msh_nodes(w, f);
        } else {
            problem = detail::read_msh_elements(w, f);
            have_elements = true;
        }
        if (!problem.empty()) return problem;
        if (w.next() != "$End" + sections[s]) return "no $End" + sections[s] + w.where();
    }
    if (!have_elements) return "no $Elements";
    // Every physical tag an entity names is a declared group of its dimension.
    for (const auto& [entity, tags] : f.entity_physicals)
        for (int32_t t : tags) {
            bool declared = false;
            for (const auto& named : f.physical_names) declared = declared || named.second == std::make_pair(entity.first, t);
            if (!declared) return "entity (" + std::to_string(entity.first) + ", " + std::to_string(entity.second) +
                                  ") has the undeclared physical tag " + std::to_string(t);
        }
    return {};
}

// --- legacy VTK ---------------------------------------------------------------------------

struct VtkFile {
    std::string title;
    std::vector<std::array<double, 3>> points;
    std::vector<std::vector<int64_t>> cells;
    std::vector<int32_t> cell_types;
    std::map<std::string, std::vector<double>> cell_data, point_data;  // SCALARS, one component
    std::map<std::string, std::string> data_type;                      // array name -> "int", "double", ...
    std::map<std::string, std::vector<int64_t>> field_data;            // the dataset's FIELD int arrays, flat
};

// "# vtk DataFile Version 2.0 or 3.0", a title line, ASCII, DATASET UNSTRUCTURED_GRID, then
// POINTS, CELLS, CELL_TYPES, the dataset's field data (at most one FIELD of int arrays) and
// CELL_DATA / POINT_DATA sections of one-component SCALARS.
inline std::string read_vtk(const std::string& text, VtkFile& f) {
    Words w(text);
    std::string_view first = w.rest_of_line();
    if (first != "# vtk DataFile Version 3.0" && first != "# vtk DataFile Version 2.0") return "not a legacy VTK header";
    f.title = std::string(w.rest_of_line());
    if (f.title.size() > 256) return "a title longer than 256 characters";
    if (w.rest_of_line() != "ASCII") return "not ASCII" + w.where();
    if (w.next() != "DATASET" || w.next() != "UNSTRUCTURED_GRID") return "not DATASET UNSTRUCTURED_GRID" + w.where();

    int64_t n = 0;
    if (w.next() != "POINTS" || !w.integer(n) || n < 0) return "no POINTS" + w.where();
    std::string_view type = w.next();
    if (type != "double" && type != "float") return "POINTS of type " + std::string(type) + w.where();
    f.points.assign(std::size_t(n), {});
    for (auto& p : f.points)
        for (double& c : p)
            if (!w.number(c)) return "POINTS: bad coordinate" + w.where();

    int64_t cells = 0, size = 0;
    if (w.next() != "CELLS" || !w.integer(cells) || !w.integer(size) || cells < 0) return "no CELLS" + w.where();
    int64_t read = 0;
    for (int64_t i = 0; i < cells; ++i) {
        int64_t k = 0;
        if (!w.integer(k) || k < 1) return "CELLS: bad size" + w.where();
        std::vector<int64_t> cell(std::size_t(k), 0);
        for (int64_t& v : cell)
            if (!w.integer(v) || v < 0 || v >= n) return "CELLS: bad point index" + w.where();
        read += 1 + k;
        f.cells.push_back(std::move(cell));
    }
    if (read != size) return "CELLS: " + std::to_string(read) + " numbers, the header says " + std::to_string(size);
    int64_t types = 0;
    if (w.next() != "CELL_TYPES" || !w.integer(types) || types != cells) return "no CELL_TYPES of every cell" + w.where();
    f.cell_types.assign(std::size_t(cells), 0);
    for (int32_t& t : f.cell_types)
        if (!w.integer(t)) return "CELL_TYPES: bad type" + w.where();

    // The data sections: each SCALARS array belongs to the last CELL_DATA or POINT_DATA.
    std::map<std::string, std::vector<double>>* arrays = nullptr;
    int64_t values = 0;
    bool had_cell_data = false, had_point_data = false;
    bool had_field = false;
    while (!w.at_end()) {
        std::string_view keyword = w.next();
        if (keyword == "FIELD") {
            // The dataset's: after the cells, before any CELL_DATA or POINT_DATA.
            if (had_field || arrays) return "FIELD twice, or after the cell or point data" + w.where();
            had_field = true;
            int64_t count = 0;
            if (w.next().empty() || !w.integer(count) || count < 0) return "FIELD: no name or array count" + w.where();
            for (int64_t k = 0; k < count; ++k) {
                std::string name(w.next());
                int64_t components = 0, tuples = 0;
                if (name.empty() || !w.integer(components) || !w.integer(tuples) || components < 1 || tuples < 0)
                    return "FIELD: a bad array header" + w.where();
                if (w.next() != "int") return "FIELD: only int arrays are read" + w.where();
                if (f.field_data.count(name)) return "FIELD: array " + name + " twice" + w.where();
                std::vector<int64_t> values(std::size_t(components * tuples), 0);
                for (int64_t& v : values)
                    if (!w.integer(v)) return "FIELD " + name + ": not an integer" + w.where();
                f.field_data[name] = std::move(values);
            }
        } else if (keyword == "CELL_DATA" || keyword == "POINT_DATA") {
            const bool cell = keyword == "CELL_DATA";
            bool& had = cell ? had_cell_data : had_point_data;
            if (had) return std::string(keyword) + " twice" + w.where();
            had = true;
            if (!w.integer(values) || values != (cell ? cells : n)) return std::string(keyword) + ": wrong count" + w.where();
            arrays = cell ? &f.cell_data : &f.point_data;
        } else if (keyword == "SCALARS") {
            if (!arrays) return "SCALARS before CELL_DATA or POINT_DATA" + w.where();
            std::string name(w.next());
            std::string value_type(w.next());
            if (name.empty() || value_type.empty()) return "SCALARS: no name or type" + w.where();
            std::string_view components = w.rest_of_line();
            if (!components.empty() && components != "1") return "SCALARS: only one component is read" + w.where();
            if (w.next() != "LOOKUP_TABLE" || w.next().empty()) return "SCALARS: no LOOKUP_TABLE" + w.where();
            if (f.cell_data.count(name) || f.point_data.count(name)) return "array " + name + " twice" + w.where();
            const bool integral = value_type == "int" || value_type == "long" || value_type == "short";
            if (!integral && value_type != "double" && value_type != "float") return "SCALARS: type " + value_type + w.where();
            std::vector<double> data(std::size_t(values), 0);
            for (double& v : data) {
                if (integral) {
                    int64_t i = 0;
                    if (!w.integer(i)) return "SCALARS " + name + ": not an integer" + w.where();
                    v = double(i);
                } else if (!w.number(v)) {
                    return "SCALARS " + name + ": not a number" + w.where();
                }
            }
            (*arrays)[name] = std::move(data);
            f.data_type[name] = value_type;
        } else {
            return "unexpected " + std::string(keyword) + w.where();
        }
    }
    return {};
}

// --- SU2 native mesh ----------------------------------------------------------------------

struct Su2Marker {
    std::string tag;
    std::vector<std::array<int64_t, 2>> lines;  // its line elements' point indices
};

struct Su2File {
    std::vector<std::array<int64_t, 4>> quads;  // NELEM's elements, all quads, in file order
    std::vector<std::array<double, 2>> points;  // NPOIN's, in order: point i is line i
    std::vector<Su2Marker> markers;
};

namespace detail {

// The lines of a text as whitespace-separated words; blank lines dropped, each keeps its number.
struct Su2Lines {
    std::vector<std::vector<std::string_view>> words;
    std::vector<int32_t> number;
    std::size_t at = 0;

    explicit Su2Lines(std::string_view text) {
        int32_t line = 0;
        std::size_t start = 0;
        while (start < text.size()) {
            std::size_t end = text.find('\n', start);
            if (end == std::string_view::npos) end = text.size();
            ++line;
            std::vector<std::string_view> w;
            Words split(text.substr(start, end - start));
            while (!split.at_end()) w.push_back(split.next());
            if (!w.empty()) {
                words.push_back(std::move(w));
                number.push_back(line);
            }
            start = end + 1;
        }
    }
    bool done() const { return at >= words.size(); }
    std::string where() const { return " (line " + std::to_string(done() ? -1 : number[at]) + ")"; }
};

template <class Int>
bool su2_integer(std::string_view w, Int& v) {
    auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    return !w.empty() && r.ec == std::errc() && r.ptr == w.data() + w.size();
}

// A "KEY= n" line, n >= 0.
inline bool su2_count(Su2Lines& in, const char* key, int64_t& n) {
    if (in.done()) return false;
    const auto& w = in.words[in.at];
    if (w.size() != 2 || w[0] != key || !su2_integer(w[1], n) || n < 0) return false;
    ++in.at;
    return true;
}

}  // namespace detail

// "NDIME= 2", then NELEM= (quads only: "9 a b c d" with the element's index after or not),
// NPOIN= ("x y", with the point's index after or not), NMARK= (each "MARKER_TAG= tag",
// "MARKER_ELEMS= n", n lines "3 a b"), in that order, the order SU2's own example writes;
// an index given must be the element's or point's place (0-based), point numbers must be
// points of NPOIN, tags distinct; nothing else.
inline std::string read_su2(const std::string& text, Su2File& f) {
    using detail::su2_integer;
    detail::Su2Lines in(text);
    int64_t n = 0;
    if (!detail::su2_count(in, "NDIME=", n) || n != 2) return "no 'NDIME= 2' first" + in.where();
    if (!detail::su2_count(in, "NELEM=", n)) return "no NELEM=" + in.where();
    for (int64_t e = 0; e < n; ++e, ++in.at) {
        if (in.done()) return "NELEM: fewer elements than it says";
        const auto& w = in.words[in.at];
        int32_t type = 0;
        if (w.empty() || !su2_integer(w[0], type) || type != 9) return "NELEM: an element that is not a quad (9)" + in.where();
        if (w.size() != 5 && w.size() != 6) return "NELEM: a quad of other than 4 points" + in.where();
        std::array<int64_t, 4> q{};
        for (std::size_t k = 0; k < 4; ++k)
            if (!su2_integer(w[k + 1], q[k]) || q[k] < 0) return "NELEM: a bad point index" + in.where();
        int64_t index = -1;
        if (w.size() == 6 && (!su2_integer(w[5], index) || index != e)) return "NELEM: an element index out of place" + in.where();
        f.quads.push_back(q);
    }
    if (!detail::su2_count(in, "NPOIN=", n)) return "no NPOIN= after the elements" + in.where();
    for (int64_t i = 0; i < n; ++i, ++in.at) {
        if (in.done()) return "NPOIN: fewer points than it says";
        const auto& w = in.words[in.at];
        if (w.size() != 2 && w.size() != 3) return "NPOIN: not 'x y [index]'" + in.where();
        std::array<double, 2> p{};
        for (std::size_t k = 0; k < 2; ++k) {
            auto r = std::from_chars(w[k].data(), w[k].data() + w[k].size(), p[k]);
            if (r.ec != std::errc() || r.ptr != w[k].data() + w[k].size()) return "NPOIN: a bad coordinate" + in.where();
        }
        int64_t index = -1;
        if (w.size() == 3 && (!su2_integer(w[2], index) || index != i)) return "NPOIN: a point index out of place" + in.where();
        f.points.push_back(p);
    }
    const int64_t points = n;
    for (const auto& q : f.quads)
        for (int64_t v : q)
            if (v >= points) return "NELEM: a quad of a point NPOIN has not";
    if (!detail::su2_count(in, "NMARK=", n)) return "no NMARK= after the points" + in.where();
    std::set<std::string> tags;
    for (int64_t k = 0; k < n; ++k) {
        if (in.done()) return "NMARK: fewer markers than it says";
        Su2Marker marker;
        const auto& w = in.words[in.at];
        if (w.size() != 2 || w[0] != "MARKER_TAG=") return "no 'MARKER_TAG= tag'" + in.where();
        marker.tag = std::string(w[1]);
        if (!tags.insert(marker.tag).second) return "the tag " + marker.tag + " twice" + in.where();
        ++in.at;
        int64_t elements = 0;
        if (!detail::su2_count(in, "MARKER_ELEMS=", elements)) return "no MARKER_ELEMS= after the tag" + in.where();
        for (int64_t e = 0; e < elements; ++e, ++in.at) {
            if (in.done()) return "MARKER_ELEMS: fewer elements than it says";
            const auto& l = in.words[in.at];
            int32_t type = 0;
            std::array<int64_t, 2> line{};
            if (l.size() != 3 || !su2_integer(l[0], type) || type != 3 || !su2_integer(l[1], line[0]) ||
                !su2_integer(l[2], line[1]))
                return "a marker element that is not '3 a b'" + in.where();
            if (line[0] < 0 || line[0] >= points || line[1] < 0 || line[1] >= points)
                return "a marker line of a point NPOIN has not" + in.where();
            marker.lines.push_back(line);
        }
        f.markers.push_back(std::move(marker));
    }
    if (!in.done()) return "text after the markers" + in.where();
    return {};
}

// --- SVG ----------------------------------------------------------------------------------

// Every element closed, in order: "<a ...>" ... "</a>", or "<a .../>"; attribute values in
// quotes may hold no '<'. Empty when balanced, else the first problem.
inline std::string svg_tags_balanced(const std::string& text) {
    std::vector<std::string> open;
    bool root_closed = false;
    std::size_t at = 0;
    while ((at = text.find('<', at)) != std::string::npos) {
        std::size_t end = at + 1;
        bool quoted = false;
        while (end < text.size() && (quoted || text[end] != '>')) {
            if (text[end] == '"') quoted = !quoted;
            if (quoted && text[end] == '<') return "a '<' inside an attribute at " + std::to_string(end);
            ++end;
        }
        if (end >= text.size()) return "a tag not closed at " + std::to_string(at);
        std::string tag = text.substr(at + 1, end - at - 1);
        at = end + 1;
        if (tag.empty()) return "an empty tag";
        if (tag[0] == '?' || tag[0] == '!') continue;
        if (tag[0] == '/') {
            std::string name = tag.substr(1);
            if (open.empty() || open.back() != name) return "</" + name + "> closes " + (open.empty() ? "nothing" : open.back());
            open.pop_back();
            root_closed = open.empty();
            continue;
        }
        if (open.empty() && root_closed) return "an element after the root's end";
        const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
        if (name.empty()) return "a tag without a name";
        if (tag.back() != '/') open.push_back(name);
        else root_closed = root_closed || open.empty();
    }
    if (!open.empty()) return "<" + open.back() + "> never closed";
    return {};
}

}  // namespace cbtest
