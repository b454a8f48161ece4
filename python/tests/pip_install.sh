#!/usr/bin/env bash
# `pip install` of the project into a fresh venv, then, from that venv, the
# installed module's MOG2 masks against cv2.createBackgroundSubtractorMOG2's.
# Exits non-zero on any failure, saying which step failed.
#
#   bash python/tests/pip_install.sh [SCRATCH]
#
# SCRATCH (default: a new temporary folder, removed at the end) holds the
# venv, the build folder and the logs; a given SCRATCH is emptied first and
# kept. PYTHON (default /usr/bin/python3, Debian's: its numpy, cv2, pybind11
# and python3-dev are what the build and the check use) makes the venv.
#
# The build backend, scikit-build-core, is not packaged by Debian 12: it is
# installed into the venv first, from PyPI, or offline from wheels in
# PIP_FIND_LINKS with PIP_NO_INDEX=1 (pip reads both from the environment).
# The project's own install then runs with --no-build-isolation --no-index:
# it downloads nothing, and builds against Debian's pybind11 and cmake.
set -euo pipefail

source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
python=${PYTHON:-/usr/bin/python3}
if [[ $# -gt 0 ]]; then
    scratch=$1
    rm -rf "$scratch"
    mkdir -p "$scratch"
else
    scratch=$(mktemp -d "${TMPDIR:-/tmp}/rgbdgmm-pip.XXXXXX")
    trap 'rm -rf "$scratch"' EXIT
fi
venv=$scratch/venv
start=$SECONDS

step() {  # step NAME LOG COMMAND...: runs COMMAND with its output in LOG; on failure shows LOG's end
    local name=$1 log=$2
    shift 2
    echo "pip_install: $name"
    if ! "$@" >"$log" 2>&1; then
        echo "pip_install: FAILED: $name ($*); the end of $log:" >&2
        tail -n 40 "$log" >&2
        exit 1
    fi
}

# --system-site-packages: Debian's numpy and cv2 serve the venv, so the
# project's dependency (numpy) is met without an index.
step "venv ($python)" "$scratch/venv.log" "$python" -m venv --system-site-packages "$venv"
pip=("$venv/bin/python" -m pip --disable-pip-version-check --no-input)

if ! "$venv/bin/python" -c "import scikit_build_core" 2>/dev/null; then
    step "scikit-build-core into the venv (PyPI, or PIP_FIND_LINKS)" "$scratch/backend.log" \
        "${pip[@]}" install --timeout 60 --retries 3 "scikit-build-core>=0.8"
fi

# The build folder in SCRATCH, so that a failed build can be looked at.
export CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}
step "pip install $source_dir" "$scratch/install.log" \
    "${pip[@]}" install --no-build-isolation --no-index -v --config-settings="build-dir=$scratch/build" "$source_dir"
echo "pip_install: built and installed in $((SECONDS - start)) s"
# pip builds the module alone (pyproject.toml): anything else compiled is
# time lost, and a dependency the wheel does not need.
if others=$(grep -o 'Building CXX object [^ ]*' "$scratch/install.log" | grep -v ' python/'); then
    echo "pip_install: FAILED: pip install compiled more than the Python module:" >&2
    echo "$others" >&2
    exit 1
fi

# From the venv only: no PYTHONPATH (a build tree's module must not be the
# one imported), run outside the source tree.
cat >"$scratch/check.py" <<'EOF'
"""The installed module is the venv's, and its MOG2 masks are cv2's."""
import os
import pathlib
import sys

import cv2
import numpy as np
import rgbdgmm

venv = pathlib.Path(sys.prefix).resolve()
where = pathlib.Path(rgbdgmm.__file__).resolve()
if venv not in where.parents:
    sys.exit(f"rgbdgmm imported from {where}, not from the venv {venv}")


def frames():
    """The scene generator's frames, then vtest.avi's first frames where it is installed."""
    for f in rgbdgmm.Scene("shadows", 160, 120, frames=60):
        yield "shadows", f.index, f.colour
    candidates = [pathlib.Path(os.environ.get("RGBDGMM_SHARED_DATA", "")) / "opencv-samples" / "vtest.avi",
                  pathlib.Path("/usr/share/doc/opencv-doc/examples/data/vtest.avi")]
    video = next((p for p in candidates if p.is_file()), None)
    if video is None:
        print("check: vtest.avi not found, synthetic frames only")
        return
    capture = cv2.VideoCapture(str(video))
    for i in range(40):
        ok, frame = capture.read()
        if not ok:
            sys.exit(f"cannot read frame {i} of {video}")
        yield "vtest.avi", i, frame


clips = {}
for clip, i, frame in frames():
    clips.setdefault(clip, []).append((i, frame))
for backend in rgbdgmm.backends():
    for clip, clip_frames in clips.items():
        ours = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
        theirs = cv2.createBackgroundSubtractorMOG2()
        foreground = 0
        for i, frame in clip_frames:
            mask, expected = ours.apply(frame), theirs.apply(frame)
            if not np.array_equal(mask, expected):
                sys.exit(f"{backend}, {clip} frame {i}: {np.count_nonzero(mask != expected)} mask pixels differ from cv2's")
            foreground += np.count_nonzero(mask)
        if not np.array_equal(ours.getBackgroundImage(), theirs.getBackgroundImage()):
            sys.exit(f"{backend}, {clip}: the background image differs from cv2's")
        if foreground == 0:
            sys.exit(f"{clip}: no foreground at all, the comparison would mean nothing")
        print(f"check: {backend}, {clip}: {len(clip_frames)} masks equal cv2's")
print(f"check: rgbdgmm {rgbdgmm.__version__} from {where}")
EOF
echo "pip_install: check from the venv"
(cd "$scratch" && env -u PYTHONPATH "$venv/bin/python" check.py) || {
    echo "pip_install: FAILED: the installed module's check" >&2
    exit 1
}
echo "pip_install: passed in $((SECONDS - start)) s"
