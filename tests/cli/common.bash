# Shared by the tests/cli/*.sh scripts (sourced, not a test itself: ctest runs *.sh only).
# Sets up a temporary folder $tmp (removed on exit) and the failure flag $fail, and defines:
#   check NAME EXPECTED_CODE COMMAND...   run COMMAND, stdout to $tmp/out, stderr to $tmp/err,
#                                         and fail unless it exits EXPECTED_CODE
#   one_line_naming NAME TEXT...          fail unless $tmp/err is exactly one line containing
#                                         every TEXT
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {
    local name=$1 want=$2
    shift 2
    "$@" >"$tmp/out" 2>"$tmp/err"
    local got=$?
    if [ "$got" != "$want" ]; then
        echo "FAIL $name: exit $got, expected $want"; sed 's/^/  stderr: /' "$tmp/err" | head -5
        fail=1
    fi
}
one_line_naming() {
    local name=$1 lines t
    shift
    lines=$(wc -l <"$tmp/err")
    if [ "$lines" != 1 ]; then
        echo "FAIL $name: expected one stderr line, got $lines:"; sed 's/^/  /' "$tmp/err"; fail=1; return
    fi
    for t in "$@"; do
        grep -qF -- "$t" "$tmp/err" || { echo "FAIL $name: stderr does not name '$t':"; sed 's/^/  /' "$tmp/err"; fail=1; }
    done
}
