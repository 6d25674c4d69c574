// Delaunay triangulation of the input points by incremental insertion in a biased randomized insertion order over a Hilbert curve (Amenta, Choi & Rote's BRIO), paper §4.5.
#include <algorithm>
#include <cmath>

#include "core/failure.hpp"
#include "mesh/space_filling.hpp"
#include "mesh/work_mesh.hpp"

namespace crossblock {
namespace tri {

namespace {

// A fixed scrambling of the index (splitmix64's finaliser): the "random" of BRIO, repeatable.
uint64_t scramble(uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

struct Keyed {
    uint64_t key;
    int32_t vertex;
};

}  // namespace

void triangulate_points(WorkMesh& m) {
    const int32_t n = m.input_count;
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (int32_t v = 0; v < n; ++v) {
        Vec2 p = m.at(v);
        x0 = std::min(x0, p.x);
        y0 = std::min(y0, p.y);
        x1 = std::max(x1, p.x);
        y1 = std::max(y1, p.y);
    }
    // A box well clear of the points, so that the triangulation covers all of them; its corners
    // are ordinary points, and no triangle touching them survives (they are outside every loop).
    const double extent = std::max(x1 - x0, y1 - y0);
    const double margin = extent;
    m.box_first = int32_t(m.xy.size());
    m.add_vertex({x0 - margin, y0 - margin}, 0, -1);
    m.add_vertex({x1 + margin, y0 - margin}, 0, -1);
    m.add_vertex({x1 + margin, y1 + margin}, 0, -1);
    m.add_vertex({x0 - margin, y1 + margin}, 0, -1);
    const int32_t b = m.box_first;
    const int32_t t0 = m.new_triangle(), t1 = m.new_triangle();
    // t0 = (b0, b1, b2), t1 = (b0, b2, b3); they share b2-b0 (edge 1 of t0, edge 2 of t1).
    const int32_t corners[6] = {b, b + 1, b + 2, b, b + 2, b + 3};
    for (int32_t k = 0; k < 6; ++k) {
        m.tv[std::size_t(k)] = corners[k];
        m.tn[std::size_t(k)] = encode_edge(-1, false);
    }
    m.set_twin(3 * t0 + 1, 3 * t1 + 2, false);
    m.set_twin(3 * t1 + 2, 3 * t0 + 1, false);

    // BRIO: rounds of growing size (about half the points in the last, a quarter in the one
    // before, ...), each round in Hilbert order. Early rounds spread out over the domain keep the
    // cavities small; the curve keeps the walks short.
    Vector<Keyed> order(m.memory);
    order.resize(std::size_t(n));
    const CurveGrid grid(x0, y0, x1, y1);
    constexpr uint32_t kRounds = 24;
    for (int32_t v = 0; v < n; ++v) {
        uint64_t r = scramble(uint64_t(v)) | (1ull << (kRounds - 1));
        uint32_t zeros = 0;
        while (!(r & 1)) {
            r >>= 1;
            ++zeros;
        }
        uint64_t round = kRounds - 1 - zeros;  // zeros == 0 (half of them): the last round
        order[std::size_t(v)] = {(round << 32) | grid.hilbert(m.at(v)), v};
    }
    std::sort(order.begin(), order.end(), [](const Keyed& p, const Keyed& q) {
        return p.key != q.key ? p.key < q.key : p.vertex < q.vertex;
    });

    int32_t t = t0;
    for (const Keyed& k : order) {
        Vec2 p = m.at(k.vertex);
        t = m.locate(p, t);
        if (t < 0 || m.grow_cavity(p, t, -1, false) != CavityStatus::ok)
            throw Failure(Status::internal, {}, "triangulate: inserting an input point failed");
        m.fill_cavity(k.vertex, -1, -1);
        t = m.created[0];
    }
}

}  // namespace tri
}  // namespace crossblock
