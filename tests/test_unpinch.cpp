// Singular points pinched in sharp wedges (layout/unpinch.hpp): on spikes of every angle below 45 degrees, rotated and scaled, no 3-star keeps two landings under a tenth of a cell, and every mesh meets the contract.
#include <doctest/doctest.h>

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

// A rectangle 1 x 0.6 with a spike of the given angle and length on its top side, rotated by
// `turn` radians and scaled by `scale`; target size 0.05 (times scale).
std::string spike_domain(double angle_deg, double length, double turn, double scale) {
    const double w = length * std::tan(angle_deg * 3.14159265358979323846 / 360);
    const double pts[7][2] = {{0, 0}, {1, 0}, {1, 0.6}, {0.5 + w, 0.6}, {0.5, 0.6 + length}, {0.5 - w, 0.6}, {0, 0.6}};
    std::string text = "crossblock 1\nsize " + std::to_string(0.05 * scale) + "\nloop\n";
    const double c = std::cos(turn), s = std::sin(turn);
    char line[96];
    for (const auto& p : pts) {
        std::snprintf(line, sizeof line, "  p %.17g %.17g\n", scale * (c * p[0] - s * p[1]), scale * (s * p[0] + c * p[1]));
        text += line;
    }
    return text + "end\n";
}

}  // namespace

TEST_CASE("unpinch: spikes of 5 to 44 degrees, rotated and scaled: no pinched 3-star, every mesh meets the contract") {
    int32_t moved = 0, runs = 0;
    cbtest::FamilyTally tally;
    for (double angle : {5.0, 8.0, 12.0, 18.0, 25.0, 33.0, 40.0, 44.0})
        for (double length : {0.25, 0.6})
            for (double turn : {0.0, 0.7, 2.3})
                for (double scale : {1.0, 250.0}) {
                    const std::string text = spike_domain(angle, length, turn, scale);
                    CAPTURE(text);
                    cbtest::LayoutRun r(text);
                    REQUIRE_MESSAGE(r.error.empty(), r.error);
                    const crossblock::Layout& layout = *r.layout;
                    moved += layout.separatrices.unpinched;
                    ++runs;
                    // No 3-valent point with two landings shorter than the move's 0.1 sizes.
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
                    for (int32_t n : short_landings) CHECK(n < 2);
                    cbtest::run_under_contract("spike", text, tally);
                }
    MESSAGE(moved << " points unpinched; " << tally.table("spikes"));
    CHECK(moved > 0);
    CHECK(tally.count(cbtest::RunOutcome::ok) == runs);
}
