// What every surface reader produces (design §9): points and triangles as the file gave
// them, before welding, orienting or any check of the shape (geometry/surface.hpp does that).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <string>

#include "core/vec3.hpp"
#include "geometry/domain.hpp"

namespace crossblock {

// A polyline the file marks (OBJ 'l', an MSH line element chain): it becomes a feature.
struct SoupLine {
    explicit SoupLine(std::pmr::memory_resource* m) : points(m), name(m) {}
    Vector<int32_t> points;   // indices into TriangleSoup::points
    SourceLocation where;     // of its first statement or element
    std::pmr::string name;    // MSH physical name; empty when the file gives none
};

struct TriangleSoup {
    explicit TriangleSoup(std::pmr::memory_resource* m)
        : name(m), points(m), point_where(m), triangles(m), triangle_where(m), lines(m) {}

    std::pmr::string name;    // file name for messages
    bool binary = false;      // locations are byte offsets (SourceLocation::offset), not lines

    Vector<Vec3> points;                       // finite, as read
    Vector<SourceLocation> point_where;        // of each point's statement or record
    Vector<std::array<int32_t, 3>> triangles;  // 0-based, every index < points.size()
    Vector<SourceLocation> triangle_where;     // of each face (a split polygon: its face's)
    Vector<SoupLine> lines;
    int32_t input_faces = 0;                   // faces as the file counts them (before splits)
};

// Surface file kinds, chosen by the caller from the extension.
enum class SurfaceFormat { obj, off, ply, stl, msh };

// Each reader fills an empty soup (its name set, for messages) and throws Failure
// (Status::parse, Status::limit) on bad input, with FILE:LINE:COL for text and
// FILE: byte N for binary. Counts and indices in the file are never trusted.
void read_obj(TriangleSoup& soup, const char* data, std::size_t length);
void read_off(TriangleSoup& soup, const char* data, std::size_t length);
void read_ply(TriangleSoup& soup, const char* data, std::size_t length);
void read_stl(TriangleSoup& soup, const char* data, std::size_t length);
void read_msh(TriangleSoup& soup, const char* data, std::size_t length);  // MSH 2.2 and 4.1
void read_surface(TriangleSoup& soup, SurfaceFormat format, const char* data, std::size_t length);

}  // namespace crossblock
