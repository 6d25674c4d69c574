#!/bin/sh
# A failing friendly call without ierr stops the program with the library's message
# (include/crossblock.f90): exit status not 0, the message on stderr, nothing after it.
# Usage: sh tests/fortran/error_stop.sh build/tests/fortran/error_stop
set -u
PROGRAM=${1:-build/tests/fortran/error_stop}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/error_stop.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT HUP INT TERM
passed=0
failed=0

# expect MODE TEXT: `PROGRAM MODE` fails, says TEXT on stderr and never reaches its end.
expect() {
    if "$PROGRAM" "$1" >"$TMP/out" 2>"$TMP/err"; then
        failed=$((failed + 1))
        echo "error_stop $1: exited with status 0" >&2
    elif ! grep -qF "$2" "$TMP/err"; then
        failed=$((failed + 1))
        echo "error_stop $1: expected '$2' on stderr, got:" >&2
        sed 's/^/    /' "$TMP/err" | head -5 >&2
    elif grep -q "not reached" "$TMP/out"; then
        failed=$((failed + 1))
        echo "error_stop $1: the program went on after the error" >&2
    else
        passed=$((passed + 1))
    fi
}

expect parse "crossblock: cbf_geometry_parse: bad.cbg:3:7: error: "
expect load "crossblock: cbf_geometry_load: no/such/file.cbg: error: cannot open"
expect handle "crossblock: cbf_geometry_validate: a null handle"
echo "fortran_error_stop: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
