// Test data: published aerofoil sections (tests/data/aerofoils/, sources in its README.md) read back and written as format v1 domains (design §6).
//
// Every file there holds one element as one closed loop, first point not repeated, starting at the
// trailing edge: for a sharp trailing edge the first point is the edge, for a blunt one the first and
// last points are its two corners and the closing segment is the base. This header knows which is
// which (the tables below) and writes each trailing-edge corner as 'c', so a blunt base stays a short
// segment between two corners whatever angle the library would give it.
//
// Standard library only (and Vec2); nothing here calls the library, so a test can compare what the
// library makes of the text with what was written.
#pragma once
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/vec2.hpp"

namespace cbtest {

using crossblock::Vec2;

constexpr double kAerofoilPi = 3.14159265358979323846;

// Relative to the repository root, where the tests run (as they read examples/geometries/).
constexpr const char* kAerofoilDir = "tests/data/aerofoils/";

// The root the data is found under: CB_SOURCE_DIR when the build defines it, else the working directory.
inline std::string aerofoil_root() {
#ifdef CB_SOURCE_DIR
    return CB_SOURCE_DIR;
#else
    return ".";
#endif
}

// One element: the file's points, unchanged.
struct AerofoilElement {
    std::string name;
    std::string file;  // in kAerofoilDir
    bool blunt = false;
    std::size_t expected_points = 0;  // what the file holds (README.md); a test compares
    std::vector<Vec2> points;
};

// A single element, or a multi-element configuration as rigged in its source (upstream element first).
struct AerofoilSection {
    std::string name;   // lower case, no spaces: used in case names
    std::string title;
    double reference_chord = 0;  // file units: the chord the rigging is quoted in; 0 for a single element (its own chord)
    std::vector<double> gaps;    // published gaps between consecutive elements, fractions of the reference chord
    std::vector<AerofoilElement> elements;
};

struct AerofoilElementSpec {
    const char* name;
    const char* file;
    bool blunt;
    std::size_t points;
};

// ---- reading -------------------------------------------------------------------------------

// "x y" per line; '#' lines and blank lines skipped; anything else is an error, so a damaged file
// cannot pass for a shorter one.
inline std::vector<Vec2> read_aerofoil_points(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path + " (run from the repository root, or define CB_SOURCE_DIR)");
    std::vector<Vec2> points;
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        std::size_t first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        const char* s = line.c_str();
        char* end = nullptr;
        double xy[2];
        for (double& v : xy) {
            v = std::strtod(s, &end);
            if (end == s || !std::isfinite(v))
                throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected two numbers");
            s = end;
        }
        for (; *s; ++s)
            if (!std::isspace(static_cast<unsigned char>(*s)))
                throw std::runtime_error(path + ":" + std::to_string(line_no) + ": more than two numbers");
        points.push_back({xy[0], xy[1]});
    }
    return points;
}

inline AerofoilElement load_aerofoil_element(const std::string& root, const AerofoilElementSpec& spec) {
    AerofoilElement e;
    e.name = spec.name;
    e.file = spec.file;
    e.blunt = spec.blunt;
    e.expected_points = spec.points;
    e.points = read_aerofoil_points(root + "/" + kAerofoilDir + spec.file);
    return e;
}

// Single elements: at least two of each kind of trailing edge.
inline std::vector<AerofoilSection> load_single_aerofoils(const std::string& root) {
    struct Single {
        const char* title;
        AerofoilElementSpec spec;
    };
    static const Single kSingles[] = {
        {"RAE 2822", {"rae2822", "rae2822.dat", false, 128}},
        {"NACA 4412", {"naca4412", "naca4412.dat", true, 69}},
        {"Eppler E387", {"e387", "e387.dat", false, 60}},
        {"Selig S1223", {"s1223", "s1223.dat", false, 80}},
        {"NASA LS(1)-0417 (GA(W)-1)", {"ls417", "ls417.dat", true, 75}},
        {"NLR 7301", {"nlr7301", "nlr7301.dat", true, 79}},
    };
    std::vector<AerofoilSection> out;
    for (const Single& s : kSingles) {
        AerofoilSection section;
        section.name = s.spec.name;
        section.title = s.title;
        section.elements.push_back(load_aerofoil_element(root, s.spec));
        out.push_back(section);
    }
    return out;
}

// Multi-element high-lift configurations, deployed as published.
inline std::vector<AerofoilSection> load_aerofoil_configurations(const std::string& root) {
    std::vector<AerofoilSection> out;
    {
        AerofoilSection s;
        s.name = "30p30n";
        s.title = "30P30N slat, main element and flap (30 deg / 30 deg), BANC thick slat trailing edge";
        s.reference_chord = 18.0;  // stowed chord, inches, in which the file is written
        s.gaps = {0.0295, 0.0127};
        for (const AerofoilElementSpec& e : {AerofoilElementSpec{"slat", "30p30n_slat.dat", true, 201},
                                             AerofoilElementSpec{"main", "30p30n_main.dat", true, 641},
                                             AerofoilElementSpec{"flap", "30p30n_flap.dat", true, 201}})
            s.elements.push_back(load_aerofoil_element(root, e));
        out.push_back(s);
    }
    {
        AerofoilSection s;
        s.name = "nlr7301_flap";
        s.title = "NLR 7301 with 32% flap at 20 deg, gap 2.6%, overlap 5.3%";
        s.reference_chord = 1.0;  // the clean aerofoil's chord
        s.gaps = {0.026};
        for (const AerofoilElementSpec& e : {AerofoilElementSpec{"main", "nlr7301_gap26_main.dat", true, 425},
                                             AerofoilElementSpec{"flap", "nlr7301_gap26_flap.dat", true, 217}})
            s.elements.push_back(load_aerofoil_element(root, e));
        out.push_back(s);
    }
    return out;
}

// ---- plane geometry (plain doubles: these are checks of test data, not the library's predicates)

inline double aerofoil_distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

inline double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
    Vec2 ab = b - a;
    double len2 = crossblock::dot(ab, ab);
    double t = len2 == 0 ? 0 : std::clamp(crossblock::dot(p - a, ab) / len2, 0.0, 1.0);
    return aerofoil_distance(p, a + t * ab);
}

// Between two loops that do not cross, the nearest pair of points has a vertex at one end.
inline double loop_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    double best = HUGE_VAL;
    for (int pass = 0; pass < 2; ++pass) {
        const std::vector<Vec2>& p = pass == 0 ? a : b;
        const std::vector<Vec2>& q = pass == 0 ? b : a;
        for (Vec2 v : p)
            for (std::size_t i = 0; i < q.size(); ++i)
                best = std::min(best, cbtest::point_segment_distance(v, q[i], q[(i + 1) % q.size()]));
    }
    return best;
}

inline int aerofoil_side(Vec2 a, Vec2 b, Vec2 c) {
    double d = crossblock::cross(b - a, c - a);
    return (d > 0) - (d < 0);
}

// Closed segments: touching counts.
inline bool segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    int s1 = aerofoil_side(a, b, c), s2 = aerofoil_side(a, b, d);
    int s3 = aerofoil_side(c, d, a), s4 = aerofoil_side(c, d, b);
    if (s1 * s2 < 0 && s3 * s4 < 0) return true;
    auto on = [](Vec2 p, Vec2 q, Vec2 r) {  // r on segment pq, given collinear
        return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
               r.y <= std::max(p.y, q.y);
    };
    return (s1 == 0 && on(a, b, c)) || (s2 == 0 && on(a, b, d)) || (s3 == 0 && on(c, d, a)) ||
           (s4 == 0 && on(c, d, b));
}

inline bool point_in_loop(Vec2 p, const std::vector<Vec2>& loop) {
    bool inside = false;
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
        Vec2 a = loop[j], b = loop[i];
        if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x)) inside = !inside;
    }
    return inside;
}

// Neither crossing, touching nor nested: two elements that may be holes of one domain.
inline bool loops_apart(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j)
            if (segments_meet(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return false;
    return !point_in_loop(a[0], b) && !point_in_loop(b[0], a);
}

inline double loop_area(const std::vector<Vec2>& loop) {
    double twice = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) twice += crossblock::cross(loop[i], loop[(i + 1) % loop.size()]);
    return 0.5 * twice;
}

// Interior angle (radians) of the element's material at vertex i, whatever the loop's orientation.
inline double material_angle(const std::vector<Vec2>& loop, std::size_t i) {
    std::size_t n = loop.size();
    Vec2 u = loop[i] - loop[(i + n - 1) % n], v = loop[(i + 1) % n] - loop[i];
    double turn = std::atan2(crossblock::cross(u, v), crossblock::dot(u, v));
    if (loop_area(loop) < 0) turn = -turn;
    return kAerofoilPi - turn;
}

inline Vec2 trailing_edge(const AerofoilElement& e) {
    return e.blunt ? 0.5 * (e.points.front() + e.points.back()) : e.points.front();
}

// The point farthest from the trailing edge: the usual definition of the leading edge.
inline Vec2 leading_edge(const AerofoilElement& e) {
    Vec2 te = trailing_edge(e), best = e.points.front();
    for (Vec2 p : e.points)
        if (aerofoil_distance(p, te) > aerofoil_distance(best, te)) best = p;
    return best;
}

inline double element_chord(const AerofoilElement& e) { return aerofoil_distance(trailing_edge(e), leading_edge(e)); }

inline std::vector<std::size_t> trailing_edge_corners(const AerofoilElement& e) {
    if (e.blunt) return {0, e.points.size() - 1};
    return {0};
}

// ---- similarity transforms -------------------------------------------------------------------

struct AerofoilSimilarity {
    double scale = 1, c = 1, s = 0;  // p -> shift + scale * R p, R the rotation by (c, s)
    Vec2 shift;
    Vec2 apply(Vec2 p) const { return {shift.x + scale * (c * p.x - s * p.y), shift.y + scale * (s * p.x + c * p.y)}; }
    AerofoilSimilarity then(const AerofoilSimilarity& b) const {  // b after this
        AerofoilSimilarity r;
        r.scale = b.scale * scale;
        r.c = b.c * c - b.s * s;
        r.s = b.s * c + b.c * s;
        r.shift = b.apply(shift);
        return r;
    }
};

// Exact for quarter turns, so a turn by 0 or 90 degrees moves no number by an ulp.
inline void aerofoil_cos_sin(double deg, double& c, double& s) {
    double q = deg / 90.0;
    if (q == std::floor(q)) {
        static const double kC[4] = {1, 0, -1, 0}, kS[4] = {0, 1, 0, -1};
        long k = ((long(q) % 4) + 4) % 4;
        c = kC[k];
        s = kS[k];
        return;
    }
    c = std::cos(deg * kAerofoilPi / 180.0);
    s = std::sin(deg * kAerofoilPi / 180.0);
}

// Counter-clockwise by deg about centre, with a scale about it.
inline AerofoilSimilarity turn_about(Vec2 centre, double deg, double scale = 1) {
    AerofoilSimilarity t;
    t.scale = scale;
    aerofoil_cos_sin(deg, t.c, t.s);
    Vec2 moved = t.apply(centre);
    t.shift = centre - moved;
    return t;
}

// Chord 1: a single element with its leading edge at the origin and its trailing edge at (1, 0); a
// configuration scaled by its reference chord and left as rigged.
inline AerofoilSimilarity normalising_transform(const AerofoilSection& section) {
    AerofoilSimilarity t;
    if (section.elements.size() == 1 && section.reference_chord == 0) {
        const AerofoilElement& e = section.elements[0];
        Vec2 le = leading_edge(e), d = trailing_edge(e) - le;
        double chord = std::hypot(d.x, d.y);
        t.scale = 1 / chord;
        if (d.y != 0) {  // else an exact identity turn: the published numbers pass through unchanged
            t.c = d.x / chord;
            t.s = -d.y / chord;
        }
        t.shift = {-t.scale * (t.c * le.x - t.s * le.y), -t.scale * (t.s * le.x + t.c * le.y)};
    } else {
        t.scale = 1 / section.reference_chord;
    }
    return t;
}

inline AerofoilSection transformed(const AerofoilSection& section, const AerofoilSimilarity& t) {
    AerofoilSection out = section;
    for (AerofoilElement& e : out.elements)
        for (Vec2& p : e.points) p = t.apply(p);
    return out;
}

inline AerofoilSection normalised(const AerofoilSection& section) {
    return transformed(section, normalising_transform(section));
}

// ---- format v1 text ------------------------------------------------------------------------

enum class FarField { box, circle };

struct AerofoilDomainOptions {
    FarField far_field = FarField::box;
    double far_field_chords = 6;  // side of the box, or diameter of the circle, in chords
    double size = 0.03;           // target size in chords (the metric is uniform: this is the far field's too)
    double alpha_deg = 0;         // angle of attack: the section turned nose up about its quarter chord
    double scale = 1;             // family: everything, size included, scaled about the origin...
    double rotate_deg = 0;        // ...then turned counter-clockwise about it
};

// What was written, in the text's own coordinates, for a test to compare with the parsed domain.
struct AerofoilDomain {
    std::string text;
    std::vector<std::vector<Vec2>> holes;  // the elements, in order
    std::vector<std::vector<std::size_t>> corners;  // per hole, the vertices written with 'c'
    double size = 0;
};

inline void put_aerofoil_point(std::string& out, const char* tag, Vec2 p) {
    char buf[96];
    // %.17g reads back to the same double, so a test can match written and parsed points exactly.
    std::snprintf(buf, sizeof buf, "  %s %.17g %.17g\n", tag, p.x, p.y);
    out += buf;
}

inline void check_written_loop(const std::vector<Vec2>& loop, const std::string& what) {
    if (loop.size() < 3) throw std::logic_error(what + ": fewer than three points");
    for (std::size_t i = 0; i < loop.size(); ++i)
        if (loop[i] == loop[(i + 1) % loop.size()])
            throw std::logic_error(what + ": point " + std::to_string(i) + " repeats the next (a zero-length edge)");
}

inline AerofoilDomain aerofoil_domain(const AerofoilSection& section, const AerofoilDomainOptions& o) {
    AerofoilSection unit = normalised(section);
    AerofoilSimilarity pose = turn_about({0.25, 0}, -o.alpha_deg);  // nose up
    AerofoilSimilarity family = turn_about({0, 0}, o.rotate_deg, o.scale);
    AerofoilSimilarity all = pose.then(family);

    AerofoilDomain d;
    d.size = o.size * o.scale;
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (const AerofoilElement& e : unit.elements) {
        std::vector<Vec2> loop;
        for (Vec2 p : e.points) {
            Vec2 q = pose.apply(p);  // the far field is centred on the posed section, before the family moves both
            x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
            loop.push_back(all.apply(p));
        }
        check_written_loop(loop, section.name + " " + e.name);
        d.holes.push_back(loop);
        d.corners.push_back(trailing_edge_corners(e));
    }
    for (std::size_t i = 0; i < d.holes.size(); ++i)
        for (std::size_t j = i + 1; j < d.holes.size(); ++j)
            if (!loops_apart(d.holes[i], d.holes[j]))
                throw std::logic_error(section.name + ": elements " + unit.elements[i].name + " and " +
                                       unit.elements[j].name + " overlap or touch");

    char buf[256];
    std::string& t = d.text;
    t += "crossblock 1\n";
    std::snprintf(buf, sizeof buf, "# %s, chord 1, alpha %g deg, scale %g, turned %g deg; written by tests/aerofoils.hpp\n",
                  section.title.c_str(), o.alpha_deg, o.scale, o.rotate_deg);
    t += buf;
    t += "# coordinates: tests/data/aerofoils/README.md\n";
    std::snprintf(buf, sizeof buf, "size %.17g\n", d.size);
    t += buf;

    Vec2 centre = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
    double half = 0.5 * o.far_field_chords;
    if (o.far_field == FarField::circle) {
        Vec2 c = family.apply(centre);
        std::snprintf(buf, sizeof buf, "circle %.17g %.17g %.17g\n", c.x, c.y, half * o.scale);
        t += buf;
    } else if (o.rotate_deg == 0) {
        Vec2 a = family.apply({centre.x - half, centre.y - half}), b = family.apply({centre.x + half, centre.y + half});
        std::snprintf(buf, sizeof buf, "rect %.17g %.17g %.17g %.17g\n", a.x, a.y, b.x, b.y);
        t += buf;
    } else {
        t += "loop  # the far-field box, turned with the section\n";
        const Vec2 box[4] = {{centre.x - half, centre.y - half}, {centre.x + half, centre.y - half},
                             {centre.x + half, centre.y + half}, {centre.x - half, centre.y + half}};
        for (Vec2 p : box) put_aerofoil_point(t, "p", family.apply(p));
        t += "end\n";
    }
    for (std::size_t h = 0; h < d.holes.size(); ++h) {
        t += "# " + unit.elements[h].name + (unit.elements[h].blunt ? ", blunt trailing edge\n" : ", sharp trailing edge\n");
        t += "loop\n";
        const std::vector<std::size_t>& c = d.corners[h];
        for (std::size_t i = 0; i < d.holes[h].size(); ++i)
            put_aerofoil_point(t, std::find(c.begin(), c.end(), i) != c.end() ? "c" : "p", d.holes[h][i]);
        t += "end\n";
    }
    return d;
}

// ---- the cases -----------------------------------------------------------------------------

struct AerofoilCase {
    std::string name;     // e.g. "rae2822 box", "30p30n box scale 0.001"
    std::string section;  // AerofoilSection::name
    std::string base;     // for a family member, the name of the case it scales or turns; else empty
    AerofoilDomainOptions options;
    AerofoilDomain domain;
    const std::string& text() const { return domain.text; }
};

// Every single element in a box and in a circle (at 6 degrees), every configuration in a box, and a
// family of scaled and turned copies of three of them. size and far_field_chords in chords.
inline std::vector<AerofoilCase> aerofoil_cases(const std::string& root, double size, double far_field_chords = 6.0) {
    std::vector<AerofoilSection> sections = load_single_aerofoils(root);
    std::size_t singles = sections.size();
    for (AerofoilSection& s : load_aerofoil_configurations(root)) sections.push_back(s);

    std::vector<AerofoilCase> out;
    auto add = [&](const AerofoilSection& s, const std::string& label, const AerofoilDomainOptions& o,
                   const std::string& base) {
        AerofoilCase c;
        c.name = s.name + " " + label;
        c.section = s.name;
        c.base = base;
        c.options = o;
        c.domain = aerofoil_domain(s, o);
        out.push_back(c);
    };
    AerofoilDomainOptions box;
    box.size = size;
    box.far_field_chords = far_field_chords;
    AerofoilDomainOptions circle = box;
    circle.far_field = FarField::circle;
    circle.alpha_deg = 6;
    for (std::size_t i = 0; i < sections.size(); ++i) {
        add(sections[i], "box", box, "");
        if (i < singles) add(sections[i], "circle alpha 6", circle, "");
    }

    struct Member {
        const char* label;
        double scale, rotate_deg;
    };
    static const Member kFamily[] = {
        {"scale 0.001", 1e-3, 0}, {"scale 1000", 1e3, 0}, {"turned 37", 1, 37}, {"scale 1000 turned 123", 1e3, 123}};
    for (const char* name : {"rae2822", "naca4412", "30p30n"}) {
        const AerofoilSection* s = nullptr;
        for (const AerofoilSection& c : sections)
            if (c.name == name) s = &c;
        if (!s) throw std::logic_error(std::string("no aerofoil section ") + name);
        for (const Member& m : kFamily) {
            AerofoilDomainOptions o = box;
            o.scale = m.scale;
            o.rotate_deg = m.rotate_deg;
            add(*s, m.label, o, s->name + " box");
        }
    }
    return out;
}

}  // namespace cbtest
