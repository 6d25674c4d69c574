// The writers of src/io given divisions (design §7): the report's keys, the SVG's labels, dashed collapsed arcs and transition outlines, the VTK's arrays and the names of the parts (issue 16).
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
#include "quad_file_readers.hpp"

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

TEST_CASE("io: a named domain's layout VTK names every loop and feature in its field data, an unnamed one's has none") {
    const std::string body = "size 0.2\nrect -2 -1 2 1 farfield\ncircle 0 0 0.3\nfeature wake\n p 0.6 0\n p 1.5 0\nend\n";
    cbtest::LayoutRun named("crossblock 1\n" + body);
    REQUIRE_MESSAGE(named.error.empty(), named.error);
    std::pmr::string out(&named.arena);
    crossblock::write_layout_vtk(named.domain, *named.layout, nullptr, out);
    const std::string vtk(out);
    cbtest::VtkFile f;
    REQUIRE(cbtest::read_vtk(vtk, f) == "");
    // Each part's array: its arc_kind and arc_ref, the unnamed hole by its default name.
    const int64_t boundary = int64_t(ArcKind::boundary), feature = int64_t(ArcKind::feature);
    CHECK(f.field_data.size() == 3);
    CHECK(f.field_data["farfield"] == std::vector<int64_t>{boundary, 0});
    CHECK(f.field_data["loop_1"] == std::vector<int64_t>{boundary, 1});
    CHECK(f.field_data["wake"] == std::vector<int64_t>{feature, 0});
    // Every arc on a loop or feature is found by one of the names.
    const auto& kinds = f.cell_data["arc_kind"];
    const auto& refs = f.cell_data["arc_ref"];
    for (std::size_t a = 0; a < named.layout->arcs.size(); ++a) {
        if (kinds[a] == double(ArcKind::interior)) continue;
        int32_t found = 0;
        for (const auto& [name, pair] : f.field_data) found += double(pair[0]) == kinds[a] && double(pair[1]) == refs[a];
        CHECK(found == 1);
    }

    // Without names: the same file but for the field data, which it has not.
    cbtest::LayoutRun plain("crossblock 1\nsize 0.2\nrect -2 -1 2 1\ncircle 0 0 0.3\nfeature\n p 0.6 0\n p 1.5 0\nend\n");
    REQUIRE_MESSAGE(plain.error.empty(), plain.error);
    std::pmr::string plain_out(&plain.arena);
    crossblock::write_layout_vtk(plain.domain, *plain.layout, nullptr, plain_out);
    const std::string unnamed(plain_out);
    CHECK(unnamed.find("FIELD") == std::string::npos);
    const std::size_t field = vtk.find("FIELD FieldData 3\n"), cell_data = vtk.find("CELL_DATA ");
    REQUIRE(field != std::string::npos);
    REQUIRE(cell_data > field);
    CHECK(vtk.substr(0, field) + vtk.substr(cell_data) == unnamed);

    // The triangles' MSH file: a physical group per loop and feature under its name.
    std::pmr::string msh(&named.arena);
    crossblock::write_trimesh_msh(named.domain, *named.mesh, msh);
    cbtest::MshFile m;
    REQUIRE(cbtest::read_msh(std::string(msh), m) == "");
    CHECK(m.physical_names.size() == 4);
    CHECK(m.physical_names["farfield"] == std::make_pair(1, 1));
    CHECK(m.physical_names["loop_1"] == std::make_pair(1, 2));
    CHECK(m.physical_names["wake"] == std::make_pair(1, 3));
    CHECK(m.physical_names["domain"] == std::make_pair(2, 1));

    // The report lists the names index by index, the default ones too.
    crossblock::RunSummary summary;
    summary.domain = &named.domain;
    std::pmr::string report(&named.arena);
    crossblock::write_report(summary, report);
    CHECK(std::string(report).find("\"loop_names\": [\"farfield\", \"loop_1\"], \"feature_names\": [\"wake\"]") !=
          std::string::npos);
}
