"""A refused call has not learned: every argument check comes before the
model is touched. After each kind of refused apply() (wrong fgmask, as when
learningRate is passed where fgmask belongs; wrong dtype, shape or size; a
learningRate out of range; parameters out of range; a frame the calibration
does not fit) frames_seen, the saved model, the background and the last
masks are what they were, and the next frame gives the mask it would have
given."""
import numpy as np
import pytest

import rgbdgmm

BACKENDS = rgbdgmm.backends()


@pytest.fixture(scope="module")
def frames():
    return list(rgbdgmm.Scene("shadows", 48, 36, frames=12))


def snapshot(s, path, *masks):
    """What a refused call must leave as it was: the saved model's bytes
    (frames_seen included), the background and whatever `masks` return."""
    s.saveModel(path)
    return path.read_bytes(), s.getBackgroundImage(), [m() for m in masks]


def assert_same(before, after, what):
    assert after[0] == before[0], f"{what}: the model changed"
    assert np.array_equal(after[1], before[1]), f"{what}: the background changed"
    for a, b in zip(before[2], after[2]):
        assert np.array_equal(a, b), f"{what}: the last masks changed"


def mog2_refusals(frame):
    """(what, the call, the exception) for each kind of refused MOG2 apply."""
    other_size = np.zeros((20, 30, 3), np.uint8)  # accepted, it would start a new model
    return [
        ("learningRate in fgmask's place", lambda s: s.apply(frame, 0.5), TypeError),
        ("fgmask of another type", lambda s: s.apply(frame, [0]), TypeError),
        ("a new size, learningRate in fgmask's place", lambda s: s.apply(other_size, 0.5), TypeError),
        ("a new size, learningRate out of range", lambda s: s.apply(other_size, None, 2.0), ValueError),
        ("float frame", lambda s: s.apply(frame.astype(np.float32)), TypeError),
        ("two channels", lambda s: s.apply(frame[:, :, :2]), ValueError),
        ("empty frame", lambda s: s.apply(frame[:0]), ValueError),
        ("learningRate 1.5", lambda s: s.apply(frame, None, 1.5), ValueError),
        ("learningRate NaN", lambda s: s.apply(frame, learningRate=float("nan")), ValueError),
        ("learningRate of type str", lambda s: s.apply(frame, None, "fast"), TypeError),
    ]


@pytest.mark.parametrize("backend", BACKENDS)
def test_mog2_refused_calls_leave_the_model(frames, tmp_path, backend):
    s = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
    reference = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
    for f in frames[:5]:
        s.apply(f.colour)
        reference.apply(f.colour)
    frame = frames[5].colour
    for what, call, error in mog2_refusals(frame):
        before = snapshot(s, tmp_path / "before.bin")
        with pytest.raises(error):
            call(s)
        assert s.getFramesSeen() == 5, f"{what}: frames_seen {s.getFramesSeen()}, expected 5"
        assert_same(before, snapshot(s, tmp_path / "after.bin"), what)
    # A parameter out of range is refused by its setter or, where the
    # setter stores it, by the next apply; either way the model is kept and,
    # once the parameter is right again, goes on as if nothing had been asked.
    before = snapshot(s, tmp_path / "before.bin")
    try:
        s.setVarMin(-1.0)
    except ValueError:
        pass
    else:
        with pytest.raises(ValueError, match="varMin"):
            s.apply(frame)
    s.setVarMin(reference.getVarMin())
    assert_same(before, snapshot(s, tmp_path / "after.bin"), "varMin out of range")
    for f in frames[5:]:
        assert np.array_equal(s.apply(f.colour), reference.apply(f.colour))
    assert s.getFramesSeen() == reference.getFramesSeen() == len(frames)


def test_mog2_refused_first_frame_builds_no_model(frames, tmp_path):
    for _, call, error in mog2_refusals(frames[0].colour):
        s = rgbdgmm.createBackgroundSubtractorMOG2()
        with pytest.raises(error):
            call(s)
        assert s.getFramesSeen() == 0 and s.getBackgroundImage() is None
        with pytest.raises(ValueError, match="no model yet"):
            s.saveModel(tmp_path / "unused.bin")


def rgbd_refusals(colour, depth):
    other_c, other_d = np.zeros((20, 30, 3), np.uint8), np.zeros((20, 30), np.uint16)
    return [
        ("learningRate in fgmask's place", lambda s: s.apply(colour, depth, 0.5), TypeError),
        ("a new size, learningRate in fgmask's place", lambda s: s.apply(other_c, other_d, 0.5), TypeError),
        ("a new size, learningRate out of range", lambda s: s.apply(other_c, other_d, None, 3.0), ValueError),
        ("grey colour", lambda s: s.apply(colour[:, :, 0], depth), ValueError),
        ("int32 depth", lambda s: s.apply(colour, depth.astype(np.int32)), TypeError),
        ("float64 depth", lambda s: s.apply(colour, depth.astype(np.float64)), TypeError),
        ("3-D depth", lambda s: s.apply(colour, depth[:, :, None]), ValueError),
        ("depth of another size", lambda s: s.apply(colour, depth[:-1]), ValueError),
        ("learningRate 1.01", lambda s: s.apply(colour, depth, None, 1.01), ValueError),
        ("learningRate of type str", lambda s: s.apply(colour, depth, None, "fast"), TypeError),
    ]


@pytest.mark.parametrize("backend", BACKENDS)
def test_rgbd_refused_calls_leave_the_model(frames, tmp_path, backend):
    s = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)
    reference = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)
    for f in frames[:5]:
        s.apply(f.colour, f.depth)
        reference.apply(f.colour, f.depth)
    f = frames[5]
    for what, call, error in rgbd_refusals(f.colour, f.depth):
        before = snapshot(s, tmp_path / "before.bin", s.getColourMask, s.getDepthMask)
        with pytest.raises(error):
            call(s)
        after = snapshot(s, tmp_path / "after.bin", s.getColourMask, s.getDepthMask)
        assert rgbdgmm.load_state(tmp_path / "after.bin").frames_seen == 5, what
        assert_same(before, after, what)
    for f in frames[5:]:
        assert np.array_equal(s.apply(f.colour, f.depth), reference.apply(f.colour, f.depth))
        assert np.array_equal(s.getDepthMask(), reference.getDepthMask())


def test_rgbd_refused_first_frame_builds_no_model(frames, tmp_path):
    f = frames[0]
    for what, call, error in rgbd_refusals(f.colour, f.depth):
        s = rgbdgmm.createBackgroundSubtractorRGBD()
        with pytest.raises(error):
            call(s)
        assert s.getBackgroundImage() is None and s.getColourMask() is None, what
        with pytest.raises(ValueError, match="no model yet"):
            s.saveModel(tmp_path / "unused.bin")


def test_rgbd_with_calibration_refuses_other_sizes_before_the_model(tmp_path):
    # The calibration fixes both frames' sizes; a frame of another size is
    # refused before a model is made for it (the first frame) or touched.
    scene = rgbdgmm.Scene("ordinary", 640, 480, frames=2, registered=False)
    small_c, small_d = np.zeros((240, 320, 3), np.uint8), np.zeros((240, 320), np.uint16)
    s = rgbdgmm.createBackgroundSubtractorRGBD(calibration=rgbdgmm.kinect_v1)
    with pytest.raises(ValueError, match="colour frame of 320x240; the calibration's colour camera is 640x480"):
        s.apply(small_c, small_d)
    f = scene[0]
    with pytest.raises(ValueError, match="depth frame of 320x240; the calibration's depth camera is 640x480"):
        s.apply(f.colour, small_d)
    assert s.getBackgroundImage() is None
    with pytest.raises(ValueError, match="no model yet"):
        s.saveModel(tmp_path / "unused.bin")
    s.apply(f.colour, f.depth)
    before = snapshot(s, tmp_path / "before.bin", s.getColourMask, s.getDepthMask)
    with pytest.raises(ValueError, match="640x480"):
        s.apply(small_c, small_d)
    with pytest.raises(TypeError):
        s.apply(scene[1].colour, scene[1].depth, 0.5)
    assert_same(before, snapshot(s, tmp_path / "after.bin", s.getColourMask, s.getDepthMask), "calibrated")
    assert rgbdgmm.load_state(tmp_path / "after.bin").frames_seen == 1
