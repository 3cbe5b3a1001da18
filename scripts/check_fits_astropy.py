#!/usr/bin/python3
"""Open a twmock FITS map file with astropy and check what other tools see.

Prints the HDUs (EXTNAME, shape, BUNIT) and the WCS centre, and verifies:
  - astropy raises no warning (CHECKSUM/DATASUM verify, the WCS needs no fix);
  - the primary HDU is empty and carries SPAXSIZE, DISTMPC and PA;
  - every image HDU has an EXTNAME, a BUNIT card and the same 2-D shape
    (LOSVD: that shape times the channels);
  - BUNIT parses as an astropy unit (per-spaxel fluxes: with SPAXAREA);
  - astropy.wcs puts world (0, 0) arcsec at CRPIX - 1 (0-based), one pixel
    along each axis is SPAXSIZE arcsec, and the LOSVD velocity axis gives
    CRVAL3 at channel 0 in km/s; with a celestial WCS (--expect-sky) the
    centre is at RA, Dec, +x points East and +y North, and the offsets are
    the alternate WCS 'A'.
Options --expect-* compare with known values. Exit 0 if all checks pass,
1 on a failed check, 77 when astropy cannot be imported (ctest SKIP_RETURN_CODE).

    /usr/bin/python3 scripts/check_fits_astropy.py maps.fits
"""
import argparse
import sys
import warnings

try:
    import numpy as np
    from astropy import units as u
    from astropy.io import fits
    from astropy.wcs import WCS
except ImportError as exc:  # astropy missing: skip, not fail
    print(f"check_fits_astropy: astropy not importable ({exc}): skipped")
    sys.exit(77)

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print(f"  FAIL: {message}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("path")
    ap.add_argument("--expect-ext", help="comma-separated EXTNAMEs, in order")
    ap.add_argument("--expect-shape", nargs=2, type=int, metavar=("NY", "NX"), help="numpy shape of the 2-D maps")
    ap.add_argument("--expect-centre", nargs=2, type=float, metavar=("X", "Y"), help="0-based galaxy centre")
    ap.add_argument("--expect-spaxel", type=float, help="spaxel side in arcsec")
    ap.add_argument("--expect-sky", nargs=2, type=float, metavar=("RA", "DEC"), help="sky position of the centre")
    args = ap.parse_args()

    # Any astropy warning (a bad CHECKSUM, a header wcslib had to fix) fails the check.
    with warnings.catch_warnings(record=True) as caught, fits.open(args.path, checksum=True) as hdul:
        warnings.simplefilter("always")
        primary = hdul[0].header
        check(hdul[0].data is None, "primary HDU should be empty (NAXIS = 0)")
        for key in ("SPAXSIZE", "DISTMPC", "PA"):
            check(key in primary, f"primary header lacks {key}")
        print(f"{args.path}: primary SPAXSIZE={primary.get('SPAXSIZE')} DISTMPC={primary.get('DISTMPC')} "
              f"PA={primary.get('PA')} INCL={primary.get('INCL')}")
        names = []
        shape2d = None
        for hdu in hdul[1:]:
            h = hdu.header
            name = h.get("EXTNAME")
            names.append(name)
            shape = hdu.data.shape
            print(f"  {name:9s} shape={shape} dtype={hdu.data.dtype} BUNIT={h.get('BUNIT')!r}")
            check(name is not None, "image HDU without EXTNAME")
            check("BUNIT" in h, f"{name}: no BUNIT card")
            try:
                u.Unit(h.get("BUNIT", ""))
            except ValueError as exc:
                check(False, f"{name}: BUNIT {h.get('BUNIT')!r} does not parse as an astropy unit: {exc}")
            check("SPAXSIZE" in h, f"{name}: no SPAXSIZE card (each extension should describe itself)")
            plane = shape[-2:]
            if shape2d is None:
                shape2d = plane
            check(plane == shape2d, f"{name}: shape {shape} differs from FLUX {shape2d}")
            if name == "LOSVD":
                check(len(shape) == 3, f"LOSVD should be 3-D, is {shape}")
            else:
                check(len(shape) == 2, f"{name} should be 2-D, is {shape}")
            check_wcs(name, h, args)
        if args.expect_ext:
            expected = args.expect_ext.split(",")
            check(names == expected, f"EXTNAMEs {names}, expected {expected}")
        if args.expect_shape:
            check(shape2d == tuple(args.expect_shape), f"map shape {shape2d}, expected {tuple(args.expect_shape)}")
        for w in caught:
            check(False, f"astropy warning: {w.category.__name__}: {w.message}")
    if failures:
        print(f"check_fits_astropy: {len(failures)} check(s) failed")
        return 1
    print("check_fits_astropy: all checks passed")
    return 0


def check_sky_wcs(name, header, args):
    w = WCS(header).celestial
    centre = [header["CRPIX1"] - 1.0, header["CRPIX2"] - 1.0]
    ra, dec = w.wcs_pix2world([centre], 0)[0]
    check(abs(ra - args.expect_sky[0]) < 1e-10 and abs(dec - args.expect_sky[1]) < 1e-10,
          f"{name}: centre at RA, Dec {ra}, {dec}, expected {args.expect_sky}")
    scales = w.proj_plane_pixel_scales()
    check(np.allclose([s.to(u.arcsec).value for s in scales], header["SPAXSIZE"], rtol=1e-9),
          f"{name}: pixel scales {scales}, expected SPAXSIZE")
    east = w.wcs_pix2world([[centre[0] + 1.0, centre[1]]], 0)[0]
    north = w.wcs_pix2world([[centre[0], centre[1] + 1.0]], 0)[0]
    check(east[0] > ra and abs(east[1] - dec) < 1e-9, f"{name}: +x should point East")
    check(north[1] > dec and abs(north[0] - ra) < 1e-9, f"{name}: +y should point North")
    if name == "FLUX":
        print(f"  sky WCS: {list(w.wcs.ctype)} centre RA, Dec {ra:.6f}, {dec:.6f}; +x East, +y North")


def check_wcs(name, header, args):
    if args.expect_sky:
        check_sky_wcs(name, header, args)
        w = WCS(header, key="A")
    else:
        w = WCS(header)
    spaxel = header["SPAXSIZE"]
    ndim = w.pixel_n_dim
    centre = [header["CRPIX1"] - 1.0, header["CRPIX2"] - 1.0] + [0.0] * (ndim - 2)
    world = np.array(w.wcs_pix2world([centre], 0)[0])
    step = np.array(w.wcs_pix2world([[centre[0] + 1.0, centre[1] + 1.0] + centre[2:]], 0)[0])
    # wcslib may convert units (km/s becomes m/s); ask it for the units it uses.
    units = [str(w.wcs.cunit[i]) for i in range(ndim)]
    to_arcsec = [u.Unit(unit).to(u.arcsec) for unit in units[:2]]
    check(np.allclose(world[:2], 0.0, atol=1e-12), f"{name}: WCS centre at world {world[:2]}, expected (0, 0)")
    dxy = (step[:2] - world[:2]) * np.array(to_arcsec)
    check(np.allclose(dxy, spaxel, rtol=1e-12), f"{name}: one pixel is {dxy} arcsec, expected {spaxel}")
    if args.expect_centre:
        check(np.allclose(centre[:2], args.expect_centre), f"{name}: centre {centre[:2]}, expected {args.expect_centre}")
    if args.expect_spaxel:
        check(abs(spaxel - args.expect_spaxel) < 1e-12, f"{name}: SPAXSIZE {spaxel}, expected {args.expect_spaxel}")
    if name == "LOSVD":
        unit = units[2]
        scale = u.Unit(unit).to(u.km / u.s)
        v0 = w.wcs_pix2world([[0.0, 0.0, 0.0]], 0)[0][2] * scale
        check(abs(v0 - header["CRVAL3"]) < 1e-9, f"LOSVD: channel 0 at {v0} km/s, expected CRVAL3 = {header['CRVAL3']}")
        print(f"  LOSVD velocity axis: {w.wcs.ctype[2]} [{unit}] channel 0 at {v0} km/s, width {header['CDELT3']} km/s")
    if name == "FLUX":
        print(f"  WCS: {[w.wcs.ctype[i] for i in range(2)]} in {units[:2]}, centre at 0-based pixel "
              f"({centre[0]}, {centre[1]}), spaxel {spaxel} arcsec")


if __name__ == "__main__":
    sys.exit(main())
