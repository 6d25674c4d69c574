// Test helper: a small closed surface (a torus of quads with a seam line) and writers of it in every surface format the readers take, in memory.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace cbtest {

struct TestSurface {
    std::vector<std::array<double, 3>> points;
    std::vector<std::array<int32_t, 4>> quads;      // convex, counter-clockwise seen from outside
    std::vector<int32_t> seam;                      // a closed polyline of point indices
    // The quads split as the readers split a convex polygon: a fan from its first vertex.
    std::vector<std::array<int32_t, 3>> triangles() const {
        std::vector<std::array<int32_t, 3>> t;
        for (const auto& q : quads) {
            t.push_back({q[0], q[1], q[2]});
            t.push_back({q[0], q[2], q[3]});
        }
        return t;
    }
};

// A torus of nu x nv quads (radii 2 and 0.7), each an isosceles trapezoid and so planar and
// convex; the seam runs round the tube at u = 0.
inline TestSurface torus(int nu, int nv) {
    TestSurface s;
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
            s.points.push_back({(2 + 0.7 * std::cos(v)) * std::cos(u), (2 + 0.7 * std::cos(v)) * std::sin(u),
                                0.7 * std::sin(v)});
        }
    auto at = [&](int i, int j) { return int32_t((i % nu) * nv + (j % nv)); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) s.quads.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    for (int j = 0; j <= nv; ++j) s.seam.push_back(at(0, j));
    return s;
}

inline std::string shortest(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

inline std::string xyz(const std::array<double, 3>& p) {
    return shortest(p[0]) + " " + shortest(p[1]) + " " + shortest(p[2]);
}

// OBJ: quads with v//vn references and negative indices on every other face, the seam as 'l'.
inline std::string write_obj(const TestSurface& s) {
    std::string t = "# torus\no torus\n";
    for (const auto& p : s.points) t += "v " + xyz(p) + "\n";
    t += "vn 0 0 1\ng faces\ns off\n";
    int32_t n = int32_t(s.points.size());
    for (std::size_t f = 0; f < s.quads.size(); ++f) {
        t += "f";
        for (int32_t v : s.quads[f])
            t += f % 2 ? " " + std::to_string(v - n) + "//1" : " " + std::to_string(v + 1);
        t += "\n";
    }
    t += "l";
    for (int32_t v : s.seam) t += " " + std::to_string(v + 1);
    return t + "\n";
}

inline std::string write_off(const TestSurface& s) {
    std::string t = "OFF\n# torus\n" + std::to_string(s.points.size()) + " " + std::to_string(s.quads.size()) + " 0\n";
    for (const auto& p : s.points) t += xyz(p) + "\n";
    for (const auto& q : s.quads)
        t += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
             std::to_string(q[3]) + "\n";
    return t;
}

// Bytes of a value in either order.
template <class T>
void put(std::string& out, T value, bool big) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof b);
    for (std::size_t k = 0; k < sizeof b; ++k) out += char(b[big ? sizeof b - 1 - k : k]);  // the host is little-endian
}

// PLY with double coordinates, an extra uchar per vertex and triangles as uchar-count int lists.
enum class PlyEncoding { ascii, little, big };
inline std::string write_ply(const TestSurface& s, PlyEncoding e) {
    auto triangles = s.triangles();
    std::string t = "ply\nformat ";
    t += e == PlyEncoding::ascii ? "ascii" : e == PlyEncoding::little ? "binary_little_endian" : "binary_big_endian";
    t += " 1.0\ncomment torus\nelement vertex " + std::to_string(s.points.size()) +
         "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar quality\nelement face " +
         std::to_string(triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
    bool big = e == PlyEncoding::big;
    for (const auto& p : s.points) {
        if (e == PlyEncoding::ascii) {
            t += xyz(p) + " 7\n";
        } else {
            for (double c : p) put(t, c, big);
            put(t, uint8_t(7), big);
        }
    }
    for (const auto& f : triangles) {
        if (e == PlyEncoding::ascii) {
            t += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
        } else {
            put(t, uint8_t(3), big);
            for (int32_t v : f) put(t, v, big);
        }
    }
    return t;
}

inline std::string write_stl_ascii(const TestSurface& s) {
    std::string t = "solid torus\n";
    for (const auto& f : s.triangles()) {
        t += "  facet normal 0 0 1\n    outer loop\n";
        for (int32_t v : f) t += "      vertex " + xyz(s.points[std::size_t(v)]) + "\n";
        t += "    endloop\n  endfacet\n";
    }
    return t + "endsolid torus\n";
}

// Binary STL whose 80-byte header starts with "solid", as some writers do: the size decides.
inline std::string write_stl_binary(const TestSurface& s) {
    auto triangles = s.triangles();
    std::string t = "solid torus, but binary";
    t.resize(80, ' ');
    put(t, uint32_t(triangles.size()), false);
    for (const auto& f : triangles) {
        for (int k = 0; k < 3; ++k) put(t, 0.0f, false);
        for (int32_t v : f)
            for (double c : s.points[std::size_t(v)]) put(t, float(c), false);
        put(t, uint16_t(0), false);
    }
    return t;
}

// MSH 2.2: sparse node tags (10 + 3 i), the quads as triangles (type 2) and the seam as line
// elements (type 1) in physical group 7, "seam".
inline std::string write_msh2(const TestSurface& s) {
    auto tag = [](int32_t v) { return std::to_string(10 + 3 * v); };
    auto triangles = s.triangles();
    std::string t = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n1 7 \"seam\"\n2 1 \"torus\"\n"
                    "$EndPhysicalNames\n$Nodes\n" + std::to_string(s.points.size()) + "\n";
    for (std::size_t i = 0; i < s.points.size(); ++i) t += tag(int32_t(i)) + " " + xyz(s.points[i]) + "\n";
    t += "$EndNodes\n$Elements\n" + std::to_string(s.seam.size() - 1 + triangles.size()) + "\n";
    int e = 1;
    for (std::size_t k = 0; k + 1 < s.seam.size(); ++k)
        t += std::to_string(e++) + " 1 2 7 3 " + tag(s.seam[k]) + " " + tag(s.seam[k + 1]) + "\n";
    for (const auto& f : triangles)
        t += std::to_string(e++) + " 2 2 1 1 " + tag(f[0]) + " " + tag(f[1]) + " " + tag(f[2]) + "\n";
    return t + "$EndElements\n";
}

// MSH 4.1: one node block, the seam on curve 3 (physical group 7, "seam"), the faces on surface 1.
inline std::string write_msh4(const TestSurface& s) {
    auto tag = [](int32_t v) { return std::to_string(10 + 3 * v); };
    auto triangles = s.triangles();
    std::size_t n = s.points.size();
    std::string t = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n1 7 \"seam\"\n$EndPhysicalNames\n"
                    "$Entities\n0 1 1 0\n3 -3 -3 -1 3 3 1 1 7 0\n1 -3 -3 -1 3 3 1 1 1 0\n$EndEntities\n";
    t += "$Nodes\n1 " + std::to_string(n) + " 10 " + tag(int32_t(n - 1)) + "\n2 1 0 " + std::to_string(n) + "\n";
    for (std::size_t i = 0; i < n; ++i) t += tag(int32_t(i)) + "\n";
    for (std::size_t i = 0; i < n; ++i) t += xyz(s.points[i]) + "\n";
    std::size_t lines = s.seam.size() - 1;
    t += "$EndNodes\n$Elements\n2 " + std::to_string(lines + triangles.size()) + " 1 " +
         std::to_string(lines + triangles.size()) + "\n1 3 1 " + std::to_string(lines) + "\n";
    int e = 1;
    for (std::size_t k = 0; k < lines; ++k) t += std::to_string(e++) + " " + tag(s.seam[k]) + " " + tag(s.seam[k + 1]) + "\n";
    t += "2 1 2 " + std::to_string(triangles.size()) + "\n";
    for (const auto& f : triangles) t += std::to_string(e++) + " " + tag(f[0]) + " " + tag(f[1]) + " " + tag(f[2]) + "\n";
    return t + "$EndElements\n";
}

}  // namespace cbtest
