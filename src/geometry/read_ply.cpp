// Reader of PLY surfaces (Stanford polygon format, design §9): ASCII and binary of either byte order.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string_view>

#include "geometry/limits.hpp"
#include "geometry/soup_builder.hpp"

namespace crossblock {

namespace {

using ll = long long;
constexpr int64_t kAnyInteger = std::numeric_limits<int64_t>::max();

enum class Type : uint8_t { none, int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct TypeName {
    const char* name;
    Type type;
};
constexpr TypeName kTypeNames[] = {
    {"char", Type::int8},     {"int8", Type::int8},       {"uchar", Type::uint8},   {"uint8", Type::uint8},
    {"short", Type::int16},   {"int16", Type::int16},     {"ushort", Type::uint16}, {"uint16", Type::uint16},
    {"int", Type::int32},     {"int32", Type::int32},     {"uint", Type::uint32},   {"uint32", Type::uint32},
    {"float", Type::float32}, {"float32", Type::float32}, {"double", Type::float64}, {"float64", Type::float64},
};

std::size_t size_of(Type t) {
    switch (t) {
    case Type::int8: case Type::uint8: return 1;
    case Type::int16: case Type::uint16: return 2;
    case Type::int32: case Type::uint32: case Type::float32: return 4;
    case Type::float64: return 8;
    case Type::none: break;
    }
    return 0;
}

bool is_integer(Type t) { return t != Type::float32 && t != Type::float64 && t != Type::none; }

const char* name_of(Type t) {
    for (const TypeName& n : kTypeNames)
        if (n.type == t) return n.name;
    return "?";
}

void range_of(Type t, int64_t& min, int64_t& max) {
    switch (t) {
    case Type::int8: min = -128, max = 127; return;
    case Type::uint8: min = 0, max = 255; return;
    case Type::int16: min = -32768, max = 32767; return;
    case Type::uint16: min = 0, max = 65535; return;
    case Type::int32: min = INT32_MIN, max = INT32_MAX; return;
    default: min = 0, max = UINT32_MAX; return;
    }
}

const char* const kAxis[3] = {"x", "y", "z"};

// What a property is to the surface; everything else is read past.
enum class Role : uint8_t { skip, x, y, z, indices };

struct Property {
    std::string_view name;
    Type type = Type::none;        // the scalar, or a list's items
    Type count_type = Type::none;  // none: not a list
    Role role = Role::skip;
    SourceLocation where;
};

struct Element {
    std::string_view name;
    int64_t count = 0;
    std::size_t first = 0, properties = 0;  // its range of PlyReader::properties_
    SourceLocation where;
};

enum class Encoding { ascii, little, big };

SourceLocation at_byte(std::size_t offset) {
    SourceLocation where;
    where.offset = int64_t(offset);
    return where;
}

// A face read before the vertices: split once they are there.
struct PendingFace {
    std::size_t first, count;  // its range of PlyReader::pending_refs_
    SourceLocation where;
};

class PlyReader {
public:
    PlyReader(TriangleSoup& soup, const char* data, std::size_t length)
        : soup_(soup), out_(soup), in_(out_.name(), data, length, Comments::none),
          data_(reinterpret_cast<const unsigned char*>(data)), length_(length), elements_(out_.memory()),
          properties_(out_.memory()), refs_(out_.memory()), pending_(out_.memory()),
          pending_refs_(out_.memory()) {}

    void read() {
        read_header();
        for (const Element& e : elements_) {
            for (int64_t i = 0; i < e.count; ++i) {
                if (encoding_ == Encoding::ascii) ascii_instance(e, i);
                else binary_instance(e, i);
            }
            if (&e == vertex_) split_pending();
        }
        if (encoding_ == Encoding::ascii && in_.next_statement()) {
            Token t = in_.next();
            in_.fail_at(Status::parse, t.where, "unexpected '%s' after the last element the header declares",
                        Quoted(t.text).text);
        }
        if (encoding_ != Encoding::ascii && pos_ != length_)
            out_.fail(Status::parse, at_byte(pos_), "%lld bytes after the last element the header declares",
                      ll(length_ - pos_));
        out_.finish(encoding_ == Encoding::ascii ? in_.end_of_input() : at_byte(length_),
                    face_ ? "the face element has no instance" : "the header declares no 'face' element");
    }

private:
    // ---- header ---------------------------------------------------------------------

    [[noreturn]] void unexpected(const Token& t, const char* expected) {
        in_.fail_at(Status::parse, t.where, "expected %s, found '%s'", expected, Quoted(t.text).text);
    }

    void header_line(const char* what) {
        if (!in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(), "the file ends inside the header: expected %s", what);
    }

    void read_header() {
        if (!in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(), "empty input: expected 'ply' as the first line");
        Token magic = in_.next();
        if (magic.text != "ply") unexpected(magic, "'ply' as the first line");
        in_.expect_line_end("'ply'");
        bool format_given = false;
        for (;;) {
            header_line("'end_header'");
            Token t = in_.next();
            if (t.text == "comment" || t.text == "obj_info") {
                in_.rest_of_line();
            } else if (!format_given) {
                if (t.text != "format")
                    unexpected(t, "'format ascii 1.0' (or binary_little_endian, binary_big_endian)");
                format();
                format_given = true;
            } else if (t.text == "element") {
                element(t);
            } else if (t.text == "property") {
                property(t);
            } else if (t.text == "end_header") {
                in_.expect_line_end("'end_header'");
                end_of_header(t.where);
                return;
            } else {
                unexpected(t, "'element', 'property', 'comment' or 'end_header'");
            }
        }
    }

    void format() {
        Token kind = in_.next();
        if (kind.text == "ascii") encoding_ = Encoding::ascii;
        else if (kind.text == "binary_little_endian") encoding_ = Encoding::little;
        else if (kind.text == "binary_big_endian") encoding_ = Encoding::big;
        else unexpected(kind, "ascii, binary_little_endian or binary_big_endian after 'format'");
        Token version = in_.next();
        if (version.text != "1.0") unexpected(version, "the version 1.0");
        in_.expect_line_end("the format line");
        soup_.binary = encoding_ != Encoding::ascii;
    }

    void element(const Token& t) {
        Element e;
        e.where = t.where;
        Token name = in_.next();
        if (name.text.empty()) unexpected(name, "the element's name");
        e.name = name.text;
        // Only the two elements read need be one of a kind (and checking others would take
        // time quadratic in a long header).
        if (e.name == "vertex" || e.name == "face")
            for (const Element& other : elements_)
                if (other.name == e.name)
                    in_.fail_at(Status::parse, name.where, "a second element '%s' (the first is at line %d)",
                                Quoted(e.name).text, int(other.where.line));
        SourceLocation at = in_.here();
        e.count = in_.integer("the element's count", -kAnyInteger, kAnyInteger);
        if (e.count < 0) in_.fail_at(Status::parse, at, "the element's count must be >= 0, found %lld", ll(e.count));
        int64_t max = e.name == "vertex" ? kMaxInputVertices : e.name == "face" ? kMaxInputTriangles : kAnyInteger;
        if (e.count > max)
            in_.fail_at(Status::limit, at, "%.*s count %lld is over the limit of %lld", int(e.name.size()),
                        e.name.data(), ll(e.count), ll(max));
        in_.expect_line_end("'element <name> <count>'");
        e.first = properties_.size();
        elements_.push_back(e);
    }

    Type type(const char* what) {
        Token t = in_.next();
        for (const TypeName& n : kTypeNames)
            if (t.text == n.name) return n.type;
        char shown[128];
        std::snprintf(shown, sizeof shown,
                      "%s (char, uchar, short, ushort, int, uint, float, double, int8 ... float64)", what);
        unexpected(t, shown);
    }

    void property(const Token& t) {
        if (elements_.empty()) in_.fail_at(Status::parse, t.where, "a property before any element");
        Property p;
        p.where = t.where;
        if (in_.peek().text == "list") {
            in_.next();
            SourceLocation at = in_.here();
            p.count_type = type("the list's count type");
            if (!is_integer(p.count_type))
                in_.fail_at(Status::parse, at, "a list's count type must be an integer type, found %s",
                            name_of(p.count_type));
        }
        p.type = type("the property's type");
        Token name = in_.next();
        if (name.text.empty()) unexpected(name, "the property's name");
        p.name = name.text;
        in_.expect_line_end(p.count_type == Type::none ? "'property <type> <name>'"
                                                        : "'property list <count type> <type> <name>'");
        properties_.push_back(p);
        ++elements_.back().properties;
    }

    // Finds the vertex and face elements and what each of their properties is to the surface.
    void end_of_header(SourceLocation end) {
        for (Element& e : elements_) {
            if (e.properties == 0 && e.count > 0)
                in_.fail_at(Status::parse, e.where, "element '%s' has %lld instances but no property",
                            Quoted(e.name).text, ll(e.count));
            if (e.name == "vertex") vertex_ = &e;
            if (e.name == "face") face_ = &e;
        }
        if (!vertex_) in_.fail_at(Status::parse, end, "the header declares no 'vertex' element");
        for (int a = 0; a < 3; ++a) {
            Property* found = nullptr;
            for (std::size_t i = vertex_->first; i < vertex_->first + vertex_->properties; ++i)
                if (properties_[i].name == kAxis[a]) {
                    if (found)
                        in_.fail_at(Status::parse, properties_[i].where, "a second property '%s' in the vertex element",
                                    kAxis[a]);
                    found = &properties_[i];
                }
            if (!found) in_.fail_at(Status::parse, vertex_->where, "the vertex element has no property '%s'", kAxis[a]);
            if (found->count_type != Type::none)
                in_.fail_at(Status::parse, found->where, "the vertex property '%s' is a list", kAxis[a]);
            found->role = Role(int(Role::x) + a);
        }
        if (!face_) return;
        Property* list = nullptr;
        for (std::size_t i = face_->first; i < face_->first + face_->properties; ++i)
            if (properties_[i].name == "vertex_indices" || properties_[i].name == "vertex_index") {
                if (list)
                    in_.fail_at(Status::parse, properties_[i].where,
                                "a second vertex index list in the face element ('vertex_indices' or 'vertex_index')");
                list = &properties_[i];
            }
        if (!list)
            in_.fail_at(Status::parse, face_->where, "the face element has no list property 'vertex_indices'");
        if (list->count_type == Type::none || !is_integer(list->type))
            in_.fail_at(Status::parse, list->where, "'%.*s' must be a list of an integer type",
                        int(list->name.size()), list->name.data());
        list->role = Role::indices;
        pos_ = in_.next_line_offset();
    }

    // ---- body -----------------------------------------------------------------------

    // A vertex index, checked against the count the header declares (the vertices may
    // come after the faces).
    void index(int64_t v, SourceLocation where) {
        if (v < 0 || v >= vertex_->count)
            out_.fail(Status::parse, where, "vertex index %lld is out of range: the vertices are numbered 0 to %lld",
                      ll(v), ll(vertex_->count - 1));
        refs_.push_back(int32_t(v));
    }

    void face_count(int64_t n, SourceLocation where) {
        if (n < 3) out_.fail(Status::parse, where, "a face needs at least 3 vertices, found %lld", ll(n));
    }

    void end_instance(const Element& e, SourceLocation where, const Vec3& p) {
        if (&e == vertex_) out_.add_point(p, where);
        if (&e != face_) return;
        if (int64_t(soup_.points.size()) == vertex_->count) return out_.add_face(refs_.data(), refs_.size(), where);
        pending_.push_back({pending_refs_.size(), refs_.size(), where});
        pending_refs_.insert(pending_refs_.end(), refs_.begin(), refs_.end());
    }

    void split_pending() {
        for (const PendingFace& f : pending_) out_.add_face(pending_refs_.data() + f.first, f.count, f.where);
        pending_.clear();
    }

    int64_t ascii_integer(Type t, const char* what) {
        SourceLocation at = in_.here();
        int64_t v = in_.integer(what, -kAnyInteger, kAnyInteger);
        int64_t min, max;
        range_of(t, min, max);
        if (v < min || v > max)
            in_.fail_at(Status::parse, at, "%s %lld is out of the range of its type, %s", what, ll(v), name_of(t));
        return v;
    }

    double ascii_value(Type t, const char* what) {
        return is_integer(t) ? double(ascii_integer(t, what)) : in_.number(what);
    }

    void ascii_instance(const Element& e, int64_t i) {
        if (!in_.next_statement())
            in_.fail_at(Status::parse, in_.end_of_input(),
                        "the file ends after %lld of the %lld instances of element '%s' the header declares", ll(i),
                        ll(e.count), Quoted(e.name).text);
        SourceLocation where = in_.here();
        double xyz[3] = {0, 0, 0};
        refs_.clear();
        for (std::size_t k = e.first; k < e.first + e.properties; ++k) {
            const Property& p = properties_[k];
            if (p.count_type == Type::none) {
                if (p.role == Role::skip || p.role == Role::indices) {
                    ascii_value(p.type, "a property value");
                    continue;
                }
                SourceLocation at = in_.here();
                int a = int(p.role) - int(Role::x);
                xyz[a] = ascii_value(p.type, kAxis[a]);
                out_.check_coordinate(xyz[a], kAxis[a], at);
                continue;
            }
            SourceLocation at = in_.here();
            int64_t n = ascii_integer(p.count_type, "a list's count");
            if (n < 0) in_.fail_at(Status::parse, at, "a list's count must be >= 0, found %lld", ll(n));
            if (p.role == Role::indices) face_count(n, at);
            for (int64_t j = 0; j < n; ++j) {
                SourceLocation item = in_.here();
                if (in_.at_line_end())
                    in_.fail_at(Status::parse, item, "expected item %lld of the list's %lld", ll(j + 1), ll(n));
                if (p.role == Role::indices) index(ascii_integer(p.type, "a vertex index"), item);
                else ascii_value(p.type, "a list item");
            }
        }
        in_.expect_line_end("the element's properties");
        end_instance(e, where, {xyz[0], xyz[1], xyz[2]});
    }

    // The raw bytes of a value of size n at pos_, in the file's byte order.
    uint64_t raw(std::size_t n) {
        uint64_t bits = 0;
        for (std::size_t k = 0; k < n; ++k) {
            std::size_t byte = encoding_ == Encoding::little ? n - 1 - k : k;
            bits = bits << 8 | data_[pos_ + byte];
        }
        pos_ += n;
        return bits;
    }

    void need(std::size_t bytes, const Element& e, int64_t i) {
        if (length_ - pos_ < bytes) truncated(e, i);
    }

    [[noreturn]] void truncated(const Element& e, int64_t i) {
        out_.fail(Status::parse, at_byte(length_),
                      "the file ends inside instance %lld of the %lld of element '%s' the header declares", ll(i + 1),
                      ll(e.count), Quoted(e.name).text);
    }

    // A scalar of type t whose bytes are there.
    double binary_value(Type t, int64_t* integer) {
        uint64_t b = raw(size_of(t));
        int64_t v = 0;
        switch (t) {
        case Type::int8: v = int8_t(uint8_t(b)); break;
        case Type::uint8: case Type::uint16: case Type::uint32: v = int64_t(b); break;
        case Type::int16: v = int16_t(uint16_t(b)); break;
        case Type::int32: v = int32_t(uint32_t(b)); break;
        case Type::float32: {
            uint32_t bits = uint32_t(b);
            float f;
            std::memcpy(&f, &bits, sizeof f);
            return double(f);
        }
        case Type::float64: {
            double d;
            std::memcpy(&d, &b, sizeof d);
            return d;
        }
        case Type::none: break;
        }
        if (integer) *integer = v;
        return double(v);
    }

    void binary_instance(const Element& e, int64_t i) {
        SourceLocation where = at_byte(pos_);
        double xyz[3] = {0, 0, 0};
        refs_.clear();
        for (std::size_t k = e.first; k < e.first + e.properties; ++k) {
            const Property& p = properties_[k];
            if (p.count_type == Type::none) {
                need(size_of(p.type), e, i);
                SourceLocation at = at_byte(pos_);
                if (p.role == Role::skip || p.role == Role::indices) {
                    pos_ += size_of(p.type);
                    continue;
                }
                int a = int(p.role) - int(Role::x);
                xyz[a] = binary_value(p.type, nullptr);
                out_.check_coordinate(xyz[a], kAxis[a], at);
                continue;
            }
            need(size_of(p.count_type), e, i);
            SourceLocation at = at_byte(pos_);
            int64_t n = 0;
            binary_value(p.count_type, &n);
            if (n < 0) out_.fail(Status::parse, at, "a list's count must be >= 0, found %lld", ll(n));
            if (p.role == Role::indices) face_count(n, at);
            std::size_t item = size_of(p.type);
            if (uint64_t(n) > (length_ - pos_) / item) truncated(e, i);
            if (p.role != Role::indices) {
                pos_ += std::size_t(n) * item;
                continue;
            }
            for (int64_t j = 0; j < n; ++j) {
                SourceLocation item_at = at_byte(pos_);
                int64_t v = 0;
                binary_value(p.type, &v);
                index(v, item_at);
            }
        }
        end_instance(e, where, {xyz[0], xyz[1], xyz[2]});
    }

    TriangleSoup& soup_;
    SoupBuilder out_;
    LineReader in_;
    const unsigned char* data_;
    std::size_t length_;
    std::size_t pos_ = 0;  // binary: the next byte of the body
    Encoding encoding_ = Encoding::ascii;
    Vector<Element> elements_;
    Vector<Property> properties_;
    const Element* vertex_ = nullptr;
    const Element* face_ = nullptr;
    Vector<int32_t> refs_;  // the current face's indices
    Vector<PendingFace> pending_;
    Vector<int32_t> pending_refs_;
};

}  // namespace

void read_ply(TriangleSoup& soup, const char* data, std::size_t length) {
    PlyReader(soup, data, length).read();
}

}  // namespace crossblock
