"""rgbdgmm.createBackgroundSubtractorRGBD against the rgbdgmm tool: the masks
`rgbdgmm segment` writes for a synthetic scene are the module's, byte for byte,
for the default fusion rule and List 1, on every backend; the module's metrics
are the tool's; with a calibration (depth registered into the colour frame)
the masks and the trained model are the tool's too; a calibration file the
tool writes is the built-in one.

The tool is the reference for registration because it is the C++ path a user
runs on files: its own front end (a Segmenter built from --calibration, frames
read from the folder's PNGs), sharing with the module only the library, not
the OpenCV drop-in subtractor nor the numpy conversions this module adds."""
import cv2
import numpy as np
import pytest

import rgbdgmm

from conftest import read_calibration_yaml, write_calibration

FRAMES = 80  # the walkers enter from frame 60


@pytest.fixture(scope="module")
def scene():
    return rgbdgmm.Scene("challenging", 64, 48, frames=FRAMES, seed=3)


@pytest.fixture(scope="module")
def sbm_folder(tool, scene, tmp_path_factory):
    root = tmp_path_factory.mktemp("sbm") / "challenging"
    scene.write(root)
    return root


@pytest.fixture(scope="module")
def list1_masks(scene):
    s = rgbdgmm.createBackgroundSubtractorRGBD("list1")
    return [s.apply(f.colour, f.depth) for f in scene]


def tool_masks(tool, sbm_folder, out, backend, fusion):
    args = ["segment", "--quiet", "--input", sbm_folder, "--out", out, "--backend", backend]
    if fusion is not None:
        args += ["--fusion", fusion]
    tool(*args)
    masks = []
    for i in range(FRAMES):
        mask = cv2.imread(str(out / f"bin{i:06d}.png"), cv2.IMREAD_UNCHANGED)
        assert mask is not None, f"the tool wrote no mask for frame {i}"
        masks.append(mask)
    return masks


@pytest.mark.parametrize("backend", rgbdgmm.backends())
@pytest.mark.parametrize("fusion", [None, "list1"])
def test_masks_equal_the_tools(tool, scene, sbm_folder, list1_masks, tmp_path, backend, fusion):
    expected = tool_masks(tool, sbm_folder, tmp_path / "masks", backend, fusion)
    if fusion is None:  # the tool's default is the module's
        subtractor = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)
        assert subtractor.getFusionName() == rgbdgmm.default_fusion_rule
    else:
        subtractor = rgbdgmm.createBackgroundSubtractorRGBD(fusion, backend=backend)
    foreground = 0
    for i, frame in enumerate(scene):
        mask = subtractor.apply(frame.colour, frame.depth)
        assert np.array_equal(mask, expected[i]), f"{fusion or 'default'} on {backend}: frame {i} differs from the tool's"
        foreground += np.count_nonzero(mask)
    assert foreground > 500, "the scene should show foreground for the comparison to mean something"
    if fusion is None:
        assert any(not np.array_equal(a, b) for a, b in zip(expected, list1_masks)), \
            "the default rule and List 1 should differ on this scene"


def test_metrics_equal_the_tools(tool, scene, sbm_folder, tmp_path):
    out = tmp_path / "masks"
    tool("segment", "--quiet", "--input", sbm_folder, "--out", out)
    subtractor = rgbdgmm.createBackgroundSubtractorRGBD()
    first = scene[0]
    evaluator = rgbdgmm.SequenceEvaluator(scene.width, scene.height, roi=first.roi)
    for i, frame in enumerate(scene):
        evaluator.add(i, subtractor.apply(frame.colour, frame.depth), frame.ground_truth)
    assert evaluator.to_csv() == (out / "metrics.csv").read_text()


def test_calibration_file_is_the_builtin_kinect_v1(tool, tmp_path):
    path = tmp_path / "kinect.yml"
    tool("calibration", "--kinect-v1", path)
    scene = rgbdgmm.Scene("ordinary", 640, 480, frames=3, registered=False)
    from_file = rgbdgmm.createBackgroundSubtractorRGBD(calibration=path)
    builtin = rgbdgmm.createBackgroundSubtractorRGBD(calibration="kinect-v1")
    for frame in scene:
        assert np.array_equal(from_file.apply(frame.colour, frame.depth), builtin.apply(frame.colour, frame.depth))
        assert np.array_equal(from_file.getDepthMask(), builtin.getDepthMask())


def written_frames(root, count):
    """The colour and depth frames of an SBM folder, as the tool reads them."""
    frames = []
    for i in range(count):
        colour = cv2.imread(str(root / "input" / f"in{i:06d}.png"), cv2.IMREAD_COLOR)
        depth = cv2.imread(str(root / "depth" / f"d{i:06d}.png"), cv2.IMREAD_UNCHANGED)
        assert colour is not None and depth is not None and depth.dtype == np.uint16, f"frame {i} of {root}"
        frames.append((colour, depth))
    return frames


@pytest.fixture(scope="module")
def unregistered(tool, tmp_path_factory):
    """A scene whose depth is rendered by the depth camera (registered=False),
    written as an SBM folder, and the calibration it was rendered with: the
    tool's Kinect v1 figures at the scene's size, without distortion."""
    root = tmp_path_factory.mktemp("unregistered")
    tool("calibration", "--kinect-v1", root / "kinect.yml")
    calibration = write_calibration(root / "scene.yml", 128, 96, read_calibration_yaml(root / "kinect.yml"))
    rgbdgmm.Scene("challenging", 128, 96, frames=FRAMES, seed=3, registered=False).write(root / "seq")
    return root / "seq", calibration


@pytest.mark.parametrize("backend", rgbdgmm.backends())
def test_registered_depth_equals_the_tools(tool, unregistered, tmp_path, backend):
    folder, calibration = unregistered
    out = tmp_path / "masks"
    tool("segment", "--quiet", "--input", folder, "--out", out, "--backend", backend, "--calibration", calibration,
         "--dump-state", tmp_path / "tool.state")
    registered = rgbdgmm.createBackgroundSubtractorRGBD(calibration=calibration, backend=backend)
    as_is = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)  # depth pixel (x, y) taken as colour pixel (x, y)
    moved = depth_foreground = 0
    for i, (colour, depth) in enumerate(written_frames(folder, FRAMES)):
        mask = registered.apply(colour, depth)
        expected = cv2.imread(str(out / f"bin{i:06d}.png"), cv2.IMREAD_UNCHANGED)
        assert np.array_equal(mask, expected), f"{backend}: frame {i}'s fused mask differs from the tool's"
        as_is.apply(colour, depth)
        depth_foreground += np.count_nonzero(registered.getDepthMask())
        moved += not np.array_equal(registered.getDepthMask(), as_is.getDepthMask())
    # The comparison means something only where registration moves the depth
    # foreground and that foreground reaches the fused mask.
    assert depth_foreground > 1000 and moved > FRAMES // 2, (depth_foreground, moved)
    registered.saveModel(tmp_path / "module.state")
    assert (tmp_path / "module.state").read_bytes() == (tmp_path / "tool.state").read_bytes(), \
        f"{backend}: the trained model differs from the tool's --dump-state"


def test_spatial_stage_equals_the_tools(tool, scene, sbm_folder, tmp_path):
    out = tmp_path / "masks"
    tool("segment", "--quiet", "--input", sbm_folder, "--out", out, "--spatial", "7", "--spatial-keep", "4")
    params = rgbdgmm.Params()
    assert (params.spatialWindow, params.spatialKeep) == (0, 0), "0: the policy's defaults"
    params.spatialWindow, params.spatialKeep = 7, 4
    subtractor = rgbdgmm.createBackgroundSubtractorRGBD(params=params)
    default = rgbdgmm.createBackgroundSubtractorRGBD()
    differs = False
    for i, frame in enumerate(scene):
        mask = subtractor.apply(frame.colour, frame.depth)
        expected = cv2.imread(str(out / f"bin{i:06d}.png"), cv2.IMREAD_UNCHANGED)
        assert np.array_equal(mask, expected), f"frame {i} differs from the tool's --spatial 7 --spatial-keep 4"
        differs |= not np.array_equal(mask, default.apply(frame.colour, frame.depth))
    assert differs, "the window and rule given should change some mask"


@pytest.mark.parametrize("window, keep", [(2, 0), (17, 0), (-1, 0), (5, 8), (5, -1)])
def test_spatial_stage_refuses_bad_values(window, keep):
    params = rgbdgmm.Params()
    params.spatialWindow, params.spatialKeep = window, keep
    with pytest.raises(ValueError, match="spatialWindow" if keep == 0 else "spatialKeep"):
        params.validate()
    mog2 = rgbdgmm.createBackgroundSubtractorMOG2()
    if keep == 0:
        with pytest.raises(ValueError, match="setSpatialWindow"):
            mog2.setSpatialWindow(window)
        assert mog2.getSpatialWindow() == 1, "a refused window leaves the setting"
