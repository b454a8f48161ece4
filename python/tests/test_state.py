"""The trained state: saveModel / loadModel and save_state / load_state round
trips continue bit for bit; damaged and mismatched files are refused."""
import numpy as np
import pytest

import rgbdgmm


@pytest.fixture(scope="module")
def frames():
    return list(rgbdgmm.Scene("shadows", 48, 36, frames=90))


@pytest.mark.parametrize("backend", rgbdgmm.backends())
def test_mog2_continues_bit_for_bit(frames, tmp_path, backend):
    running = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
    for f in frames[:60]:
        running.apply(f.colour)
    path = tmp_path / "mog2.bin"
    running.saveModel(path)
    resumed = rgbdgmm.createBackgroundSubtractorMOG2(backend="scalar")  # the state is the same bytes on every backend
    resumed.loadModel(path)
    assert resumed.getFramesSeen() == 60
    for f in frames[60:]:
        assert np.array_equal(resumed.apply(f.colour), running.apply(f.colour))
        assert np.array_equal(resumed.getBackgroundImage(), running.getBackgroundImage())


@pytest.mark.parametrize("backend", rgbdgmm.backends())
def test_rgbd_continues_bit_for_bit_through_save_state(frames, tmp_path, backend):
    running = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)
    for f in frames[:60]:
        running.apply(f.colour, f.depth)
    saved, rewritten = tmp_path / "rgbd.bin", tmp_path / "rewritten.bin"
    running.saveModel(saved)
    state = rgbdgmm.load_state(saved)
    rgbdgmm.save_state(state, rewritten)
    assert rewritten.read_bytes() == saved.read_bytes()
    assert rgbdgmm.load_state(rewritten) == state
    resumed = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)
    resumed.loadModel(rewritten)
    for f in frames[60:]:
        assert np.array_equal(resumed.apply(f.colour, f.depth), running.apply(f.colour, f.depth))
        assert np.array_equal(resumed.getColourMask(), running.getColourMask())
        assert np.array_equal(resumed.getDepthMask(), running.getDepthMask())


def test_state_contents(frames, tmp_path):
    s = rgbdgmm.createBackgroundSubtractorRGBD("list1", nmixtures=3)
    for f in frames[:10]:
        s.apply(f.colour, f.depth)
    s.saveModel(tmp_path / "s.bin")
    state = rgbdgmm.load_state(tmp_path / "s.bin")
    p = state.policy
    assert (p.modes, p.colour, p.depth, p.fusion) == (3, "ColourBgr8", "Depth16", "list1")
    assert state.frames_seen == 10
    c, d = state.colour, state.depth
    assert (c.modes, c.channels, c.width, c.height) == (3, 3, 48, 36)
    assert c.weight.shape == (3, 36, 48) and c.weight.dtype == np.float32
    assert c.mean.shape == (3, 3, 36, 48) and d.mean.shape == (3, 1, 36, 48)
    assert c.modes_used.dtype == np.uint8 and 1 <= c.modes_used.min() and c.modes_used.max() <= 3
    assert np.allclose(c.weight.sum(axis=0), 1.0, atol=1e-4)
    assert state.fusion_counter.shape == (36, 48) and state.fusion_counter.dtype == np.int8
    assert set(np.unique(state.fusion_output)) <= {0, 1}


def test_mismatched_and_damaged_files_refused(frames, tmp_path):
    rgbd = rgbdgmm.createBackgroundSubtractorRGBD()
    mog2 = rgbdgmm.createBackgroundSubtractorMOG2()
    for f in frames[:5]:
        rgbd.apply(f.colour, f.depth)
        mog2.apply(f.colour)
    rgbd.saveModel(tmp_path / "rgbd.bin")
    mog2.saveModel(tmp_path / "mog2.bin")
    with pytest.raises(ValueError, match="holds a model of Mixtures<5>, ColourBgr8, Depth16"):
        mog2.loadModel(tmp_path / "rgbd.bin")
    with pytest.raises(ValueError, match="fusion chroma"):
        rgbdgmm.createBackgroundSubtractorRGBD("veto").loadModel(tmp_path / "rgbd.bin")
    data = bytearray((tmp_path / "mog2.bin").read_bytes())
    data[len(data) // 2] ^= 1
    (tmp_path / "flipped.bin").write_bytes(bytes(data))
    (tmp_path / "short.bin").write_bytes(bytes(data[:100]))
    for name in ("flipped.bin", "short.bin"):
        with pytest.raises((ValueError, RuntimeError), match=name):
            rgbdgmm.load_state(tmp_path / name)
        with pytest.raises((ValueError, RuntimeError), match=name):
            mog2.loadModel(tmp_path / name)
    # The refused files left the model as it was.
    reference = rgbdgmm.createBackgroundSubtractorMOG2()
    for f in frames[:5]:
        reference.apply(f.colour)
    for f in frames[5:10]:
        assert np.array_equal(mog2.apply(f.colour), reference.apply(f.colour))
