// The writers of src/io given divisions (design §7): the report's keys, the SVG's labels, dashed collapsed arcs and transition outlines, the VTK's arrays.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdio>
#include <memory_resource>
#include <string>
#include <vector>

#include "divide/divisions.hpp"
#include "io/mesh_files.hpp"
#include "io/report.hpp"
#include "io/svg.hpp"
#include "layout_run.hpp"

using crossblock::ArcKind;
using crossblock::Divisions;
using crossblock::Layout;

namespace {

std::size_t count_of(const std::string& s, const std::string& part) {
    std::size_t n = 0;
    for (std::size_t at = s.find(part); at != std::string::npos; at = s.find(part, at + part.size())) ++n;
    return n;
}

// The d attribute of the first <path> whose attributes contain `attribute`, "" if none.
std::string path_data_after(const std::string& svg, const std::string& attribute) {
    std::size_t at = svg.find(attribute);
    if (at == std::string::npos) return "";
    std::size_t d = svg.find(" d=\"", at);
    std::size_t end = d == std::string::npos ? d : svg.find('"', d + 4);
    return end == std::string::npos ? "" : svg.substr(d + 4, end - d - 4);
}

// The divisions the solver gives, then changed by hand into what the domains of the examples
// do not produce: the given blocks as transition blocks and the given arcs collapsed (the
// writers draw what they are given; whether it is a solution is the solver's business).
Divisions altered(const Divisions& solved, const std::vector<int32_t>& transitions, const std::vector<int32_t>& zeros,
                  std::pmr::memory_resource* m) {
    Divisions d(m);
    d = solved;
    for (int32_t b : transitions) {
        d.transition[std::size_t(b)] = 1;
        d.transition_blocks.push_back(b);
    }
    for (int32_t e : zeros) {
        d.n[std::size_t(e)] = 0;
        ++d.zero_segments;
    }
    return d;
}

std::vector<int32_t> interior_arcs(const Layout& l) {
    std::vector<int32_t> out;
    for (std::size_t i = 0; i < l.arcs.size(); ++i)
        if (l.arcs[i].kind == ArcKind::interior) out.push_back(int32_t(i));
    return out;
}

}  // namespace

TEST_CASE("io: the SVG draws collapsed arcs dashed and transition blocks outlined, each listed") {
    cbtest::LayoutRun run("crossblock 1\nsize 0.1\ncircle 0 0 1\n");  // the disk: five blocks
    REQUIRE_MESSAGE(run.error.empty(), run.error);
    const Layout& l = *run.layout;
    crossblock::Metric metric(run.domain);
    Divisions solved = crossblock::compute_divisions(l, metric, crossblock::DivisionOptions{}, &run.arena);
    std::vector<int32_t> inside = interior_arcs(l);
    REQUIRE(inside.size() >= 2);
    REQUIRE(l.blocks.size() >= 3);
    const std::vector<int32_t> transitions = {0, int32_t(l.blocks.size()) - 1};
    const std::vector<int32_t> zeros = {inside.front(), inside.back()};
    Divisions d = altered(solved, transitions, zeros, &run.arena);

    std::pmr::string out(&run.arena);
    crossblock::write_layout_svg(run.domain, *run.mesh, *run.field, l, &d, out);
    std::string svg(out);
    CHECK(svg.find("<title>crossblock divisions: ") != std::string::npos);
    // The collapsed arcs: one dashed path with a subpath each, left out of the solid one.
    CHECK(count_of(path_data_after(svg, "stroke-dasharray="), "M") == zeros.size());
    CHECK(count_of(path_data_after(svg, "stroke=\"#404040\""), "M") == inside.size() - zeros.size());
    // The transition blocks: hatched outlines over the fills, and the group's title lists them.
    CHECK(count_of(svg, "<pattern id=\"transition-hatch\"") == 1);
    CHECK(count_of(svg, "<polygon points=\"") == transitions.size());
    CHECK(count_of(svg, "<polygon fill=\"#") == l.blocks.size());
    char listed[96];
    std::snprintf(listed, sizeof listed, "(a 3-5 singularity pair inside each): %d %d</title>", int(transitions[0]),
                  int(transitions[1]));
    CHECK(svg.find(listed) != std::string::npos);
    // A collapsed arc's label still says what it wanted: (target, 0).
    char label[64];
    std::snprintf(label, sizeof label, ">(%.1f, 0)<title>arc %d:", d.target[std::size_t(zeros[0])], int(zeros[0]));
    CHECK(svg.find(label) != std::string::npos);
    CHECK(count_of(svg, "<text ") == l.arcs.size());

    // Without divisions the picture is the layout's: no labels, nothing dashed or hatched.
    std::pmr::string plain(&run.arena);
    crossblock::write_layout_svg(run.domain, *run.mesh, *run.field, l, nullptr, plain);
    for (const char* absent : {"<text ", "stroke-dasharray", "transition", "crossblock divisions"})
        CHECK(std::string(plain).find(absent) == std::string::npos);
    CHECK(std::string(plain).find("<title>crossblock layout: ") != std::string::npos);
}

TEST_CASE("io: the report and the VTK file carry the transition blocks and the collapsed arcs they are given") {
    cbtest::LayoutRun run("crossblock 1\nsize 0.1\ncircle 0 0 1\n");
    REQUIRE_MESSAGE(run.error.empty(), run.error);
    const Layout& l = *run.layout;
    crossblock::Metric metric(run.domain);
    Divisions solved = crossblock::compute_divisions(l, metric, crossblock::DivisionOptions{}, &run.arena);
    std::vector<int32_t> inside = interior_arcs(l);
    REQUIRE_FALSE(inside.empty());
    Divisions d = altered(solved, {1, 3}, {inside.front()}, &run.arena);

    crossblock::RunSummary summary;
    summary.domain = &run.domain;
    summary.stage = 4;
    summary.trimesh = &*run.mesh;
    summary.field = &*run.field;
    summary.layout = &l;
    summary.divisions = &d;
    summary.divisions_ms = 1.5;
    std::pmr::string report(&run.arena);
    crossblock::write_report(summary, report);
    std::string json(report);
    CHECK(json.find("\"transition_blocks\": [1, 3]") != std::string::npos);
    CHECK(json.find("\"zero_segments\": 1,") != std::string::npos);
    CHECK(json.find("\"segments\": " + std::to_string(l.arcs.size()) + ",") != std::string::npos);
    CHECK(json.find("\"divisions\": 1.5") != std::string::npos);  // timings_ms

    std::pmr::string out(&run.arena);
    crossblock::write_layout_vtk(run.domain, l, &d, out);
    std::string vtk(out);
    std::size_t at = vtk.find("SCALARS divisions int 1\nLOOKUP_TABLE default\n");
    REQUIRE(at != std::string::npos);
    // Arc cells in arc order: the collapsed one reads 0.
    std::size_t line = at + std::string("SCALARS divisions int 1\nLOOKUP_TABLE default\n").size();
    for (int32_t e = 0; e < inside.front(); ++e) line = vtk.find('\n', line) + 1;
    CHECK(vtk.compare(line, 2, "0\n") == 0);
    std::pmr::string plain(&run.arena);
    crossblock::write_layout_vtk(run.domain, l, nullptr, plain);
    CHECK(std::string(plain).find("SCALARS divisions") == std::string::npos);
    CHECK(std::string(plain).find("SCALARS target") == std::string::npos);
}
