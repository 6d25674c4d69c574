// The triangulator's input as a planar straight-line graph: merged points, segments, and the input angles that decide concentric-shell splitting (Ruppert 1995; Shewchuk 2002), paper §4.5.
#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "mesh/work_mesh.hpp"

namespace crossblock {
namespace tri {

namespace {


}  // namespace

double build_input(WorkMesh& m, const Domain& domain, Vector<int32_t>& input_vertices) {
    Vector<int32_t>& input_owner = m.input_owner;
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    std::size_t total = 0;
    auto grow = [&](const Vector<Vec2>& points) {
        for (Vec2 p : points) {
            x0 = std::min(x0, p.x);
            y0 = std::min(y0, p.y);
            x1 = std::max(x1, p.x);
            y1 = std::max(y1, p.y);
        }
        total += points.size();
    };
    for (const Loop& l : domain.loops) grow(l.points);
    for (const Feature& f : domain.features) grow(f.points);

    // Work at a power-of-two scale that makes the extent about 1: exact both ways (so input
    // points come out bit-identical), invisible to the predicates, and it keeps products of
    // squared lengths in the quality tests far from overflow and underflow whatever the units.
    int exponent = 0;
    std::frexp(std::max(x1 - x0, y1 - y0), &exponent);
    const double scale = std::ldexp(1.0, -exponent);

    struct Point {
        Vec2 p;
        int32_t input;
    };
    Vector<Point> points(m.memory);
    points.reserve(total);
    for (const Loop& l : domain.loops)
        for (Vec2 p : l.points) points.push_back({scale * p, int32_t(points.size())});
    for (const Feature& f : domain.features)
        for (Vec2 p : f.points) points.push_back({scale * p, int32_t(points.size())});

    // Equal points (a feature ending on a loop vertex, features sharing a point) become one
    // vertex, numbered by its first appearance.
    Vector<Point> sorted(points, m.memory);
    std::sort(sorted.begin(), sorted.end(), [](const Point& a, const Point& b) {
        if (a.p.x != b.p.x) return a.p.x < b.p.x;
        if (a.p.y != b.p.y) return a.p.y < b.p.y;
        return a.input < b.input;
    });
    Vector<int32_t> representative(m.memory);
    representative.resize(total);
    for (std::size_t i = 0; i < total; ++i) {
        bool same = i > 0 && sorted[i].p == sorted[i - 1].p;
        representative[std::size_t(sorted[i].input)] =
            same ? representative[std::size_t(sorted[i - 1].input)] : sorted[i].input;
    }
    input_vertices.resize(total);
    int32_t count = 0;
    for (std::size_t i = 0; i < total; ++i) {
        int32_t r = representative[i];
        input_vertices[i] = int32_t(i) == r ? count++ : input_vertices[std::size_t(r)];
    }
    m.input_count = count;
    m.xy.resize(std::size_t(count));
    m.flags.assign(std::size_t(count), kVertexInput);
    m.vseg.assign(std::size_t(count), -1);
    input_owner.assign(std::size_t(count), kNoTag);
    for (std::size_t i = 0; i < total; ++i) m.xy[std::size_t(input_vertices[i])] = points[i].p;

    std::size_t base = 0;
    auto owned = [&](int32_t v, int32_t owner, uint8_t bit) {
        m.flags[std::size_t(v)] |= bit;
        if (input_owner[std::size_t(v)] == kNoTag) input_owner[std::size_t(v)] = owner;
    };
    for (std::size_t l = 0; l < domain.loops.size(); ++l) {
        std::size_t n = domain.loops[l].points.size();
        for (std::size_t k = 0; k < n; ++k) {
            int32_t a = input_vertices[base + k], b = input_vertices[base + (k + 1) % n];
            owned(a, loop_tag(int32_t(l)), kVertexLoop);
            m.segments.push_back({a, b, loop_tag(int32_t(l))});
        }
        base += n;
    }
    for (std::size_t f = 0; f < domain.features.size(); ++f) {
        std::size_t n = domain.features[f].points.size();
        for (std::size_t k = 0; k < n; ++k) {
            int32_t a = input_vertices[base + k];
            owned(a, feature_tag(int32_t(f)), kVertexFeature);
            if (k + 1 < n) {
                int32_t b = input_vertices[base + k + 1];
                if (a != b) m.segments.push_back({a, b, feature_tag(int32_t(f))});
            }
        }
        base += n;
    }
    Vector<std::size_t> loop_start(domain.loops.size() + 1, 0, m.memory);
    for (std::size_t l = 0; l < domain.loops.size(); ++l)
        loop_start[l + 1] = loop_start[l] + domain.loops[l].points.size();
    for (const Corner& c : domain.corners)
        m.flags[std::size_t(input_vertices[loop_start[std::size_t(c.loop)] + std::size_t(c.vertex)])] |=
            kVertexCorner;
    return scale;
}

void classify_input_angles(WorkMesh& m) {
    // Segments round each input vertex, in compressed rows.
    const std::size_t n = std::size_t(m.input_count);
    Vector<int32_t> start(n + 1, 0, m.memory);
    for (const Segment& s : m.segments) {
        ++start[std::size_t(s.a) + 1];
        ++start[std::size_t(s.b) + 1];
    }
    for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
    struct Spoke {
        double angle;
        bool exterior_after;  // the wedge from this spoke counter-clockwise to the next is outside
    };
    Vector<Spoke> spokes(std::size_t(start[n]), Spoke{0, false}, m.memory);
    Vector<int32_t> fill(start.begin(), start.end() - 1, m.memory);
    for (const Segment& s : m.segments) {
        Vec2 a = m.at(s.a), b = m.at(s.b);
        // The domain is on the left of a loop, so the wedge that starts at the incoming
        // segment's direction (seen from b) and turns counter-clockwise lies outside.
        spokes[std::size_t(fill[std::size_t(s.a)]++)] = {std::atan2(b.y - a.y, b.x - a.x), false};
        spokes[std::size_t(fill[std::size_t(s.b)]++)] = {std::atan2(a.y - b.y, a.x - b.x),
                                                         tag_is_loop(s.owner)};
    }
    for (std::size_t v = 0; v < n; ++v) {
        auto first = spokes.begin() + start[v], last = spokes.begin() + start[v + 1];
        std::size_t k = std::size_t(last - first);
        if (k < 2) continue;
        std::sort(first, last, [](const Spoke& a, const Spoke& b) { return a.angle < b.angle; });
        double smallest = 2 * kPi;
        for (std::size_t j = 0; j < k; ++j) {
            if (first[std::ptrdiff_t(j)].exterior_after) continue;
            double next = j + 1 < k ? first[std::ptrdiff_t(j + 1)].angle : first[0].angle + 2 * kPi;
            smallest = std::min(smallest, next - first[std::ptrdiff_t(j)].angle);
        }
        if (smallest < kPi / 3) m.flags[v] |= kVertexSmallAngle;
        if (smallest < kPi / 2) m.flags[v] |= kVertexAcute;
    }
}

}  // namespace tri
}  // namespace crossblock
