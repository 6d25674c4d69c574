// What the surface readers share (design §9): points checked against the limits, faces
// split into triangles, messages that name the file.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <string_view>

#include "geometry/line_reader.hpp"
#include "geometry/triangle_soup.hpp"

namespace crossblock {

// Bytes of the input made safe to quote in a message (quote_token): "%s", Quoted(t).text.
struct Quoted {
    explicit Quoted(std::string_view bytes);
    char text[256];
};

class SoupBuilder {
public:
    explicit SoupBuilder(TriangleSoup& soup);

    const char* name() const { return name_; }  // the soup's name, or "geometry" as for a domain
    std::pmr::memory_resource* memory() const { return soup_.points.get_allocator().resource(); }
    int32_t point_count() const { return int32_t(soup_.points.size()); }
    const Vec3& point(int32_t i) const { return soup_.points[std::size_t(i)]; }

    [[noreturn]] void fail(Status status, SourceLocation where, const char* format, ...)
#if defined(__GNUC__)
        __attribute__((format(printf, 4, 5)))
#endif
        ;

    // A coordinate of a point: finite and of magnitude at most kMaxInputCoordinate.
    void check_coordinate(double value, const char* what, SourceLocation where);
    // A coordinate token of a text format, checked.
    double read_coordinate(LineReader& in, const char* what);
    // Appends a point whose coordinates were checked; Status::limit past kMaxInputVertices.
    int32_t add_point(const Vec3& p, SourceLocation where);
    // A face of n >= 3 point indices (each < point_count()): a triangle as it is, a polygon
    // convex in its best-fit plane as a fan from its first vertex; any other is refused.
    void add_face(const int32_t* v, std::size_t n, SourceLocation where);
    // A polyline of n >= 2 point indices; name may be empty.
    void add_line(const int32_t* v, std::size_t n, SourceLocation where, std::string_view name);
    // After the last face: a file without one triangle is refused at `end`.
    void finish(SourceLocation end, const char* expected);

private:
    void add_triangle(int32_t a, int32_t b, int32_t c, SourceLocation where);
    void check_convex(const int32_t* v, std::size_t n, SourceLocation where);

    TriangleSoup& soup_;
    const char* name_;
};

}  // namespace crossblock
