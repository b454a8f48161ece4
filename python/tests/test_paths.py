"""Every argument that names a file takes str, bytes and os.PathLike (what
os.fsencode takes: bytes are the file system's own, so b"x.state" is the
file x.state and a name that is not UTF-8 still works), and refuses anything
else with a TypeError that says what it expected. Each test runs in an empty
folder and checks the exact names that appear there."""
import os
import pathlib

import numpy as np
import pytest

import rgbdgmm

from conftest import write_calibration


class BytesPathLike:
    """An os.PathLike whose __fspath__ gives bytes (os.fsencode takes it too)."""

    def __init__(self, path):
        self.path = os.fsencode(path)

    def __fspath__(self):
        return self.path


KINDS = {
    "str": str,
    "bytes": os.fsencode,
    "pathlib": pathlib.Path,
    "pathlike-bytes": BytesPathLike,
}
NOT_PATHS = [3, None, 2.5, ["x.state"], bytearray(b"x.state")]


@pytest.fixture
def folder(tmp_path, monkeypatch):
    # Relative names: a path taken as str(b"x") would show up here as "b'x'".
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.fixture(scope="module")
def frames():
    return list(rgbdgmm.Scene("ordinary", 32, 24, frames=4))


def trained_mog2(frames):
    s = rgbdgmm.createBackgroundSubtractorMOG2()
    for f in frames:
        s.apply(f.colour)
    return s


def trained_rgbd(frames):
    s = rgbdgmm.createBackgroundSubtractorRGBD()
    for f in frames:
        s.apply(f.colour, f.depth)
    return s


def names(folder):
    return sorted(os.listdir(folder))


@pytest.mark.parametrize("kind", KINDS)
def test_mog2_save_model_and_load_model(folder, frames, kind):
    s = trained_mog2(frames)
    s.saveModel(KINDS[kind]("model.state"))
    s.save(KINDS[kind]("params.yml"))
    assert names(folder) == ["model.state", "params.yml"]
    resumed = rgbdgmm.createBackgroundSubtractorMOG2()
    resumed.loadModel(KINDS[kind]("model.state"))
    assert resumed.getFramesSeen() == len(frames)
    assert "BackgroundSubtractor.MOG2" in (folder / "params.yml").read_text()


@pytest.mark.parametrize("kind", KINDS)
def test_rgbd_save_model_and_load_model(folder, frames, kind):
    s = trained_rgbd(frames)
    s.saveModel(KINDS[kind]("rgbd.state"))
    assert names(folder) == ["rgbd.state"]
    resumed = rgbdgmm.createBackgroundSubtractorRGBD()
    resumed.loadModel(KINDS[kind]("rgbd.state"))
    f = frames[0]
    assert np.array_equal(resumed.apply(f.colour, f.depth), s.apply(f.colour, f.depth))


@pytest.mark.parametrize("kind", KINDS)
def test_load_state_and_save_state(folder, frames, kind):
    trained_mog2(frames).saveModel("first.state")
    state = rgbdgmm.load_state(KINDS[kind]("first.state"))
    assert state.frames_seen == len(frames)
    rgbdgmm.save_state(state, KINDS[kind]("second.state"))
    assert names(folder) == ["first.state", "second.state"]
    assert (folder / "second.state").read_bytes() == (folder / "first.state").read_bytes()


@pytest.mark.parametrize("kind", KINDS)
def test_scene_write(folder, kind):
    rgbdgmm.Scene("ordinary", 16, 12, frames=2).write(KINDS[kind]("scene"))
    assert names(folder) == ["scene"]
    assert (folder / "scene" / "input").is_dir()


@pytest.mark.parametrize("kind", KINDS)
def test_calibration_path(folder, kind):
    write_calibration(folder / "camera.yml", 32, 24)
    s = rgbdgmm.createBackgroundSubtractorRGBD(calibration=KINDS[kind]("camera.yml"))
    scene = rgbdgmm.Scene("ordinary", 32, 24, frames=1, registered=False)
    assert s.apply(scene[0].colour, scene[0].depth).shape == (24, 32)
    assert names(folder) == ["camera.yml"]
    with pytest.raises(RuntimeError, match="missing.yml"):
        rgbdgmm.createBackgroundSubtractorRGBD(calibration=KINDS[kind]("missing.yml"))


def test_a_name_that_is_not_utf8(folder, frames):
    # bytes reach the file system as they are; str with surrogate escapes
    # (what os.fsdecode makes of such bytes) names the same file.
    raw = b"model-\xff.state"
    trained_mog2(frames).saveModel(raw)
    assert os.listdir(b".") == [raw]
    resumed = rgbdgmm.createBackgroundSubtractorMOG2()
    resumed.loadModel(os.fsdecode(raw))
    assert resumed.getFramesSeen() == len(frames)
    assert rgbdgmm.load_state(raw).frames_seen == len(frames)
    write_calibration(folder / os.fsdecode(b"camera-\xff.yml"), 32, 24)
    assert rgbdgmm.createBackgroundSubtractorRGBD(calibration=os.fsdecode(b"camera-\xff.yml")).getBackendName()


def path_calls(frames):
    """Every function that takes a path, as a call of one argument."""
    mog2, rgbd = trained_mog2(frames), trained_rgbd(frames)
    state_of = rgbdgmm.load_state
    return {
        "MOG2.save": mog2.save,
        "MOG2.saveModel": mog2.saveModel,
        "MOG2.loadModel": mog2.loadModel,
        "RGBD.saveModel": rgbd.saveModel,
        "RGBD.loadModel": rgbd.loadModel,
        "load_state": state_of,
        "save_state": lambda p: rgbdgmm.save_state(state_of("model.state"), p),
        "Scene.write": rgbdgmm.Scene("ordinary", 16, 12, frames=1).write,
    }


@pytest.mark.parametrize("bad", NOT_PATHS, ids=lambda v: type(v).__name__)
def test_other_types_are_refused(folder, frames, bad):
    trained_mog2(frames).saveModel("model.state")
    for name, call in path_calls(frames).items():
        with pytest.raises(TypeError, match=r"path of type .*; expected str, bytes or os\.PathLike"):
            call(bad)
        assert names(folder) == ["model.state"], f"{name}({bad!r}) wrote something"
    with pytest.raises(TypeError, match=r"calibration of type .*; expected None, \"kinect-v1\" or the path"):
        rgbdgmm.createBackgroundSubtractorRGBD(calibration=bad if bad is not None else 3)


@pytest.mark.parametrize("kind", ["str", "bytes"])
def test_embedded_nul_is_refused(folder, frames, kind):
    # A NUL would end the name early in C++: refused as open() refuses it.
    trained_mog2(frames).saveModel("model.state")
    for name, call in path_calls(frames).items():
        with pytest.raises(ValueError, match="embedded NUL"):
            call(KINDS[kind]("model.state\0junk"))
        assert names(folder) == ["model.state"], f"{name} wrote something"
