// The geometry stage's data: a planar domain of boundary loops, features and metric samples (design §1, §6).
#pragma once
#include <cstdint>
#include <memory_resource>
#include <string>
#include <vector>

#include "core/failure.hpp"
#include "core/vec2.hpp"

namespace crossblock {

template <class T>
using Vector = std::pmr::vector<T>;

struct Surface;  // geometry/surface.hpp

// Caller's metric: target sizes h1 >= 0, h2 >= 0 and the direction of h1 (degrees) at (x, y, z).
// Returns 0 on success; anything else aborts the stage that asked.
using MetricFn = int32_t (*)(void* user, double x, double y, double z, double* h1, double* h2,
                             double* angle_deg);

// A closed boundary loop; the last point joins the first.
struct Loop {
    explicit Loop(std::pmr::memory_resource* m) : points(m), marked_corner(m), where(m), name(m) {}
    Vector<Vec2> points;
    Vector<uint8_t> marked_corner;  // 1 where the input said 'c': a corner whatever its angle
    Vector<SourceLocation> where;   // of each point's statement
    SourceLocation start;           // of the 'loop', 'circle' or 'rect' statement
    std::pmr::string name;          // the input's; else loop_<i> once validated (geometry/part_names.hpp)
    bool named = false;             // the input gave the name
};

// An internal alignment constraint (paper §6, Fig. 14): an open polyline inside the domain.
struct Feature {
    explicit Feature(std::pmr::memory_resource* m) : points(m), where(m), name(m) {}
    Vector<Vec2> points;
    Vector<SourceLocation> where;
    SourceLocation start;
    std::pmr::string name;  // the input's; else feature_<j> once validated
    bool named = false;
};

// A sample of the target metric: sizes h1 along angle_deg and h2 across it.
struct MetricSample {
    Vec2 at;
    double h1 = 0, h2 = 0, angle_deg = 0;
    SourceLocation where;
};

// A size rule (issue 16): size h on the named loop or feature, growing linearly at `rate`
// with the distance d from it: h + (rate - 1) * d. Validation finds the part by its name.
struct Grade {
    explicit Grade(std::pmr::memory_resource* m) : name(m) {}
    std::pmr::string name;
    double h = 0, rate = 1;
    SourceLocation where;  // of the name's token
    bool feature = false;  // set by validation: the part the name names
    int32_t part = -1;
};

// A boundary layer (issue 16) on the named loop: across the wall h1 + (rate - 1) * d while
// d < thickness, along it the isotropic size; validation finds the loop by its name.
struct Layer {
    explicit Layer(std::pmr::memory_resource* m) : name(m) {}
    std::pmr::string name;
    double h1 = 0, rate = 1, thickness = 0;
    SourceLocation where;  // of the name's token
    int32_t loop = -1;     // set by validation
};

// A boundary vertex where the cross cannot follow one tangent (paper §4.2, Eq. 10).
struct Corner {
    int32_t loop = 0;
    int32_t vertex = 0;
    double angle = 0;    // interior angle, radians, in (0, 2*pi)
    int32_t n = 0;       // n_c = round(angle / (pi/2))
    bool added = false;  // the pi corner given to a smooth hole (paper §7)
};

struct Domain {
    explicit Domain(std::pmr::memory_resource* m)
        : name(m), loops(m), features(m), metric(m), grades(m), layers(m), corners(m) {}

    std::pmr::string name;   // file name used in messages ("geometry" when built by calls)
    bool from_text = false;  // messages give line:column, else loop and vertex indices

    Vector<Loop> loops;
    Vector<Feature> features;
    Vector<MetricSample> metric;
    Vector<Grade> grades;
    Vector<Layer> layers;
    double size = 0;         // 0: not given
    SourceLocation size_where;
    double w1 = 50, w2 = 50; // Eq. 14 weights (paper §6 uses 50 and 50)
    MetricFn metric_fn = nullptr;
    void* metric_user = nullptr;
    double parse_ms = 0;     // time spent reading the text, for the report

    // A triangulated surface (design §9) instead of loops and features: cleaned when loaded
    // (geometry/surface.hpp), on the domain's memory; the planar fields stay empty.
    Surface* surface = nullptr;
    bool is_surface() const { return surface != nullptr; }

    // Set by validate_domain(): loops[0] is the outer loop, counter-clockwise; holes follow,
    // clockwise, so the domain is always on the left of a loop. Each unnamed loop and feature
    // is given its default name by its place: loop_<i>, feature_<j>.
    bool validated = false;
    Vector<Corner> corners;
    double area = 0;
    double target_size = 0;  // size, or the bounding-box diagonal / 20
};

// Checks everything design §6 requires and fills the derived fields; throws Failure.
void validate_domain(Domain& domain);

// Bounding-box diagonal / 20: the default target size (design §6).
double default_size(const Domain& domain);

}  // namespace crossblock
