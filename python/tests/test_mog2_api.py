"""The MOG2 drop-in's parameters as cv2's: getters after the same setters, and
the parameter file cv2 reads. (test_mog2.py compares masks on vtest.avi.)"""
import cv2

import rgbdgmm
from test_mog2 import configure_setters


def test_getters_return_what_cv2_returns():
    ours = rgbdgmm.createBackgroundSubtractorMOG2(300, 12.0, False)
    theirs = cv2.createBackgroundSubtractorMOG2(300, 12.0, False)
    configure_setters(ours)
    configure_setters(theirs)
    for name in ("History", "NMixtures", "BackgroundRatio", "VarThreshold", "VarThresholdGen", "VarInit", "VarMin",
                 "VarMax", "ComplexityReductionThreshold", "DetectShadows", "ShadowValue", "ShadowThreshold"):
        assert getattr(ours, "get" + name)() == getattr(theirs, "get" + name)(), name
    assert ours.getDefaultName() == theirs.getDefaultName()


def test_saved_parameters_read_by_cv2(tmp_path):
    ours = rgbdgmm.createBackgroundSubtractorMOG2(321, 20.0, False)
    ours.setVarMax(50.0)
    path = tmp_path / "mog2.yml"
    ours.save(str(path))
    theirs = cv2.createBackgroundSubtractorMOG2()
    storage = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    theirs.read(storage.getFirstTopLevelNode())
    assert (theirs.getHistory(), theirs.getVarThreshold(), theirs.getDetectShadows(), theirs.getVarMax()) == \
        (321, 20.0, False, 50.0)
