#!/usr/bin/python3
"""output.table_format: ecsv (docs/OUTPUTS.md, "Tables as ECSV"): every
table a campaign writes (results, slits, profiles, pa_scan, radial_tw) and
`twmock measure --table-format ecsv` writes is ECSV 1.0 (astropy APE 6):
astropy.table.Table.read(path) gives each column the unit docs/OUTPUTS.md
gives it, a description, and the values of the CSV a csv run writes (an
empty cell masked); the lines below the header are that CSV's bytes. The
bytes are the same with 1 or 2 threads, 2 MPI ranks, after a --resume, and
from shards merged; twmock report reads the directory, and a later run in the other
format leaves no stale table beside the new ones.
Usage: test_ecsv_tables.py (TWMOCK = the twmock executable). ~30 s on 2 cores."""
import csv
import glob
import io
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
import warnings

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_outputs_doc import doc_section  # noqa: E402

TWMOCK = os.environ.get("TWMOCK", os.path.join(ROOT, "build", "pipelines", "twmock"))
# i = 0: undefined rows (empty cells); a swept key of its own column
# (tw.half_length_kpc); every table: profiles, the PA scan, the radial TW.
CONFIG = """model: {n_particles: 20000, seed: 3}
view: {phi_bar: 45, incl: [0, 50]}
observation: {psf: {fwhm_arcsec: 1.5}}
tw:
  methods: [tw_average, tw_fit, twr]
  half_length_kpc: [8, 10]
  footprint: exact  # the PA scan needs it
  pa_scan: {enabled: true, dpa_min_deg: -2, dpa_max_deg: 2, step_deg: 2}
output: {profiles: true, maps: true, TABLE_FORMAT}
"""
STEMS = ["results", "slits", "profiles", "pa_scan", "radial_tw"]
DOC_SECTIONS = {"results": "results.csv", "slits": "slits.csv", "profiles": "profiles.csv",
                "pa_scan": "pa_scan.csv", "radial_tw": "radial_tw.csv"}


def run(*args):
    r = subprocess.run([TWMOCK, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"twmock {' '.join(args)}: {r.stderr}")
    return r


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def body(text):
    """An ECSV file's lines below its '#' header."""
    lines = text.splitlines(keepends=True)
    k = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    return "".join(lines[k:])


def tables(d, suffix):
    return {os.path.basename(p): read(p) for p in sorted(glob.glob(os.path.join(d, "*" + suffix)))}


def documented_unit(stem, column):
    """The unit docs/OUTPUTS.md gives the column (its table, else results.csv's
    task columns): a row naming several columns gives one unit to all, or
    one each (`x_mean_err`, `v_mean_err` | kpc, km/s)."""
    for section in (DOC_SECTIONS[stem], "results.csv"):
        for line in doc_section(section).splitlines():
            cells = [c.strip() for c in line.split("|")[1:-1]]
            if len(cells) < 3 or not cells[0].startswith("`"):
                continue
            names = re.findall(r"`([A-Za-z0-9_.]+)`", cells[0])
            units = [u.strip() for u in cells[1].split(",")]
            units = units if len(units) == len(names) else [cells[1]] * len(names)
            if column in names:
                return units[names.index(column)]
    return None


def same_unit(unit, doc):
    import astropy.units as u
    if doc in (None, "", "-", "Re", "flux") or doc.split()[0] == "F":
        return unit is None
    m = re.fullmatch(r"\((.*)\)\^2", doc)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # km/s/kpc: "multiple slashes"
        want = u.Unit(m.group(1)) ** 2 if m else u.Unit(doc)
    return unit == want


class EcsvTables(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="twmock-ecsv-")
        d = cls.tmp.name
        cls.cfg = {}
        for fmt in ("csv", "ecsv"):
            cls.cfg[fmt] = os.path.join(d, f"{fmt}.yaml")
            with open(cls.cfg[fmt], "w") as f:
                f.write(CONFIG.replace("TABLE_FORMAT", f"table_format: {fmt}"))
        cls.csv_dir, cls.ecsv_dir = os.path.join(d, "csv"), os.path.join(d, "ecsv")
        run("run", cls.cfg["csv"], "--out", cls.csv_dir, "--quiet", "--threads", "1")
        run("run", cls.cfg["ecsv"], "--out", cls.ecsv_dir, "--quiet", "--threads", "1")
        cls.ecsv = tables(cls.ecsv_dir, ".ecsv")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_table_is_ecsv_with_the_csv_rows(self):
        self.assertEqual(sorted(self.ecsv), sorted(s + ".ecsv" for s in STEMS))
        self.assertEqual(tables(self.ecsv_dir, ".csv"), {})
        for stem in STEMS:
            with self.subTest(table=stem):
                text = self.ecsv[stem + ".ecsv"]
                self.assertTrue(text.startswith("# %ECSV 1.0\n# ---\n"))
                self.assertEqual(body(text), read(os.path.join(self.csv_dir, stem + ".csv")))
        # The manifest and the completion marker name the files written.
        self.assertIn('"results.ecsv"', read(os.path.join(self.ecsv_dir, "manifest.json")))
        self.assertIn("results.ecsv\t", read(os.path.join(self.ecsv_dir, ".twmock-complete")))

    def test_astropy_reads_units_descriptions_and_values(self):
        from astropy.table import Table
        for stem in STEMS:
            t = Table.read(os.path.join(self.ecsv_dir, stem + ".ecsv"))  # the format from the name
            rows = list(csv.reader(io.StringIO(read(os.path.join(self.csv_dir, stem + ".csv")))))
            header, cells = rows[0], rows[1:]
            self.assertEqual(t.colnames, header)
            self.assertEqual(len(t), len(cells))
            self.assertGreater(len(t), 0)
            for k, name in enumerate(header):
                with self.subTest(table=stem, column=name):
                    col = t[name]
                    if name != "tw.half_length_kpc":  # the swept key: checked below
                        self.assertTrue(same_unit(col.unit, documented_unit(stem, name)),
                                        f"{col.unit} against docs' {documented_unit(stem, name)!r}")
                    self.assertTrue(col.description, "no description")
                    mask = getattr(col, "mask", None)
                    for i, text in enumerate(c[k] for c in cells):
                        if text == "":
                            self.assertTrue(mask is not None and mask[i], f"row {i}: empty cell not masked")
                            continue
                        v = col[i]
                        if col.dtype.kind == "f":
                            self.assertEqual(float(v), float(text), f"row {i}")
                            self.assertEqual(repr(float(v)), repr(float(text)))
                        elif col.dtype.kind == "i":
                            self.assertEqual(int(v), int(text), f"row {i}")
                        else:
                            self.assertEqual(str(v), text, f"row {i}")
        # Undefined rows (i = 0) are there, with masked numbers.
        t = Table.read(os.path.join(self.ecsv_dir, "results.ecsv"))
        undefined = t["status"] == "undefined"
        self.assertTrue(undefined.any())
        self.assertTrue(t["omega_p"].mask[undefined].all())
        self.assertEqual(str(t["omega_p"].unit), "km / (kpc s)")
        self.assertEqual(str(t["tw.half_length_kpc"].unit), "kpc")  # a swept key: the schema's unit

    def test_same_bytes_with_two_threads(self):
        d = os.path.join(self.tmp.name, "threads2")
        run("run", self.cfg["ecsv"], "--out", d, "--quiet", "--threads", "2")
        self.assertEqual(tables(d, ".ecsv"), self.ecsv)

    def test_same_bytes_with_two_mpi_ranks(self):
        mpirun = shutil.which("mpirun")
        if not mpirun:
            self.skipTest("no mpirun")
        d = os.path.join(self.tmp.name, "mpi2")
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
        cmd = [mpirun, "-np", "2", "--oversubscribe", TWMOCK, "run", self.cfg["ecsv"], "--out", d, "--quiet"]
        r = subprocess.run(cmd, capture_output=True, text=True, env=env)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn('"mpi_ranks": 2', read(os.path.join(d, "manifest.json")))
        self.assertEqual(tables(d, ".ecsv"), self.ecsv)

    def test_resume_writes_the_same_bytes(self):
        # A run killed after its first group: the journal's header and first
        # entry (what a SIGKILL leaves), then --resume.
        d = os.path.join(self.tmp.name, "resumed")
        os.makedirs(d)
        journal = read(os.path.join(self.ecsv_dir, ".twmock-journal"))
        first_end = journal.index("\nend ") + 1
        with open(os.path.join(d, ".twmock-journal"), "w", encoding="utf-8") as f:
            f.write(journal[:journal.index("\n", first_end) + 1])
        run("run", self.cfg["ecsv"], "--out", d, "--quiet", "--resume")
        self.assertEqual(tables(d, ".ecsv"), self.ecsv)

    def test_merged_shards_write_the_same_bytes(self):
        shards = []
        for k in (1, 2):
            shards.append(os.path.join(self.tmp.name, f"shard{k}"))
            run("run", self.cfg["ecsv"], "--shard", f"{k}/2", "--out", shards[-1], "--quiet")
        merged = os.path.join(self.tmp.name, "merged")
        run("merge", merged, *shards)
        self.assertEqual(tables(merged, ".ecsv"), self.ecsv)

    def test_report_reads_the_ecsv_run(self):
        pages = {}
        for name, d in (("csv", self.csv_dir), ("ecsv", self.ecsv_dir)):
            page = os.path.join(self.tmp.name, f"{name}.html")
            run("report", d, "--out", page)
            pages[name] = read(page)
        counts = [re.findall(r"data-count='(\w+)'>(\d+)<", p) for p in pages.values()]
        self.assertTrue(counts[0])
        self.assertEqual(counts[0], counts[1])

    def test_measure_writes_ecsv(self):
        from astropy.table import Table
        fits = os.path.join(self.ecsv_dir, "maps", "task_000001.fits")  # incl 50
        out = {}
        for fmt in ("csv", "ecsv"):
            out[fmt] = os.path.join(self.tmp.name, f"measure_{fmt}")
            run("measure", fits, "--table-format", fmt, "--methods", "tw_average,tw_fit,twr", "--pa-scan",
                "--out", out[fmt])
        for stem in ("results", "slits", "pa_scan", "radial_tw"):
            with self.subTest(table=stem):
                text = read(os.path.join(out["ecsv"], stem + ".ecsv"))
                self.assertEqual(body(text), read(os.path.join(out["csv"], stem + ".csv")))
                t = Table.read(os.path.join(out["ecsv"], stem + ".ecsv"))
                self.assertTrue(all(t[c].description for c in t.colnames))
        t = Table.read(os.path.join(out["ecsv"], "results.ecsv"))
        self.assertEqual(str(t["distance_mpc"].unit), "Mpc")
        self.assertEqual(str(t["centre_x_pix"].unit), "pix")
        self.assertIn('"results.ecsv"', read(os.path.join(out["ecsv"], "manifest.json")))

    def test_a_run_in_the_other_format_replaces_the_tables(self):
        d = os.path.join(self.tmp.name, "switched")
        shutil.copytree(self.csv_dir, d)
        run("run", self.cfg["ecsv"], "--out", d, "--quiet")
        self.assertEqual(tables(d, ".csv"), {})
        self.assertEqual(tables(d, ".ecsv"), self.ecsv)

    def test_bad_table_format_is_refused(self):
        r = subprocess.run([TWMOCK, "run", self.cfg["csv"], "--set", "output.table_format=fits",
                            "--out", os.path.join(self.tmp.name, "bad"), "--quiet"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 1)
        self.assertIn("output.table_format", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp.name, "bad")))


if __name__ == "__main__":
    unittest.main()
