"""One galaxy in every snapshot layout of format_writers.py (written from the
layouts' published documentation), read by twmock: one variant per ctest
test (tests/mock/snapshot_formats.cmake):

    test_snapshot_formats.py --list
    test_snapshot_formats.py VARIANT --twmock BIN --work DIR

The galaxy is the built-in model (`twmock make-galaxy`, 2e5 particles),
the native HDF5 file. Each variant writes it in another layout and checks,
against the native file:

- `twmock info`: the same N and total mass of the selected particles, and
  the same shrinking-sphere centre. Tolerances are float rounding: every
  layout stores positions as float64 (EAGLE, TNG) or float32 after a unit
  conversion, masses as float32 in code units, so one value moves by at
  most ~1 ulp of float (6e-8 relative); the mass sum over 2e5 particles
  then agrees to ~1e-7, printed with 8 digits (MASS_TOL 1e-6), and the
  centre to 1e-4 kpc at the 4 printed decimals (CENTRE_TOL 2e-4 kpc);
- a campaign (`twmock run`, one view, no noise): Omega_p equal to the
  native file's to OMEGA_TOL = 1e-5 relative (the issue's bound; float
  rounding of the inputs moves it by ~1e-7).

Exit 0 = pass, 1 = fail, 77 = h5py or numpy missing (skip).
"""

import argparse
import csv
import os
import re
import shutil
import subprocess
import sys

try:
    import numpy as np
    import format_writers as fw
except ImportError as e:  # h5py or numpy missing: skip
    print("skip: %s" % e)
    sys.exit(77)

N_PARTICLES = 200000
MASS_TOL = 1e-6
CENTRE_TOL = 2e-4
OMEGA_TOL = 1e-5


class Ctx:
    def __init__(self, args):
        self.twmock, self.work = args.twmock, args.work
        self.failures = []
        self._native = None

    def run(self, *args, expect_ok=True):
        p = subprocess.run([self.twmock] + list(args), capture_output=True, text=True)
        if expect_ok and p.returncode != 0:
            raise RuntimeError("twmock %s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr.strip()))
        return p

    def check(self, cond, what):
        print("  %s: %s" % ("ok" if cond else "FAIL", what))
        if not cond:
            self.failures.append(what)

    def native(self):
        if self._native is None:
            path = os.path.join(self.work, "native.hdf5")
            self.run("make-galaxy", "--set", "n_particles=%d" % N_PARTICLES, "--out", path, "--quiet")
            self._native = path
        return self._native

    def galaxy(self):
        return fw.read_native(self.native())

    def path(self, name):
        return os.path.join(self.work, name)

    def info(self, path, *extra):
        out = self.run("info", path, *extra).stdout
        blocks = out.split("\n\n")
        # The summary of all selected particles: the last block with an N line.
        block = [b for b in blocks if "\n  N " in "\n" + b][-1]

        def nums(label):
            line = re.search(r"^  %s\s+(.*)$" % re.escape(label), block, re.M).group(1)
            return [float(x) for x in re.findall(r"[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?", line)]

        return {"text": out, "n": int(nums("N")[0]), "mass": nums("total mass")[0], "centre": nums("centre")[:3]}

    def omega_p(self, path, tag, snapshot_keys=""):
        out = self.path("run_" + tag)
        shutil.rmtree(out, ignore_errors=True)
        cfg = self.path("run_%s.yaml" % tag)
        with open(cfg, "w") as f:
            f.write("snapshot: {path: %s%s}\n" % (path, snapshot_keys))
            f.write("view: {phi_bar: [30], incl: [50]}\n")
            f.write("observation: {distance_mpc: 100, spaxel_arcsec: 0.4, psf: {type: gaussian, fwhm_arcsec: 1.0},"
                    " noise: {enabled: false}}\n")
            f.write("tw: {methods: [tw_average, tw_fit], slit_width_arcsec: 1.2, slits: inner}\n")
        self.run("run", cfg, "--out", out, "--quiet")
        with open(os.path.join(out, "results.csv")) as f:
            rows = {r["method"]: r for r in csv.DictReader(f)}
        return {m: float(rows[m]["omega_p"]) for m in ("tw_average", "tw_fit")}

    def shifted_native(self, offset_kpc):
        """The native file with every position moved by offset_kpc (float64
        sum, stored in the file's float32): the same particles as a layout
        that keeps the galaxy at that place in its box (RAMSES: positions
        in [0, boxlen]). twmock keeps positions as float, so at 300 kpc
        from the origin a position carries ~2e-5 kpc of rounding, which
        moves Omega_p by ~1e-5: a layout is compared with the native read
        of the same positions, not with the galaxy at the origin."""
        path = self.path("native_shifted.hdf5")
        shutil.copy(self.native(), path)
        with fw.h5py.File(path, "r+") as f:
            for t in range(6):
                g = "PartType%d" % t
                if g not in f:
                    continue
                d = f[g]["Coordinates"]
                scale = d.attrs["to_cgs"] / fw.KPC_CM
                d[...] = (d[...].astype(np.float64) + np.asarray(offset_kpc) / scale).astype(d.dtype)
        return path

    def same_as_native(self, path, tag, info_of=None, info_args=(), snapshot_keys="", native=None):
        """Info and campaign on `path` against the native file (or `native`)."""
        native = native or self.native()
        ref, got = self.info(native), self.info(path, *info_args)
        print("  native: N %d, mass %.7e, centre %s" % (ref["n"], ref["mass"], ref["centre"]))
        print("  %s: N %d, mass %.7e, centre %s" % (tag, got["n"], got["mass"], got["centre"]))
        self.check(got["n"] == ref["n"], "star count %d == native %d" % (got["n"], ref["n"]))
        self.check(abs(got["mass"] / ref["mass"] - 1.0) <= MASS_TOL,
                   "total mass %.7e == native %.7e to %g" % (got["mass"], ref["mass"], MASS_TOL))
        centre = np.asarray(got["centre"]) if info_of is None else info_of(np.asarray(got["centre"]))
        self.check(np.all(np.abs(centre - np.asarray(ref["centre"])) <= CENTRE_TOL),
                   "centre %s == native %s to %g kpc" % (list(centre), ref["centre"], CENTRE_TOL))
        w_ref, w_got = self.omega_p(native, "native"), self.omega_p(path, tag, snapshot_keys)
        for m in w_ref:
            rel = abs(w_got[m] / w_ref[m] - 1.0)
            self.check(rel <= OMEGA_TOL, "%s Omega_p %.8g == native %.8g (rel %.2e <= %g)" %
                       (m, w_got[m], w_ref[m], rel, OMEGA_TOL))
        return got


# --- variants -------------------------------------------------------------

def v_eagle(ctx):
    p = ctx.path("eagle_snap_028_z000p000.0.hdf5")
    fw.write_eagle(p, ctx.galaxy())
    got = ctx.same_as_native(p, "eagle")
    ctx.check("HDF5 (EAGLE)" in got["text"], "flavour EAGLE")
    ctx.check("RuntimePars/ComovingIntegrationOn = 1" in got["text"], "cosmological from RuntimePars")
    ctx.check(re.search(r"type 1 \(dark matter\): 2000\s+\[not selected\]", got["text"]) is not None,
              "dark matter listed, not selected")


def v_tng_snapshot(ctx):
    p = ctx.path("snap_067.hdf5")
    fw.write_tng(p, ctx.galaxy())
    got = ctx.same_as_native(p, "tng")
    ctx.check("Parameters/ComovingIntegrationOn = 1" in got["text"], "cosmological from Parameters")


def v_tng_cutout(ctx):
    # An API cutout: Header only, no unit attributes: TNG's documented
    # ckpc/h, km sqrt(a)/s, 1e10 Msun/h from HubbleParam and Time = a.
    p = ctx.path("cutout_67_123.hdf5")
    fw.write_tng(p, ctx.galaxy(), cutout=True)
    got = ctx.same_as_native(p, "tng_cutout")
    ctx.check("= 1/(1 + Redshift)" in got["text"], "cosmological from Time = 1/(1+z)")


def v_tng_straddle_wind(ctx):
    # Straddling the box corner in x and z (and near y = 0), 3% wind cells
    # among the stars: the same stars, mass and Omega_p as the native file.
    box, h, a = 35000.0, 0.6774, 2.0 / 3.0
    box_kpc = box * a / h
    offset = (box_kpc - 1.5, 0.8, box_kpc - 0.4)
    p = ctx.path("cutout_straddle_wind.hdf5")
    fw.write_tng(p, ctx.galaxy(), box_ckpc_h=box, h=h, a=a, offset_kpc=offset, wind_fraction=0.03, cutout=True)
    raw = fw.h5py.File(p, "r")["PartType4/Coordinates"][...]
    ctx.check(raw[:, 0].min() < 5.0 and raw[:, 0].max() > box - 5.0, "the file's galaxy straddles the box edge")

    def unwrapped(c):  # the centre read, unwrapped about the galaxy: offset modulo the box
        return c - np.asarray(offset) + box_kpc * np.round((np.asarray(offset)) / box_kpc)

    got = ctx.same_as_native(p, "tng_straddle_wind", info_of=unwrapped)
    n_wind = int(round(0.03 * N_PARTICLES))
    ctx.check(re.search(r"excluded\s+%d wind-phase cells" % n_wind, got["text"]) is not None,
              "%d wind-phase cells excluded and said so" % n_wind)
    ctx.check("periodic box" in got["text"], "periodic box reported")


def v_tipsy_xdr(ctx):
    # ChaNGa's naming: galaxy.00100 with galaxy.param beside it.
    p = ctx.path("galaxy.00100")
    fw.write_tipsy(p, ctx.galaxy(), kpc_unit=1.0, msol_unit=2.325e5, big_endian=True)
    fw.write_changa_param(ctx.path("galaxy.param"), 1.0, 2.325e5)
    got = ctx.same_as_native(p, "tipsy_xdr")
    ctx.check("tipsy standard binary, big-endian (XDR)" in got["text"], "flavour tipsy big-endian")
    ctx.check("galaxy.param (dKpcUnit, dMsolUnit; G = 1)" in got["text"], "units from galaxy.param")
    ctx.check(re.search(r"type 1 \(dark matter\): 2000\s+\[not selected\]", got["text"]) is not None,
              "dark particles listed, not selected")


def v_tipsy_native_param_file(ctx):
    # Little-endian, other units, the .param named by snapshot.param_file.
    os.makedirs(ctx.path("params"))
    p = ctx.path("run.bin")
    fw.write_tipsy(p, ctx.galaxy(), kpc_unit=3.5, msol_unit=1.0e10, big_endian=False)
    pf = ctx.path("params/other_name.param")
    fw.write_changa_param(pf, 3.5, 1.0e10)
    with open(ctx.path("decoy.param"), "w") as f:  # a second .param beside it: ambiguous without the key
        f.write("dKpcUnit = 1\ndMsolUnit = 1\n")
    with open(ctx.path("decoy2.param"), "w") as f:
        f.write("dKpcUnit = 1\ndMsolUnit = 1\n")
    e = ctx.run("info", p, expect_ok=False)
    ctx.check(e.returncode == 1 and "snapshot.param_file" in e.stderr, "several .param files: error naming the key")
    got = ctx.same_as_native(p, "tipsy_native", info_args=("--param-file", pf),
                             snapshot_keys=", param_file: %s" % pf)
    ctx.check("little-endian (native)" in got["text"], "flavour tipsy little-endian")
    # Length and mass given: no .param is needed, so the ambiguous ones are not an error.
    g = ctx.info(p, "--length-unit-kpc", "3.5", "--mass-unit-msun", "1e10")
    ctx.check(g["n"] == got["n"] and g["mass"] == got["mass"], "snapshot.units instead of a .param: the same")


def v_tipsy_double_positions(ctx):
    p = ctx.path("dbl.00010")
    fw.write_tipsy(p, ctx.galaxy(), kpc_unit=1.0, msol_unit=2.325e5, double_pos=True)
    fw.write_changa_param(ctx.path("dbl.param"), 1.0, 2.325e5)
    got = ctx.same_as_native(p, "tipsy_double")
    ctx.check("double positions" in got["text"], "double positions detected")


def v_tipsy_no_units(ctx):
    p = ctx.path("lonely.00010")
    fw.write_tipsy(p, ctx.galaxy())
    e = ctx.run("info", p, expect_ok=False)
    print("  " + e.stderr.strip())
    ctx.check(e.returncode == 1 and "snapshot.param_file" in e.stderr and "snapshot.units.length_kpc" in e.stderr
              and e.stderr.count("\n") == 1, "no units: one line naming the keys, exit 1")
    got = ctx.info(p, "--length-unit-kpc", "1", "--mass-unit-msun", "2.325e5")
    ref = ctx.info(ctx.native())
    ctx.check(got["n"] == ref["n"] and abs(got["mass"] / ref["mass"] - 1) <= MASS_TOL,
              "snapshot.units given instead: the same stars and mass")


def v_gadget4_multifile(ctx):
    # Four files, the galaxy in PartType2 split unevenly (file 1 holds none),
    # named by any member or by the base name.
    os.makedirs(ctx.path("snapdir_080"))
    base = ctx.path("snapdir_080/snapshot_080")
    paths = fw.write_gadget4_multifile(base, ctx.galaxy())
    got = ctx.same_as_native(paths[2], "gadget4_multifile")
    ctx.check("4 file(s)" in got["text"], "all 4 files read (named by file 2)")
    for name in (paths[0], paths[3], base):
        g = ctx.info(name)
        ctx.check(g["n"] == got["n"] and g["mass"] == got["mass"], "the same set through %s" % os.path.basename(name))
    os.rename(paths[1], paths[1] + ".moved")
    e = ctx.run("info", paths[3], expect_ok=False)
    print("  " + e.stderr.strip())
    ctx.check(e.returncode == 1 and "snapshot_080.1.hdf5: missing file 1 of the 4" in e.stderr
              and e.stderr.count("\n") == 1, "a missing member: one line naming it, exit 1")


def v_nemo_gyrfalcon(ctx):
    # Native byte order, float Position/Velocity, two earlier snapshots
    # before the galaxy; units given in full.
    p = ctx.path("run.snp")
    fw.write_nemo(p, ctx.galaxy(), kpc_unit=1.0, msol_unit=2.325e5, vel_unit=0.9778, earlier=2)
    units = ("--length-unit-kpc", "1", "--mass-unit-msun", "2.325e5", "--velocity-unit-kms", "0.9778")
    got = ctx.same_as_native(p, "nemo", info_args=units,
                             snapshot_keys=", units: {length_kpc: 1, mass_msun: 2.325e5, velocity_kms: 0.9778}")
    ctx.check("3 snapshot(s), the last read" in got["text"], "the last of 3 snapshots read")
    first = ctx.info(p, "--index", "0", *units)
    n_first = len(range(0, N_PARTICLES, 7))  # format_writers: the earlier snapshots hold every 7th particle
    ctx.check(first["n"] == n_first and "number 0 read (t = 0)" in first["text"],
              "snapshot.index 0: the first snapshot (%d particles)" % first["n"])
    e = ctx.run("info", p, "--index", "3", *units, expect_ok=False)
    ctx.check(e.returncode == 1 and "snapshot.index = 3: the file holds 3 snapshot(s), 0 to 2" in e.stderr,
              "snapshot.index beyond the file: an error naming the key and the count")
    e = ctx.run("info", p, expect_ok=False)
    print("  " + e.stderr.strip())
    ctx.check(e.returncode == 1 and "snapshot.units.length_kpc" in e.stderr, "no units: an error naming the key")


def v_nemo_phasespace_swapped(ctx):
    # The other byte order, double PhaseSpace[N][2][3], velocity unit from G = 1.
    p = ctx.path("run_be.snp")
    fw.write_nemo(p, ctx.galaxy(), kpc_unit=2.0, msol_unit=1.0e6, big_endian=True, real="d", phase_space=True)
    units = ("--length-unit-kpc", "2", "--mass-unit-msun", "1e6")
    got = ctx.same_as_native(p, "nemo_be", info_args=units,
                             snapshot_keys=", units: {length_kpc: 2, mass_msun: 1.0e6}")
    ctx.check("byte-swapped" in got["text"] and "PhaseSpace double" in got["text"], "byte-swapped PhaseSpace read")


def v_ramses_descriptor(ctx):
    # A post-2017 output: part_file_descriptor.txt with families, 3 CPU
    # files (the second empty), dark matter beside the stars, positions
    # about the box centre (300 kpc), named by its directory.
    d = fw.write_ramses(ctx.path("output_00080"), ctx.galaxy(), ncpu=3, boxlen=600.0)
    got = ctx.same_as_native(d, "ramses", native=ctx.shifted_native([300.0] * 3))
    ctx.check("RAMSES (part_file_descriptor.txt version 1), 3 file(s)" in got["text"], "flavour and 3 CPU files")
    ctx.check("info_00080.txt (unit_l, unit_d, unit_t)" in got["text"], "units from the info file")
    ctx.check(re.search(r"type 1 \(dark matter\): 2000\s+\[not selected\]", got["text"]) is not None,
              "dark matter listed, not selected")
    for name in ("info_00080.txt", "part_00080.out00002", "part_file_descriptor.txt", "header_00080.txt"):
        g = ctx.info(os.path.join(d, name))
        ctx.check(g["n"] == got["n"] and g["mass"] == got["mass"], "the same output through %s" % name)
    os.rename(os.path.join(d, "info_00080.txt"), os.path.join(d, "moved.txt"))
    e = ctx.run("info", d, expect_ok=False)
    print("  " + e.stderr.strip())
    ctx.check(e.returncode == 1 and "not a RAMSES output directory (no info_NNNNN.txt in it)" in e.stderr and e.stderr.count("\n") == 1,
              "no info file: one line, exit 1")


def v_ramses_legacy_swapped(ctx):
    # A pre-2017 output: no descriptor, no family: stars by birth epoch != 0;
    # big-endian, 4-byte identities, 3 kpc and 2.3e9 Msun code units, named
    # by its info file.
    d = fw.write_ramses(ctx.path("output_00012"), ctx.galaxy(), number=12, ncpu=2, split=(0.3, 0.7),
                        unit_l_kpc=3.0, unit_m_msun=2.3e9, boxlen=200.0, descriptor=False, big_endian=True,
                        long_ids=False)
    got = ctx.same_as_native(os.path.join(d, "info_00012.txt"), "ramses_legacy",
                             native=ctx.shifted_native([300.0] * 3))
    ctx.check("pre-2017 layout" in got["text"], "flavour: the pre-2017 layout")


def v_ramses_cosmological_straddle(ctx):
    # aexp = 0.5: units are physical at aexp (amr/units.f90); the galaxy
    # straddles the periodic box's corner in x and z: unwrapped.
    box_kpc = 25000.0
    centre = np.array([box_kpc - 1.5, 0.8, box_kpc - 0.4])
    d = fw.write_ramses(ctx.path("output_00042"), ctx.galaxy(), number=42, ncpu=2, split=(0.6, 0.4),
                        unit_l_kpc=box_kpc, unit_m_msun=1.0e17, boxlen=1.0, centre_code=centre / box_kpc,
                        aexp=0.5)

    def unwrapped(c):
        return c - centre + box_kpc * np.round(centre / box_kpc)

    got = ctx.same_as_native(d, "ramses_cosmo", info_of=unwrapped)
    ctx.check("aexp = 0.5 != 1" in got["text"] and "periodic box 25000 kpc" in got["text"],
              "cosmological from aexp, periodic box reported")


def _write_like_native(ctx, name, parts):
    """A file in the native layout (twmock's writer: internal units with
    to_cgs and h_scaling = a_scaling = 0) holding `parts`, a list of
    (pos, vel, mass) in kpc, km/s, Msun, all as PartType2."""
    path = ctx.path(name)
    shutil.copy(ctx.native(), path)
    pos = np.concatenate([p for p, _, _ in parts])
    vel = np.concatenate([v for _, v, _ in parts])
    mass = np.concatenate([m for _, _, m in parts])
    with fw.h5py.File(path, "r+") as f:
        g = f["PartType2"]
        for key, data in (("Coordinates", pos), ("Velocities", vel), ("Masses", mass)):
            d = g[key]
            attrs, dtype = dict(d.attrs), d.dtype
            del g[key]
            scale = attrs["to_cgs"] / {"Coordinates": fw.KPC_CM, "Velocities": fw.CM_PER_S_PER_KMS,
                                        "Masses": fw.MSUN_G}[key]
            nd = g.create_dataset(key, data=(data / scale).astype(dtype))
            for k, v in attrs.items():
                nd.attrs[k] = v
        del g["ParticleIDs"]
        g.create_dataset("ParticleIDs", data=np.arange(1, len(mass) + 1, dtype=np.uint64))
        n = np.zeros(6, dtype=np.uint64)
        n[2] = len(mass)
        f["Header"].attrs["NumPart_ThisFile"] = n
        f["Header"].attrs["NumPart_Total"] = n.astype(np.uint32)
    return path


def v_select_two_galaxies(ctx):
    # A box of two galaxies: A (the native galaxy) at P1 and B (every other
    # particle of it, turned by 90 deg about z: half the mass, another bar
    # angle) at P2, 80 kpc apart. snapshot.centre_kpc + aperture_kpc pick
    # one: its Omega_p and star count are those of that galaxy alone (the
    # same particles at the same place); auto centre takes the more massive.
    g = ctx.galaxy()
    p1, p2 = np.array([10.0, 20.0, 5.0]), np.array([-60.0, 50.0, 0.0])
    rot = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    a = (g["pos"] + p1, g["vel"], g["mass"])
    b = ((g["pos"][::2] @ rot.T) + p2, g["vel"][::2] @ rot.T, g["mass"][::2])
    box = _write_like_native(ctx, "two_galaxies.hdf5", [a, b])
    alone_a = _write_like_native(ctx, "galaxy_a.hdf5", [a])
    alone_b = _write_like_native(ctx, "galaxy_b.hdf5", [b])
    w_a, w_b = ctx.omega_p(alone_a, "alone_a"), ctx.omega_p(alone_b, "alone_b")
    for tag, keys, want in (("select_a", ", centre_kpc: [10, 20, 5], aperture_kpc: 40", w_a),
                            ("select_b", ", centre_kpc: [-60, 50, 0], aperture_kpc: 40", w_b),
                            ("select_auto", ", centre_kpc: auto, aperture_kpc: 40", w_a)):
        got = ctx.omega_p(box, tag, keys)
        for m in want:
            rel = abs(got[m] / want[m] - 1.0)
            ctx.check(rel <= OMEGA_TOL, "%s: %s Omega_p %.8g == that galaxy alone %.8g (rel %.2e)" %
                      (tag, m, got[m], want[m], rel))
    ctx.check(abs(w_a["tw_average"] / w_b["tw_average"] - 1.0) > 10 * OMEGA_TOL,
              "the two galaxies alone differ (%.8g, %.8g): the test tells them apart" %
              (w_a["tw_average"], w_b["tw_average"]))
    # Without a selection the box is not galaxy A (measured: 36.61 against 36.84).
    w_box = ctx.omega_p(box, "no_selection")
    ctx.check(abs(w_box["tw_average"] / w_a["tw_average"] - 1.0) > 10 * OMEGA_TOL,
              "the whole box gives another Omega_p (%.8g): the selection is what makes it A" % w_box["tw_average"])
    cfg = ctx.path("bad_select.yaml")
    with open(cfg, "w") as f:
        f.write("snapshot: {path: %s, centre_kpc: [10, 20, 5]}\n" % box)
    e = ctx.run("run", cfg, "--out", ctx.path("bad_select"), "--quiet", expect_ok=False)
    print("  " + e.stderr.strip())
    ctx.check(e.returncode != 0 and "snapshot.aperture_kpc" in e.stderr, "a centre without an aperture: an error")
    with open(cfg, "w") as f:
        f.write("snapshot: {path: %s, centre_kpc: [500, 0, 0], aperture_kpc: 10}\n" % box)
    e = ctx.run("run", cfg, "--out", ctx.path("bad_select"), "--quiet", expect_ok=False)
    print("  " + e.stderr.strip())
    ctx.check(e.returncode != 0 and "holds none of the particles read" in e.stderr, "an empty aperture: an error")


def v_catalogue_listing(ctx):
    # A TNG box of two galaxies (A, then 500 fuzz stars of A's group, then
    # B: half of A's particles turned by 90 deg) with its group catalogue
    # in the TNG layout (offsets from the lengths) and in Gadget-4's
    # (SubhaloOffsetType): `twmock info --catalogue` lists both subhaloes,
    # largest first, with their star counts, first stars and physical
    # positions; damaged catalogues are one-line errors.
    g = ctx.galaxy()
    h, a, box = 0.6774, 2.0 / 3.0, 35000.0
    rng = np.random.default_rng(7)
    p1, p2 = np.array([10.0, 20.0, 5.0]), np.array([-60.0, 50.0, 0.0])
    rot = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    n_a, n_f = len(g["mass"]), 500
    fuzz = p1 + rng.normal(0.0, 30.0, (n_f, 3))
    gal = {"pos": np.concatenate([g["pos"] + p1, fuzz, (g["pos"][::2] @ rot.T) + p2]),
           "vel": np.concatenate([g["vel"], rng.normal(0.0, 100.0, (n_f, 3)), g["vel"][::2] @ rot.T]),
           "mass": np.concatenate([g["mass"], np.full(n_f, 1e5), g["mass"][::2]])}
    n_b = len(g["mass"][::2])
    snap = ctx.path("snap_two_099.hdf5")
    fw.write_tng(snap, gal, h=h, a=a, box_ckpc_h=box)
    ckpc_h = fw.KPC_CM / fw.CM_PER_KPC * h / a
    mass_code = fw.MSUN_G / fw.G_PER_1E10MSUN * h
    m_a, m_b = g["mass"].sum(), g["mass"][::2].sum()
    group_len = [[0, 1500, 0, 0, n_a + n_f, 0], [0, 500, 0, 0, n_b, 0], [0, 0, 0, 0, 0, 0]]
    sub_len = [[0, 1000, 0, 0, n_a, 0], [0, 300, 0, 0, n_b, 0]]
    pos_code = [np.mod(p1 * ckpc_h, box), np.mod(p2 * ckpc_h, box)]
    mass = [[0, 0, 0, 0, m_a * mass_code, 0], [0, 0, 0, 0, m_b * mass_code, 0]]
    # SubhaloPos is float32 (TNG specification): at 23000 ckpc/h its rounding is 0.003 kpc, so
    # the listed position is compared with the stored value converted (to the 4 printed decimals).
    stored = [np.asarray(p, dtype=np.float32).astype(np.float64) / ckpc_h for p in pos_code]
    want = [(0, m_a, n_a, 0, stored[0]), (1, m_b, n_b, n_a + n_f, stored[1])]
    for layout in ("tng", "gadget4"):
        cat = ctx.path("fof_subhalo_tab_099_%s.hdf5" % layout)
        fw.write_subfind(cat, group_len, [1, 1, 0], sub_len, pos_code, mass, layout=layout, h=h, a=a, box_code=box)
        text = ctx.run("info", snap, "--catalogue", cat).stdout
        rows = re.findall(r"^\s+(\d+)\s+(\S+)\s+(\d+)\s+(\d+)\s+\(([^)]*)\)$", text, re.M)
        print("  %s: %s" % (layout, rows))
        ctx.check(len(rows) == 2, "%s: two subhaloes listed" % layout)
        for row, (idx, m, n, first, pos) in zip(rows, want):
            got_pos = np.array([float(x) for x in row[4].split(",")])
            ctx.check(int(row[0]) == idx and abs(float(row[1]) / m - 1.0) <= 1e-6 and int(row[2]) == n
                      and int(row[3]) == first and np.all(np.abs(got_pos - pos) <= 2e-4),
                      "%s: subhalo %d: M* %s (%.7g), N %s (%d), first %s (%d), position %s (%s)" %
                      (layout, idx, row[1], m, row[2], n, row[3], first, row[4], pos))
    # Damaged catalogues.
    bad = [("overrun", "gadget4", lambda sl, gl, ns: sl[1].__setitem__(4, n_b + 1),
            "Subhalo 1: particles %d + %d of type 4 overrun the snapshot's %d" % (n_a + n_f, n_b + 1, n_a + n_f + n_b)),
           ("subhaloes_exceed_group", "tng", lambda sl, gl, ns: sl[0].__setitem__(4, n_a + n_f + 1),
            "Group 0: its subhaloes hold %d particles of type 4 but GroupLenType says %d" % (n_a + n_f + 1, n_a + n_f)),
           ("group_lengths_overrun", "tng", lambda sl, gl, ns: gl[1].__setitem__(4, n_b + 10),
            "Group/GroupLenType: the groups hold %d particles of type 4 but the snapshot has %d" %
            (n_a + n_f + n_b + 10, n_a + n_f + n_b))]
    for tag, layout, damage, message in bad:
        sl, gl, ns = [list(r) for r in sub_len], [list(r) for r in group_len], [1, 1, 0]
        damage(sl, gl, ns)
        cat = ctx.path("fof_bad_%s.hdf5" % tag)
        fw.write_subfind(cat, gl, ns, sl, pos_code, mass, layout=layout, h=h, a=a, box_code=box)
        e = ctx.run("info", snap, "--catalogue", cat, expect_ok=False)
        print("  %s: %s" % (tag, e.stderr.strip()))
        ctx.check(e.returncode == 1 and message in e.stderr and e.stderr.count("\n") == 1,
                  "%s: one line, exit 1" % tag)
    cat = ctx.path("fof_bad_first_sub.hdf5")
    fw.write_subfind(cat, group_len, [1, 1, 0], sub_len, pos_code, mass, layout="tng", h=h, a=a, box_code=box)
    with fw.h5py.File(cat, "r+") as f:
        f["Group/GroupFirstSub"][1] = 5
    e = ctx.run("info", snap, "--catalogue", cat, expect_ok=False)
    print("  first_sub: " + e.stderr.strip())
    ctx.check(e.returncode == 1 and "Group 1: GroupFirstSub = 5, GroupNsubs = 1: expected subhaloes within the "
              "catalogue's 2" in e.stderr, "GroupFirstSub out of range: one line, exit 1")
    e = ctx.run("info", snap, "--catalogue", ctx.path("no_such_catalogue.hdf5"), expect_ok=False)
    ctx.check(e.returncode == 1 and e.stderr.count("\n") == 1, "a missing catalogue: one line, exit 1")


# --- ages and metallicities -------------------------------------------------
#
# The optional columns, checked against values computed here from what the
# writer put in the file: `twmock info` prints each column's range and
# mass-weighted mean with 6 significant digits (so COLUMN_TOL 1e-5
# relative, with 1e-6 Gyr absolute for ages near 0); ages are stored as
# float (6e-8 relative). Ages from scale factors are checked against
# astropy's LambdaCDM (Tcmb0 = 0: no radiation, as twmock's Friedmann
# integral), an implementation independent of twmock's.

COLUMN_TOL = 1e-5


def _column_lines(text):
    block = [b for b in text.split("\n\n") if "\n  N " in "\n" + b][-1]
    out = {}
    for label, key in (("age", "age"), ("metallicity Z", "z")):
        m = re.search(r"^  %s\s+\[(\S+), (\S+)\](?: Gyr)?, mass-weighted mean (\S+)" % re.escape(label), block, re.M)
        out[key] = None if m is None else [float(m.group(i)) for i in (1, 2, 3)]
    return out


def _check_column(ctx, text, key, values, weights, what):
    got = _column_lines(text)[key]
    if got is None:
        ctx.check(False, "%s: no %s line in twmock info" % (what, key))
        return
    want = [values.min(), values.max(), np.sum(values * weights) / np.sum(weights)]
    for name, g, w in zip(("min", "max", "mass-weighted mean"), got, want):
        ctx.check(abs(g - w) <= COLUMN_TOL * abs(w) + (1e-6 if key == "age" else 1e-9),
                  "%s %s %s %.7g == expected %.7g" % (what, key, name, g, w))


def _lcdm_ages(a_form, a_now, h, om, ol):
    from astropy.cosmology import LambdaCDM
    c = LambdaCDM(H0=100.0 * h, Om0=om, Ode0=ol, Tcmb0=0.0)
    return c.age(1.0 / a_now - 1.0).value - c.age(1.0 / a_form - 1.0).value


def _has_astropy(ctx):
    try:
        import astropy.cosmology  # noqa: F401
        return True
    except ImportError:
        print("skip: astropy missing")
        return False


KPC_PER_KMS_GYR = 1.0 / 1.0227121650537077  # kpc / (km/s) in Gyr


def v_ages_eagle(ctx):
    if not _has_astropy(ctx):
        sys.exit(77)
    p = ctx.path("eagle_ages.hdf5")
    fw.write_eagle(p, ctx.galaxy())
    with fw.h5py.File(p, "r") as f:
        hd = f["Header"].attrs
        sft = f["PartType4/StellarFormationTime"][...].astype(np.float64)
        z = f["PartType4/SmoothedMetallicity"][...].astype(np.float64)
        w = f["PartType4/Mass"][...].astype(np.float64)
        ages = _lcdm_ages(sft, hd["ExpansionFactor"], hd["HubbleParam"], hd["Omega0"], hd["OmegaLambda"])
    text = ctx.info(p)["text"]
    print("  " + "\n  ".join(l for l in text.splitlines() if "age" in l or "metallicit" in l))
    ctx.check("PartType4/StellarFormationTime (formation scale factor" in text and "Friedmann integral" in text,
              "ages from StellarFormationTime through the Friedmann integral, said so")
    ctx.check("PartType4/SmoothedMetallicity (mass fraction)" in text, "metallicity from SmoothedMetallicity")
    _check_column(ctx, text, "age", ages, w, "EAGLE")
    _check_column(ctx, text, "z", z, w, "EAGLE")


def v_ages_tng_wind(ctx):
    if not _has_astropy(ctx):
        sys.exit(77)
    # The straddling cutout with 3% wind cells: wind cells have no age, and
    # carry none into the stars' columns.
    box, h, a = 35000.0, 0.6774, 2.0 / 3.0
    box_kpc = box * a / h
    p = ctx.path("cutout_ages_wind.hdf5")
    fw.write_tng(p, ctx.galaxy(), box_ckpc_h=box, h=h, a=a, offset_kpc=(box_kpc - 1.5, 0.8, box_kpc - 0.4),
                 wind_fraction=0.03, cutout=True)
    with fw.h5py.File(p, "r") as f:
        sft = f["PartType4/GFM_StellarFormationTime"][...].astype(np.float64)
        w = f["PartType4/Masses"][...].astype(np.float64)
        hd = f["Header"].attrs
        star = sft > 0.0
        ages = _lcdm_ages(sft[star], hd["Time"], hd["HubbleParam"], hd["Omega0"], hd["OmegaLambda"])
    text = ctx.info(p)["text"]
    ctx.check("PartType4/GFM_StellarFormationTime (formation scale factor" in text, "TNG ages read")
    _check_column(ctx, text, "age", ages, w[star], "TNG, wind cells excluded")


def v_fire(ctx):
    if not _has_astropy(ctx):
        sys.exit(77)
    # FIRE-2 (GIZMO, cosmological, no unit attributes, Metallicity (N, 11)):
    # the same galaxy as the native file, and its columns.
    p = ctx.path("snapshot_600.hdf5")
    h, a, om, ol = 0.702, 0.8, 0.272, 0.728
    cols = fw.write_fire(p, ctx.galaxy(), h=h, a=a, omega_m=om, omega_l=ol)
    got = ctx.same_as_native(p, "fire")
    ctx.check("= 1/(1 + Redshift) and Omega0 = 0.272" in got["text"], "cosmological from Time = 1/(1+z)")
    ctx.check("PartType4/Metallicity (mass fraction, column 0 (the total) of 11)" in got["text"],
              "metallicity: column 0 of the (N, 11) dataset")
    w = ctx.galaxy()["mass"]
    _check_column(ctx, got["text"], "age", _lcdm_ages(cols["tform"], a, h, om, ol), w, "FIRE")
    _check_column(ctx, got["text"], "z", cols["metallicity"], w, "FIRE")


def v_ages_gizmo_isolated(ctx):
    # An isolated GIZMO run: StellarFormationTime is a code time (kpc/(km/s)
    # with kpc, km/s, h = 1); with an old disk (PartType2) that has none,
    # the default selection (2 and 4) reads no ages, and says why.
    p = ctx.path("gizmo_isolated.hdf5")
    cols = fw.write_fire(p, ctx.galaxy(), cosmological=False, time=1.2)
    text = ctx.info(p)["text"]
    ctx.check("formation time in code units" in text, "ages from code times")
    w = ctx.galaxy()["mass"]
    _check_column(ctx, text, "age", (1.2 - cols["tform"]) * KPC_PER_KMS_GYR, w, "GIZMO isolated")
    p2 = ctx.path("gizmo_isolated_disk.hdf5")
    cols = fw.write_fire(p2, ctx.galaxy(), cosmological=False, time=1.2, disk_without_ages=True)
    text = ctx.info(p2)["text"]
    ctx.check(re.search(r"ages\s+not read", text) is not None and
              "ages not read: PartType4 has them but PartType2 not" in text,
              "types 2 and 4 selected, only 4 has ages: not read, and why")
    text = ctx.info(p2, "--types", "4")["text"]
    _check_column(ctx, text, "age", (1.2 - cols["tform"]) * KPC_PER_KMS_GYR, w[cols["star"]], "--types 4")


def v_ages_tipsy(ctx):
    p = ctx.path("ages.00100")
    cols = fw.write_tipsy(p, ctx.galaxy(), kpc_unit=2.0, msol_unit=2.325e5, big_endian=True)
    fw.write_changa_param(ctx.path("ages.param"), 2.0, 2.325e5)
    text = ctx.info(p)["text"]
    ctx.check("star tform (code time" in text, "tipsy ages from tform")
    w = ctx.galaxy()["mass"]
    ages = (cols["time"] - cols["tform"]) * cols["time_unit_kpc_per_kms"] * KPC_PER_KMS_GYR
    _check_column(ctx, text, "age", ages, w, "tipsy")
    _check_column(ctx, text, "z", cols["metallicity"], w, "tipsy")
    text = ctx.info(p, "--types", "0,4")["text"]
    ctx.check("ages not read: only star records have tform" in text, "gas selected too: no ages, said so")
    ctx.check(_column_lines(text)["z"] is not None, "gas and stars: metallicities still read")


def v_ages_ramses(ctx):
    for descriptor in (True, False):
        cols = {}
        d = fw.write_ramses(ctx.path("output_0009%d" % descriptor), ctx.galaxy(), number=90 + descriptor,
                            ncpu=2, split=(0.4, 0.6), descriptor=descriptor, columns=cols)
        text = ctx.info(d)["text"]
        tag = "RAMSES %s" % ("descriptor" if descriptor else "pre-2017")
        ctx.check("birth_time (code time" in text, "%s: ages from birth_time" % tag)
        w = ctx.galaxy()["mass"]
        ages = (cols["time"] - cols["birth"]) * cols["unit_t"] / 3.15576e16
        _check_column(ctx, text, "age", ages, w, tag)
        _check_column(ctx, text, "z", cols["metallicity"], w, tag)
    d = fw.write_ramses(ctx.path("output_00095"), ctx.galaxy(), number=95, aexp=0.5, boxlen=600.0)
    text = ctx.info(d)["text"]
    ctx.check("ages not read: a cosmological RAMSES run's birth_time is a conformal time" in text,
              "cosmological RAMSES: ages not converted, and said so")


def v_ages_hostile(ctx):
    # Damaged columns in an EAGLE file: one line naming the dataset, the
    # value and the index; exit 1; nothing read.
    base = ctx.path("eagle_hostile_base.hdf5")
    fw.write_eagle(base, ctx.galaxy())
    cases = [
        ("nan_age", "PartType4/StellarFormationTime", lambda d: d.__setitem__(17, np.nan),
         "PartType4/StellarFormationTime: value nan at index 17: expected a finite formation time"),
        ("future_age", "PartType4/StellarFormationTime", lambda d: d.__setitem__(5, 0.95),
         "PartType4/StellarFormationTime: value 0.95"),
        ("zero_age", "PartType4/StellarFormationTime", lambda d: d.__setitem__(3, 0.0),
         "at index 3: expected a formation scale factor > 0"),
        ("metal_high", "PartType4/SmoothedMetallicity", lambda d: d.__setitem__(9, 1.5),
         "PartType4/SmoothedMetallicity: value 1.5 at index 9: expected a metal mass fraction in [0, 1]"),
        ("metal_nan", "PartType4/SmoothedMetallicity", lambda d: d.__setitem__(0, np.nan),
         "PartType4/SmoothedMetallicity: value nan at index 0"),
    ]
    for tag, name, damage, message in cases:
        p = ctx.path("eagle_%s.hdf5" % tag)
        shutil.copy(base, p)
        with fw.h5py.File(p, "r+") as f:
            damage(f[name])
        e = ctx.run("info", p, expect_ok=False)
        print("  %s: %s" % (tag, e.stderr.strip()))
        ctx.check(e.returncode == 1 and message in e.stderr and e.stderr.count("\n") == 1,
                  "%s: one line naming %s, exit 1" % (tag, name))
    # A column of the wrong length.
    p = ctx.path("eagle_short_metals.hdf5")
    shutil.copy(base, p)
    with fw.h5py.File(p, "r+") as f:
        z = f["PartType4/SmoothedMetallicity"][...]
        del f["PartType4/SmoothedMetallicity"]
        f["PartType4"].create_dataset("SmoothedMetallicity", data=z[:-3])
    e = ctx.run("info", p, expect_ok=False)
    print("  short: " + e.stderr.strip())
    ctx.check(e.returncode == 1 and "PartType4/SmoothedMetallicity: shape (%d): expected (%d)" % (len(z) - 3, len(z))
              in e.stderr, "a metallicity column of the wrong length: one line naming it")


def v_shared_bar_unchanged(ctx):
    # An isolated Gadget-4 run (Time is a time): not cosmological, numbers
    # pinned from main before issue 27 (docs/SNAPSHOTS.md).
    p = "/work/shared/nbody-bar/snapshot_080.hdf5"
    if not os.path.exists(p):
        print("skip: %s not here" % p)
        sys.exit(77)
    got = ctx.info(p)
    ctx.check("cosmology" not in got["text"], "not taken as cosmological")
    for want in SHARED_BAR_INFO:
        ctx.check(want in got["text"], "info line %r" % want)
    w = ctx.omega_p(p, "shared_bar")
    for m, want in SHARED_BAR_OMEGA.items():
        ctx.check(abs(w[m] / want - 1.0) <= 1e-12, "%s Omega_p %.15g == before %.15g" % (m, w[m], want))


# `twmock info /work/shared/nbody-bar/snapshot_080.hdf5` and the campaign of
# Ctx.omega_p on it with main's (89392bd) HDF5 reader, before issue 27:
# numbers that must not move (the same binary otherwise: the same bytes).
SHARED_BAR_INFO = [
    "format            HDF5 (Gadget / GIZMO), 1 file(s)",
    "units             Header unit attributes: 1 code length = 1 kpc, velocity = 1 km/s, mass = 1.0003e+10 Msun",
    "particles         type 1 (dark matter): 120000  [selected]",
    "total mass        4.2512614e+10 Msun",
    "centre            (-0.0501, -0.0695, 0.0053) kpc (shrinking spheres)",
    "systemic velocity (1.783, -1.982, 0.161) km/s",
    "bar (m = 2)       A2 max 0.416 at R = 3.89-4.37 kpc",
]
SHARED_BAR_OMEGA = {"tw_average": 36.5461400508375, "tw_fit": 36.55727173293724}

VARIANTS = {k[2:]: v for k, v in globals().items() if k.startswith("v_")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("variant", nargs="?")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--twmock")
    ap.add_argument("--work")
    args = ap.parse_args()
    if args.list:
        print("\n".join(VARIANTS))
        return 0
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    ctx = Ctx(args)
    print("variant %s" % args.variant)
    VARIANTS[args.variant](ctx)
    if ctx.failures:
        print("%d failure(s)" % len(ctx.failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
