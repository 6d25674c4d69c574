// Golden-section search for one-dimensional minimisation: the local optimiser of the smoothing step (paper §4.7, Alg. 3).
#pragma once
#include <cmath>

namespace crossblock {

// The minimiser of f on [lo, hi] to within tol, f unimodal there. Each step keeps the part of
// the bracket holding the lower of two interior values, shrinking it by 1/phi for one new
// evaluation of f.
template <class F>
double golden_section_minimise(F&& f, double lo, double hi, double tol) {
    const double inv_phi = 0.6180339887498949;  // (sqrt 5 - 1) / 2
    double a = lo, b = hi;
    double c = b - inv_phi * (b - a), d = a + inv_phi * (b - a);
    double fc = f(c), fd = f(d);
    while (b - a > tol) {
        if (fc <= fd) {  // the minimum is in [a, d]
            b = d;
            d = c;
            fd = fc;
            c = b - inv_phi * (b - a);
            fc = f(c);
        } else {         // in [c, b]
            a = c;
            c = d;
            fc = fd;
            d = a + inv_phi * (b - a);
            fd = f(d);
        }
    }
    return fc <= fd ? c : d;
}

// The minimiser of a function of period `period` near `centre`: a coarse scan of the bracket
// [centre - period/2, centre + period/2) at `samples` points picks the best, and golden-section
// search refines within one sample step either side. For a function with one minimum and one
// maximum per period, samples >= 4 makes that sub-bracket unimodal.
template <class F>
double minimise_periodic(F&& f, double centre, double period, int samples, double tol) {
    const double step = period / samples;
    double best = centre - 0.5 * period, best_value = f(best);
    for (int i = 1; i < samples; ++i) {
        double x = centre - 0.5 * period + i * step;
        double v = f(x);
        if (v < best_value) {
            best = x;
            best_value = v;
        }
    }
    return golden_section_minimise(f, best - step, best + step, tol);
}

}  // namespace crossblock
