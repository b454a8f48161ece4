#!/usr/bin/env bash
# .ci/setup run by a user who is not root, on a machine without sudo, with
# packages missing: it must stop with a message naming the packages and the
# command to run, and exit non-zero, before installing or building anything.
# PATH holds only stubs (id says uid 1000, dpkg-query finds nothing) and the
# few real tools the script needs, so no sudo, apt-get or cmake can be found.
#   ci_setup_without_sudo.sh <path of .ci/setup> <scratch dir>
set -u
setup=$1
stubs=$2/bin
rm -rf "$2" && mkdir -p "$stubs"
printf '#!/bin/sh\necho 1000\n' >"$stubs/id"
printf '#!/bin/sh\nexit 1\n' >"$stubs/dpkg-query"
chmod +x "$stubs"/*
for tool in dirname grep; do ln -s "$(command -v $tool)" "$stubs/$tool"; done

err=$(PATH=$stubs "$(command -v bash)" "$setup" 2>&1 >/dev/null)
rc=$?
fail() { echo "FAIL: $1"; echo "--- .ci/setup said (exit $rc):"; echo "$err"; exit 1; }
[ $rc -ne 0 ] || fail "exit status 0"
[ $rc -ne 127 ] || fail "a command was not found instead of a clear message"
for word in "no sudo" "apt-get install" "cmake" "opencv-doc" "pocl-opencl-icd"; do
    grep -qF -- "$word" <<<"$err" || fail "the message does not mention '$word'"
done
rm -rf "$2"
echo "refused clearly: $(head -n 1 <<<"$err")"
