#!/bin/sh
# The crossblock command on triangulated surfaces (issue 17): the geometry stage and its report,
# bad surfaces (exit 2), the stages not there yet (exit 3), outputs that would overwrite the input.
# Usage: sh tests/cli/surface_cli_test.sh build/crossblock DIR   (DIR: make_surfaces' files)
set -u

NAME=surface_cli
CLI=${1:-build/crossblock}
SURFACES=${2:-examples/geometries}
EXAMPLES=examples/geometries
. "$(dirname "$0")/harness.sh"
json_ok() {
    if command -v python3 >/dev/null 2>&1; then
        python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$1" 2>/dev/null
    else
        [ "$(dd if="$1" bs=1 count=1 2>/dev/null)" = "{" ]
    fi
}
empty_dir() { [ ! -d "$1" ] || [ -z "$(ls -A "$1")" ]; }

# --- the committed examples and the generator's files: the geometry stage and its report ----

# name  chi  loops  corners  features
while read -r file chi loops corners features; do
    [ -n "$file" ] || continue
    for dir in "$EXAMPLES" "$SURFACES"; do
        [ -r "$dir/$file" ] || continue
        json=$TMP/$file.json
        run 0 "$dir/$file to the geometry stage" --until geometry --quiet --report "$json" "$dir/$file"
        check "$file: report is JSON" json_ok "$json"
        check "$file: status ok" has "$json" '"status": "ok"'
        check "$file: chi $chi" has "$json" "\"chi\": $chi,"
        check "$file: $loops loops" has "$json" "\"surface\": {\"vertices\": [0-9]*, \"triangles\": [0-9]*, \"loops\": $loops,"
        check "$file: $corners corners" has "$json" "\"features\": $features, \"corners\": $corners, \"chi\""
        check "$file: Gauss-Bonnet" has "$json" '"gauss_bonnet_ok": true'
        for key in '"components": 1' '"total_gaussian_curvature": ' '"input_faces": ' '"welded_vertices": 0'; do
            check "$file: report has $key" has "$json" "$key"
        done
    done
done <<EOF
sphere_octant.obj 1 1 3 0
hemisphere.off 1 1 0 0
wine_bottle_quarter.obj 1 1 4 0
ellipsoid_quarter.off 1 1 2 0
cube.obj 2 0 24 12
saddle.obj 1 1 4 0
torus.obj 0 0 0 0
open_tube.obj 0 2 0 0
lune.obj 1 1 2 0
EOF

run 0 "--feature-angle 0 turns the cube's features off" --until geometry --feature-angle 0 --report - "$EXAMPLES/cube.obj"
check "no features without a feature angle" has "$OUT" '"features": 0, "corners": 0, "chi": 2'
run 1 "a negative weld tolerance" --until geometry --weld -1 "$EXAMPLES/cube.obj"
run 1 "a feature angle above 180" --until geometry --feature-angle 181 "$EXAMPLES/cube.obj"

# --- an STL soup welds; a gap closes with --weld -------------------------------------------

cat >"$TMP/two.stl" <<'STL'
solid two
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 1 0 0
vertex 0 1 0
endloop
endfacet
facet normal 0 0 1
outer loop
vertex 1 0 0
vertex 1 1 0
vertex 0 1 0
endloop
endfacet
endsolid two
STL
run 0 "an ASCII STL square" --until geometry --report - "$TMP/two.stl"
check "STL: six points weld into four" has "$OUT" '"vertices": 4, "triangles": 2,'
check "STL: two welded" has "$OUT" '"welded_vertices": 2'
check "STL: a square's four corners" has "$OUT" '"corners": 4, "chi": 1'
# The second facet's copies of the shared points moved by 1e-7: no point in common.
sed '9,11s/^vertex 1 0 0$/vertex 1 0.0000001 0/; 9,13s/^vertex 0 1 0$/vertex 0 1.0000001 0/' "$TMP/two.stl" >"$TMP/gap.stl"
run 2 "a gap the exact weld leaves" --until geometry "$TMP/gap.stl"
check "a gap: two pieces" has "$ERR" "in 2 pieces"
run 0 "a gap --weld closes" --until geometry --weld 1e-6 --report - "$TMP/gap.stl"
check "a gap: welded" has "$OUT" '"vertices": 4, "triangles": 2,'

# --- bad surfaces: exit 2, the file and line named, nothing written ---------------------------

printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 0 -1\nf 1 2 3\nf 1 2 4\nf 1 2 -1\n' >"$TMP/fin.obj"
run 2 "three faces on an edge" --until geometry --report "$TMP/fin.json" -o "$TMP/bad" "$TMP/fin.obj"
check "three faces: file:line:col" has "$ERR" "fin.obj:8:1: error: the face on line 8 is the third face on the edge"
check "three faces: the failure report holds the message" has "$TMP/fin.json" 'fin.obj:8:1: error: '
check "three faces: nothing written" empty_dir "$TMP/bad"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n' >"$TMP/bowtie.obj"
run 2 "a bowtie" --until geometry "$TMP/bowtie.obj"
check "a bowtie: the vertex named" has "$ERR" "bowtie.obj:1:1: error: the vertex at (0, 0, 0) is non-manifold"
printf 'v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n' >"$TMP/flat.obj"
run 2 "a face of zero area" --until geometry "$TMP/flat.obj"
check "zero area: the face named" has "$ERR" "flat.obj:4:1: error: the face on line 4 is degenerate"

# --- the field stage (issue 18): the surface's own triangles, its singularities in space ----

run 0 "the sphere octant to the field stage" --until field --quiet --vtk -o "$TMP/field" --report "$TMP/octant.json" \
    "$EXAMPLES/sphere_octant.obj"
check "field: Poincare-Hopf" has "$TMP/octant.json" '"poincare_hopf_ok": true'
check "field: one 3-valent point, in space" has "$TMP/octant.json" '"singularities": \[{"k": -1, "x": [-0-9.e]*, "y": [-0-9.e]*, "z": 0\.'
check "field: a VTK file" test -s "$TMP/field/sphere_octant.vtk"
run 0 "the hemisphere to the field stage" --until field --quiet --report - "$EXAMPLES/hemisphere.off"
check "field: four 3-valent points on the hemisphere" has "$OUT" '"negative": 4, "positive": 0'

# --- layout and divisions (issue 19): blocks on the surface, the arcs in space ------------

run 0 "the sphere octant to the divisions stage" --until divisions --quiet --vtk -o "$TMP/divisions" \
    --report "$TMP/octant_divisions.json" "$EXAMPLES/sphere_octant.obj"
check "layout: three blocks on the octant" has "$TMP/octant_divisions.json" '"blocks": 3, '
check "layout: valid" has "$TMP/octant_divisions.json" '"blocks_valid": true'
check "divisions: solved" has "$TMP/octant_divisions.json" '"status": "optimal"'
check "layout: the VTK file's arcs in space" has "$TMP/divisions/sphere_octant.vtk" '^0\.[0-9e-]* 0\.[0-9e-]* 0\.[0-9]'
run 0 "the hemisphere to the layout stage" --until layout --quiet --report - "$EXAMPLES/hemisphere.off"
check "layout: five blocks on the hemisphere" has "$OUT" '"blocks": 5, '

# --- the mesh stage is not there yet: exit 3, said so --------------------------------------

run 3 "a surface to the mesh stage" --quiet -o "$TMP/later" "$EXAMPLES/sphere_octant.obj"
check "later stages: not implemented" has "$ERR" "the mesh stage on a triangulated surface is not implemented yet"
check "later stages: nothing written" empty_dir "$TMP/later"
run 3 "an SVG of a surface" --until geometry --svg -o "$TMP/svg" "$EXAMPLES/sphere_octant.obj"
check "an SVG of a surface: not implemented" has "$ERR" "not implemented yet"

# --- an output never overwrites the input -------------------------------------------------

mkdir -p "$TMP/same"
cp "$EXAMPLES/sphere_octant.obj" "$TMP/same/wing.msh"
cp "$TMP/same/wing.msh" "$TMP/wing.msh.orig"
(cd "$TMP/same" && "$CLI" wing.msh --msh -o . >"$OUT" 2>"$ERR")
check "-o . with --msh on wing.msh: usage error" test $? -eq 1
check "the input is kept" cmp -s "$TMP/same/wing.msh" "$TMP/wing.msh.orig"
check "the refusal says why" has "$ERR" "is the input: it is never overwritten"
run 1 "the report onto the input" --until geometry --report "$TMP/same/wing.msh" "$TMP/same/wing.msh"
check "the input is kept from the report" cmp -s "$TMP/same/wing.msh" "$TMP/wing.msh.orig"
cp "$EXAMPLES/square.cbg" "$TMP/same/square.svg"
run 1 "an SVG over its own input" --svg -o "$TMP/same" "$TMP/same/square.svg"
check "an SVG over its own input: refused as such" has "$ERR" "is the input"

summary
