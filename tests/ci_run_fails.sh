#!/usr/bin/env bash
# .ci/run must fail, naming the step, when any step fails: a broken set-up, a
# failing or skipped test, a compiler warning in the README build, or a
# failing sanitizer, clang, other-ISA or pip stage; and pass when none does
# (the control, without which "it failed" would prove nothing). Runs the real
# .ci/run and README.md in a scratch tree whose step scripts, and ctest on
# PATH, are stubs told by $CI_CASE what to do.
#   ci_run_fails.sh <source dir> <scratch dir>
set -u
src=$1
scratch=$2
tree=$scratch/tree
bin=$scratch/bin
rm -rf "$scratch" && mkdir -p "$tree/.ci" "$tree/python/tests" "$bin"
cp "$src/.ci/run" "$tree/.ci/run"
cp "$src/README.md" "$tree/README.md"

# stub <path> <case that makes it fail> [line printed when it runs]
stub() {
    printf '#!/usr/bin/env bash\necho "%s ran"\n%s\n[ "$CI_CASE" != %s ] || exit 1\n' \
        "$1" "${3:-}" "$2" >"$tree/$1"
}
stub .ci/setup setup 'if [ "$CI_CASE" = warning ]; then echo "include/x.hpp:63:33: warning: writing 32 bytes [-Wstringop-overflow=]"; fi'
stub .ci/sanitize sanitize
stub .ci/clang clang
stub .ci/other_isa other_isa
stub python/tests/pip_install.sh pip
cat >"$bin/ctest" <<'STUB'
#!/usr/bin/env bash
echo "ctest ran"
[ "$CI_CASE" != skip ] || printf 'The following tests did not run:\n\t 7 - opencv_agreement (Skipped)\n'
[ "$CI_CASE" != test ] || exit 8
exit 0
STUB
chmod +x "$bin/ctest"

failures=0
# expect <case> <wanted exit: 0 or nonzero> [text the output must hold]...
expect() {
    local case=$1 wanted=$2
    shift 2
    local out rc
    out=$(cd "$tree" && rm -rf ci-logs && CI_CASE=$case PATH="$bin:$PATH" bash .ci/run 2>&1)
    rc=$?
    local ok=1
    if [ "$wanted" = 0 ]; then [ $rc -eq 0 ] || ok=0; else [ $rc -ne 0 ] || ok=0; fi
    for word in "$@"; do grep -qF -- "$word" <<<"$out" || ok=0; done
    if [ $ok -eq 1 ]; then
        echo "ok: case $case: exit $rc"
    else
        echo "FAIL: case $case: exit $rc, wanted $wanted with: $*"
        echo "--- .ci/run said:"
        echo "$out"
        failures=$((failures + 1))
    fi
}
expect none 0 "every step passed" "pip_install.sh ran"
expect setup nonzero "FAILED at step readme"
expect test nonzero "FAILED at step readme"
expect warning nonzero "FAILED at step readme" "compiler warnings" "Wstringop-overflow"
expect skip nonzero "FAILED at step readme" "opencv_agreement (Skipped)"
expect sanitize nonzero "FAILED at step sanitize"
expect clang nonzero "FAILED at step clang"
expect other_isa nonzero "FAILED at step other_isa"
expect pip nonzero "FAILED at step pip"
# A set-up that fails must stop the run before any later step.
out=$(cd "$tree" && CI_CASE=setup PATH="$bin:$PATH" bash .ci/run 2>&1)
if grep -qE "ctest ran|sanitize ran" <<<"$out"; then
    echo "FAIL: after a failed set-up, later steps still ran:"
    echo "$out"
    failures=$((failures + 1))
fi
[ $failures -eq 0 ] || exit 1
rm -rf "$scratch"
