// Messages of the surface cleaning that name the soup's elements where the file has them (design §9).
#include <cstdarg>
#include <cstdio>

#include "geometry/diagnostic.hpp"
#include "geometry/surface_steps.hpp"

namespace crossblock {

void fail_soup(const TriangleSoup& soup, Status status, SourceLocation where, const char* format, ...) {
    char text[Failure::kMessageCapacity];
    va_list args;
    va_start(args, format);
    std::vsnprintf(text, sizeof text, format, args);
    va_end(args);
    fail_named(soup.name.empty() ? "geometry" : soup.name.c_str(), status, where, "%s", text);
}

namespace {

template <class Locations>
SourceLocation at(const Locations& where, int32_t i) {
    return i >= 0 && std::size_t(i) < where.size() ? where[std::size_t(i)] : SourceLocation{};
}

}  // namespace

SourceLocation face_where(const TriangleSoup& soup, int32_t input_triangle) {
    return at(soup.triangle_where, input_triangle);
}

SourceLocation point_where(const TriangleSoup& soup, int32_t input_point) {
    return at(soup.point_where, input_point);
}

SourceLocation line_where(const TriangleSoup& soup, int32_t line) {
    if (line < 0 || std::size_t(line) >= soup.lines.size()) return {};
    return soup.lines[std::size_t(line)].where;
}

const char* face_name(const TriangleSoup& soup, int32_t input_triangle, char* out, std::size_t size) {
    SourceLocation w = face_where(soup, input_triangle);
    if (w.line > 0)
        std::snprintf(out, size, "the face on line %d", int(w.line));
    else if (w.offset >= 0)
        std::snprintf(out, size, "the face at byte %lld", static_cast<long long>(w.offset));
    else
        std::snprintf(out, size, "triangle %d", int(input_triangle));
    return out;
}

const char* point_text(const Vec3& p, char* out, std::size_t size) {
    std::snprintf(out, size, "(%.9g, %.9g, %.9g)", p.x, p.y, p.z);
    return out;
}

}  // namespace crossblock
