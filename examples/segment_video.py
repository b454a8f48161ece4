#!/usr/bin/env python3
"""Segments a video with rgbdgmm's MOG2 drop-in and writes each frame's mask as a PNG.

    PYTHONPATH=build/python /usr/bin/python3 examples/segment_video.py [VIDEO] [--out DIR]
        [--frames N] [--backend scalar|threaded|opencl]

VIDEO defaults to OpenCV's sample vtest.avi (Debian's opencv-doc). Masks go to
DIR/mask%06d.png (0 background, 127 shadow, 255 foreground). The same code runs
on cv2.createBackgroundSubtractorMOG2 and gives the same masks.
"""
import argparse
import pathlib
import sys

import cv2

import rgbdgmm

VTEST = pathlib.Path("/usr/share/doc/opencv-doc/examples/data/vtest.avi")
SKIPPED = 77  # ctest's SKIP_RETURN_CODE


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("video", nargs="?", default=str(VTEST), help="video file (default: %(default)s)")
    parser.add_argument("--out", default="segment_video_masks", help="folder for the masks (default: %(default)s)")
    parser.add_argument("--frames", type=int, default=0, help="the first N frames only (default: all)")
    parser.add_argument("--backend", default="scalar", choices=rgbdgmm.backends())
    parser.add_argument("--skip-without-video", action="store_true",
                        help=f"exit {SKIPPED} instead of 1 when the video does not exist (for ctest)")
    args = parser.parse_args()

    if not pathlib.Path(args.video).is_file():
        print(f"segment_video: no video at {args.video}" + (" (apt-get install opencv-doc)" if args.video == str(VTEST)
                                                              else ""), file=sys.stderr)
        return SKIPPED if args.skip_without_video else 1
    video = cv2.VideoCapture(args.video)
    if not video.isOpened():
        print(f"segment_video: cannot open {args.video}", file=sys.stderr)
        return 1
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    subtractor = rgbdgmm.createBackgroundSubtractorMOG2(backend=args.backend)  # was cv2.createBackgroundSubtractorMOG2()
    written = 0
    while args.frames <= 0 or written < args.frames:
        ok, frame = video.read()
        if not ok:
            break
        mask = subtractor.apply(frame)
        if not cv2.imwrite(str(out / f"mask{written:06d}.png"), mask):
            print(f"segment_video: cannot write into {out}", file=sys.stderr)
            return 1
        written += 1
    if written == 0:
        print(f"segment_video: {args.video} has no frames", file=sys.stderr)
        return 1
    print(f"segment_video: {written} masks of {args.video} in {out}/ ({args.backend} backend)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
