"""One subtractor shared by Python threads: apply releases the GIL, and the
module serialises the calls on one object, so every frame is learned once
and whole, on every backend, also across a frame-size change mid-stream;
getters, setters, saveModel and loadModel wait their turn too, and separate
objects in separate threads give what they give alone.

Each test runs a few threads that start together (a barrier) and hammer one
object; every thread gets a deadline, so a hang fails the test instead of
stalling the suite. Threads apply copies of one frame: the model after N
identical frames does not depend on the order the calls got the object, so
its saved bytes must equal those of N calls in one thread."""
import threading
import time

import numpy as np
import pytest

import rgbdgmm

BACKENDS = rgbdgmm.backends()
THREADS = 4
CALLS = 30       # per thread
DEADLINE = 60    # seconds for all the threads of one test to finish


def run_together(work, threads=THREADS):
    """work(i) in `threads` threads started at once; re-raises the first
    error a thread raised, fails on a thread that does not finish."""
    barrier = threading.Barrier(threads)
    errors = []

    def body(i):
        try:
            barrier.wait()
            work(i)
        except BaseException as e:  # noqa: BLE001 - reported below, in the test's thread
            errors.append(e)

    # Daemon threads: one stuck in a deadlock must not keep pytest from exiting.
    pool = [threading.Thread(target=body, args=(i,), daemon=True) for i in range(threads)]
    for t in pool:
        t.start()
    end = time.monotonic() + DEADLINE
    for t in pool:
        t.join(max(0.0, end - time.monotonic()))
    stuck = sum(t.is_alive() for t in pool)
    assert stuck == 0, f"{stuck} of {threads} threads still running after {DEADLINE} s (a deadlock?)"
    if errors:
        raise errors[0]


def colour(width, height, seed=1):
    return np.random.default_rng(seed).integers(0, 256, (height, width, 3), dtype=np.uint8)


def depth(width, height, seed=1):
    return np.random.default_rng(seed).integers(500, 4000, (height, width), dtype=np.uint16)


def saved(subtractor, path):
    subtractor.saveModel(path)
    return path.read_bytes()


def mog2_alone(backend, frame, calls):
    s = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
    for _ in range(calls):
        s.apply(frame)
    return s


@pytest.mark.parametrize("backend", BACKENDS)
def test_mog2_one_object_many_threads(backend, tmp_path):
    frame = colour(64, 48)
    s = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)

    def work(i):
        for _ in range(CALLS):
            mask = s.apply(frame.copy())
            assert mask.shape == (48, 64) and mask.dtype == np.uint8

    run_together(work)
    assert s.getFramesSeen() == THREADS * CALLS
    alone = mog2_alone(backend, frame, THREADS * CALLS)
    assert saved(s, tmp_path / "shared.bin") == saved(alone, tmp_path / "alone.bin"), \
        "the model learned by threads differs from the same frames learned in one thread"


@pytest.mark.parametrize("backend", BACKENDS)
def test_mog2_size_changes_mid_stream(backend, tmp_path):
    # Every call may change the size or the layout (a new model each time).
    # Large enough that one call's work overlaps another's model change.
    frames = [colour(160, 120, 1), colour(120, 90, 2), colour(160, 120, 3)[:, :, 0].copy(), colour(97, 61, 4)]
    s = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)

    def mixed(i):
        for j in range(CALLS):
            f = frames[(i + j) % len(frames)]
            assert s.apply(f).shape == f.shape[:2]
            s.getBackgroundImage()

    run_together(mixed)
    # One size from here on: the first call starts a new model, then every call counts.
    last = colour(48, 36, 5)
    s.apply(last)
    assert s.getFramesSeen() == 1

    def steady(i):
        for _ in range(CALLS):
            assert s.apply(last).shape == (36, 48)

    run_together(steady)
    assert s.getFramesSeen() == 1 + THREADS * CALLS
    assert saved(s, tmp_path / "shared.bin") == saved(mog2_alone(backend, last, 1 + THREADS * CALLS),
                                                      tmp_path / "alone.bin")


@pytest.mark.parametrize("backend", BACKENDS)
def test_mog2_every_method_waits_its_turn(backend, tmp_path):
    frame = colour(64, 48)
    s = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
    s.apply(frame)
    s.saveModel(tmp_path / "one.bin")
    appliers = THREADS - 1
    counts = []

    def work(i):
        if i < appliers:
            for _ in range(CALLS):
                s.apply(frame)
            return
        # The other thread: every other method, in a loop, while the frames go in.
        for j in range(CALLS):
            counts.append(s.getFramesSeen())
            s.setHistory(s.getHistory())
            s.setVarThreshold(s.getVarThreshold())
            s.setNMixtures(s.getNMixtures())
            assert s.getBackgroundImage().shape == (48, 64, 3)
            assert s.getBackendName() == backend and not s.empty()
            path = tmp_path / f"during{j}.bin"
            s.saveModel(str(path))
            assert rgbdgmm.load_state(path).frames_seen >= counts[-1]  # frames may go in between
            s.save(tmp_path / "params.yml")

    run_together(work)
    assert counts == sorted(counts), "frames_seen went backwards while frames were applied"
    assert s.getFramesSeen() == 1 + appliers * CALLS
    seen = [rgbdgmm.load_state(tmp_path / f"during{j}.bin").frames_seen for j in range(CALLS)]
    assert seen == sorted(seen) and all(1 <= n <= 1 + appliers * CALLS for n in seen)
    assert saved(s, tmp_path / "shared.bin") == saved(mog2_alone(backend, frame, 1 + appliers * CALLS),
                                                      tmp_path / "alone.bin")


@pytest.mark.parametrize("backend", BACKENDS)
def test_mog2_load_and_clear_while_applying(backend, tmp_path):
    frame = colour(64, 48)
    donor = mog2_alone(backend, frame, 10)
    donor.saveModel(tmp_path / "ten.bin")
    s = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)

    def work(i):
        for j in range(CALLS):
            if i == 0 and j % 5 == 0:
                s.loadModel(tmp_path / "ten.bin")
            elif i == 1 and j % 7 == 0:
                s.clear()
            else:
                assert s.apply(frame).shape == (48, 64)

    run_together(work)
    # Whatever the order, the model is one that a sequence of those calls makes:
    # it continues whole, bit for bit, from its own saved state.
    s.saveModel(tmp_path / "after.bin")
    resumed = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
    resumed.loadModel(tmp_path / "after.bin")
    assert 0 < s.getFramesSeen() <= 10 + THREADS * CALLS
    for f in (colour(64, 48, 7), frame):
        assert np.array_equal(s.apply(f), resumed.apply(f))


def rgbd_alone(backend, c, d, calls):
    s = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)
    for _ in range(calls):
        s.apply(c, d)
    return s


@pytest.mark.parametrize("backend", BACKENDS)
def test_rgbd_one_object_many_threads_and_size_change(backend, tmp_path):
    sizes = [(160, 120), (120, 90), (97, 61)]
    pairs = [(colour(w, h, k), depth(w, h, k)) for k, (w, h) in enumerate(sizes)]
    s = rgbdgmm.createBackgroundSubtractorRGBD(backend=backend)

    def mixed(i):
        for j in range(CALLS):
            c, d = pairs[(i + j) % len(pairs)]
            assert s.apply(c, d).shape == c.shape[:2]
            s.getColourMask()
            s.getDepthMask()
            s.getDepthBackgroundImage()
            s.setParams(s.getParams())

    run_together(mixed)
    c, d = colour(48, 36, 9), depth(48, 36, 9)
    s.apply(c, d)  # a new size: a new model

    def steady(i):
        for _ in range(CALLS):
            assert s.apply(c, d.astype(np.uint16)).shape == (36, 48)
            assert s.getColourMask().shape == s.getDepthMask().shape == (36, 48)

    run_together(steady)
    shared = saved(s, tmp_path / "shared.bin")
    assert rgbdgmm.load_state(tmp_path / "shared.bin").frames_seen == 1 + THREADS * CALLS
    assert shared == saved(rgbd_alone(backend, c, d, 1 + THREADS * CALLS), tmp_path / "alone.bin")


@pytest.mark.parametrize("backend", BACKENDS)
def test_separate_objects_in_parallel_match_alone(backend, tmp_path):
    # Different objects are not serialised against one another: each one's
    # model must still be the one it makes alone.
    frames = [colour(64, 48, k) for k in range(THREADS)]
    subtractors = [rgbdgmm.createBackgroundSubtractorMOG2(backend=backend) for _ in range(THREADS)]
    masks = [[] for _ in range(THREADS)]

    def work(i):
        for j in range(CALLS):
            masks[i].append(subtractors[i].apply(frames[(i + j) % THREADS]))

    run_together(work)
    for i in range(THREADS):
        alone = rgbdgmm.createBackgroundSubtractorMOG2(backend=backend)
        for j in range(CALLS):
            assert np.array_equal(masks[i][j], alone.apply(frames[(i + j) % THREADS])), f"object {i}, call {j}"
        assert saved(subtractors[i], tmp_path / f"{i}.bin") == saved(alone, tmp_path / f"alone{i}.bin")


def test_scene_renders_in_parallel():
    # Scene.render releases the GIL too; a Scene does not change, so frames
    # rendered by threads at once are those rendered one by one.
    scene = rgbdgmm.Scene("challenging", 48, 36, frames=THREADS * 3)
    rendered = {}

    def work(i):
        for k in range(i, scene.frame_count, THREADS):
            rendered[k] = scene.render(k)

    run_together(work)
    for k in range(scene.frame_count):
        alone = scene[k]
        for plane in ("colour", "depth", "ground_truth", "roi"):
            assert np.array_equal(getattr(rendered[k], plane), getattr(alone, plane)), f"frame {k}, {plane}"
