#!/usr/bin/env bash
# Digests of whole runs, for a change that must leave every byte as it was:
#   bash tests/digests/run.sh build > before.txt   # on the old commit
#   bash tests/digests/run.sh build > after.txt    # on the new one
#   diff before.txt after.txt
# Prints the lane_widths programs' digests (every cross-check run of the
# scalar backend, per lane count and compiler), then for three built-in
# scenes, every backend built, every modality, with and without a
# calibration: a digest of the tool's dumped state and of its masks.
# OPTIONS, if given, are added to every tool run (e.g. "--spatial 1": a
# change of defaults compared with the old defaults' bytes).
#   bash tests/digests/run.sh BUILD_DIR [OPTIONS]
set -euo pipefail
build=${1:?usage: run.sh BUILD_DIR [OPTIONS]}
read -r -a options <<< "${2:-}"
tool=$build/tools/rgbdgmm
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
digest() { md5sum | cut -c1-16; }
for program in "$build"/tests/lane_digest_*; do
    [ -x "$program" ] && [ -f "$program" ] || continue
    echo "$(basename "$program"): $("$program" | grep -v '^#' | digest)"   # its first line names the build
done
"$build"/tests/digest_scenes "$work/scenes"
for scene in ordinary challenging illumination; do
    for backend in scalar threaded opencl; do
        for modality in rgb depth fused augmented; do
            for calibration in none yaml; do
                extra=()
                if [ $calibration = yaml ]; then
                    case $modality in rgb | depth) continue ;; esac   # one stream: nothing to register
                    extra=(--calibration "$work/scenes/$scene.yaml")
                fi
                out=$work/$scene-$backend-$modality-$calibration
                if "$tool" segment --quiet --input "$work/scenes/$scene" --out "$out" --backend $backend \
                    --modality $modality "${extra[@]}" "${options[@]}" --dump-state "$out.state" > "$out.log" 2>&1; then
                    echo "$scene $backend $modality $calibration: state $(digest < "$out.state")" \
                         "masks $(cat "$out"/bin*.png | digest)"
                else
                    echo "$scene $backend $modality $calibration: failed: $(tail -1 "$out.log")"
                fi
            done
        done
    done
done
