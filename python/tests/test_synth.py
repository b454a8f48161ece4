"""The scene generator from Python: shapes, dtypes, labels, determinism, and the
frames the C++ writer puts on disk (io::write_scene) are the arrays rendered here."""
import cv2
import numpy as np
import pytest

import rgbdgmm

PRESETS = ["ordinary", "challenging", "illumination", "colour_camouflage", "depth_camouflage", "intermittent",
           "out_of_range", "shadows", "bootstrapping", "wall_panel", "double_camouflage", "panel_light_switch"]


def test_presets():
    assert rgbdgmm.scene_presets() == PRESETS


@pytest.mark.parametrize("preset", PRESETS)
def test_frame_arrays(preset):
    scene = rgbdgmm.Scene(preset, 40, 30, frames=3)
    assert (scene.preset, scene.width, scene.height, scene.frame_count, len(scene)) == (preset, 40, 30, 3, 3)
    f = scene.render(2)
    assert f.index == 2 and f.registered
    assert f.colour.shape == (30, 40, 3) and f.colour.dtype == np.uint8 and f.colour.flags.c_contiguous
    assert f.depth.shape == (30, 40) and f.depth.dtype == np.uint16
    assert f.ground_truth.shape == (30, 40) and f.ground_truth.dtype == np.uint8
    assert f.roi.shape == (30, 40) and set(np.unique(f.roi)) <= {0, 255}
    assert set(np.unique(f.ground_truth)) <= {0, 50, 85, 170, 255}
    assert f.exposure_gain > 0
    assert 0 < np.count_nonzero(f.depth) and f.depth.max() <= 4500 + 100  # range [0.5, 4.5] m plus noise
    assert f.depth[f.depth > 0].min() >= 400


def test_default_length_and_determinism():
    scene = rgbdgmm.Scene()
    assert (scene.preset, scene.width, scene.height, scene.frame_count) == ("ordinary", 320, 240, 300)
    a, b = rgbdgmm.Scene("shadows", 32, 24, frames=100), rgbdgmm.Scene("shadows", 32, 24, frames=100)
    for i in (0, 99):
        assert np.array_equal(a[i].colour, b.render(i).colour) and np.array_equal(a[i].depth, b[i].depth)
    assert np.array_equal(a[-1].colour, a[99].colour)
    with pytest.raises(IndexError):
        a.render(100)
    assert sum(1 for _ in a) == 100
    noisy = rgbdgmm.Scene("shadows", 32, 24, frames=100, seed=2)
    assert not np.array_equal(noisy[50].colour, a[50].colour)  # the seed moves the sensor noise only
    assert np.array_equal(noisy[50].ground_truth, a[50].ground_truth)


def test_walkers_appear_in_the_ground_truth():
    scene = rgbdgmm.Scene("challenging", 64, 48, frames=80)
    assert np.count_nonzero(scene[0].ground_truth == 255) == 0
    assert np.count_nonzero(scene[79].ground_truth == 255) > 50


def test_unregistered_depth_is_the_depth_cameras_view():
    registered = rgbdgmm.Scene("ordinary", 64, 48, frames=1)[0]
    raw = rgbdgmm.Scene("ordinary", 64, 48, frames=1, registered=False)[0]
    assert not raw.registered and raw.depth.shape == (48, 64)
    assert np.array_equal(raw.colour, registered.colour)
    assert not np.array_equal(raw.depth, registered.depth)


def test_written_folder_holds_the_rendered_frames(tmp_path):
    scene = rgbdgmm.Scene("depth_camouflage", 40, 30, frames=4, seed=5)
    scene.write(tmp_path / "sbm")
    for i, f in enumerate(scene):
        assert np.array_equal(cv2.imread(str(tmp_path / "sbm" / "input" / f"in{i:06d}.png"), cv2.IMREAD_UNCHANGED),
                              f.colour)
        assert np.array_equal(cv2.imread(str(tmp_path / "sbm" / "depth" / f"d{i:06d}.png"), cv2.IMREAD_UNCHANGED),
                              f.depth)
    assert np.array_equal(cv2.imread(str(tmp_path / "sbm" / "ROI.bmp"), cv2.IMREAD_GRAYSCALE), scene[0].roi)


def test_bad_arguments():
    with pytest.raises(ValueError, match="no scene preset named 'kitchen'; the presets are ordinary, challenging"):
        rgbdgmm.Scene("kitchen")
    with pytest.raises(ValueError, match="scene size 0x10"):
        rgbdgmm.Scene(width=0, height=10)
    with pytest.raises(ValueError, match="frames = -1"):
        rgbdgmm.Scene(frames=-1)
