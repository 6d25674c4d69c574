// PLOT3D multiblock grid writer: whole (no iblank), formatted, 2-D, one PLOT3D block per StructuredGrid (design §7).
#include "io/quad_files.hpp"
#include "io/text.hpp"

namespace crossblock {

namespace {

// Short lines keep the file readable and within any fixed record length a Fortran reader
// may have; list-directed input does not care where the lines break.
constexpr int kNumbersPerLine = 4;

// One coordinate of every vertex of a grid, i fastest, starting on a fresh line.
template <class Coordinate>
void put_coordinate(const QuadMesh& mesh, const StructuredGrid& grid, Coordinate coordinate, std::pmr::string& out) {
    const int64_t count = int64_t(grid.ni + 1) * (grid.nj + 1);
    for (int64_t k = 0; k < count; ++k) {
        const Vec2 p = mesh.vertices[std::size_t(mesh.grid_vertices[std::size_t(grid.first + k)])];
        append_number(out, coordinate(p));
        out += (k + 1) % kNumbersPerLine == 0 || k + 1 == count ? '\n' : ' ';
    }
}

}  // namespace

void write_plot3d(const QuadMesh& mesh, std::pmr::string& out) {
    append_integer(out, int64_t(mesh.grids.size()));
    out += '\n';
    for (const StructuredGrid& grid : mesh.grids) {
        append_integer(out, grid.ni + 1);
        out += ' ';
        append_integer(out, grid.nj + 1);
        out += '\n';
    }
    // The shortest text that reads back to the same double (at most 17 significant digits).
    for (const StructuredGrid& grid : mesh.grids) {
        put_coordinate(mesh, grid, [](Vec2 p) { return p.x; }, out);
        put_coordinate(mesh, grid, [](Vec2 p) { return p.y; }, out);
    }
}

}  // namespace crossblock
