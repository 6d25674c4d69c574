#!/bin/sh
# Keeps include/crossblock.f90 in step with include/crossblock.h (design §2, §3): every
# function of the header has a bind(C, name="...") interface with as many arguments, that
# is public; every `#define CB_*` is a public parameter with the same value (compiled and
# compared); every struct with a body (cb_options) is a bind(C) type with the same fields,
# types, offsets and size; C names are at most 63 characters (Fortran's limit).
#
# Usage: sh tests/fortran/check_bindings.sh [HEADER F90]     (from the repository root)
#        sh tests/fortran/check_bindings.sh --selftest       (breaks copies of F90 on purpose
#                                                             and expects each to be caught)
# Environment: CC (default cc), FC (default gfortran). Prints
# "fortran_bindings: N passed, M failed" and exits 1 on any failure.
set -u

CC=${CC:-cc}
FC=${FC:-gfortran}
SELF=$0

if [ "${1:-}" = "--selftest" ]; then
    header=include/crossblock.h
    f90=include/crossblock.f90
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/check_bindings.XXXXXX") || exit 1
    trap 'rm -rf "$tmp"' EXIT HUP INT TERM
    passed=0
    failed=0
    # expect_failure WHAT SED-SCRIPT [header]: the mutated module (or header) must be refused.
    expect_failure() {
        if [ "${3:-}" = header ]; then
            sed "$2" "$header" >"$tmp/crossblock.h"
            cp "$f90" "$tmp/crossblock.f90"
            original=$header mutated=$tmp/crossblock.h
        else
            sed "$2" "$f90" >"$tmp/crossblock.f90"
            cp "$header" "$tmp/crossblock.h"
            original=$f90 mutated=$tmp/crossblock.f90
        fi
        if cmp -s "$original" "$mutated"; then
            echo "fortran_bindings_selftest: the mutation '$1' changed nothing" >&2
            failed=$((failed + 1))
        elif CC=$CC FC=$FC sh "$SELF" "$tmp/crossblock.h" "$tmp/crossblock.f90" >"$tmp/out" 2>&1; then
            echo "fortran_bindings_selftest: not caught: $1" >&2
            failed=$((failed + 1))
        else
            passed=$((passed + 1))
        fi
    }
    expect_failure "a function without interface" '/name="cb_result_svg"/d'
    expect_failure "an interface with an argument too few" \
        's/cb_geometry_measures(g, area, target_size) bind/cb_geometry_measures(g, area) bind/'
    expect_failure "a constant missing" '/:: CB_MAX_METRIC_SAMPLES =/d'
    expect_failure "a constant with another value" 's/CB_ERR_INTERNAL = 10/CB_ERR_INTERNAL = 11/'
    expect_failure "a string constant with another value" 's/CB_VERSION_STRING = "0.1.0"/CB_VERSION_STRING = "0.1"/'
    expect_failure "a cb_options field of another type" \
        's/integer(c_int64_t) :: max_vertices/real(c_double) :: max_vertices/'
    expect_failure "cb_options fields swapped" \
        's/integer(c_int32_t) :: until = 0 /integer(c_int32_t) :: smooth_iterations = 0 /; s/integer(c_int32_t) :: smooth_iterations = 0   /integer(c_int32_t) :: until = 0   /'
    expect_failure "a raw interface not public" 's/public :: cb_options_init$/public :: cb_options/'
    expect_failure "a function new in the header" \
        's|^cb_status cb_result_svg(.*|&\ncb_status cb_result_quads(const cb_result* r,\n    int32_t* n);|' header
    expect_failure "a constant new in the header" 's|^#define CB_FORMAT_POLY 2.*|&\n#define CB_FORMAT_NEXT 99|' header
    expect_failure "a field new in cb_options" 's|^    void\* progress_user;.*|&\n    int32_t threads;|' header
    echo "fortran_bindings_selftest: $passed passed, $failed failed"
    [ "$failed" -eq 0 ]
    exit
fi

HEADER=${1:-include/crossblock.h}
F90=${2:-include/crossblock.f90}
for f in "$HEADER" "$F90"; do
    if [ ! -r "$f" ]; then
        echo "check_bindings: cannot read $f" >&2
        echo "fortran_bindings: 0 passed, 1 failed"
        exit 1
    fi
done

HEADER_ABS=$(cd "$(dirname "$HEADER")" && pwd)/$(basename "$HEADER")
F90_ABS=$(cd "$(dirname "$F90")" && pwd)/$(basename "$F90")

WORK=$(mktemp -d "${TMPDIR:-/tmp}/check_bindings.XXXXXX") || exit 1
[ -n "${KEEP_WORK:-}" ] || trap 'rm -rf "$WORK"' EXIT HUP INT TERM

passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() {
    failed=$((failed + 1))
    echo "check_bindings: $*" >&2
}

# --- the header, without comments, preprocessor lines or extern "C" braces, one
#     declaration a line -----------------------------------------------------------------
awk '
{
    line = $0; out = ""
    while (length(line) > 0) {
        if (in_comment) {
            i = index(line, "*/")
            if (i == 0) line = ""; else { line = substr(line, i + 2); in_comment = 0 }
        } else {
            i = index(line, "/*")
            if (i == 0) { out = out line; line = "" }
            else { out = out substr(line, 1, i - 1) " "; line = substr(line, i + 2); in_comment = 1 }
        }
    }
    print out
}' "$HEADER" >"$WORK/h_nocomments"

grep '^[[:space:]]*#[[:space:]]*define[[:space:]][[:space:]]*CB_' "$WORK/h_nocomments" |
    sed 's/^[[:space:]]*#[[:space:]]*define[[:space:]]*\(CB_[A-Za-z0-9_]*\)[[:space:]]*\(.*\)$/\1 \2/' \
    >"$WORK/c_defines"

grep -v '^[[:space:]]*#' "$WORK/h_nocomments" | grep -v 'extern "C"' | tr '\n\t' '  ' |
    tr ';' '\n' | sed 's/  */ /g; s/^ //; s/ $//' >"$WORK/h_statements"

# "name nargs" of each function declared (not typedefs of function pointers).
sed 's/^} *//' "$WORK/h_statements" | grep -v '^typedef' |
    grep '^[A-Za-z_][A-Za-z0-9_ *]*[ *]cb_[A-Za-z0-9_]*(.*)$' |
    sed 's/^.*[ *]\(cb_[A-Za-z0-9_]*\)(\(.*\))$/\1 \2/' |
    awk '{ name = $1; $1 = ""; args = $0; gsub(/^ +| +$/, "", args)
           n = (args == "void" || args == "") ? 0 : split(args, parts, ",")
           print name, n }' >"$WORK/c_functions"

if [ ! -s "$WORK/c_functions" ]; then
    fail "no function found in $HEADER"
fi

# --- the module, without comments, continuation lines joined, lower case -----------------
awk '
{
    line = $0; out = ""; quote = ""
    for (i = 1; i <= length(line); i++) {
        ch = substr(line, i, 1)
        if (quote != "") { if (ch == quote) quote = "" }
        else if (ch == "\"" || ch == "'\''") quote = ch
        else if (ch == "!") break
        out = out ch
    }
    sub(/[ \t]+$/, "", out)
    if (pending != "") { sub(/^[ \t]*&?/, "", out); out = pending out; pending = "" }
    if (out ~ /&$/) { sub(/&$/, "", out); pending = out; next }
    print out
}' "$F90" >"$WORK/f_joined"

# The case of names is kept only for CB_ constants; Fortran ignores it.
tr 'A-Z' 'a-z' <"$WORK/f_joined" >"$WORK/f_lower"

# "cname fname nargs" of each bind(C, name="cb_...") interface.
grep 'bind *( *c *, *name *= *"cb_[a-z0-9_]*" *)' "$WORK/f_lower" |
    sed -E 's/^.*(function|subroutine) *([a-z0-9_]*) *\(([^)]*)\).*bind *\( *c *, *name *= *"(cb_[a-z0-9_]*)" *\).*$/\4 \2 \3/' |
    awk '{ c = $1; f = $2; $1 = ""; $2 = ""; args = $0; gsub(/ /, "", args)
           n = (args == "") ? 0 : split(args, parts, ",")
           print c, f, n }' >"$WORK/f_binds"

# Public names.
grep '^ *public *::' "$WORK/f_lower" | sed 's/^ *public *:://' | tr ',' '\n' |
    sed 's/ //g' | grep -v '^$' | sort -u >"$WORK/f_public"

# Names of parameters.
grep 'parameter *::' "$WORK/f_lower" | sed 's/^.*parameter *:: *\([a-z0-9_]*\).*$/\1/' |
    sort -u >"$WORK/f_parameters"

# --- functions and constants, in one pass: prints "pass" or "fail: why" lines ----------
# Files: c_functions "name nargs", f_binds "cname fname nargs", f_public, f_parameters,
# c_defines "NAME value".
awk -v header="$HEADER" -v f90="$F90" '
FILENAME ~ /f_public$/ { public[$1] = 1; next }
FILENAME ~ /f_parameters$/ { parameter[$1] = 1; next }
FILENAME ~ /f_binds$/ { binds[$1]++; fname[$1] = $2; fargs[$1] = $3; order[++nb] = $1; next }
FILENAME ~ /c_functions$/ {
    name = $1; declared[name] = 1
    if (length(name) > 63) print "fail: " name ": longer than 63 characters (Fortran'"'"'s limit)"
    else print "pass"
    if (binds[name] != 1) {
        print "fail: " name ": " (binds[name] + 0) " bind(C, name=\"" name "\") interfaces in " f90 " (expected 1)"
        next
    }
    print "pass"
    if (fargs[name] != $2) print "fail: " name ": " $2 " arguments in C, " fargs[name] " in the Fortran interface " fname[name]
    else print "pass"
    if (public[fname[name]]) print "pass"; else print "fail: " name ": the Fortran interface " fname[name] " is not public"
    next
}
FILENAME ~ /c_defines$/ {
    lower = tolower($1)
    if (!parameter[lower]) { print "fail: " $1 ": no parameter in " f90; next }
    print "pass"
    if (public[lower]) print "pass"; else print "fail: " $1 ": the parameter is not public"
    next
}
END {
    # No interface for a function the header does not have.
    for (i = 1; i <= nb; i++)
        if (declared[order[i]]) print "pass"
        else print "fail: " fname[order[i]] " binds " order[i] ", which " header " does not declare"
}' "$WORK/f_public" "$WORK/f_parameters" "$WORK/f_binds" "$WORK/c_functions" "$WORK/c_defines" \
    >"$WORK/verdicts"
passed=$((passed + $(grep -c '^pass$' "$WORK/verdicts")))
failed=$((failed + $(grep -c '^fail' "$WORK/verdicts")))
sed -n 's/^fail: /check_bindings: /p' "$WORK/verdicts" >&2

# --- constants: the same values (compiled), structs: the same layout ----------------------
{
    printf '%s\n' "#include \"$HEADER_ABS\""
    printf '%s\n' "#include <stdio.h>"
    printf '%s\n' "#include <stddef.h>"
    printf '%s\n' "int main(void) {"
    while read -r name value; do
        case $value in
        \"*) printf '%s\n' "    printf(\"%s=%s\\n\", \"$name\", $name);" ;;
        *) printf '%s\n' "    printf(\"%s=%lld\\n\", \"$name\", (long long)($name));" ;;
        esac
    done <"$WORK/c_defines"
} >"$WORK/values.c"
{
    printf '%s\n' "program values"
    printf '%s\n' "  use crossblock"
    printf '%s\n' "  use, intrinsic :: iso_c_binding, only: c_intptr_t, c_loc, c_sizeof"
    printf '%s\n' "  implicit none"
    while read -r name value; do
        case $value in
        \"*) printf '%s\n' "  print '(a,a)', '$name=', $name" ;;
        *) printf '%s\n' "  print '(a,i0)', '$name=', $name" ;;
        esac
    done <"$WORK/c_defines"
} >"$WORK/values.f90"

# --- structs with a body: a bind(C) type with the same fields ------------------------------
# "struct field ctype" for each field of each `typedef struct name { ... } name`.
awk '
/typedef struct [A-Za-z0-9_]+ *\{/ {
    s = $0; sub(/^.*typedef struct /, "", s); sub(/ *\{.*$/, "", s); name = s
    body = $0; sub(/^.*\{/, "", body)
    if (body != "") print name "\t" body
    inside = 1; next
}
inside && /^\}/ { inside = 0; next }
inside { print name "\t" $0 }
' "$WORK/h_statements" |
    awk -F'\t' '{ f = $2; gsub(/^ +| +$/, "", f); if (f == "") next
                  n = split(f, w, " "); field = w[n]
                  type = f; sub(/ *[^ ]+$/, "", type)
                  while (field ~ /^\*/) { sub(/^\*/, "", field); type = type "*" }
                  gsub(/ +\*/, "*", type)
                  print $1, field, type }' >"$WORK/c_fields"

fortran_type_of() {
    case $1 in
    size_t) printf '%s\n' "integer(c_size_t)" ;;
    int32_t | cb_status) printf '%s\n' "integer(c_int32_t)" ;;
    int64_t) printf '%s\n' "integer(c_int64_t)" ;;
    double) printf '%s\n' "real(c_double)" ;;
    *_fn) printf '%s\n' "type(c_funptr)" ;;
    *\*) printf '%s\n' "type(c_ptr)" ;;
    *) printf '%s\n' "" ;;
    esac
}

for struct in $(awk '{ print $1 }' "$WORK/c_fields" | sort -u); do
    # The components of the Fortran type, in order: "name fortran-type".
    awk -v s="$struct" '
        $0 ~ "^ *type *, *bind *\\( *c *\\) *:: *" s " *$" { inside = 1; next }
        inside && /^ *end *type/ { inside = 0; next }
        inside && /::/ {
            t = $0; sub(/ *::.*$/, "", t); gsub(/ /, "", t)
            n = $0; sub(/^.*:: */, "", n); sub(/[ =].*$/, "", n)
            print n, t
        }' "$WORK/f_lower" >"$WORK/f_fields_$struct"
    if [ ! -s "$WORK/f_fields_$struct" ]; then
        fail "struct $struct: no type, bind(C) :: $struct in $F90"
        continue
    fi
    awk -v s="$struct" '$1 == s { print $2, $3 }' "$WORK/c_fields" >"$WORK/c_fields_$struct"
    i=0
    while read -r field ctype; do
        i=$((i + 1))
        want=$(fortran_type_of "$ctype")
        got=$(sed -n "${i}p" "$WORK/f_fields_$struct")
        if [ -z "$want" ]; then
            fail "struct $struct: field $field has the C type $ctype, unknown to check_bindings.sh"
        elif [ "$got" = "$field $want" ]; then
            pass
        else
            fail "struct $struct: field $i is '$field $ctype' in C, so '$field $want' in Fortran, not '$got'"
        fi
    done <"$WORK/c_fields_$struct"
    if [ "$(wc -l <"$WORK/f_fields_$struct")" -eq "$i" ]; then pass; else
        fail "struct $struct: $i fields in C, $(wc -l <"$WORK/f_fields_$struct") in Fortran"
    fi
    # Offsets and size, compiled on both sides.
    {
        printf '%s\n' "    printf(\"sizeof($struct)=%zu\\n\", sizeof($struct));"
        while read -r field ctype; do
            printf '%s\n' "    printf(\"offsetof($struct, $field)=%zu\\n\", offsetof($struct, $field));"
        done <"$WORK/c_fields_$struct"
    } >>"$WORK/values.c"
    {
        printf '%s\n' "  block"
        printf '%s\n' "    type($struct), target :: probe"
        printf '%s\n' "    integer(c_intptr_t) :: base"
        printf '%s\n' "    base = transfer(c_loc(probe), base)"
        printf '%s\n' "    print '(a,i0)', 'sizeof($struct)=', c_sizeof(probe)"
        while read -r field ctype; do
            printf '%s\n' "    print '(a,i0)', 'offsetof($struct, $field)=', transfer(c_loc(probe%$field), base) - base"
        done <"$WORK/c_fields_$struct"
        printf '%s\n' "  end block"
    } >>"$WORK/values.f90"
done
printf '%s\n' "    return 0;" >>"$WORK/values.c"
printf '%s\n' "}" >>"$WORK/values.c"
printf '%s\n' "end program values" >>"$WORK/values.f90"

# --- compile both sides and compare -------------------------------------------------------
if ! $CC -std=c99 -o "$WORK/values_c" "$WORK/values.c" 2>"$WORK/cc.err"; then
    fail "the C side does not compile:"; sed 's/^/    /' "$WORK/cc.err" >&2
elif ! (cd "$WORK" && $FC -c "$F90_ABS" -o crossblock.o) \
    2>"$WORK/fc.err"; then
    fail "$F90 does not compile:"; sed 's/^/    /' "$WORK/fc.err" | head -20 >&2
elif ! (cd "$WORK" && $FC -I. values.f90 -o values_f) 2>"$WORK/fc.err"; then
    fail "the Fortran side does not compile (a constant or field missing?):"
    sed 's/^/    /' "$WORK/fc.err" | head -20 >&2
else
    "$WORK/values_c" >"$WORK/values_c.out"
    "$WORK/values_f" | sed 's/ *$//' >"$WORK/values_f.out"
    if diff "$WORK/values_c.out" "$WORK/values_f.out" >"$WORK/diff"; then
        pass
    else
        fail "values differ (< C, > Fortran):"; sed 's/^/    /' "$WORK/diff" >&2
    fi
fi

echo "fortran_bindings: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
