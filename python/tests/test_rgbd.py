"""The RGB-D subtractor's own behaviour: defaults, per-stream masks, depth in
float metres, parameters, calibration argument, and its refusals."""
import numpy as np
import pytest

import rgbdgmm


@pytest.fixture(scope="module")
def scene():
    return rgbdgmm.Scene("depth_camouflage", 48, 36, frames=80)


def test_defaults_are_the_tools():
    s = rgbdgmm.createBackgroundSubtractorRGBD()
    assert s.getFusionName() == rgbdgmm.default_fusion_rule == "chroma"
    assert s.getBackendName() == "scalar"
    assert s.getNMixtures() == 5
    p = s.getParams()
    assert (p.colour.varInit, p.depth.varInit, p.depth.varMax, p.depth.detectShadows) == (15.0, 400.0, 2500.0, False)
    assert p.learningRate == -1.0
    assert rgbdgmm.fusion_rules() == ["list1", "veto", "margin", "chroma"]
    assert rgbdgmm.backends()[0] == "scalar"


@pytest.mark.parametrize("backend", rgbdgmm.backends())
def test_stream_masks_and_backgrounds(scene, backend):
    s = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)
    assert s.getColourMask() is None and s.getBackgroundImage() is None and s.getDepthBackgroundImage() is None
    seen_colour = seen_depth = 0
    for f in scene:
        fused = s.apply(f.colour, f.depth)
        colour, depth = s.getColourMask(), s.getDepthMask()
        assert fused.shape == colour.shape == depth.shape == (scene.height, scene.width)
        assert set(np.unique(fused)) <= {0, 255} and set(np.unique(depth)) <= {0, 255}
        assert set(np.unique(colour)) <= {0, 127, 255}
        seen_colour += np.count_nonzero(colour == 255)
        seen_depth += np.count_nonzero(depth)
    assert seen_colour > 0 and seen_depth > 0
    assert s.getBackgroundImage().shape == (scene.height, scene.width, 3)
    background = s.getDepthBackgroundImage()
    assert background.dtype == np.uint16 and background.shape == (scene.height, scene.width)


@pytest.mark.parametrize("backend", rgbdgmm.backends())
def test_backends_agree_on_metres(scene, backend):
    reference = rgbdgmm.createBackgroundSubtractorRGBD("margin")
    s = rgbdgmm.createBackgroundSubtractorRGBD("margin", backend=backend)
    for f in scene:
        metres = f.depth.astype(np.float32) / np.float32(1000)
        assert np.array_equal(s.apply(f.colour, metres), reference.apply(f.colour, metres))
        assert np.array_equal(s.getDepthMask(), reference.getDepthMask())


def test_params_are_used_and_checked(scene):
    params = rgbdgmm.Params()
    params.colour.detectShadows = False
    params.depth.varThreshold = 9.0
    s = rgbdgmm.createBackgroundSubtractorRGBD(params=params)
    assert s.getParams().colour.detectShadows is False and s.getParams().depth.varThreshold == 9.0
    for f in scene:
        s.apply(f.colour, f.depth)
        assert 127 not in s.getColourMask()
    params.colour.varMin = -1.0
    with pytest.raises(ValueError, match="colour.varMin"):
        s.setParams(params)
    with pytest.raises(ValueError, match="colour.varMin"):
        rgbdgmm.createBackgroundSubtractorRGBD(params=params)
    with pytest.raises(ValueError, match="colour.varMin"):
        params.validate()


def test_learning_rate_zero_leaves_the_model(scene):
    s, t = rgbdgmm.createBackgroundSubtractorRGBD(), rgbdgmm.createBackgroundSubtractorRGBD()
    frames = list(scene)
    for f in frames[:10]:
        s.apply(f.colour, f.depth)
        t.apply(f.colour, f.depth)
    s.apply(frames[70].colour, frames[70].depth, learningRate=0)
    for f in frames[10:20]:
        assert np.array_equal(s.apply(f.colour, f.depth), t.apply(f.colour, f.depth))


def test_kinect_calibration_fixes_the_frame_sizes():
    # Sizes only: the registered masks and model are compared byte for byte
    # with the tool's in test_rgbd_tool.py (test_registered_depth_equals_the_tools).
    scene = rgbdgmm.Scene("ordinary", 640, 480, frames=2, registered=False)
    s = rgbdgmm.createBackgroundSubtractorRGBD(calibration=rgbdgmm.kinect_v1)
    for f in scene:
        assert s.apply(f.colour, f.depth).shape == (480, 640)
    with pytest.raises(ValueError, match="640x480"):
        s.apply(np.zeros((240, 320, 3), np.uint8), np.zeros((240, 320), np.uint16))


def test_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="no fusion rule named 'best'; the rules offered are list1, veto, margin, chroma"):
        rgbdgmm.createBackgroundSubtractorRGBD("best")
    with pytest.raises(ValueError, match="nmixtures = 4"):
        rgbdgmm.createBackgroundSubtractorRGBD(nmixtures=4)
    with pytest.raises(TypeError, match="calibration of type <class 'int'>; expected None, \"kinect-v1\" or the path"):
        rgbdgmm.createBackgroundSubtractorRGBD(calibration=3)
    with pytest.raises(RuntimeError, match="missing.yml"):
        rgbdgmm.createBackgroundSubtractorRGBD(calibration=tmp_path / "missing.yml")
    (tmp_path / "bad.yml").write_text("%YAML:1.0\n---\nfoo: 1\n")
    with pytest.raises(RuntimeError, match="bad.yml"):
        rgbdgmm.createBackgroundSubtractorRGBD(calibration=str(tmp_path / "bad.yml"))


def test_clear_starts_a_new_model(scene):
    s, t = rgbdgmm.createBackgroundSubtractorRGBD(), rgbdgmm.createBackgroundSubtractorRGBD()
    frames = list(scene)
    for f in frames[60:70]:
        s.apply(f.colour, f.depth)
    s.clear()
    assert s.getColourMask() is None
    for f in frames[:5]:
        assert np.array_equal(s.apply(f.colour, f.depth), t.apply(f.colour, f.depth))
