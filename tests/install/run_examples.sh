#!/bin/sh
# Runs the examples (examples/c/decompose.c, examples/fortran/decompose.f90), built in the
# tree or against an installation: each decomposes the default NACA 0012 and a file given
# on the command line up to the quad mesh, prints counts, the blocks, their sides' divisions,
# the mesh and its grids, and the report, and exits 2 with the message on bad input.
# Usage (from the repository root): sh tests/install/run_examples.sh PROGRAM...
set -u
if [ $# -eq 0 ]; then
    echo "usage: run_examples.sh PROGRAM..." >&2
    exit 1
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/run_examples.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT HUP INT TERM
printf 'crossblock 1\nrect 0 0 1 1\nloop\n  p 0.2 zero\nend\n' >"$TMP/bad.cbg"
passed=0
failed=0

# check PROGRAM WHAT STATUS TEXT FILE [ARG]: `PROGRAM [ARG]` exits with STATUS and TEXT is in FILE
# (out or err).
check() {
    program=$1 what=$2 want=$3 text=$4 file=$5
    shift 5
    "$program" "$@" >"$TMP/out" 2>"$TMP/err"
    got=$?
    if [ "$got" -ne "$want" ]; then
        failed=$((failed + 1))
        echo "examples: $program: $what: exit status $got, expected $want" >&2
        sed 's/^/    /' "$TMP/err" | head -5 >&2
    elif ! grep -qF -- "$text" "$TMP/$file"; then
        failed=$((failed + 1))
        echo "examples: $program: $what: '$text' not in its std$file" >&2
        sed 's/^/    /' "$TMP/$file" | head -5 >&2
    else
        passed=$((passed + 1))
    fi
}

for program in "$@"; do
    check "$program" "the default input" 0 '"status": "ok"' out
    check "$program" "the default input's counts" 0 \
        "examples/geometries/naca0012.cbg: loops 2 (holes 1), features 0, corners 5" out
    check "$program" "the default input's layout" 0 '  layout: ' out
    check "$program" "the default input's report has the layout" 0 '"layout": {"separatrices": ' out
    check "$program" "the default input's divisions" 0 '  divisions: ' out
    check "$program" "the default input's block sides" 0 '  block 1: sides divided ' out
    check "$program" "the default input's report has the divisions" 0 '"divisions": {"segments": ' out
    check "$program" "a file given" 0 '"input": "examples/geometries/feature.cbg"' out \
        examples/geometries/feature.cbg
    check "$program" "bad input" 2 "$TMP/bad.cbg:4:9: error: " err "$TMP/bad.cbg"
    check "$program" "a missing file" 2 "$TMP/missing.cbg: error: cannot open" err "$TMP/missing.cbg"
done
echo "examples: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
