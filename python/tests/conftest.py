"""Fixtures shared by the module's tests, and ctest's SKIP convention.

ctest runs one pytest per test file. pytest exits 0 when every test was
skipped, which ctest would count as a pass: a file whose tests were all
skipped (vtest.avi or the rgbdgmm tool missing) exits 77 instead, the
SKIP_RETURN_CODE of its ctest entry.
"""
import os
import pathlib
import subprocess

import pytest

SKIP_EXIT_CODE = 77
_outcomes = {"passed": 0, "skipped": 0}


def pytest_runtest_logreport(report):
    if report.when == "call" and report.passed:
        _outcomes["passed"] += 1
    if report.skipped:
        _outcomes["skipped"] += 1


def pytest_sessionfinish(session, exitstatus):
    if exitstatus == 0 and _outcomes["passed"] == 0 and _outcomes["skipped"] > 0:
        session.exitstatus = SKIP_EXIT_CODE


def find_vtest():
    """vtest.avi, OpenCV's sample clip: the workplace's copy or Debian's opencv-doc."""
    candidates = [pathlib.Path(os.environ.get("RGBDGMM_SHARED_DATA", "")) / "opencv-samples" / "vtest.avi",
                  pathlib.Path("/usr/share/doc/opencv-doc/examples/data/vtest.avi")]
    return next((p for p in candidates if p.is_file()), None)


@pytest.fixture(scope="session")
def vtest_path():
    path = find_vtest()
    if path is None:
        pytest.skip("vtest.avi not found (apt-get install opencv-doc)")
    return path


@pytest.fixture(scope="session")
def tool():
    """Runs build/tools/rgbdgmm (RGBDGMM_TOOL, set by ctest) with the given arguments."""
    path = os.environ.get("RGBDGMM_TOOL")
    if not path or not os.access(path, os.X_OK):
        pytest.skip("the rgbdgmm tool is not built (RGBDGMM_TOOL unset)")

    def run(*args):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, f"rgbdgmm {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout
    return run


# Depth -> colour calibration at 640x480 in the shape of the Kinect v1's
# (depth fx ~594, colour fx ~529, the colour camera ~2 cm aside): a
# non-identity mapping for tests that need one without the tool.
NOMINAL_CALIBRATION = {
    "depth": {"width": 640, "height": 480, "fx": 594.2, "fy": 591.0, "cx": 339.3, "cy": 242.7},
    "colour": {"width": 640, "height": 480, "fx": 529.2, "fy": 525.6, "cx": 328.9, "cy": 267.5},
    "rotation": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    "translation": [0.02, 0.0, -0.011],
}


def read_calibration_yaml(path):
    """A calibration YAML (what 'rgbdgmm calibration' writes) as NOMINAL_CALIBRATION's dict."""
    import cv2
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    assert fs.isOpened(), f"cannot read the calibration {path}"
    cameras = {side: {key: fs.getNode(side).getNode(key).real() for key in ("width", "height", "fx", "fy", "cx", "cy")}
               for side in ("depth", "colour")}
    calibration = dict(cameras, rotation=fs.getNode("rotation").mat().ravel().tolist(),
                       translation=fs.getNode("translation").mat().ravel().tolist())
    fs.release()
    return calibration


def write_calibration(path, width, height, reference=NOMINAL_CALIBRATION):
    """`reference` at width x height for both cameras, without distortion:
    the calibration that rgbdgmm.Scene(..., width, height, registered=False)
    renders with when the reference is the tool's kinect-v1 (the generator
    scales pixel edges: c' = (c + 0.5) * s - 0.5)."""
    lines = ["%YAML:1.0", "---", "depth_unit_mm: 1."]
    for side in ("depth", "colour"):
        cam = reference[side]
        sx, sy = width / cam["width"], height / cam["height"]
        lines += [f"{side}:", f"   width: {width}", f"   height: {height}",
                  f"   fx: {cam['fx'] * sx!r}", f"   fy: {cam['fy'] * sy!r}",
                  f"   cx: {(cam['cx'] + 0.5) * sx - 0.5!r}", f"   cy: {(cam['cy'] + 0.5) * sy - 0.5!r}",
                  "   k1: 0.", "   k2: 0.", "   p1: 0.", "   p2: 0.", "   k3: 0."]
    for name, values, rows in (("rotation", reference["rotation"], 3), ("translation", reference["translation"], 3)):
        cols = len(values) // rows
        lines += [f"{name}: !!opencv-matrix", f"   rows: {rows}", f"   cols: {cols}", "   dt: d",
                  "   data: [ " + ", ".join(repr(float(v)) for v in values) + " ]"]
    pathlib.Path(path).write_text("\n".join(lines) + "\n")
    return path
