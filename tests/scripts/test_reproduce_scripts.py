#!/usr/bin/python3
"""Tests of scripts/check_figures.py (the CI check that every figure of
scripts/reproduce-paper.sh is a real image) and of the conventions
paper_findings.py judges the paper's findings with."""
import os
import subprocess
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import paper_findings  # noqa: E402


def write_status(out, steps):
    with open(os.path.join(out, "status.tsv"), "w") as f:
        f.write("step\tkind\trc\tseconds\tload\tmessage\n")
        for name, rc, msg in steps:
            f.write(f"{name}\tfigure\t{rc}\t1.0\t1.0\t{msg}\n")


def check(out):
    p = subprocess.run([sys.executable, os.path.join(SCRIPTS, "check_figures.py"), out], capture_output=True,
                       text=True)
    return p.returncode, p.stdout + p.stderr


class ReproduceOptions(unittest.TestCase):
    """scripts/reproduce-paper.sh refuses a bad --series before it runs anything."""

    def run_script(self, *args):
        env = dict(os.environ, TWMOCK="/bin/true")  # never called: every case stops at the options
        with tempfile.TemporaryDirectory() as out:
            p = subprocess.run(["bash", os.path.join(SCRIPTS, "reproduce-paper.sh"), *args, out],
                               capture_output=True, text=True, env=env)
            self.assertFalse(os.path.exists(os.path.join(out, "status.tsv")), "nothing run")
        return p.returncode, p.stderr

    def test_series_needs_a_snapshot(self):
        rc, err = self.run_script("--series", "a b c")
        self.assertEqual(rc, 2)
        self.assertIn("--series is for --snapshot", err)

    def test_series_needs_three_readable_snapshots(self):
        with tempfile.TemporaryDirectory() as d:
            snaps = []
            for k in range(3):
                snaps.append(os.path.join(d, f"s_{k:03d}.hdf5"))
                open(snaps[-1], "w").close()
            rc, err = self.run_script("--snapshot", snaps[0], "--omega-true", "36.3", "--series", " ".join(snaps[:2]))
            self.assertEqual(rc, 2)
            self.assertIn("2 snapshot(s); a spectrogram needs three or more", err)
            missing = os.path.join(d, "missing.hdf5")
            rc, err = self.run_script("--snapshot", snaps[0], "--omega-true", "36.3", "--series",
                                      " ".join(snaps[:2] + [missing]))
            self.assertEqual(rc, 2)
            self.assertIn(f"--series: {missing}: no such readable file", err)


class CheckFigures(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = self.tmp.name
        self.figs = os.path.join(self.out, "figures")
        os.makedirs(self.figs)
        fig, ax = plt.subplots(figsize=(3, 3))
        ax.plot([0, 1], [0, 1])
        fig.savefig(os.path.join(self.figs, "good.png"))
        plt.close(fig)

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_real_figure_passes(self):
        write_status(self.out, [("good.png", 0, "")])
        rc, text = check(self.out)
        self.assertEqual(rc, 0, text)
        self.assertIn("1 of 1 figures", text)

    def test_each_bad_figure_is_named_and_fails_the_check(self):
        plt.imsave(os.path.join(self.figs, "blank.png"), np.ones((200, 200, 3)))
        open(os.path.join(self.figs, "empty.png"), "w").close()
        with open(os.path.join(self.figs, "text.png"), "w") as f:
            f.write("not an image\n")
        plt.imsave(os.path.join(self.figs, "tiny.png"), np.random.default_rng(1).random((20, 20, 3)))
        write_status(self.out, [("good.png", 0, ""), ("blank.png", 0, ""), ("empty.png", 0, ""),
                                ("text.png", 0, ""), ("tiny.png", 0, ""), ("absent.png", 0, ""),
                                ("failed.png", 1, "not drawn: run pa_error failed")])
        rc, text = check(self.out)
        self.assertEqual(rc, 1, text)
        for name, why in (("blank.png", "blank"), ("empty.png", "empty file"), ("text.png", "not a PNG"),
                          ("tiny.png", "too small"), ("absent.png", "missing"),
                          ("failed.png", "step failed: not drawn: run pa_error failed")):
            self.assertIn(f"{name}: {why}", text)
        self.assertIn("1 of 7 figures", text)

    def test_no_status_file_fails(self):
        rc, text = check(self.out)
        self.assertEqual(rc, 1, text)
        self.assertIn("status.tsv: no such file", text)


class Conventions(unittest.TestCase):
    def test_pa_error_sign(self):
        # Paper Sect. 4.5.1 (and Debattista 2003): dPA > 0 turns the true disk
        # counterclockwise, widening the bar-axis angle for phi_bar < 90 (an
        # overestimate) and narrowing it for phi_bar > 90. Seen from below
        # (i > 90) the projected bar angle changes sign, so the sense flips.
        self.assertEqual(paper_findings.expected_sign(30, 45, +1), +1)
        self.assertEqual(paper_findings.expected_sign(30, 45, -1), -1)
        self.assertEqual(paper_findings.expected_sign(120, 45, +1), -1)
        self.assertEqual(paper_findings.expected_sign(30, 135, +1), -1)
        self.assertEqual(paper_findings.expected_sign(120, 135, +1), +1)

    def test_optimal_box(self):
        # Paper Sect. 4.6: 10 <~ phi <~ 75 or 105 <~ phi <~ 170, and 15 <~ i <~ 70.
        self.assertTrue(paper_findings.in_box(45, 45))
        self.assertTrue(paper_findings.in_box(170, 15))
        self.assertFalse(paper_findings.in_box(90, 45))
        self.assertFalse(paper_findings.in_box(45, 75))
        self.assertFalse(paper_findings.in_box(5, 45))


if __name__ == "__main__":
    unittest.main(verbosity=2)
