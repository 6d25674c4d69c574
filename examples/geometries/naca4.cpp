// Writes a symmetric NACA 4-digit aerofoil (default 0012) in a far-field box as crossblock format v1.
// Usage: naca4 [thickness_percent] [points_per_side]  >  naca0012.cbg
// The thickness is the 4-digit formula with the closed trailing edge (last coefficient -0.1036);
// points follow cosine spacing, dense at both edges, with chord 1 from (0, 0) to (1, 0).
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace {

double half_thickness(double x, double t) {
    // The coefficients sum to zero at x = 1; clamp the rounding there to a sharp edge.
    return std::fmax(0.0, 5 * t * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x -
                    0.1036 * x * x * x * x));
}

}  // namespace

int main(int argc, char** argv) {
    int percent = argc > 1 ? std::atoi(argv[1]) : 12;
    int n = argc > 2 ? std::atoi(argv[2]) : 64;
    if (percent <= 0 || percent >= 100 || n < 4) {
        std::fprintf(stderr, "usage: naca4 [thickness_percent 1..99] [points_per_side >= 4]\n");
        return 1;
    }
    const double pi = 3.14159265358979323846, t = percent / 100.0;
    std::printf("crossblock 1\n# NACA 00%02d aerofoil, chord 1, in a far-field box; written by naca4.cpp\n",
                percent);
    std::printf("size 0.1\nrect -2 -1.5 3 1.5\nloop\n");
    // Upper surface from the trailing edge to the leading edge, then the lower surface back.
    for (int i = 0; i < n; ++i) {
        double x = 0.5 * (1 + std::cos(pi * i / n));
        std::printf("  %s %.9f %.9f\n", i == 0 ? "c" : "p", x, half_thickness(x, t));
    }
    for (int i = n; i > 0; --i) {
        double x = 0.5 * (1 + std::cos(pi * i / n));
        if (i == n) {
            std::printf("  p %.9f %.9f\n", x, 0.0);  // the leading edge
            continue;
        }
        std::printf("  p %.9f %.9f\n", x, -half_thickness(x, t));
    }
    std::printf("end\n");
    return 0;
}
