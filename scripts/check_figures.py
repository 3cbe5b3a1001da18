#!/usr/bin/python3
"""Check the figures of a scripts/reproduce-paper.sh report: every figure
step of OUTDIR/status.tsv succeeded and its PNG is a real, non-blank image
(PNG signature, decodable, more than one colour in it). Prints one line per
problem and exits 1 if there is any.

    /usr/bin/python3 scripts/check_figures.py OUTDIR
"""
import csv
import os
import sys

import matplotlib.image as mpimg
import numpy as np

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def problem(path):
    """Why path is not a usable figure, or None."""
    if not os.path.isfile(path):
        return "missing"
    if os.path.getsize(path) == 0:
        return "empty file"
    with open(path, "rb") as f:
        if f.read(8) != PNG_SIGNATURE:
            return "not a PNG"
    try:
        img = mpimg.imread(path)
    except (OSError, ValueError, SyntaxError) as e:
        return f"cannot be decoded ({e})"
    if img.ndim < 2 or img.shape[0] < 100 or img.shape[1] < 100:
        return f"too small ({img.shape})"
    if np.ptp(img[..., :3] if img.ndim == 3 else img) == 0:
        return "blank (one colour)"
    return None


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    status = os.path.join(out, "status.tsv")
    if not os.path.isfile(status):
        sys.exit(f"check_figures: {status}: no such file")
    with open(status, newline="") as f:
        figs = [r for r in csv.DictReader(f, delimiter="\t") if r["kind"] == "figure"]
    if not figs:
        sys.exit(f"check_figures: {status}: no figure steps")
    bad = 0
    for r in figs:
        why = problem(os.path.join(out, "figures", r["step"]))
        if r["rc"] != "0":
            why = f"step failed: {r['message']}" + (f"; file {why}" if why and why != "missing" else "")
        if why:
            bad += 1
            print(f"check_figures: {r['step']}: {why}")
    print(f"check_figures: {len(figs) - bad} of {len(figs)} figures are non-empty PNG images")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
