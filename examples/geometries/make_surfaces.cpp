// Writes the analytic test surfaces (analytic_surfaces.hpp) as Wavefront OBJ or OFF files.
// Usage: make_surfaces DIR [NAME...]   (no NAME: every family; `make surfaces` refreshes
// examples/geometries). A name ending in .off is written as OFF, any other as OBJ.
#include <cstdio>
#include <string>

#include "analytic_surfaces.hpp"

namespace {

bool write(const analytic::Surface& s, const std::string& path, bool off) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        std::fprintf(stderr, "make_surfaces: cannot write %s\n", path.c_str());
        return false;
    }
    if (off) {
        std::fprintf(f, "OFF\n# %s, written by make_surfaces.cpp\n%zu %zu 0\n", s.name.c_str(), s.points.size(),
                     s.triangles.size());
        for (const auto& p : s.points) std::fprintf(f, "%.17g %.17g %.17g\n", p[0], p[1], p[2]);
        for (const auto& t : s.triangles) std::fprintf(f, "3 %d %d %d\n", t[0], t[1], t[2]);
    } else {
        std::fprintf(f, "# %s, written by make_surfaces.cpp\n", s.name.c_str());
        for (const auto& p : s.points) std::fprintf(f, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
        for (const auto& t : s.triangles) std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    bool ok = std::fclose(f) == 0;
    if (ok) std::printf("make_surfaces: wrote %s (%zu points, %zu triangles)\n", path.c_str(), s.points.size(),
                        s.triangles.size());
    return ok;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: make_surfaces DIR [NAME[.obj|.off]...]\n");
        return 1;
    }
    const std::string dir = argv[1];
    bool ok = true, all = argc == 2;
    for (const analytic::Surface& s : analytic::families()) {
        if (all) {
            ok = write(s, dir + "/" + s.name + ".obj", false) && ok;
            continue;
        }
        for (int i = 2; i < argc; ++i) {
            std::string want = argv[i];
            bool off = want.size() > 4 && want.compare(want.size() - 4, 4, ".off") == 0;
            bool obj = want.size() > 4 && want.compare(want.size() - 4, 4, ".obj") == 0;
            std::string stem = off || obj ? want.substr(0, want.size() - 4) : want;
            if (stem == s.name) ok = write(s, dir + "/" + stem + (off ? ".off" : ".obj"), off) && ok;
        }
    }
    return ok ? 0 : 1;
}
