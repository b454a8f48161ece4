"""Frames the subtractors refuse, with the exception type and a message naming
what was expected; the model unchanged after a refused frame; row-strided views
read in place and other layouts copied, to the same masks; C++ exceptions as
Python's (std::invalid_argument -> ValueError, std::runtime_error -> RuntimeError)."""
import numpy as np
import pytest

import rgbdgmm

H, W = 24, 32


def colour_frames(n, seed=1):
    rng = np.random.default_rng(seed)
    base = rng.integers(0, 256, (H, W, 3), dtype=np.uint8)
    frames = []
    for i in range(n):
        f = base.copy()
        f[4:12, 2 + i:10 + i] = 255 - f[4:12, 2 + i:10 + i]  # a moving square
        frames.append(f)
    return frames


def depth_frames(n):
    frames = []
    for i in range(n):
        d = np.full((H, W), 2000, np.uint16)
        d[4:12, 2 + i:10 + i] = 1200
        frames.append(d)
    return frames


def both_kinds():
    return [("mog2", rgbdgmm.createBackgroundSubtractorMOG2), ("rgbd", rgbdgmm.createBackgroundSubtractorRGBD)]


def feed(subtractor, kind, colour, depth):
    return subtractor.apply(colour) if kind == "mog2" else subtractor.apply(colour, depth)


BAD_COLOUR = [
    ("float32", np.zeros((H, W, 3), np.float32), TypeError, "dtype float32; expected uint8"),
    ("uint16", np.zeros((H, W, 3), np.uint16), TypeError, "expected uint8"),
    ("bool", np.zeros((H, W, 3), bool), TypeError, "expected uint8"),
    ("four channels", np.zeros((H, W, 4), np.uint8), ValueError, "shape (24, 32, 4); expected uint8 (H, W, 3) BGR"),
    ("one dimension", np.zeros(H * W * 3, np.uint8), ValueError, "expected uint8 (H, W, 3) BGR"),
    ("four dimensions", np.zeros((1, H, W, 3), np.uint8), ValueError, "expected uint8 (H, W, 3) BGR"),
    ("empty", np.zeros((0, W, 3), np.uint8), ValueError, "empty colour frame (shape (0, 32, 3)); expected"),
]


@pytest.mark.parametrize("kind,make", both_kinds())
@pytest.mark.parametrize("name,frame,error,message", BAD_COLOUR, ids=[c[0] for c in BAD_COLOUR])
def test_bad_colour_refused_model_unchanged(kind, make, name, frame, error, message):
    colours, depths = colour_frames(6), depth_frames(6)
    tested, clean = make(), make()
    for i in range(3):
        feed(tested, kind, colours[i], depths[i])
        feed(clean, kind, colours[i], depths[i])
    with pytest.raises(error, match=message.replace("(", r"\(").replace(")", r"\)")):
        feed(tested, kind, frame, depths[3])
    for i in range(3, 6):
        assert np.array_equal(feed(tested, kind, colours[i], depths[i]), feed(clean, kind, colours[i], depths[i]))


def test_grey_frames_only_for_mog2():
    grey = np.zeros((H, W), np.uint8)
    assert rgbdgmm.createBackgroundSubtractorMOG2().apply(grey).shape == (H, W)
    with pytest.raises(ValueError, match=r"shape \(24, 32\); expected uint8 \(H, W, 3\) BGR$"):
        rgbdgmm.createBackgroundSubtractorRGBD().apply(grey, np.zeros((H, W), np.uint16))


BAD_DEPTH = [
    ("int32", np.zeros((H, W), np.int32), TypeError, "depth frame of dtype int32; expected uint16 .H, W. millimetres or float32"),
    ("float64", np.zeros((H, W), np.float64), TypeError, "dtype float64; expected uint16"),
    ("three dimensions", np.zeros((H, W, 1), np.uint16), ValueError, r"shape \(24, 32, 1\); expected uint16 \(H, W\)"),
    ("empty", np.zeros((H, 0), np.uint16), ValueError, "empty depth frame"),
    ("another size", np.zeros((H, W + 2), np.uint16), ValueError,
     "depth frame of 34x24; without a calibration it must be registered to the colour frame, 32x24"),
]


@pytest.mark.parametrize("name,frame,error,message", BAD_DEPTH, ids=[c[0] for c in BAD_DEPTH])
def test_bad_depth_refused_model_unchanged(name, frame, error, message):
    colours, depths = colour_frames(6), depth_frames(6)
    tested, clean = rgbdgmm.createBackgroundSubtractorRGBD(), rgbdgmm.createBackgroundSubtractorRGBD()
    for i in range(3):
        tested.apply(colours[i], depths[i])
        clean.apply(colours[i], depths[i])
    with pytest.raises(error, match=message):
        tested.apply(colours[3], frame)
    for i in range(3, 6):
        assert np.array_equal(tested.apply(colours[i], depths[i]), clean.apply(colours[i], depths[i]))
        assert np.array_equal(tested.getColourMask(), clean.getColourMask())
        assert np.array_equal(tested.getDepthMask(), clean.getDepthMask())


def test_not_an_array_is_a_type_error():
    with pytest.raises(TypeError):
        rgbdgmm.createBackgroundSubtractorMOG2().apply("frame.png")
    with pytest.raises(TypeError, match="fgmask of type <class 'float'>; expected None or a numpy uint8 array"):
        rgbdgmm.createBackgroundSubtractorMOG2().apply(np.zeros((H, W, 3), np.uint8), 0.5)


def layouts(frame):
    """The same pixels in other memory layouts: (name, array, read in place)."""
    big = np.zeros((frame.shape[0] + 10, frame.shape[1] + 6) + frame.shape[2:], frame.dtype)
    big[5:-5, 3:-3] = frame
    flipped = np.ascontiguousarray(frame[:, ::-1])[:, ::-1]
    strided = np.zeros((frame.shape[0], frame.shape[1] * 2) + frame.shape[2:], frame.dtype)
    strided[:, ::2] = frame
    readonly = frame.copy()
    readonly.setflags(write=False)
    return [("rows cut from a larger image", big[5:-5, 3:-3]),
            ("reversed columns", flipped),
            ("every other column", strided[:, ::2]),
            ("Fortran order", np.asfortranarray(frame)),
            ("read-only", readonly)]


@pytest.mark.parametrize("backend", rgbdgmm.backends())
def test_any_layout_gives_the_contiguous_frames_masks(backend):
    colours, depths = colour_frames(5), depth_frames(5)
    for index in range(5):
        reference_mog2 = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
        reference_rgbd = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)
        expected_mog2 = [reference_mog2.apply(c) for c in colours]
        expected_rgbd = [reference_rgbd.apply(c, d) for c, d in zip(colours, depths)]
        for (name, colour), (_, depth) in zip(layouts(colours[index]), layouts(depths[index])):
            mog2 = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
            rgbd = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)
            for i in range(5):
                c, d = (colour, depth) if i == index else (colours[i], depths[i])
                assert np.array_equal(mog2.apply(c), expected_mog2[i]), f"{name}, frame {i}"
                assert np.array_equal(rgbd.apply(c, d), expected_rgbd[i]), f"{name}, frame {i}"


def test_the_frame_is_not_changed():
    frame = colour_frames(1)[0]
    before = frame.copy()
    rgbdgmm.createBackgroundSubtractorMOG2().apply(frame)
    assert np.array_equal(frame, before)


def test_masks_own_their_memory():
    s = rgbdgmm.createBackgroundSubtractorMOG2()
    colours = colour_frames(3)
    first = s.apply(colours[0])
    kept = first.copy()
    s.apply(colours[1])
    s.apply(colours[2])
    assert np.array_equal(first, kept)
    assert first.flags.owndata is False and first.flags.writeable


def test_cpp_exceptions_become_python_ones(tmp_path):
    frame = colour_frames(1)[0]
    s = rgbdgmm.createBackgroundSubtractorMOG2()
    with pytest.raises(ValueError, match="learningRate = 2; expected negative .automatic. or in \\[0, 1\\]"):
        s.apply(frame, learningRate=2.0)
    with pytest.raises(ValueError, match="there is no model yet"):
        s.saveModel(tmp_path / "none.bin")
    with pytest.raises(RuntimeError, match="cannot open state file"):
        s.loadModel(tmp_path / "missing.bin")
    with pytest.raises(ValueError, match="no backend named 'cuda'|'cuda'"):
        rgbdgmm.createBackgroundSubtractorMOG2(backend="cuda")
    with pytest.raises(ValueError, match="nmixtures = 4"):
        s.setNMixtures(4)
    # Refused by the setter, or (where the setter stores it) by the next apply.
    with pytest.raises(ValueError, match="varThreshold"):
        s.setVarThreshold(-1.0)
        s.apply(frame)
