"""A mock written in the survey layouts (observation.output_layout: manga_dap,
gist) read back by the rules of the layouts' own data models, with astropy
and numpy only (not twmock's reader), and measured by `twmock measure`:

    test_mock_layouts.py --twmock BIN --work DIR

One built-in-galaxy view with map noise (FLUX_ERR, VEL_ERR) is run three
times, once per layout; the maps are the same (the layout is an output key:
it enters neither the noise seed nor the map). Checks:

- MaNGA DAP MAPS (DR17 data model, sdss/mangadap 3.1.2 docs/datamodel.rst,
  "DAP MAPS file" and "HDUCLASS"; docs/tables/dapmapsbitmask.rst): the
  extensions by name, float32 maps and int32 masks, HDUCLASS = SDSS with
  HDUCLAS2 DATA / ERROR / QUALITY naming each other in ERRDATA / QUALDATA /
  SCIDATA, HDUCLAS3 INVMSE, BUNIT km/s and (km/s)^{-2}; the celestial WCS
  with East to the left (RA falls with x) putting OBJRA/OBJDEC on the
  galaxy's pixel; SPX_SKYCOO zero there, +x toward +RA. Read by those rules
  -- STELLAR_VEL where bit 30 (DONOTUSE) of STELLAR_VEL_MASK is clear,
  sigma = 1/sqrt(STELLAR_VEL_IVAR), BINID channel 1 >= 0 -- the maps equal
  the twmock-layout mock's, mirrored in x, to float32 storage (the data
  model's type: 2^-24 relative).
- nGIST (geckos-survey/gist-geckos: spatialBinning/voronoi.py save_table,
  readData/MUSE_WFM.py): _table.fits with PIXSIZE and TABLE (one row per
  spaxel, x fastest, X = (pixel - ORIGIN) * PIXSIZE, BIN_ID < 0 outside),
  the WCS in HDU 3; _KIN_maps.fits with V and FORM_ERR_V, NaN outside the
  bins: the same maps (doubles: exactly).
- `twmock measure` tells each file's layout from its content (not twmock's
  own) and gives the twmock-layout file's Omega_p to 1e-6 relative for
  tw_average and tw_fit, with the same status (the DAP's float32 storage
  moves a slit's <V> by ~1e-7 relative; a wrong flip, centre or PA moves
  Omega_p by > 1e-2). The survey layouts carry no bar angle: --phi-bar
  gives them the one the twmock layout's PHIBAR card gives (a bar angle
  measured from the map instead moved Omega_p by 2e-3 through the inner
  slits and the Xc/Vsys fit).
Exit 0 = pass, 1 = fail, 77 = astropy missing (skip).
"""

import argparse
import csv
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
    from astropy.io import fits
    from astropy.wcs import WCS
except ImportError as e:
    print("skip: %s" % e)
    sys.exit(77)

DONOTUSE = 1 << 30
RA, DEC = 150.25, 2.5

CONFIG = """
model: {n_particles: 200000}
view: {phi_bar: 30, incl: 50}
observation:
  distance_mpc: 100
  spaxel_arcsec: 0.4
  psf: {type: gaussian, fwhm_arcsec: 1.5}
  noise: {enabled: true, velocity_noise_kms: 5}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
  uncertainty: {omega_err: monte_carlo}
output: {maps: true, ra_deg: %r, dec_deg: %r}
""" % (RA, DEC)

failures = []


def check(cond, what):
    print(("ok: " if cond else "FAILED: ") + what)
    if not cond:
        failures.append(what)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    print("$ " + " ".join(cmd[1:]))
    if p.returncode != 0:
        print(p.stdout + p.stderr)
    return p


def measure(twmock, work, name, target, flags):
    out = os.path.join(work, "measure_" + name)
    p = run([twmock, "measure", target] + flags + ["--out", out])
    check(p.returncode == 0, "%s: twmock measure exits 0" % name)
    if p.returncode != 0:
        return p.stdout, {}
    with open(os.path.join(out, "results.csv")) as f:
        rows = {r["method"]: r for r in csv.DictReader(f)}
    for m in ("tw_average", "tw_fit"):
        r = rows[m]
        print("  %-10s Omega_p %s %s %s" % (m, r["omega_p"], r["status"], r["reason"]))
    return p.stdout, rows


def read_twmock(path):
    with fits.open(path) as f:
        h = f["VEL"].header
        return dict(flux=f["FLUX"].data.astype(float), vel=f["VEL"].data.astype(float),
                    vel_err=f["VEL_ERR"].data.astype(float), flux_err=f["FLUX_ERR"].data.astype(float),
                    valid=f["MASK"].data == 0, incl=h["INCL"], pa=h["PA"], phi_bar=h["PHIBAR"], distance=h["DISTMPC"],
                    spaxel=h["SPAXSIZE"], centre=(h["CRPIX1"] - 1.0, h["CRPIX2"] - 1.0))


def mirrored(a):
    return a[:, ::-1]


def check_dap(path, ref):
    with fits.open(path) as f:
        names = [h.name for h in f]
        for ext in ("SPX_SKYCOO", "SPX_MFLUX", "SPX_MFLUX_IVAR", "BINID", "STELLAR_VEL", "STELLAR_VEL_IVAR",
                    "STELLAR_VEL_MASK"):
            check(ext in names, "DAP: extension %s" % ext)
        p = f[0].header
        check(p.get("DAPFRMT") == "MAPS", "DAP: DAPFRMT = MAPS")
        vel_h, ivar_h, mask_h = f["STELLAR_VEL"].header, f["STELLAR_VEL_IVAR"].header, f["STELLAR_VEL_MASK"].header
        check(vel_h["HDUCLASS"] == "SDSS" and vel_h["HDUCLAS2"] == "DATA" and vel_h["ERRDATA"] == "STELLAR_VEL_IVAR"
              and vel_h["QUALDATA"] == "STELLAR_VEL_MASK", "DAP: STELLAR_VEL HDUCLASS/ERRDATA/QUALDATA")
        check(ivar_h["HDUCLAS2"] == "ERROR" and ivar_h["HDUCLAS3"] == "INVMSE" and ivar_h["SCIDATA"] == "STELLAR_VEL",
              "DAP: STELLAR_VEL_IVAR is HDUCLAS2 ERROR, HDUCLAS3 INVMSE")
        check(mask_h["HDUCLAS2"] == "QUALITY" and mask_h["HDUCLAS3"] == "FLAG32BIT", "DAP: mask FLAG32BIT")
        check(vel_h["BUNIT"] == "km/s" and ivar_h["BUNIT"] == "(km/s)^{-2}", "DAP: BUNIT km/s, (km/s)^{-2}")
        check(f["STELLAR_VEL"].data.dtype == np.dtype(">f4") and f["STELLAR_VEL_MASK"].data.dtype == np.dtype(">i4"),
              "DAP: float32 maps, int32 masks")
        check(f["BINID"].data.shape[0] == 5 and f["BINID"].header["C02"] == "STELLAR_CONTINUA",
              "DAP: BINID in 5 named channels")
        w = WCS(vel_h)
        check(vel_h["CD1_1"] < 0 and vel_h["CD2_2"] > 0, "DAP: CD1_1 < 0 (East left), CD2_2 > 0 (North up)")
        x, y = w.world_to_pixel_values(p["OBJRA"], p["OBJDEC"])
        cx = ref["flux"].shape[1] - 1 - ref["centre"][0]
        check(abs(x - cx) < 1e-6 and abs(y - ref["centre"][1]) < 1e-6,
              "DAP: OBJRA/OBJDEC at the galaxy's (mirrored) pixel (%.6f, %.6f)" % (x, y))
        ra0, _ = w.pixel_to_world_values(cx, y)
        ra1, _ = w.pixel_to_world_values(cx + 1, y)
        check(ra1 < ra0, "DAP: RA falls along +x (East left)")
        sky = f["SPX_SKYCOO"].data
        iy, ix = int(round(ref["centre"][1])), int(round(cx))
        check(abs(sky[0, iy, ix]) < 0.5 * ref["spaxel"] and sky[0, iy, ix + 1] < sky[0, iy, ix],
              "DAP: SPX_SKYCOO ~0 at the centre, +x toward +RA")
        # The data model's rules.
        good = (f["STELLAR_VEL_MASK"].data & DONOTUSE) == 0
        good &= f["BINID"].data[1] >= 0
        ivar = f["STELLAR_VEL_IVAR"].data.astype(float)
        good &= ivar > 0
        vel = f["STELLAR_VEL"].data.astype(float)
        flux = f["SPX_MFLUX"].data.astype(float)
        fivar = f["SPX_MFLUX_IVAR"].data.astype(float)
    valid = mirrored(ref["valid"])
    check(np.array_equal(good, valid), "DAP: DONOTUSE, BINID >= 0 and IVAR > 0 mask exactly the mock's MASK")
    f32 = lambda a: np.float32(a).astype(float)
    check(np.array_equal(vel[good], f32(mirrored(ref["vel"]))[good]), "DAP: STELLAR_VEL = the mock's VEL (float32)")
    check(np.array_equal(flux[good], f32(mirrored(ref["flux"]))[good]), "DAP: SPX_MFLUX = the mock's FLUX (float32)")
    sig = 1.0 / np.sqrt(ivar[good])
    check(np.allclose(sig, mirrored(ref["vel_err"])[good], rtol=3e-7, atol=0),
          "DAP: 1/sqrt(STELLAR_VEL_IVAR) = the mock's VEL_ERR (float32)")
    check(np.allclose(1.0 / np.sqrt(fivar[good]), mirrored(ref["flux_err"])[good], rtol=3e-7, atol=0),
          "DAP: 1/sqrt(SPX_MFLUX_IVAR) = the mock's FLUX_ERR (float32)")


def check_gist(table_path, maps_path, ref):
    with fits.open(table_path) as f:
        pix = f[0].header["PIXSIZE"]
        t = f["TABLE"].data
        w = WCS(f[2].header)
    ny, nx = ref["flux"].shape
    check(abs(pix - ref["spaxel"]) < 1e-12 and len(t) == nx * ny, "GIST: PIXSIZE and one row per spaxel")
    ix = np.rint((t["X"] - t["X"].min()) / pix).astype(int)
    iy = np.rint((t["Y"] - t["Y"].min()) / pix).astype(int)
    check(np.array_equal(iy * nx + ix, np.arange(nx * ny)), "GIST: rows x fastest")
    # ORIGIN: where X = Y = 0.
    ox, oy = -t["X"].min() / pix, -t["Y"].min() / pix
    cx = nx - 1 - ref["centre"][0]
    check(abs(ox - cx) < 1e-9 and abs(oy - ref["centre"][1]) < 1e-9, "GIST: X = Y = 0 at the galaxy")
    ra, dec = w.pixel_to_world_values(cx, ref["centre"][1])
    check(abs(ra - RA) < 1e-9 and abs(dec - DEC) < 1e-9 and w.wcs.cdelt[0] * w.wcs.pc[0, 0] < 0,
          "GIST: the cube's WCS (HDU 3): the galaxy at RA, Dec; East left")
    binid = t["BIN_ID"].reshape(ny, nx)
    flux = t["FLUX"].reshape(ny, nx)
    with fits.open(maps_path) as f:
        v = f["V"].data
        e = f["FORM_ERR_V"].data
    good = np.isfinite(v) & (binid >= 0)
    valid = mirrored(ref["valid"])
    check(np.array_equal(good, valid), "GIST: NaN in V and BIN_ID < 0 mask exactly the mock's MASK")
    check(np.array_equal(v[good], mirrored(ref["vel"])[good]), "GIST: V = the mock's VEL")
    check(np.array_equal(e[good], mirrored(ref["vel_err"])[good]), "GIST: FORM_ERR_V = the mock's VEL_ERR")
    check(np.array_equal(flux[good], mirrored(ref["flux"])[good]), "GIST: FLUX = the mock's FLUX")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--twmock", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    cfg = os.path.join(a.work, "mock.yaml")
    with open(cfg, "w") as f:
        f.write(CONFIG)
    outs = {}
    for layout in ("twmock", "manga_dap", "gist"):
        outs[layout] = os.path.join(a.work, "run_" + layout)
        p = run([a.twmock, "run", cfg, "--set", "observation.output_layout=" + layout, "--out", outs[layout]])
        check(p.returncode == 0, "twmock run with observation.output_layout=%s" % layout)
        if p.returncode != 0:
            return 1
    # What a survey layout cannot hold is a config error before any output.
    for sets, words in ((["output.ra_deg=null", "output.dec_deg=null"], "output.ra_deg"),
                        (["observation.noise.velocity_noise_kms=0"], "velocity_noise_kms"),
                        (["output.maps=false"], "output.maps")):
        out = os.path.join(a.work, "refused")
        cmd = [a.twmock, "run", cfg, "--set", "observation.output_layout=manga_dap", "--out", out]
        for s in sets:
            cmd += ["--set", s]
        p = run(cmd)
        check(p.returncode == 1 and len(p.stderr.strip().splitlines()) == 1 and words in p.stderr
              and not os.path.exists(os.path.join(out, "maps")),
              "refused with one line naming %s, no maps written: %s" % (words, p.stderr.strip()))
    maps = lambda layout, leaf: os.path.join(outs[layout], "maps", leaf)
    ref = read_twmock(maps("twmock", "task_000000.fits"))
    dap = maps("manga_dap", "task_000000-MAPS.fits")
    table, kin = maps("gist", "task_000000_table.fits"), maps("gist", "task_000000_KIN_maps.fits")
    check(sorted(os.listdir(os.path.join(outs["gist"], "maps"))) ==
          ["task_000000_KIN_maps.fits", "task_000000_table.fits"], "GIST: the two files, nothing else")
    check_dap(dap, ref)
    check_gist(table, kin, ref)

    _, base = measure(a.twmock, a.work, "twmock", maps("twmock", "task_000000.fits"), [])
    # The sky PA of the receding half is the mock's PA_disk (twcore/survey_write.hpp);
    # the survey layouts carry no bar angle (the twmock layout's PHIBAR card):
    # given, as the header gives it to the twmock layout (inner slits, Xc/Vsys fit).
    sky = ["--incl", repr(ref["incl"]), "--pa", repr(ref["pa"]), "--phi-bar", repr(ref["phi_bar"])]
    out_dap, rows_dap = measure(a.twmock, a.work, "manga_dap", dap, sky)
    out_gist, rows_gist = measure(a.twmock, a.work, "gist", table, sky + ["--distance", repr(ref["distance"])])
    check(": layout manga-dap: MaNGA DAP MAPS" in out_dap, "DAP: detected as manga-dap")
    check(": layout gist: GIST/nGIST" in out_gist, "GIST: detected as gist")
    for name, rows in (("manga_dap", rows_dap), ("gist", rows_gist)):
        for m in ("tw_average", "tw_fit"):
            if m not in rows or m not in base:
                check(False, "%s: %s row" % (name, m))
                continue
            om, om0 = float(rows[m]["omega_p"]), float(base[m]["omega_p"])
            check(abs(om / om0 - 1) < 1e-6, "%s %s: Omega_p %.9g = twmock layout's %.9g to 1e-6 (%.1e)"
                  % (name, m, om, om0, om / om0 - 1))
            check(rows[m]["status"] == base[m]["status"], "%s %s: status %s as the twmock layout's %s"
                  % (name, m, rows[m]["status"], base[m]["status"]))
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
