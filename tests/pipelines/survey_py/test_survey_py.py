"""`twmock measure` on survey products written by astropy (survey_writers.py,
which cites the data models), one variant per ctest test
(tests/pipelines/measure.cmake):

    test_survey_py.py --list
    test_survey_py.py VARIANT --twmock BIN --seed BIN --work DIR

The field is the built-in continuity-exact galaxy (survey_py_seed:
mock::GalaxyModel::analytic_maps, Omega_b = 36.3 km/s/kpc by construction,
docs/MODEL.md), laid onto the survey's sky grid by whole-pixel operations.

Two checks on every measurement that should be ok:

- against the truth, 1% of Omega_b (the issue's acceptance bound). With
  v_R = 0 the model's TW integrand is odd in X on every slit (docs/MODEL.md),
  so a slit cut symmetrically about the minor axis -- by the IFU's hexagon, a
  masked star, NaN outside -- still gives Omega_b up to the footprint's
  discretisation (~1e-4): a mask's expected effect is nil here;
- against the same pixels in twmock's own layout (write_twmock_reference,
  the geometry given on the grid, the same errors), REF_TOL = 1e-5 relative,
  and the same status and reason: the survey file differs only by float32
  storage (2^-24 per value: 1.8e-4 km/s on an absolute 3000 km/s, 2e-5 of a
  slit's <V> ~ 10 km/s before the slit's sum averages it down) and by the PA
  and centre passing through the celestial WCS (~1e-7 deg); observed <= 3e-7.
  A wrong mask, centre, PA, binning or Vsys moves Omega_p by >= 1e-2 (the
  issue's failures were 10-700%).

Binned variants (Voronoi bins) are checked against their reference only: a
bin's one velocity at each of its spaxels is not the continuity-exact field,
and the bias it gives is the binning's, not the reader's.
Exit 0 = pass, 1 = fail, 77 = astropy missing (skip).
"""

import argparse
import csv
import os
import shlex
import shutil
import subprocess
import sys

try:
    import numpy as np
    import survey_writers as sw
except ImportError as e:  # astropy or numpy missing: skip
    print("skip: %s" % e)
    sys.exit(77)

OMEGA_B = 36.3
TRUTH_TOL = 0.01
REF_TOL = 1e-5


class Ctx:
    def __init__(self, args):
        self.twmock, self.seed_exe, self.work = args.twmock, args.seed, args.work
        self.failures = []

    def seed(self, spaxel, n, distance, pa_disk, incl=50.0, phi_bar=45.0):
        path = os.path.join(self.work, "seed_%g_%g.fits" % (spaxel, pa_disk))
        subprocess.run([self.seed_exe, path, str(n), str(spaxel), str(distance), str(incl), str(pa_disk),
                        str(phi_bar)], check=True)
        return path

    def measure(self, target, flags):
        out = os.path.join(self.work, "out")
        shutil.rmtree(out, ignore_errors=True)
        cmd = [self.twmock, "measure", target] + shlex.split(flags) + ["--out", out]
        p = subprocess.run(cmd, capture_output=True, text=True)
        rows = {}
        if p.returncode == 0:
            with open(os.path.join(out, "results.csv")) as f:
                rows = {r["method"]: r for r in csv.DictReader(f)}
        print("$ " + " ".join(cmd[1:]))
        for m in ("tw_average", "tw_fit"):
            if m in rows:
                r = rows[m]
                print("  %-10s Omega_p %s  %s %s" % (m, r["omega_p"], r["status"], r["reason"]))
        if p.returncode != 0:
            print("  exit %d: %s" % (p.returncode, p.stderr.strip()))
        return p.returncode, p.stdout, p.stderr, rows

    def check(self, cond, what):
        if not cond:
            self.failures.append(what)
            print("FAILED: " + what)

    def reference(self, flux, vel, good, centre, pa_disk, spaxel, distance, flags, vel_err=None, flux_err=None):
        """The same pixels (and errors) in twmock's own layout, measured."""
        path = os.path.join(self.work, "reference.fits")
        sw.write_twmock_reference(path, flux, vel, good, spaxel, centre, pa_disk, 50.0, distance,
                                  vel_err=vel_err, flux_err=flux_err)
        code, _, err, rows = self.measure(path, flags)
        self.check(code == 0, "reference measurement runs: " + err)
        return rows

    def recovered(self, result, ref_rows=None, truth=True, status=None):
        """Omega_p within TRUTH_TOL of Omega_b and REF_TOL of the reference;
        the status given, else the reference's (the same slits flagged for
        the same reasons), else ok."""
        code, out, err, rows = result
        self.check(code == 0, "exit 0 (got %d: %s)" % (code, err.strip()))
        if code != 0:
            return
        for m in ("tw_average", "tw_fit"):
            r = rows[m]
            om = float(r["omega_p"])
            want = status or (ref_rows[m]["status"] if ref_rows else "ok")
            self.check(r["status"] == want, "%s status %s (got %s: %s)" % (m, want, r["status"], r["reason"]))
            if ref_rows and r["status"] != "ok":
                self.check(r["reason"] == ref_rows[m]["reason"], "%s reason as the reference's" % m)
            if truth:
                self.check(abs(om / OMEGA_B - 1) < TRUTH_TOL,
                           "%s Omega_p %.4f within %g of %g" % (m, om, TRUTH_TOL, OMEGA_B))
            if ref_rows:
                ref = float(ref_rows[m]["omega_p"])
                print("  %-10s relative to the reference: %.2e" % (m, om / ref - 1))
                self.check(abs(om / ref - 1) < REF_TOL,
                           "%s Omega_p %.6f equals the twmock-layout reference %.6f to %g" % (m, om, ref, REF_TOL))

    def error(self, result, *words):
        code, out, err, rows = result
        self.check(code == 1 and not rows, "exit 1 and no results (got %d)" % code)
        self.check(len(err.strip().splitlines()) == 1, "one line on stderr")
        for w in words:
            self.check(w in err, "the message names %r" % w)


def pa_disk_of(phi):
    """PA_disk (conventions.hpp) of the receding axis at grid angle phi (deg from +x, ccw)."""
    return (90.0 - phi + 180.0) % 360.0 - 180.0


def column(rows, col, m="tw_average"):
    return float(rows[m][col])


def check_vsys(ctx, result, ref_rows, offset):
    """vsys_file_kms is the offset written plus what the TW fit finds on the
    reference (the same pixels at rest), to 0.01 km/s (float32 velocities of
    ~3000 km/s are stored to 2e-4 km/s)."""
    if result[3] and ref_rows:
        v, ref = column(result[3], "vsys_file_kms"), column(ref_rows, "vsys_file_kms")
        ctx.check(abs(v - offset - ref) < 0.01, "vsys_file_kms %.4f is %g + the reference's %.4f" % (v, offset, ref))


# ---- MaNGA DAP ----------------------------------------------------------------

MANGA = dict(spaxel=0.5, n=81, distance=80.0)
ONE_LINER = "--incl 50 --distance 80"


def dap(ctx, pa=30.0, rotation=0.0, offset=(0, 0), window=(45, 45), star=None, **kw):
    """A DAP MAPS file (hexagonal bundle of radius 20 spaxels) and its field."""
    seed = ctx.seed(MANGA["spaxel"], MANGA["n"], MANGA["distance"], pa)
    field, phi = sw.twmock_to_sky(seed, window=window, centre_offset=offset, rotation_deg=rotation)
    if star is not None:
        star = sw.cut_star(field, *star)
    path = os.path.join(ctx.work, "manga-8138-12704-MAPS-HYB10-MILESHC-MASTARHC2.fits")
    written = sw.write_dap_maps(path, field, star=star, hexagon_radius=20, **kw)
    return path, field, phi, written


def dap_reference(ctx, field, phi, written, flags, vel_offset=0.0):
    # write_dap_maps' defaults: 5 km/s velocity errors, flux S/N 30.
    return ctx.reference(written["flux"], written["vel"] - vel_offset, written["good"], field.centre,
                         pa_disk_of(phi), field.spaxel, MANGA["distance"], flags,
                         vel_err=np.full(field.shape, 5.0), flux_err=written["flux"] / 30.0)


def sky_pa(field, phi):
    """--pa: the sky PA (North through East, at the nucleus) astropy gives the receding axis."""
    return " --pa %.6f" % field.sky_pa_of_grid_angle(phi)


def v_dap_clean(ctx):
    path, field, phi, w = dap(ctx)
    r = ctx.measure(path, ONE_LINER + sky_pa(field, phi))
    ctx.recovered(r, dap_reference(ctx, field, phi, w, ONE_LINER + " --slit-width 2spx"))
    rows = r[3]
    if rows:
        ctx.check(abs(column(rows, "pa_sky_deg") - 30.0) < 1e-3, "pa_sky_deg 30")
        ctx.check(abs(column(rows, "pa_disk_deg") + 30.0) < 1e-3, "pa_disk_deg -30 (North up, East left)")
        ctx.check("width 1\" (2 spaxels)" in r[1], "default slit 2 whole 0.5\" spaxels")


def v_dap_pa_not_kinematic(ctx):
    # The receding half at PA 30; PA 210 names the approaching half: the sign
    # of Omega_p flips (the convention is pinned by this).
    # Every row is flagged: the velocity field's receding half is 180 deg away.
    path, field, phi, w = dap(ctx)
    code, out, err, rows = ctx.measure(path, ONE_LINER + " --pa 210")
    ctx.check(code == 0, "exit 0")
    for m in rows and ("tw_average", "tw_fit"):
        om = float(rows[m]["omega_p"])
        ctx.check(abs(om / -OMEGA_B - 1) < TRUTH_TOL, "Omega_p %.4f is -Omega_b" % om)
        ctx.check(rows[m]["status"] == "flagged" and "approaching half" in rows[m]["reason"],
                  "%s flagged: the approaching half" % m)
    # The minor axis (PA 120; before the check: -312 +- 110 km/s/kpc, ok).
    code, out, err, rows = ctx.measure(path, ONE_LINER + " --pa 120")
    for m in rows and ("tw_average", "tw_fit"):
        ctx.check(rows[m]["status"] == "flagged" and "receding half" in rows[m]["reason"],
                  "%s flagged: PA 90 deg from the kinematic axis" % m)


def v_dap_star_masked(ctx):
    # A foreground star 5 spaxels from the nucleus, radius 2, FORESTAR | DONOTUSE.
    # The slits through it are cut at the star on both sides of the minor
    # axis and flagged as the reference's are (the same masked spaxels).
    # Two inner slits are cut to almost nothing on both sides (0.01 and 0.1
    # kpc of 10): their Omega_p carries no information and moves with the
    # last digit of Xc, so neither the truth nor the reference bounds TW
    # averaging here. What must hold: every row flagged for the truncated
    # slits, its error bar covering the truth (2 sigma), and TW fitting,
    # which weights slits by their lever arm, still within 1% of Omega_b.
    path, field, phi, w = dap(ctx, star=(field_x(0) + 5, field_y(0) + 3, 2.0))
    r = ctx.measure(path, ONE_LINER + " --pa 30")
    code, out, err, rows = r
    ctx.check(code == 0, "exit 0 (got %d: %s)" % (code, err.strip()))
    for m in ("tw_average", "tw_fit"):
        row = rows.get(m, {})
        om, oe = float(row.get("omega_p") or "nan"), float(row.get("omega_err") or "nan")
        ctx.check(row.get("status") == "flagged" and "truncated_slit" in row.get("reason", ""),
                  "%s flagged for the truncated slits (got %s: %s)" % (m, row.get("status"), row.get("reason")))
        ctx.check(abs(om - OMEGA_B) <= 2.0 * oe, "%s Omega_p %.3f +- %.3f covers %g at 2 sigma" % (m, om, oe, OMEGA_B))
    om = float(rows.get("tw_fit", {}).get("omega_p") or "nan")
    ctx.check(abs(om / OMEGA_B - 1) < TRUTH_TOL, "tw_fit Omega_p %.4f within %g of %g" % (om, TRUTH_TOL, OMEGA_B))
    ctx.check("masked by STELLAR_VEL_MASK" in out, "the masked count is printed")


def v_dap_star_unmasked(ctx):
    # The same star without its mask bits: a wrong answer (the check above can fail).
    path, field, phi, w = dap(ctx, star=(field_x(0) + 5, field_y(0) + 3, 2.0), star_in_mask=False)
    code, out, err, rows = ctx.measure(path, ONE_LINER + " --pa 30")
    ctx.check(code == 0, "exit 0")
    if rows:
        om = column(rows, "omega_p")
        ctx.check(abs(om / OMEGA_B - 1) > 0.1, "an unmasked star is not the galaxy: Omega_p %.3f" % om)


def field_x(dx):
    return 22 + dx  # the 45 x 45 window's reference pixel, 0-based


def field_y(dy):
    return 22 + dy


def v_dap_vel_offset_25(ctx):
    path, field, phi, w = dap(ctx, vel_offset=25.0)
    r = ctx.measure(path, ONE_LINER + " --pa 30")
    ref = dap_reference(ctx, field, phi, w, ONE_LINER + " --slit-width 2spx", 25.0)
    ctx.recovered(r, ref)
    check_vsys(ctx, r, ref, 25.0)


def v_dap_vel_absolute_3000(ctx):
    # Absolute velocities (SCINPVEL 0, V = cz + v).
    path, field, phi, w = dap(ctx, vel_offset=3000.0, scinpvel=0.0)
    r = ctx.measure(path, ONE_LINER + " --pa 30")
    ref = dap_reference(ctx, field, phi, w, ONE_LINER + " --slit-width 2spx", 3000.0)
    ctx.recovered(r, ref)
    check_vsys(ctx, r, ref, 3000.0)
    # --vsys the user gives: near the truth it is refined; far off it is an error.
    ctx.recovered(ctx.measure(path, ONE_LINER + " --pa 30 --vsys 3003"))
    ctx.error(ctx.measure(path, ONE_LINER + " --pa 30 --vsys 2950"), "--vsys")


def v_dap_nucleus_off_reference(ctx):
    # The nucleus 6 spaxels from the WCS reference pixel (IFU centre):
    # OBJRA/OBJDEC and SPX_SKYCOO give it.
    path, field, phi, w = dap(ctx, offset=(6, -4), window=(57, 57))
    r = ctx.measure(path, ONE_LINER + sky_pa(field, phi))
    ctx.recovered(r, dap_reference(ctx, field, phi, w, ONE_LINER + " --slit-width 2spx"))
    if r[3]:
        ctx.check(abs(column(r[3], "centre_x_pix") - field.centre[0]) < 1e-3 and
                  abs(column(r[3], "centre_y_pix") - field.centre[1]) < 1e-3,
                  "centre at the nucleus %s" % (field.centre,))


def v_dap_pa150_rotated(ctx):
    # The field rotated 25 deg on the sky (CD matrix), PA 150 deg: the sky PA
    # that astropy gives for the receding axis on the rotated grid.
    path, field, phi, w = dap(ctx, pa=150.0, rotation=25.0)
    r = ctx.measure(path, ONE_LINER + sky_pa(field, phi))
    ctx.recovered(r, dap_reference(ctx, field, phi, w, ONE_LINER + " --slit-width 2spx"))
    if r[3]:
        ctx.check(abs(column(r[3], "pa_disk_deg") - pa_disk_of(phi)) < 1e-3,
                  "pa_disk_deg %.3f on the grid" % pa_disk_of(phi))


def v_dap_ivar(ctx):
    # STELLAR_VEL_IVAR and SPX_MFLUX_IVAR are inverse variances (HDUCLAS3
    # INVMSE): read as such, the Monte Carlo error from 5 km/s velocity errors
    # is small and finite; read as sigma (1/25 km/s) it would be ~0.
    path, field, phi, w = dap(ctx)
    r = ctx.measure(path, ONE_LINER + " --pa 30 --monte-carlo 40 --seed 3")
    ctx.recovered(r)
    if r[3]:
        e = column(r[3], "omega_err_monte_carlo")
        ctx.check(0.01 < e < 3.0, "Monte Carlo error %.4f from 5 km/s errors" % e)
    # The same maps named as a user layout: an _IVAR extension is never sigma.
    user = ("--layout user --flux-ext SPX_MFLUX --vel-ext STELLAR_VEL --vel-err-ext STELLAR_VEL_IVAR "
            "--flux-err-ext SPX_MFLUX_IVAR --sigma-ext STELLAR_SIGMA --mask-ext '' --centre-pix %g,%g --pa 30 "
            % field.centre)
    ru = ctx.measure(path, ONE_LINER + " " + user + "--monte-carlo 40 --seed 3")
    if ru[0] == 0:
        ctx.check(abs(column(ru[3], "omega_err_monte_carlo") / column(r[3], "omega_err_monte_carlo") - 1) < 0.5,
                  "user layout: the same error bar")
    # Without the _IVAR extensions the file is not the data model: an error.
    path2, *_ = dap(ctx, with_ivar=False)
    ctx.error(ctx.measure(path2, ONE_LINER + " --pa 30"), "STELLAR_VEL_IVAR")


def v_dap_skycoo_contradicts_wcs(ctx):
    # SPX_SKYCOO turned by 25 deg against the header WCS: the file contradicts itself.
    path, *_ = dap(ctx, skycoo_rotation_deg=25.0)
    ctx.error(ctx.measure(path, ONE_LINER + " --pa 30"), "SPX_SKYCOO")


def v_dap_voronoi(ctx):
    # HYB10: stellar kinematics on 3 x 3 bins beyond 6 spaxels of the nucleus.
    seed = ctx.seed(MANGA["spaxel"], MANGA["n"], MANGA["distance"], 30.0)
    field, phi = sw.twmock_to_sky(seed, window=(45, 45))
    bins = sw.voronoi_like_bins(field, 6.0)
    path = os.path.join(ctx.work, "manga-binned-MAPS.fits")
    w = sw.write_dap_maps(path, field, hexagon_radius=20, bins=bins)
    r = ctx.measure(path, ONE_LINER + " --pa 30")
    ctx.recovered(r, dap_reference(ctx, field, phi, w, ONE_LINER + " --slit-width 2spx"), truth=False)


def v_dap_gas(ctx):
    # Emission lines by name: EMLINE_GVEL channel Ha-6564, on spaxels (BINID channel 3).
    path, field, phi, w = dap(ctx)
    r = ctx.measure(path, ONE_LINER + " --pa 30 --line Ha-6564")
    ctx.recovered(r)
    ctx.error(ctx.measure(path, ONE_LINER + " --pa 30 --line Ha-6563"), "Ha-6564")


# ---- nGIST --------------------------------------------------------------------

MUSE = dict(spaxel=0.2, n=121, distance=100.0)
MUSE_FLAGS = "--incl 50 --distance 100"


def ngist(ctx, pa=90.0, bins=False, **kw):
    seed = ctx.seed(MUSE["spaxel"], MUSE["n"], MUSE["distance"], pa)
    field, phi = sw.twmock_to_sky(seed, window=(81, 81), centre_offset=(3, -3))
    b = sw.voronoi_like_bins(field, 10.0) if bins else None
    run = os.path.join(ctx.work, "NGC0000")
    shutil.rmtree(run, ignore_errors=True)
    w = sw.write_ngist_run(run, "NGC0000", field, bins=b, **kw)
    return run, field, phi, w


def ngist_reference(ctx, field, phi, w, flags, vel_offset=0.0):
    ids = w["ids"]
    vel = np.where(ids >= 0, w["vbin"][np.maximum(ids, 0)] - vel_offset, 0.0)
    # write_ngist_run's default FORM_ERR_V (5 km/s); nGIST has no flux error.
    return ctx.reference(field.flux, vel, ids >= 0, field.centre, pa_disk_of(phi), field.spaxel,
                         MUSE["distance"], flags, vel_err=np.full(field.shape, 5.0))


def v_ngist_tables(ctx):
    # Bin tables through a shuffled BIN_ID, an integer centre (ORIGIN),
    # PA 90 (rows along X_grid) and the default 6-spaxel (1.2") slits.
    run, field, phi, w = ngist(ctx, shuffle_seed=7, vel_offset=4.0)
    ref = ngist_reference(ctx, field, phi, w, MUSE_FLAGS + " --slit-width 6spx", 4.0)
    for target in (run, os.path.join(run, "NGC0000_kin.fits"), os.path.join(run, "NGC0000_table.fits")):
        r = ctx.measure(target, MUSE_FLAGS + sky_pa(field, phi))
        ctx.recovered(r, ref)
        ctx.check("width 1.2\" (6 spaxels)" in r[1], "default slit 6 whole 0.2\" spaxels")


def v_ngist_maps_nan(ctx):
    # The _KIN_maps.fits images, NaN outside the bins, the centre from the table beside them.
    run, field, phi, w = ngist(ctx, vel_offset=4.0)
    ref = ngist_reference(ctx, field, phi, w, MUSE_FLAGS + " --slit-width 6spx", 4.0)
    maps = os.path.join(run, "NGC0000_KIN_maps.fits")
    ctx.recovered(ctx.measure(maps, MUSE_FLAGS + sky_pa(field, phi)), ref)
    os.remove(os.path.join(run, "NGC0000_table.fits"))
    ctx.error(ctx.measure(maps, MUSE_FLAGS + sky_pa(field, phi)), "--centre")
    ctx.recovered(ctx.measure(maps, MUSE_FLAGS + sky_pa(field, phi) + " --centre-pix %g,%g" % field.centre), ref)


def v_ngist_voronoi(ctx):
    # Voronoi-like bins (3 x 3 beyond 10 spaxels), shuffled ids, PA 30.
    run, field, phi, w = ngist(ctx, pa=30.0, bins=True, shuffle_seed=11)
    ref = ngist_reference(ctx, field, phi, w, MUSE_FLAGS + " --slit-width 6spx")
    ctx.recovered(ctx.measure(run, MUSE_FLAGS + sky_pa(field, phi)), ref, truth=False)
    ctx.recovered(ctx.measure(os.path.join(run, "NGC0000_KIN_maps.fits"), MUSE_FLAGS + sky_pa(field, phi)), ref,
                  truth=False)


def v_ngist_voronoi_bias(ctx):
    # Where a binned nGIST case's offset from Omega_b comes from: the reader,
    # or the binning (docs/BINNING.md)? Large bins (5 x 5 spaxels, 1" beyond
    # 1.2" of the nucleus) give a bias of several per cent. The survey files
    # give the Omega_p of the same binned pixels in twmock's layout (REF_TOL:
    # the reader adds nothing), and the same field unbinned in twmock's layout
    # gives Omega_b (TRUTH_TOL): the whole offset is the bins'.
    seed = ctx.seed(MUSE["spaxel"], MUSE["n"], MUSE["distance"], 30.0)
    field, phi = sw.twmock_to_sky(seed, window=(81, 81), centre_offset=(3, -3))
    bins = sw.voronoi_like_bins(field, 6.0, block=5)
    run = os.path.join(ctx.work, "NGC0000")
    shutil.rmtree(run, ignore_errors=True)
    w = sw.write_ngist_run(run, "NGC0000", field, bins=bins, shuffle_seed=5)
    flags = MUSE_FLAGS + " --slit-width 6spx"
    binned = ngist_reference(ctx, field, phi, w, flags)
    r = ctx.measure(run, MUSE_FLAGS + sky_pa(field, phi))
    ctx.recovered(r, binned, truth=False)
    unbinned = ctx.reference(field.flux, field.vel, field.valid & (field.flux > 0), field.centre, pa_disk_of(phi),
                             field.spaxel, MUSE["distance"], flags, vel_err=np.full(field.shape, 5.0))
    for m in ("tw_average", "tw_fit"):
        if m in unbinned and m in binned:
            om, ob = float(unbinned[m]["omega_p"]), float(binned[m]["omega_p"])
            print("  %-10s unbinned %+.2f%%, binned %+.2f%% of Omega_b" % (m, 100 * (om / OMEGA_B - 1),
                                                                          100 * (ob / OMEGA_B - 1)))
            ctx.check(abs(om / OMEGA_B - 1) < TRUTH_TOL, "%s unbinned within %g of Omega_b" % (m, TRUTH_TOL))


def v_ngist_minus_zero(ctx):
    # Spaxels outside the bins store -(nearest bin) in an integer BIN_ID, so
    # next to bin 0 they read 0 (voronoi.py save_table). Without _mask.fits
    # the reader sees more rows in bin 0 than its NSPAX: the _KIN_maps.fits
    # (NaN outside) tell them apart, else it is an error naming the files.
    seed = ctx.seed(MUSE["spaxel"], MUSE["n"], MUSE["distance"], 90.0)
    field, phi = sw.twmock_to_sky(seed, window=(81, 81), centre_offset=(3, -3))
    outside = np.zeros(field.shape, bool)
    outside[0, 1:6] = True  # bin 0 is spaxel (0, 0); (1, 0) is nearest to it
    run = os.path.join(ctx.work, "NGC0000")
    shutil.rmtree(run, ignore_errors=True)
    w = sw.write_ngist_run(run, "NGC0000", field, outside=outside)
    os.remove(os.path.join(run, "NGC0000_mask.fits"))
    ref = ngist_reference(ctx, field, phi, w, MUSE_FLAGS + " --slit-width 6spx")
    r = ctx.measure(run, MUSE_FLAGS + sky_pa(field, phi))
    ctx.recovered(r, ref)
    ctx.check("BIN_ID 0 holds 2 spaxels but NSPAX says 1" in r[1], "the -0 spaxel found and named")
    ctx.check(r[3] and column(r[3], "n_masked") == np.count_nonzero(w["ids"] < 0), "masked as the reference")
    for leaf in ("NGC0000_KIN_maps.fits", "NGC0000_SPATIAL_BINNING_maps.fits"):
        os.remove(os.path.join(run, leaf))
    ctx.error(ctx.measure(run, MUSE_FLAGS + sky_pa(field, phi)), "_mask.fits", "NSPAX")


def v_ngist_table_without_wcs(ctx):
    # A _table.fits without its WCS HDU (HDU 3): --pa is placed through the
    # WCS of the _KIN_maps.fits beside it (the same cube grid); without the
    # maps it is an error naming --pa-grid.
    run, field, phi, w = ngist(ctx, vel_offset=4.0, drop_wcs_hdu=True)
    ref = ngist_reference(ctx, field, phi, w, MUSE_FLAGS + " --slit-width 6spx", 4.0)
    r = ctx.measure(run, MUSE_FLAGS + sky_pa(field, phi))
    ctx.recovered(r, ref)
    ctx.check("celestial WCS from NGC0000_KIN_maps.fits" in r[1], "the WCS read from _KIN_maps.fits")
    for leaf in ("NGC0000_KIN_maps.fits", "NGC0000_SPATIAL_BINNING_maps.fits"):
        os.remove(os.path.join(run, leaf))
    ctx.error(ctx.measure(run, MUSE_FLAGS + sky_pa(field, phi)), "--pa-grid")


# ---- PHANGS-MUSE --------------------------------------------------------------

def phangs(ctx, pa=150.0, rotation=-40.0, **kw):
    seed = ctx.seed(MUSE["spaxel"], MUSE["n"], MUSE["distance"], pa)
    field, phi = sw.twmock_to_sky(seed, window=(81, 81), centre_offset=(-4, 5), rotation_deg=rotation,
                                  ra=40.1, dec=-0.5)
    yy, xx = np.indices(field.shape)
    outside = np.hypot(xx - 40, yy - 40) > 38  # the mosaic's edge: NaN
    path = os.path.join(ctx.work, "NGC0000_MAPS.fits")
    sw.write_phangs_maps(path, field, nan_outside=outside, **kw)
    ra, dec = field.centre_sky()
    flags = MUSE_FLAGS + " --pa %.6f --centre %.10f,%.10f" % (field.sky_pa_of_grid_angle(phi), ra, dec)
    good = field.valid & (field.flux > 0) & ~outside
    return path, field, phi, flags, good


def v_phangs_absolute_rotated(ctx):
    # Absolute velocities (+3000 km/s), a mosaic rotated -40 deg, NaN outside,
    # the centre given on the sky, BIN_ID with NaN outside.
    path, field, phi, flags, good = phangs(ctx, vsys=3000.0)
    # write_phangs_maps' default FORM_ERR_V_STARS (4 km/s); no stellar flux error.
    ref = ctx.reference(field.flux, field.vel, good, field.centre, pa_disk_of(phi), field.spaxel,
                        MUSE["distance"], MUSE_FLAGS + " --slit-width 6spx", vel_err=np.full(field.shape, 4.0))
    r = ctx.measure(path, flags)
    ctx.recovered(r, ref)
    check_vsys(ctx, r, ref, 3000.0)
    ctx.recovered(ctx.measure(path, flags + " --line HA6562"), ref)
    ctx.error(ctx.measure(path, MUSE_FLAGS + " --pa 150"), "--centre")


def v_phangs_dr1_no_flux(ctx):
    # The public DR1 MAPS: no stellar FLUX image. Stellar TW cannot weight by
    # light: an error naming what to add; the gas still measures.
    path, field, phi, flags, good = phangs(ctx, vsys=3000.0, with_flux=False)
    ctx.error(ctx.measure(path, flags), "FLUX")
    ctx.recovered(ctx.measure(path, flags + " --line HA6562"))


def v_phangs_voronoi(ctx):
    seed = ctx.seed(MUSE["spaxel"], MUSE["n"], MUSE["distance"], 150.0)
    field, phi = sw.twmock_to_sky(seed, window=(81, 81), rotation_deg=-40.0)
    ids, vbin = sw.voronoi_like_bins(field, 10.0)
    path = os.path.join(ctx.work, "NGC0000_MAPS.fits")
    sw.write_phangs_maps(path, field, vsys=1500.0, bins=(ids.astype(float), vbin))
    good = field.valid & (field.flux > 0)
    ref = ctx.reference(field.flux, vbin, good, field.centre, pa_disk_of(phi), field.spaxel,
                        MUSE["distance"], MUSE_FLAGS + " --slit-width 6spx", vel_err=np.full(field.shape, 4.0))
    ra, dec = field.centre_sky()
    r = ctx.measure(path, MUSE_FLAGS + " --pa %.6f --centre %.10f,%.10f" % (field.sky_pa_of_grid_angle(phi), ra, dec))
    ctx.recovered(r, ref, truth=False)


VARIANTS = {k[2:]: v for k, v in sorted(globals().items()) if k.startswith("v_")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("variant", nargs="?")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--twmock")
    ap.add_argument("--seed")
    ap.add_argument("--work")
    args = ap.parse_args()
    if args.list:
        print("\n".join(VARIANTS))
        return 0
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    ctx = Ctx(args)
    VARIANTS[args.variant](ctx)
    if ctx.failures:
        print("%d check(s) failed in %s" % (len(ctx.failures), args.variant))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
