"""CDnet's metrics from Python on small cases whose counts are known."""
import math

import numpy as np
import pytest

import rgbdgmm

#                 ground truth labels: background, hard shadow, outside ROI, unknown, motion
TRUTH = np.array([[0, 0, 50, 50, 85],
                  [170, 255, 255, 255, 0]], np.uint8)
MASK = np.array([[255, 0, 255, 127, 255],
                 [255, 255, 0, 200, 128]], np.uint8)


def test_counts_of_a_known_frame():
    c = rgbdgmm.count_frame(MASK, TRUTH)
    # tp: motion detected (255, 200); fn: motion missed (0); fp: background or shadow detected
    # (255 on 0, 255 on 50, 128 on 0); tn: 0 on 0, 127 (shadow value: background) on 50.
    assert (c.tp, c.fn, c.fp, c.tn, c.shadow_fp, c.not_evaluated) == (2, 1, 3, 2, 1, 2)
    r = c.ratios()
    assert r.recall == pytest.approx(2 / 3) and r.precision == pytest.approx(2 / 5)
    assert r.f1 == pytest.approx(2 * (2 / 5) * (2 / 3) / (2 / 5 + 2 / 3))
    assert r.specificity == pytest.approx(2 / 5) and r.fpr == pytest.approx(3 / 5) and r.fnr == pytest.approx(1 / 3)
    assert r.pwc == pytest.approx(100 * 4 / 8)
    assert rgbdgmm.ratios(c).f1 == r.f1


def test_threshold_rule_and_roi():
    assert rgbdgmm.count_frame(MASK, TRUTH, mask_threshold=128).tp == 2  # 200 still foreground, 128 not
    assert rgbdgmm.count_frame(MASK, TRUTH, mask_threshold=128).fp == 2
    binary = rgbdgmm.count_frame(MASK, TRUTH, ground_truth_rule="binary")  # > 127 moving, nothing excluded
    assert binary.evaluated() == 10 and binary.not_evaluated == 0 and (binary.tp, binary.fn) == (3, 1)
    roi = np.zeros_like(TRUTH)
    roi[1] = 255
    inside = rgbdgmm.count_frame(MASK, TRUTH, roi=roi)
    assert inside.not_evaluated == 6 and (inside.tp, inside.fn, inside.fp) == (2, 1, 1)


def test_undefined_ratios_are_nan():
    empty = rgbdgmm.count_frame(np.zeros((2, 2), np.uint8), np.zeros((2, 2), np.uint8))
    r = empty.ratios()
    assert math.isnan(r.recall) and math.isnan(r.precision) and math.isnan(r.f1) and r.specificity == 1.0


def test_sequence_evaluator_sums_counts_in_its_temporal_roi():
    ev = rgbdgmm.SequenceEvaluator(5, 2, temporal_roi=(1, 2))
    assert not ev.add(0, MASK, TRUTH)
    assert ev.add(1, MASK, TRUTH) and ev.add(2, MASK, TRUTH)
    assert not ev.add(3, MASK, TRUTH)
    one = rgbdgmm.count_frame(MASK, TRUTH)
    assert ev.total == one + one and [n for n, _ in ev.frames] == [1, 2]
    assert ev.summary().f1 == pytest.approx(one.ratios().f1)
    assert '"schema": "rgbdgmm.metrics/1"' in ev.to_json("tiny")
    lines = ev.to_csv().splitlines()
    assert lines[0].startswith("frame,tp,fp,tn,fn") and lines[-1].startswith("total,4,6,4,2,2,4,")
    means = rgbdgmm.mean_of([one.ratios(), empty_ratios()])
    assert means.f1 == pytest.approx(one.ratios().f1)  # NaN items left out


def empty_ratios():
    return rgbdgmm.count_frame(np.zeros((1, 1), np.uint8), np.zeros((1, 1), np.uint8)).ratios()


def test_bad_inputs():
    with pytest.raises(ValueError, match="ground truth of shape \\(2, 4\\); expected the mask's \\(2, 5\\)"):
        rgbdgmm.count_frame(MASK, TRUTH[:, :4])
    with pytest.raises(TypeError, match="mask of dtype int64; expected uint8"):
        rgbdgmm.count_frame(MASK.astype(np.int64), TRUTH)
    with pytest.raises(ValueError, match="ground-truth value 100"):
        rgbdgmm.count_frame(MASK, np.full_like(TRUTH, 100))
    with pytest.raises(ValueError, match="expected 'cdnet' or 'binary'"):
        rgbdgmm.count_frame(MASK, TRUTH, ground_truth_rule="sbm")
    with pytest.raises(ValueError, match="width and height must be positive"):
        rgbdgmm.SequenceEvaluator(0, 2)
