// Renumbering of a triangulation's refinement vertices along a space-filling curve and of its triangles after them: refinement creates both in no spatial order, and the field stage is bound by memory latency otherwise.
#include "mesh/locality.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "mesh/space_filling.hpp"

namespace crossblock {

namespace {

// Puts the record whose old index is order[k] at position first + k, `width` values a record:
// gathered into scratch (reads scattered, writes in order, so the loads overlap) and copied back.
template <class T>
void gather(std::pmr::vector<T>& a, std::size_t width, std::size_t first, const int32_t* order, std::size_t n,
            std::pmr::vector<uint64_t>& scratch) {
    if (n == 0) return;  // and no memcpy from a vector that may have no storage
    const std::size_t record = sizeof(T) * width;
    scratch.resize((n * record + sizeof(uint64_t) - 1) / sizeof(uint64_t));
    unsigned char* out = reinterpret_cast<unsigned char*>(scratch.data());
    const unsigned char* in = reinterpret_cast<const unsigned char*>(a.data());
    for (std::size_t k = 0; k < n; ++k) std::memcpy(out + k * record, in + std::size_t(order[k]) * record, record);
    std::memcpy(reinterpret_cast<unsigned char*>(a.data()) + first * record, out, n * record);
}

}  // namespace

void order_for_locality(TriMesh& m, int32_t first_free, std::pmr::memory_resource* memory) {
    const int32_t nv = m.vertex_count(), nt = m.triangle_count();
    if (nv == 0) return;
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (Vec2 p : m.vertices) {
        x0 = std::min(x0, p.x);
        y0 = std::min(y0, p.y);
        x1 = std::max(x1, p.x);
        y1 = std::max(y1, p.y);
    }
    const CurveGrid grid(x0, y0, x1, y1);
    std::pmr::vector<uint64_t> scratch(memory);
    std::pmr::vector<int32_t> order(memory), new_of_old(memory);

    // Vertices from first_free on, by curve index, ties by old number.
    {
        std::pmr::vector<uint64_t> keys(std::size_t(nv - first_free), 0, memory);
        for (int32_t v = first_free; v < nv; ++v)
            keys[std::size_t(v - first_free)] = (uint64_t(grid.morton(m.vertices[std::size_t(v)])) << 32) | uint32_t(v);
        std::sort(keys.begin(), keys.end());
        order.resize(keys.size());
        for (std::size_t k = 0; k < keys.size(); ++k) order[k] = int32_t(uint32_t(keys[k]));
    }
    new_of_old.resize(std::size_t(nv));
    for (int32_t v = 0; v < first_free; ++v) new_of_old[std::size_t(v)] = v;
    for (std::size_t k = 0; k < order.size(); ++k) new_of_old[std::size_t(order[k])] = first_free + int32_t(k);
    gather(m.vertices, 1, std::size_t(first_free), order.data(), order.size(), scratch);
    gather(m.vertex_flags, 1, std::size_t(first_free), order.data(), order.size(), scratch);
    gather(m.vertex_owner, 1, std::size_t(first_free), order.data(), order.size(), scratch);
    for (int32_t& v : m.triangles) v = new_of_old[std::size_t(v)];
    for (int32_t& v : m.input_vertices) v = new_of_old[std::size_t(v)];

    // Triangles by their lowest vertex, ties by old number: a counting sort, linear.
    std::pmr::vector<int32_t>& start = new_of_old;  // reused: per vertex, then per triangle
    start.assign(std::size_t(nv) + 1, 0);
    auto lowest = [&](int32_t t) {
        const int32_t* r = &m.triangles[3 * std::size_t(t)];
        return std::min(r[0], std::min(r[1], r[2]));
    };
    for (int32_t t = 0; t < nt; ++t) ++start[std::size_t(lowest(t)) + 1];
    for (int32_t v = 0; v < nv; ++v) start[std::size_t(v) + 1] += start[std::size_t(v)];
    order.resize(std::size_t(nt));
    for (int32_t t = 0; t < nt; ++t) order[std::size_t(start[std::size_t(lowest(t))]++)] = t;
    gather(m.triangles, 3, 0, order.data(), order.size(), scratch);
    gather(m.neighbours, 3, 0, order.data(), order.size(), scratch);
    gather(m.edge_tags, 3, 0, order.data(), order.size(), scratch);
    new_of_old.resize(std::size_t(nt));
    for (int32_t k = 0; k < nt; ++k) new_of_old[std::size_t(order[std::size_t(k)])] = k;
    for (int32_t& t : m.neighbours)
        if (t >= 0) t = new_of_old[std::size_t(t)];
}

}  // namespace crossblock
