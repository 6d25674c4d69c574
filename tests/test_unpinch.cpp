// Singular points pinched in sharp wedges (layout/unpinch.hpp): on spikes of every angle below 45 degrees, upright and leaning, and in the bends of features, rotated and scaled, no 3-star keeps two landings under a tenth of a cell, and every mesh meets the contract.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "contract_families.hpp"
#include "divide/divisions.hpp"
#include "layout_run.hpp"

namespace {

using crossblock::ArcKind;
using crossblock::NodeKind;

// Points rotated by `turn` radians and scaled by `scale`, as cbg lines.
std::string placed(const std::vector<std::array<double, 2>>& pts, double turn, double scale) {
    const double c = std::cos(turn), s = std::sin(turn);
    std::string text;
    char line[96];
    for (const auto& p : pts) {
        std::snprintf(line, sizeof line, "  p %.17g %.17g\n", scale * (c * p[0] - s * p[1]), scale * (s * p[0] + c * p[1]));
        text += line;
    }
    return text;
}

// A rectangle 1 x 0.6 with a spike of about the given angle and length on its top side, its
// tip leaning sideways by `lean` times its length (the bisector then off the vertical).
std::string spike_domain(double angle_deg, double length, double lean, double turn, double scale) {
    const double w = length * std::tan(angle_deg * 3.14159265358979323846 / 360);
    const std::vector<std::array<double, 2>> pts = {{0, 0},           {1, 0},         {1, 0.6},
                                                    {0.5 + w, 0.6},   {0.5 + lean * length, 0.6 + length},
                                                    {0.5 - w, 0.6},   {0, 0.6}};
    return "crossblock 1\nsize " + std::to_string(0.05 * scale) + "\nloop\n" + placed(pts, turn, scale) + "end\n";
}

// A square with a feature bent to the given angle inside it: the wedge inside the bend.
std::string bent_feature_domain(double angle_deg, double turn, double scale) {
    const double h = 0.5 * angle_deg * 3.14159265358979323846 / 180, length = 0.5;
    const std::vector<std::array<double, 2>> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const std::vector<std::array<double, 2>> bend = {
        {0.5 - length * std::sin(h), 0.8 - length * std::cos(h)}, {0.5, 0.8}, {0.5 + length * std::sin(h), 0.8 - length * std::cos(h)}};
    return "crossblock 1\nsize " + std::to_string(0.05 * scale) + "\nloop\n" + placed(square, turn, scale) + "end\nfeature\n" +
           placed(bend, turn, scale) + "end\n";
}

// The layout's 3-valent points with two landings shorter than the move's 0.1 sizes.
int32_t pinched_stars(const cbtest::LayoutRun& r) {
    const crossblock::Layout& layout = *r.layout;
    std::vector<int32_t> short_landings(layout.nodes.size(), 0);
    for (std::size_t a = 0; a < layout.arcs.size(); ++a) {
        const crossblock::LayoutArc& arc = layout.arcs[a];
        if (arc.kind != ArcKind::interior) continue;
        const crossblock::LayoutNode& from = layout.nodes[std::size_t(arc.from)];
        const crossblock::LayoutNode& to = layout.nodes[std::size_t(arc.to)];
        if (from.kind != NodeKind::singularity || to.kind != NodeKind::landing) continue;
        if (r.field->singularities[std::size_t(from.ref)].k != -1) continue;
        short_landings[std::size_t(arc.from)] += crossblock::arc_target(layout, int32_t(a), *r.metric) < 0.1;
    }
    int32_t pinched = 0;
    for (int32_t n : short_landings) pinched += n >= 2;
    return pinched;
}

// Layout and mesh of one domain: no pinched star; the outcome into the tally.
void check_domain(const std::string& text, int32_t& moved, cbtest::FamilyTally& tally) {
    CAPTURE(text);
    cbtest::LayoutRun r(text);
    REQUIRE_MESSAGE(r.error.empty(), r.error);
    moved += r.layout->separatrices.unpinched;
    CHECK(pinched_stars(r) == 0);
    cbtest::run_under_contract("domain", text, tally);
}

}  // namespace

TEST_CASE("unpinch: spikes of 5 to 44 degrees, upright and leaning, rotated and scaled: no pinched 3-star, every mesh meets the contract") {
    int32_t moved = 0;
    cbtest::FamilyTally tally;
    for (double angle : {5.0, 8.0, 12.0, 18.0, 25.0, 33.0, 40.0, 44.0})
        for (double length : {0.25, 0.6})
            for (double lean : {0.0, 0.3})
                for (double turn : {0.0, 0.7, 2.3})
                    for (double scale : {1.0, 250.0}) check_domain(spike_domain(angle, length, lean, turn, scale), moved, tally);
    MESSAGE(moved << " points unpinched; " << tally.table("spikes"));
    CHECK(moved > 0);
    CHECK(tally.count(cbtest::RunOutcome::ok) == tally.runs);
}

TEST_CASE("unpinch: features bent to 8 to 40 degrees: no pinched 3-star in the bend, every mesh meets the contract") {
    int32_t moved = 0;
    cbtest::FamilyTally tally;
    for (double angle : {8.0, 15.0, 25.0, 40.0})
        for (double turn : {0.0, 1.1})
            for (double scale : {1.0, 250.0}) check_domain(bent_feature_domain(angle, turn, scale), moved, tally);
    MESSAGE(moved << " points unpinched; " << tally.table("bent features"));
    CHECK(tally.count(cbtest::RunOutcome::ok) == tally.runs);
}
