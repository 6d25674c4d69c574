# What the CLI test scripts share, sourced after they set NAME (the prefix of their lines) and
# CLI: the CLI made absolute, a scratch folder, and the checks. `summary` ends a script.
case $CLI in
/*) ;;
*) CLI=$(pwd)/$CLI ;;  # absolute, since some checks run from another folder
esac
if [ ! -x "$CLI" ]; then
    echo "$NAME: $CLI is not an executable" >&2
    echo "$NAME: 0 passed, 1 failed"
    exit 1
fi

TMP=$(mktemp -d "${TMPDIR:-/tmp}/${NAME}_test.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT HUP INT TERM

passed=0
failed=0
OUT=$TMP/stdout
ERR=$TMP/stderr

pass() { passed=$((passed + 1)); }
fail() {
    failed=$((failed + 1))
    echo "$NAME: FAILED: $*" >&2
    if [ -s "$ERR" ]; then sed 's/^/    stderr: /' "$ERR" | head -5 >&2; fi
}

# check WHAT CONDITION...: the condition is a command; pass if it succeeds.
check() {
    what=$1
    shift
    if "$@"; then pass; else fail "$what"; fi
}

# run EXPECTED_EXIT WHAT CLI-ARGS...: runs the CLI, stdout and stderr kept in $OUT and $ERR.
run() {
    expect=$1
    what=$2
    shift 2
    "$CLI" "$@" >"$OUT" 2>"$ERR"
    rc=$?
    if [ "$rc" -eq "$expect" ]; then pass; else fail "$what: exit $rc, expected $expect"; fi
}

has() { grep -q -- "$2" "$1"; }             # has FILE TEXT: a line of FILE contains TEXT

summary() {
    echo "$NAME: $passed passed, $failed failed"
    [ "$failed" -eq 0 ]
}
