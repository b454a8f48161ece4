#!/usr/bin/env bash
# The lane_abi_symbols test: no weak (inline or template) function whose code
# depends on the lane count is defined in both of lane_abi's objects, where
# the linker would keep one body for both sides (an ODR violation: one side
# would run the other's lane count, or its instruction set).
#   symbols.sh NM OBJDUMP CXXFILT BASELINE.o NATIVE.o PROBE.o
# BASELINE is side.cpp at the x86-64 baseline, one lane; NATIVE for this CPU;
# PROBE is BASELINE's flags with 4 lanes. A function both sides define is
# lane-dependent when its code differs between BASELINE and PROBE, which
# differ in the lane count alone (relocations name their targets; offsets
# into sections, and the numbers of local clones, are left out).
set -euo pipefail
nm=$1 objdump=$2 cxxfilt=$3 baseline=$4 native=$5 probe=$6
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

weak() { "$nm" --defined-only "$1" | awk '$2 == "W" || $2 == "V" || $2 == "u" { print $3 }' | sort -u; }
weak "$baseline" >"$work/baseline"
weak "$native" >"$work/native"
comm -12 "$work/baseline" "$work/native" >"$work/shared"

# Each function's disassembly as "symbol<TAB>line" lines.
bodies() {
    "$objdump" -d -r --no-show-raw-insn "$1" | awk '
        /^Disassembly of section/ { sym = ""; next }
        /^[0-9a-f]+ <.*>:$/ { sym = $2; sub(/^</, "", sym); sub(/>:$/, "", sym); next }
        sym != "" && NF > 0 {
            line = $0
            gsub(/\.(constprop|isra|part|cold|lto_priv)\.[0-9]+/, ".\\1", line)
            gsub(/\.LC[0-9]+/, ".LC", line)
            # An offset into a section (constants, strings, local functions)
            # depends on what else the object holds.
            if (line ~ /R_[A-Z0-9_]+[ \t]+\./) sub(/[-+]0x[0-9a-f]+$/, "", line)
            print sym "\t" line
        }'
}
bodies "$baseline" >"$work/baseline.s"
bodies "$probe" >"$work/probe.s"

awk -F'\t' -v shared="$work/shared" -v out="$work" '
    BEGIN { while ((getline s < shared) > 0) want[s] = 1 }
    FNR == 1 { file++ }
    ($1 in want) { body[file, $1] = body[file, $1] "\n" $2 }
    END {
        for (s in want) {
            if (!((1, s) in body)) continue
            compared++
            if (!((2, s) in body)) print s > (out "/unchecked")
            else if (body[1, s] != body[2, s]) print s > (out "/violations")
        }
        print compared + 0 > (out "/compared")
    }' "$work/baseline.s" "$work/probe.s"

shared_count=$(wc -l <"$work/shared")
compared=$(cat "$work/compared")
echo "lane_abi_symbols: $shared_count weak symbols defined in both sides, $compared of them functions compared"
if [ -s "$work/unchecked" ]; then
    echo "defined in both sides, not emitted in the probe (not compared):"
    "$cxxfilt" <"$work/unchecked" | sort | sed 's/^/  /'
fi
if [ "$compared" -eq 0 ]; then
    echo "lane_abi_symbols: no function was compared: the objects or objdump's output are not what this script reads" >&2
    exit 1
fi
if [ -s "$work/violations" ]; then
    echo "lane_abi_symbols: weak functions whose code depends on the lane count, defined in both sides:" >&2
    "$cxxfilt" <"$work/violations" | sort | sed 's/^/  /' >&2
    exit 1
fi
echo "lane_abi_symbols: none of them depends on the lane count"
