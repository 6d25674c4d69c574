#!/bin/sh
# The crossblock command (design §7): exit codes, messages, output files and the report.
# Usage: sh tests/cli/cli_test.sh build/crossblock   (from the repository root)
set -u

NAME=cli
CLI=${1:-build/crossblock}
EXAMPLES=examples/geometries
. "$(dirname "$0")/harness.sh"

lacks() { ! grep -q -- "$2" "$1"; }
first_bytes_are() { [ "$(dd if="$1" bs=1 count="${#2}" 2>/dev/null)" = "$2" ]; }
same_text() { [ -n "$1" ] && [ "$1" = "$2" ]; }
empty_dir() { [ ! -d "$1" ] || [ -z "$(ls -A "$1")" ]; }

# A JSON check where a validator is at hand; a report must parse, whatever its content.
json_ok() {
    if command -v python3 >/dev/null 2>&1; then
        python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$1" 2>/dev/null
    else
        first_bytes_are "$1" "{"
    fi
}

# The value of "status" in a one-line report (enough for messages without quotes).
status_of() { sed -n 's/.*"status": "\([^"]*\)".*/\1/p' "$1"; }

# --- informational options --------------------------------------------------------------

run 0 "--version" --version
check "--version names the version" grep -q '^crossblock [0-9][0-9]*\.[0-9][0-9]*\.[0-9][0-9]*$' "$OUT"
run 0 "--help" --help
check "--help prints the usage on stdout" has "$OUT" "usage: crossblock"
check "--help lists the exit codes" has "$OUT" "exit: 0 ok, 1 usage, 2 bad input"
run 0 "-h" -h

# --- usage errors: exit 1 -----------------------------------------------------------------

run 1 "no input"
check "no input is explained" has "$ERR" "no INPUT"
run 1 "unknown option" --frobnicate "$EXAMPLES/square.cbg"
check "the unknown option is named" has "$ERR" "frobnicate"
run 1 "two inputs" "$EXAMPLES/square.cbg" "$EXAMPLES/disk.cbg"
run 1 "unknown stage" --until everything "$EXAMPLES/square.cbg"
run 1 "--size without a number" --size
run 1 "--size not a number" --size big "$EXAMPLES/square.cbg"
run 1 "--size <= 0" --size -1 "$EXAMPLES/square.cbg"
run 1 "--smooth not whole" --smooth 1.5 "$EXAMPLES/square.cbg"
run 1 "--until geometry --msh" --until geometry --msh -o "$TMP/msh" "$EXAMPLES/square.cbg"
check "--msh after geometry is explained" has "$ERR" "need a stage after geometry"
check "--msh refused: nothing written" empty_dir "$TMP/msh"
run 1 "--until geometry --vtk" --until geometry --vtk "$EXAMPLES/square.cbg"
run 1 "--until geometry --plot3d" --until geometry --plot3d "$EXAMPLES/square.cbg"
printf 'crossblock 1\nrect 0 0 1 1\n' >"$TMP/square.txt"
run 1 "unknown input type" --until geometry "$TMP/square.txt"
check "the unknown type is named" has "$ERR" "square.txt"

# --- bad input: exit 2 --------------------------------------------------------------------

run 2 "missing file" --until geometry "$TMP/no_such_file.cbg"
check "the missing file is named" has "$ERR" "$TMP/no_such_file.cbg: error: "

printf 'crossblock 1\nloop\n  p 0 zz\nend\n' >"$TMP/bad.cbg"
run 2 "syntax error" --until geometry --svg -o "$TMP/out_bad" "$TMP/bad.cbg"
check "syntax error message is FILE:LINE:COL: error:" has "$ERR" "^$TMP/bad.cbg:3:7: error: "
check "syntax error: no SVG, no folder" empty_dir "$TMP/out_bad"
check "syntax error: nothing on stdout" test ! -s "$OUT"

printf 'crossblock 1\nrect 0 0 2 2\nrect 1 1 3 3\n' >"$TMP/crossing.cbg"
run 2 "crossing loops" --until geometry --svg -o "$TMP/out_crossing" "$TMP/crossing.cbg"
check "geometry error message is FILE:LINE:COL: error:" grep -q "^$TMP/crossing.cbg:[0-9][0-9]*:[0-9][0-9]*: error: " "$ERR"
check "geometry error: no output files" empty_dir "$TMP/out_crossing"

printf '' >"$TMP/empty.cbg"
run 2 "empty file" --until geometry "$TMP/empty.cbg"
check "empty file message" has "$ERR" "$TMP/empty.cbg:1:1: error: "

printf '4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 9\n0\n' >"$TMP/bad.poly"
run 2 "bad .poly" --until geometry "$TMP/bad.poly"
check "bad .poly message names file and line" grep -q "^$TMP/bad.poly:[0-9][0-9]*:[0-9][0-9]*: error: " "$ERR"

# --- success: exit 0 ----------------------------------------------------------------------

for name in square disk lshape square_hole naca0012 feature; do
    dir=$TMP/out_$name
    run 0 "$name --until geometry" --until geometry --svg --report "$TMP/$name.json" -o "$dir" \
        "$EXAMPLES/$name.cbg"
    check "$name: SVG written" test -s "$dir/$name.svg"
    check "$name: SVG starts with <svg" first_bytes_are "$dir/$name.svg" "<svg"
    check "$name: SVG is closed" has "$dir/$name.svg" "</svg>"
    check "$name: report written" test -s "$TMP/$name.json"
    check "$name: report is JSON" json_ok "$TMP/$name.json"
    check "$name: report status ok" has "$TMP/$name.json" '"status": "ok"'
    check "$name: report names the input" has "$TMP/$name.json" "\"input\": \"$EXAMPLES/$name.cbg\""
    check "$name: report has the arena peak" has "$TMP/$name.json" '"arena_peak_bytes": [1-9]'
    check "$name: report has the version" has "$TMP/$name.json" "\"crossblock_version\": \"$("$CLI" --version | cut -d' ' -f2)\""
    check "$name: nothing on stdout" test ! -s "$OUT"
done

# A .poly input, and the default output folder (.) taken from where the command runs.
printf '8 2 0 0\n1 0 0\n2 4 0\n3 4 4\n4 0 4\n5 1 1\n6 3 1\n7 3 3\n8 1 3\n8 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n6 6 7\n7 7 8\n8 8 5\n1\n1 2 2\n' \
    >"$TMP/hole.poly"
mkdir "$TMP/here"
(cd "$TMP/here" && "$CLI" --until geometry --svg --quiet "$TMP/hole.poly" >"$OUT" 2>"$ERR")
rc=$?
if [ "$rc" -eq 0 ]; then pass; else fail ".poly --until geometry: exit $rc"; fi
check ".poly: SVG named after the input, in ." first_bytes_are "$TMP/here/hole.svg" "<svg"
check "--quiet: nothing on stderr" test ! -s "$ERR"

# --report - : the JSON goes to stdout, and only it.
run 0 "--report -" --until geometry --quiet --report - "$EXAMPLES/square_hole.cbg"
check "--report - prints JSON on stdout" first_bytes_are "$OUT" "{"
check "--report - is JSON" json_ok "$OUT"
check "--report - status ok" has "$OUT" '"status": "ok"'
check "--report - holes" has "$OUT" '"holes": 1'
check "--report -: nothing on stderr with --quiet" test ! -s "$ERR"

# Options reach the library: the report shows the overrides.
run 0 "--size --w1 --w2" --until geometry --size 0.125 --w1 3 --w2 4 --report - "$EXAMPLES/square.cbg"
check "--size in the report" has "$OUT" '"target_size": 0.125'
check "--w1 in the report" has "$OUT" '"w1": 3'
check "--w2 in the report" has "$OUT" '"w2": 4'

# --- the field stage: exit 0, every file, the report's field keys ------------------------

# What the field, layout and divisions stages share. stage_files STAGE NAME TITLE KEY...: runs
# example NAME until STAGE with every file written into $dir ($TMP/STAGE_NAME); the SVG has the
# TITLE and is closed, the report is JSON with status ok and has every KEY (a pattern).
stage_files() {
    stage=$1
    name=$2
    title=$3
    shift 3
    dir=$TMP/${stage}_$name
    run 0 "$name --until $stage" --until "$stage" --svg --msh --vtk --report "$dir/$name.json" -o "$dir" \
        "$EXAMPLES/$name.cbg"
    check "$name $stage: SVG of the $stage" has "$dir/$name.svg" "$title"
    check "$name $stage: SVG is closed" has "$dir/$name.svg" "</svg>"
    check "$name $stage: report is JSON" json_ok "$dir/$name.json"
    check "$name $stage: report status ok" has "$dir/$name.json" '"status": "ok"'
    for key in "$@"; do
        check "$name $stage: report has $key" has "$dir/$name.json" "$key"
    done
}

# report_on_stdout STAGE KEY: --report - after STAGE prints JSON with KEY on stdout, and only it.
report_on_stdout() {
    run 0 "--until $1 --report -" --until "$1" --quiet --report - "$EXAMPLES/naca0012.cbg"
    check "--until $1 --report -: JSON on stdout" json_ok "$OUT"
    check "--until $1 --report -: the $1 keys" has "$OUT" "$2"
    check "--until $1 --report -: nothing on stderr" test ! -s "$ERR"
}

# plot3d_refused STAGE: --plot3d needs the mesh; at STAGE the CLI says so and writes nothing.
plot3d_refused() {
    run 1 "--until $1 --plot3d" --until "$1" --plot3d -o "$TMP/plot3d_$1" "$EXAMPLES/square.cbg"
    check "--plot3d at the $1 stage is explained" has "$ERR" "it needs --until mesh"
    check "--plot3d refused at the $1 stage: nothing written" empty_dir "$TMP/plot3d_$1"
}

# The number of singularities with index k in a one-line report.
count_k() { grep -o "\"k\": $2," "$1" | wc -l | tr -d ' '; }

for name in square disk lshape square_hole naca0012 feature; do
    stage_files field "$name" "crossblock cross-field" \
        '"field": {"singularities": \[' '"euler_characteristic": ' '"corners": \[' \
        '"negative": ' '"positive": ' '"cancelled_pairs": ' '"smooth_iterations": ' \
        '"smooth_updates": ' '"triangulation": {' '"field": [0-9]'
    check "$name field: msh written" has "$dir/$name.msh" '$MeshFormat'
    check "$name field: vtk has the crosses" has "$dir/$name.vtk" "VECTORS cross double"
    check "$name field: vtk has the distance" has "$dir/$name.vtk" "SCALARS distance double 1"
    check "$name field: vtk has the singularity index" has "$dir/$name.vtk" "SCALARS singularity_index int 1"
    check "$name field: Poincare-Hopf holds" has "$dir/$name.json" '"poincare_hopf_ok": true'
    check "$name field: no layout key" lacks "$dir/$name.json" '"layout"'
done
check "square: no singularity" lacks "$TMP/field_square/square.json" '"k": '
check "square: Euler characteristic 1" has "$TMP/field_square/square.json" '"euler_characteristic": 1'
check "square: 4 corners with n 1" same_text "$(grep -o '"n": 1}' "$TMP/field_square/square.json" | wc -l | tr -d ' ')" 4
check "disk: 4 singularities" same_text "$(grep -o '"k": ' "$TMP/field_disk/disk.json" | wc -l | tr -d ' ')" 4
check "disk: all of them 3-valent (k = -1)" same_text "$(count_k "$TMP/field_disk/disk.json" -1)" 4
check "disk: negative 4" has "$TMP/field_disk/disk.json" '"negative": 4'
check "square_hole: Euler characteristic 0" has "$TMP/field_square_hole/square_hole.json" '"euler_characteristic": 0'

# --smooth reaches the field stage: no smoothing at all with 0.
run 0 "--smooth 0" --until field --smooth 0 --quiet --report - "$EXAMPLES/disk.cbg"
check "--smooth 0: no smoothing iteration ran" has "$OUT" '"smooth_iterations": 0,'
check "--smooth 0: no update" has "$OUT" '"smooth_updates": 0'
check "--smooth 0: Poincare-Hopf still holds" has "$OUT" '"poincare_hopf_ok": true'

# --- the layout stage: exit 0, every file, the report's layout keys ------------------------

# The number of times TEXT occurs in FILE (several may be on one line).
occurrences() { grep -o -- "$2" "$1" | wc -l | tr -d ' '; }
# An integer value of the report: json_int FILE KEY (the first "KEY": N in it).
json_int() { grep -o "\"$2\": [0-9-][0-9]*" "$1" | head -n 1 | sed 's/.*: //'; }

for name in square disk lshape square_hole naca0012 feature; do
    stage_files layout "$name" "crossblock layout" \
        '"layout": {"separatrices": ' '"blocks": ' '"t_junctions": ' '"spirals_cut": ' \
        '"blocks_valid": true' '"nodes": ' '"arcs": ' '"withdrawn": ' '"narrow_snaps": ' \
        '"merged_arcs": ' '"min_corner_angle_deg": ' '"layout": [0-9]' '"field": {' '"triangulation": {'
    check "$name layout: msh has the triangles" has "$dir/$name.msh" '$Elements'
    check "$name layout: vtk is the layout" has "$dir/$name.vtk" "crossblock layout of "
    check "$name layout: vtk has arc kinds" has "$dir/$name.vtk" "SCALARS arc_kind int 1"
    check "$name layout: vtk has arc refs" has "$dir/$name.vtk" "SCALARS arc_ref int 1"
    check "$name layout: vtk has node kinds" has "$dir/$name.vtk" "SCALARS node_kind int 1"
    check "$name layout: vtk has no field data" lacks "$dir/$name.vtk" "VECTORS cross"
    check "$name layout: no divisions key" lacks "$dir/$name.json" '"divisions"'
    blocks=$(json_int "$dir/$name.json" blocks)
    check "$name layout: one filled polygon per block ($blocks)" same_text "$(occurrences "$dir/$name.svg" '<polygon fill="#')" "$blocks"
    # VTK: a cell per arc and per node, the arcs' poly-lines (4) first, then the nodes' vertices (1).
    arcs=$(json_int "$dir/$name.json" arcs)
    nodes=$(json_int "$dir/$name.json" nodes)
    check "$name layout: vtk cells are arcs + nodes" has "$dir/$name.vtk" "^CELL_TYPES $((arcs + nodes))\$"
    check "$name layout: vtk has a poly-line per arc" same_text \
        "$(sed -n '/^CELL_TYPES/,/^CELL_DATA/p' "$dir/$name.vtk" | grep -c '^4$')" "$arcs"
    check "$name layout: vtk has a vertex per node" same_text \
        "$(sed -n '/^CELL_TYPES/,/^CELL_DATA/p' "$dir/$name.vtk" | grep -c '^1$')" "$nodes"
done
check "square layout: 1 block" same_text "$(json_int "$TMP/layout_square/square.json" blocks)" 1
check "lshape layout: 2 blocks" same_text "$(json_int "$TMP/layout_lshape/lshape.json" blocks)" 2
check "disk layout: 5 blocks" same_text "$(json_int "$TMP/layout_disk/disk.json" blocks)" 5
report_on_stdout layout '"layout": {"separatrices": '
plot3d_refused layout

# --- the divisions stage: exit 0, every file, the report's divisions keys --------------------

for name in square disk lshape square_hole naca0012 feature; do
    stage_files divisions "$name" "crossblock divisions" \
        '"divisions": {"segments": [0-9]*, "status": "\(optimal\|feasible\)"' '"objective": ' \
        '"max_relative_deviation": ' '"bound": ' '"gap": ' '"nodes": ' '"pivots": ' '"components": ' \
        '"zero_segments": ' '"transition_blocks": \[' '"divisions": [0-9]' '"layout": {"separatrices": '
    check "$name divisions: msh has the triangles" has "$dir/$name.msh" '$Elements'
    check "$name divisions: vtk is the layout" has "$dir/$name.vtk" "crossblock layout of "
    check "$name divisions: vtk has the arc kinds" has "$dir/$name.vtk" "SCALARS arc_kind int 1"
    check "$name divisions: vtk has the divisions" has "$dir/$name.vtk" "SCALARS divisions int 1"
    check "$name divisions: vtk has the targets" has "$dir/$name.vtk" "SCALARS target double 1"
    check "$name divisions: no mesh key" lacks "$dir/$name.json" '"mesh"'
    # A segment per arc; a label per arc in the picture, and a divisions value per VTK cell.
    arcs=$(json_int "$dir/$name.json" arcs)
    nodes=$(json_int "$dir/$name.json" nodes)
    check "$name divisions: a segment per arc ($arcs)" same_text "$(json_int "$dir/$name.json" segments)" "$arcs"
    check "$name divisions: a (target, n) label per arc" same_text "$(occurrences "$dir/$name.svg" '<text ')" "$arcs"
    check "$name divisions: vtk divisions on every cell" same_text \
        "$(sed -n '/^SCALARS divisions int 1$/,/^SCALARS target/p' "$dir/$name.vtk" | grep -c '^-\{0,1\}[0-9][0-9]*$')" \
        "$((arcs + nodes))"
done
report_on_stdout divisions '"divisions": {"segments": '
plot3d_refused divisions

# --- the mesh stage (the default): exit 0, every file, the report's mesh keys ----------------

for name in square disk lshape square_hole naca0012 feature; do
    dir=$TMP/mesh_$name
    run 0 "$name mesh" --svg --msh --vtk --plot3d --su2 --report "$dir/$name.json" -o "$dir" "$EXAMPLES/$name.cbg"
    check "$name mesh: report is JSON" json_ok "$dir/$name.json"
    check "$name mesh: report status ok" has "$dir/$name.json" '"status": "ok"'
    for key in '"mesh": {"quads": [1-9]' '"vertices": ' '"irregular_vertices": ' '"min_scaled_jacobian": ' \
        '"mean_scaled_jacobian": ' '"inverted": 0' '"mesh": [0-9]'; do
        check "$name mesh: report has $key" has "$dir/$name.json" "$key"
    done
    sj=$(grep -o '"min_scaled_jacobian": [0-9.e+-]*' "$dir/$name.json" | sed 's/.*: //')
    check "$name mesh: min scaled Jacobian $sj >= 0.3" awk "BEGIN { exit !($sj >= 0.3) }"
    quads=$(grep -o '"mesh": {"quads": [0-9]*' "$dir/$name.json" | sed 's/.*: //')
    check "$name mesh: msh has the blocks as physical groups" has "$dir/$name.msh" '"block_0"'
    check "$name mesh: msh has the loops as physical groups" has "$dir/$name.msh" '"loop_0"'
    check "$name mesh: vtk has a quad cell per quad ($quads)" has "$dir/$name.vtk" "^CELL_TYPES $quads\$"
    check "$name mesh: vtk has the scaled Jacobian" has "$dir/$name.vtk" "SCALARS scaled_jacobian double"
    check "$name mesh: vtk has the block ids" has "$dir/$name.vtk" "SCALARS block int"
    grids=$(json_int "$dir/$name.json" grids)
    check "$name mesh: PLOT3D starts with the grid count ($grids)" same_text "$(head -n 1 "$dir/$name.xyz" | tr -d ' ')" "$grids"
    check "$name mesh: connectivity written" test -s "$dir/$name.conn"
    check "$name mesh: SVG is closed" has "$dir/$name.svg" "</svg>"
    check "$name mesh: SU2 starts with its dimension" same_text "$(head -n 1 "$dir/$name.su2")" "NDIME= 2"
    check "$name mesh: SU2 has a quad element per quad ($quads)" has "$dir/$name.su2" "^NELEM= $quads\$"
    check "$name mesh: SU2 has the outer loop as a marker" has "$dir/$name.su2" "^MARKER_TAG= loop_0\$"
done
report_on_stdout mesh '"mesh": {"quads": '
run 1 "--until layout --su2" --until layout --su2 -o "$TMP/su2_layout" "$EXAMPLES/square.cbg"
check "--su2 at the layout stage is explained" has "$ERR" "it needs --until mesh"
check "--su2 refused at the layout stage: nothing written" empty_dir "$TMP/su2_layout"

# --- names (issue 16): the input's names in every file ----------------------------------------

printf 'crossblock 1\nsize 0.25\nrect 0 0 4 2 farfield\ncircle 1.5 1 0.4 cylinder\nfeature wake\n p 1.9 1\n p 3.5 1\nend\n' \
    >"$TMP/named.cbg"
run 0 "named mesh" --msh --su2 --plot3d --report "$TMP/named/named.json" -o "$TMP/named" "$TMP/named.cbg"
check "named: msh groups are the names" has "$TMP/named/named.msh" '^1 1 "farfield"$'
check "named: msh names the feature" has "$TMP/named/named.msh" '^1 3 "wake"$'
check "named: msh has no default names" lacks "$TMP/named/named.msh" '"loop_'
check "named: su2 markers are the names" has "$TMP/named/named.su2" '^MARKER_TAG= cylinder$'
check "named: su2 names the feature" has "$TMP/named/named.su2" '^MARKER_TAG= wake$'
check "named: connectivity names the loops" has "$TMP/named/named.conn" ' -> boundary loop 1 cylinder$'
check "named: report lists the names" has "$TMP/named/named.json" '"loop_names": \["farfield", "cylinder"\], "feature_names": \["wake"\]'
printf 'crossblock 1\nrect 0 0 1 1 inf\n' >"$TMP/badname.cbg"
run 2 "a number as a name" "$TMP/badname.cbg"
check "a number as a name: file:line:col" has "$ERR" "badname.cbg:2:14: error: 'inf' is not a name"
run 0 "--help names the stages" --help
check "--help lists mesh as the default" has "$OUT" "divisions|mesh (default mesh)"

# --- a stage that fails: exit 3, a failure report, nothing written ---------------------------

printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$TMP/wing.obj"
run 3 "surface input with files" --svg --msh --report "$TMP/fail.json" -o "$TMP/fail_out" "$TMP/wing.obj"
check "failure: failure report written" test -s "$TMP/fail.json"
check "failure: failure report is JSON" json_ok "$TMP/fail.json"
check "failure: failure report names the input" has "$TMP/fail.json" "\"input\": \"$TMP/wing.obj\""
check "failure: failure report status is not ok" lacks "$TMP/fail.json" '"status": "ok"'
status=$(status_of "$TMP/fail.json")
message=$(head -n 1 "$ERR")
check "failure: failure status holds the message" same_text "$status" "$message"
check "failure: no output files" empty_dir "$TMP/fail_out"
run 0 "--until triangulate writes svg, msh, vtk" --until triangulate --svg --msh --vtk -o "$TMP/tri" "$EXAMPLES/square_hole.cbg"
check "triangulate: svg written" has "$TMP/tri/square_hole.svg" "<svg"
check "triangulate: msh written" has "$TMP/tri/square_hole.msh" 'MeshFormat'
check "triangulate: vtk written" has "$TMP/tri/square_hole.vtk" "UNSTRUCTURED_GRID"
run 3 "surface input past the divisions stage" --until mesh "$TMP/wing.obj"
check "surface input: not implemented" has "$ERR" "not implemented"

summary
