#!/bin/sh
# CGAL's isotropic_remeshing beside bench/remesh on the same inputs (issue 17's comparison).
# Needs libcgal-dev (Debian: apt-get install libcgal-dev); not part of make test or make bench.
# Usage: sh bench/cgal/run_remesh_cgal.sh [BUILD]   (BUILD defaults to build; run from the repository root)
set -e
BUILD=${1:-build}
if ! [ -f /usr/include/CGAL/version.h ]; then
    echo "remesh_cgal: SKIPPED, CGAL not installed (Debian: apt-get install libcgal-dev)"
    exit 0
fi
mkdir -p "$BUILD/bench"
${CXX:-g++} -std=c++17 -O2 -DNDEBUG bench/cgal/remesh_cgal.cpp -o "$BUILD/bench/remesh_cgal" -lgmp -lmpfr
make BUILD="$BUILD" "$BUILD/bench/remesh" >/dev/null
# The hemisphere of examples/geometries (make_surfaces' analytic hemisphere, 400 faces) at the
# issue's edge length, 3 iterations; then coarser targets and the wine bottle.
for case in "hemisphere.off hemisphere 0.0075" "hemisphere.off hemisphere 0.03" "wine_bottle_quarter.obj wine_bottle_quarter 0.02"; do
    set -- $case
    "$BUILD/bench/remesh_cgal" "examples/geometries/$1" "$3" 3
    "$BUILD/bench/remesh" "$2" "$3" 3
done
