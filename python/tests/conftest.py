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
