"""rgbdgmm.createBackgroundSubtractorMOG2 against cv2.createBackgroundSubtractorMOG2
on vtest.avi: every frame's mask np.array_equal, background images equal, on every
backend, with the defaults and with changed parameters."""
import cv2
import numpy as np
import pytest

import rgbdgmm

FRAMES = 120
BACKGROUND_AT = {0, 29, 59, FRAMES - 1}


@pytest.fixture(scope="module")
def clip(vtest_path):
    video = cv2.VideoCapture(str(vtest_path))
    frames = []
    while len(frames) < FRAMES:
        ok, frame = video.read()
        if not ok:
            break
        frames.append(frame)
    assert len(frames) == FRAMES, f"{vtest_path} has {len(frames)} frames"
    return frames


def configure_setters(s):
    s.setVarThresholdGen(6.0)
    s.setBackgroundRatio(0.8)
    s.setComplexityReductionThreshold(0.1)
    s.setShadowValue(90)
    s.setShadowThreshold(0.6)
    s.setVarInit(20.0)
    s.setVarMin(2.0)
    s.setVarMax(60.0)
    s.setNMixtures(3)


# name: (constructor arguments, setter calls, learningRate, grey frames)
CASES = {
    "defaults": ((), None, -1, False),
    "history_threshold": ((200, 25.0), None, -1, False),
    "no_shadows": ((500, 16.0, False), None, -1, False),
    "learning_rate": ((), None, 0.01, False),
    "setters": ((300, 12.0), configure_setters, -1, False),
    "grey": ((), None, -1, True),
}

_references = {}


def reference(clip, case):
    """cv2's masks and backgrounds for a case (computed once for every backend)."""
    if case not in _references:
        args, configure, rate, grey = CASES[case]
        mog2 = cv2.createBackgroundSubtractorMOG2(*args)
        if configure:
            configure(mog2)
        masks, backgrounds = [], {}
        for i, frame in enumerate(clip):
            if grey:
                frame = cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
            masks.append(mog2.apply(frame, learningRate=rate))
            if i in BACKGROUND_AT:
                backgrounds[i] = mog2.getBackgroundImage()
        _references[case] = (masks, backgrounds)
    return _references[case]


@pytest.mark.parametrize("backend", rgbdgmm.backends())
@pytest.mark.parametrize("case", CASES)
def test_masks_and_backgrounds_equal_cv2(clip, case, backend):
    args, configure, rate, grey = CASES[case]
    masks, backgrounds = reference(clip, case)
    ours = rgbdgmm.createBackgroundSubtractorMOG2(*args, backend=backend)
    if configure:
        configure(ours)
    for i, frame in enumerate(clip):
        if grey:
            frame = cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
        mask = ours.apply(frame, learningRate=rate)
        assert mask.dtype == np.uint8 and mask.shape == frame.shape[:2]
        assert np.array_equal(mask, masks[i]), f"{case} on {backend}: frame {i}'s mask differs from cv2's"
        if i in BACKGROUND_AT:
            assert np.array_equal(ours.getBackgroundImage(), backgrounds[i]), \
                f"{case} on {backend}: frame {i}'s background differs from cv2's"
    assert ours.getBackendName() == backend
    assert ours.getFramesSeen() == len(clip)


def test_positional_fgmask_is_filled_as_cv2_fills_it(clip):
    ours = rgbdgmm.createBackgroundSubtractorMOG2()
    theirs = cv2.createBackgroundSubtractorMOG2()
    out = np.full(clip[0].shape[:2], 7, np.uint8)
    for frame in clip[:5]:
        got = ours.apply(frame, out, 0.05)
        assert got is out
        assert np.array_equal(out, theirs.apply(frame, None, 0.05))
