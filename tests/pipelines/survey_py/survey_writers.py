"""Survey map products written with astropy from their published data models.

Independent of twmock's C++ writer and of its C++ test helpers: these files
are laid out the way the survey pipelines write them, so that `twmock measure`
is tried on files nobody on the twmock team wrote.

Data models followed:

- MaNGA DAP MAPS, DR17 (DAP 3.1): sdss/mangadap docs/datamodel.rst ("DAP MAPS
  file", "HDUCLASS"), docs/metadatamodel.rst and docs/tables/dapmapsbitmask.rst
  (MANGA_DAPPIXMASK: 0 NOCOV, 3 FORESTAR, 4 NOVALUE, 5 UNRELIABLE, 30 DONOTUSE),
  mangadap/dapfits.py finalize_dap_header (HDUCLASS = 'SDSS', HDUCLAS1 = IMAGE /
  CUBE, HDUCLAS2 = DATA / ERROR / QUALITY, HDUCLAS3 = 'INVMSE' / 'FLAG32BIT',
  ERRDATA, QUALDATA, SCIDATA); Westfall et al. 2019, AJ 158, 231. float32
  maps, int32 masks, BINID in 5 channels (HYB10: channels 1-2 Voronoi,
  3-5 single spaxels), the 35 DR17 emission-line channels C01..C35, the DRP
  cube's RA---TAN/DEC--TAN WCS with a CD matrix, SPX_SKYCOO offsets "+x toward
  +RA and +y toward +DEC" from OBJRA/OBJDEC, velocities relative to SCINPVEL.
- nGIST (geckos-survey/ngist): spatialBinning/voronoi.py save_table
  (<RUN>_table.fits: PIXSIZE, TABLE with ID, BIN_ID, X, Y, FLUX, SNR, XBIN,
  YBIN, SNRBIN, NSPAX, one row per spaxel, x fastest; X = (ix - ORIGIN_x) *
  PIXSIZE from readData/MUSE_WFM.py; BIN_ID < 0 = -(nearest bin) outside the
  Voronoi region; HDU 2 = the cube's WCS header), stellarKinematics/ppxf.py
  save_ppxf (<RUN>_kin.fits: KIN_DATA with V, SIGMA, H3, H4, FORM_ERR_V,
  FORM_ERR_SIGMA, SNR_POSTFIT), spatialMasking (<RUN>_mask.fits: MASK,
  MASK_DEFUNCT), plotting/save_maps_fits.py savefitsmaps (<RUN>_KIN_maps.fits:
  one image per KIN_DATA column on the cube grid, NaN outside, WCS turned to
  CDELT form).
- PHANGS-MUSE DR1 MAPS (Emsellem et al. 2022, A&A 659, A191; the public
  <GAL>_MAPS.fits): BIN_ID, V_STARS, FORM_ERR_V_STARS, SIGMA_STARS,
  FORM_ERR_SIGMA_STARS, then <LINE>_FLUX(_ERR) / _VEL(_ERR) / _SIGMA(_ERR) for
  HB4861, OIII4958, OIII5006, NII6548, HA6562, NII6583, SII6716, SII6730; NaN
  where there is no measurement; the mosaic's TAN WCS (0.2"). The DR1 MAPS
  carry no stellar flux image; the internal/DR2 MAPS used by Williams et al.
  2021 add FLUX and SNR (`with_flux`).

A field is given on twmock's own grid (+X East, +Y North; docs/CONVENTIONS.md)
and laid onto the survey's sky grid by whole-pixel operations only (flip,
crop): no resampling, so the TW integrals of the two files are the same.
"""

import numpy as np
from astropy.coordinates import SkyCoord
from astropy.io import fits
from astropy.wcs import WCS
import astropy.units as u

DONOTUSE = 1 << 30
NOCOV, FORESTAR, NOVALUE, UNRELIABLE = 1 << 0, 1 << 3, 1 << 4, 1 << 5

DR17_EMLINES = [
    "OII-3727", "OII-3729", "H12-3751", "H11-3771", "Hthe-3798", "Heta-3836",
    "NeIII-3869", "HeI-3889", "Hzet-3890", "NeIII-3968", "Heps-3971",
    "Hdel-4102", "Hgam-4341", "HeII-4687", "Hb-4862", "OIII-4960",
    "OIII-5008", "NI-5199", "NI-5201", "HeI-5877", "OI-6302", "OI-6365",
    "NII-6549", "Ha-6564", "NII-6585", "SII-6718", "SII-6732", "HeI-7067",
    "ArIII-7137", "ArIII-7753", "Peta-9017", "SIII-9071", "Pzet-9231",
    "SIII-9533", "Peps-9548",
]
PHANGS_LINES = ["HB4861", "OIII4958", "OIII5006", "NII6548", "HA6562", "NII6583", "SII6716", "SII6730"]


def read_twmock(path):
    """FLUX, VEL, valid (MASK == 0) and the header of a twmock mock."""
    with fits.open(path) as f:
        flux = np.array(f["FLUX"].data, dtype=float)
        vel = np.array(f["VEL"].data, dtype=float)
        valid = np.ones(flux.shape, bool) if "MASK" not in f else f["MASK"].data == 0
        hdr = f["VEL"].header.copy()
    return flux, vel, valid, hdr


class SkyField:
    """Maps on a sky grid: arrays [iy, ix], the WCS, the galaxy's pixel."""

    def __init__(self, flux, vel, valid, spaxel, centre_pix, cd, crpix, crval):
        self.flux, self.vel, self.valid = flux, vel, valid
        self.spaxel = spaxel
        self.centre = centre_pix  # 0-based (x, y)
        self.cd = np.array(cd, float)
        self.crpix = crpix  # 1-based
        self.crval = crval
        self.err = None  # 1-sigma velocity error
        self.ferr = None  # 1-sigma flux error
        self.binid = None  # Voronoi bin per spaxel, -1 = none

    @property
    def shape(self):
        return self.flux.shape

    def wcs(self):
        w = WCS(naxis=2)
        w.wcs.ctype = ["RA---TAN", "DEC--TAN"]
        w.wcs.cunit = ["deg", "deg"]
        w.wcs.crpix = list(self.crpix)
        w.wcs.crval = list(self.crval)
        w.wcs.cd = self.cd
        return w

    def wcs_cards(self, form="CD"):
        """The celestial cards, as a CD matrix or as CDELTi with PCi_j."""
        h = fits.Header()
        h["WCSAXES"] = 2
        h["CTYPE1"], h["CTYPE2"] = "RA---TAN", "DEC--TAN"
        h["CUNIT1"], h["CUNIT2"] = "deg", "deg"
        h["CRPIX1"], h["CRPIX2"] = self.crpix
        h["CRVAL1"], h["CRVAL2"] = self.crval
        if form == "CD":
            for i in range(2):
                for j in range(2):
                    h["CD%d_%d" % (i + 1, j + 1)] = self.cd[i, j]
        else:
            c1 = np.hypot(*self.cd[0]) * np.sign(self.cd[0, 0] or 1.0)
            c2 = np.hypot(*self.cd[1]) * np.sign(self.cd[1, 1] or 1.0)
            h["CDELT1"], h["CDELT2"] = c1, c2
            h["PC1_1"], h["PC1_2"] = self.cd[0, 0] / c1, self.cd[0, 1] / c1
            h["PC2_1"], h["PC2_2"] = self.cd[1, 0] / c2, self.cd[1, 1] / c2
        return h

    def centre_sky(self):
        ra, dec = self.wcs().wcs_pix2world([[self.centre[0], self.centre[1]]], 0)[0]
        return float(ra), float(dec)

    def sky_pa_of_grid_angle(self, phi_deg):
        """Sky PA (N through E) at the galaxy of the pixel direction phi (deg
        from +x, ccw): the great circle through the points half a pixel either
        side leaves the first at bearing a and reaches the second at b; the
        mean of a and b is its bearing at the centre to second order in the
        step (each alone is off by the meridians' convergence, ~1e-5 deg)."""
        w = self.wcs()
        c = np.array(self.centre, float)
        step = 0.5 * np.array([np.cos(np.radians(phi_deg)), np.sin(np.radians(phi_deg))])
        a, b = w.wcs_pix2world([c - step, c + step], 0)
        p0 = SkyCoord(a[0] * u.deg, a[1] * u.deg)
        p1 = SkyCoord(b[0] * u.deg, b[1] * u.deg)
        fwd = p0.position_angle(p1).to(u.deg).value
        arrive = p1.position_angle(p0).to(u.deg).value - 180.0
        mean = fwd + 0.5 * ((arrive - fwd + 180.0) % 360.0 - 180.0)
        return float(mean) % 360.0


def twmock_to_sky(path, spaxel=None, window=None, centre_offset=(0, 0), rotation_deg=0.0,
                  east_left=True, ra=180.0, dec=30.0):
    """A twmock mock laid on a survey grid.

    east_left: flip X (twmock's +X is East; a North-up map shows East left).
    window: (nx, ny) of the survey map, cut from the mock with the galaxy at
    the window's centre + centre_offset (pixels, on the survey grid).
    rotation_deg: the grid's +y is turned by this angle East of North (a CD
    matrix with rotation), whole pixels untouched.
    Returns the SkyField and the grid angle (deg) of the receding major axis.
    """
    flux, vel, valid, hdr = read_twmock(path)
    s = float(hdr["SPAXSIZE"]) if spaxel is None else spaxel
    pa_disk = float(hdr["PA"])
    cx, cy = hdr["CRPIX1"] - 1.0, hdr["CRPIX2"] - 1.0
    # Receding major axis on twmock's grid: 90 - PA_disk from +X (CONVENTIONS.md).
    phi = 90.0 - pa_disk
    if east_left:
        flux, vel, valid = flux[:, ::-1], vel[:, ::-1], valid[:, ::-1]
        cx = flux.shape[1] - 1 - cx
        phi = 180.0 - phi
    ny0, nx0 = flux.shape
    if window is not None:
        nx, ny = window
        # The survey window's reference pixel (IFU centre) at its middle, the
        # galaxy at reference + offset.
        gx, gy = (nx - 1) // 2 + centre_offset[0], (ny - 1) // 2 + centre_offset[1]
        x0, y0 = int(round(cx - gx)), int(round(cy - gy))
        assert 0 <= x0 and x0 + nx <= nx0 and 0 <= y0 and y0 + ny <= ny0, "window outside the mock"
        sl = (slice(y0, y0 + ny), slice(x0, x0 + nx))
        flux, vel, valid = flux[sl], vel[sl], valid[sl]
        cx, cy = cx - x0, cy - y0
        ref = ((nx - 1) / 2.0 + 1.0, (ny - 1) / 2.0 + 1.0)
    else:
        ref = (cx + 1.0, cy + 1.0)
    # CD: pixel +x, +y -> (East, North) components, deg. North-up, East-left:
    # +x is West (CD1_1 < 0). A rotation turns both pixel axes on the sky.
    sx = -1.0 if east_left else 1.0
    t = np.radians(rotation_deg)
    rot = np.array([[np.cos(t), np.sin(t)], [-np.sin(t), np.cos(t)]])
    cd = (s / 3600.0) * rot @ np.diag([sx, 1.0])
    field = SkyField(flux, vel, valid, s, (cx, cy), cd, ref, (ra, dec))
    return field, phi


def cut_star(field, x, y, radius):
    """Spaxels of a foreground star (a disc of `radius` pixels at x, y)."""
    yy, xx = np.indices(field.shape)
    return (xx - x) ** 2 + (yy - y) ** 2 <= radius ** 2


def hexagon(field, radius_pix):
    """The MaNGA IFU's hexagonal footprint about the reference pixel."""
    yy, xx = np.indices(field.shape)
    x = xx - (field.crpix[0] - 1.0)
    y = yy - (field.crpix[1] - 1.0)
    inside = np.ones(field.shape, bool)
    for k in range(6):
        a = np.radians(60.0 * k)
        inside &= x * np.cos(a) + y * np.sin(a) <= radius_pix * np.sqrt(3) / 2
    return inside


def voronoi_like_bins(field, min_radius_pix, block=3):
    """Bins of block x block spaxels beyond min_radius of the galaxy, single
    spaxels inside: a stand-in for Voronoi bins at S/N 10 (outer bins
    larger). Returns bin ids (-1 = uncovered) and the flux-weighted bin
    velocity at every spaxel (a binned spectrum's velocity is the
    light-weighted mean of its spaxels')."""
    ny, nx = field.shape
    yy, xx = np.indices(field.shape)
    r = np.hypot(xx - field.centre[0], yy - field.centre[1])
    key = np.where(r < min_radius_pix, yy * nx + xx, nx * ny + (yy // block) * nx + xx // block)
    key = np.where(field.valid, key, -1)
    ids = -np.ones(field.shape, int)
    vbin = np.zeros(field.shape)
    uniq = np.unique(key[key >= 0])
    for n, k in enumerate(uniq):
        sel = key == k
        ids[sel] = n
        w = field.flux[sel]
        vbin[sel] = np.sum(w * field.vel[sel]) / np.sum(w) if np.sum(w) > 0 else np.mean(field.vel[sel])
    return ids, vbin


# ---- MaNGA DAP MAPS ---------------------------------------------------------

def _dap_hdr(field, ext, hduclas2, bunit=None, channels=None, err=True, qual=True, wcs_form="CD"):
    h = field.wcs_cards(wcs_form)
    if bunit is not None:
        h["BUNIT"] = (bunit, "Unit of pixel value")
    h["HDUCLASS"] = ("SDSS", "SDSS format class")
    h["HDUCLAS1"] = ("CUBE" if channels else "IMAGE", "Data format")
    h["HDUCLAS2"] = hduclas2
    if hduclas2 == "DATA":
        if err:
            h["ERRDATA"] = (ext + "_IVAR", "Associated inv. variance extension")
        if qual:
            h["QUALDATA"] = (ext + "_MASK", "Associated quality extension")
    elif hduclas2 == "ERROR":
        h["HDUCLAS3"] = ("INVMSE", "Value is inverse mean-square error")
        h["SCIDATA"] = (ext, "Associated data extension")
        if qual:
            h["QUALDATA"] = (ext + "_MASK", "Associated quality extension")
    elif hduclas2 == "QUALITY":
        h["HDUCLAS3"] = "FLAG32BIT"
        h["SCIDATA"] = (ext, "Associated data extension")
        if err:
            h["ERRDATA"] = (ext + "_IVAR", "Associated inv. variance extension")
        h["MASKNAME"] = "MANGA_DAPPIXMASK"
    if channels:
        for k, name in enumerate(channels):
            h["C%02d" % (k + 1)] = (name, "Data in channel %d" % (k + 1))
    return h


def write_dap_maps(path, field, scinpvel=3000.0, vel_offset=0.0, star=None, star_in_mask=True,
                   unreliable=None, hexagon_radius=None, bins=None, vel_err=5.0, flux_snr=30.0,
                   plateifu="8138-12704", objradec=None, with_ivar=True, ivar_as=None,
                   wcs_form="CD", skycoo_shift=(0.0, 0.0), skycoo_rotation_deg=0.0, daptype="HYB10-MILESHC-MASTARHC2",
                   dapfrmt="MAPS"):
    """A DAP MAPS file of `field` (velocities relative to SCINPVEL + vel_offset).

    star: boolean map of a foreground star (flux and velocity of the star
    replace the galaxy's: a star's spectrum has V ~ -cz relative to the
    galaxy); star_in_mask: flag it FORESTAR | DONOTUSE as the DAP does.
    unreliable: spaxels flagged UNRELIABLE only (informational, kept).
    bins: (ids, vbin) from voronoi_like_bins: HYB10 stellar binning.
    objradec: OBJRA/OBJDEC written (default: the galaxy centre).
    skycoo_shift: arcsec added to SPX_SKYCOO (a file contradicting its WCS);
    skycoo_rotation_deg: SPX_SKYCOO turned about the centre (a header WCS whose
    rotation disagrees with the offsets).
    ivar_as: name of the error extension written instead of SPX_MFLUX_IVAR
    (e.g. "SPX_MFLUX_ERR", to test a wrong layout).
    """
    ny, nx = field.shape
    w = field.wcs()
    inside = field.valid.copy()
    if hexagon_radius is not None:
        inside &= hexagon(field, hexagon_radius)
    flux = np.where(inside, field.flux, 0.0)
    vel = np.where(inside, field.vel + vel_offset, 0.0)
    if bins is not None:
        ids, vbin = bins
        ids = np.where(inside, ids, -1)
        vel = np.where(ids >= 0, vbin + vel_offset, 0.0)
    else:
        ids = np.where(inside, np.arange(nx * ny).reshape(ny, nx), -1)
    mask = np.where(inside, 0, NOCOV | DONOTUSE).astype(np.int32)
    # Spaxels without flux: not analysed (NOVALUE, DONOTUSE; BINID -1).
    nov = inside & ~(flux > 0)
    mask[nov] = NOVALUE | DONOTUSE
    ids = np.where(nov, -1, ids)
    vel = np.where(nov, 0.0, vel)
    if star is not None:
        # The star's own light, and a velocity at the DAP's -2000 km/s bound
        # (a Milky Way star is at V ~ -cz).
        flux = np.where(star, flux + 20.0 * np.nanmax(flux), flux)
        vel = np.where(star, -1995.0, vel)
        if star_in_mask:
            mask[star] |= FORESTAR | DONOTUSE
    if unreliable is not None:
        mask[unreliable & (mask == 0)] |= UNRELIABLE
    good = (mask & DONOTUSE) == 0
    ivar_v = np.where(good, 1.0 / vel_err ** 2, 0.0)
    ferr = np.where(flux > 0, flux / flux_snr, 0.0)
    ivar_f = np.where(ferr > 0, 1.0 / np.where(ferr > 0, ferr, 1.0) ** 2, 0.0)

    ra, dec = field.centre_sky() if objradec is None else objradec
    ifura, ifudec = field.crval
    prim = fits.Header()
    prim["AUTHOR"] = "twmock tests (astropy), MaNGA DAP DR17 layout"
    prim["PLATEIFU"] = plateifu
    prim["MANGAID"] = "1-000000"
    prim["OBJRA"], prim["OBJDEC"] = ra, dec
    prim["IFURA"], prim["IFUDEC"] = ifura, ifudec
    prim["EBVGAL"] = 0.02
    prim["VERSDRP3"] = "v3_1_1"
    prim["VERSDAP"] = "3.1.0"
    prim["DAPTYPE"] = daptype
    prim["DAPFRMT"] = dapfrmt
    prim["DAPQUAL"] = 0
    prim["BINKEY"] = daptype.split("-")[0]
    prim["SCKEY"] = "MILESHC"
    prim["SCINPVEL"] = (scinpvel, "Initial guess stellar velocity")
    prim["SCINPSIG"] = 100.0
    prim["NBINS"] = int(ids.max() + 1)
    prim["MASKNAME"] = "MANGA_DAPPIXMASK"

    hdus = [fits.PrimaryHDU(header=prim)]

    def img(data, name, hdr, dtype=np.float32):
        h = fits.ImageHDU(np.asarray(data, dtype=dtype), header=hdr, name=name)
        hdus.append(h)

    # SPX_SKYCOO: sky-right offsets (+x toward +RA, +y toward +DEC) from OBJRA/OBJDEC.
    yy, xx = np.indices(field.shape)
    rad, decd = w.wcs_pix2world(xx.ravel(), yy.ravel(), 0)
    centre = SkyCoord(ra * u.deg, dec * u.deg)
    dra, ddec = centre.spherical_offsets_to(SkyCoord(rad * u.deg, decd * u.deg))
    e, n_ = dra.to(u.arcsec).value.reshape(ny, nx), ddec.to(u.arcsec).value.reshape(ny, nx)
    t = np.radians(skycoo_rotation_deg)
    skycoo = np.array([np.cos(t) * e - np.sin(t) * n_ + skycoo_shift[0],
                       np.sin(t) * e + np.cos(t) * n_ + skycoo_shift[1]])
    img(skycoo, "SPX_SKYCOO", _dap_hdr(field, "SPX_SKYCOO", "DATA", "arcsec", ["On-sky X", "On-sky Y"],
                                       err=False, qual=False, wcs_form=wcs_form))
    r = np.hypot(skycoo[0], skycoo[1])
    ellcoo = np.array([r, r / 5.0, r * 0.485 * 0.7, np.degrees(np.arctan2(skycoo[1], skycoo[0])) % 360])
    img(ellcoo, "SPX_ELLCOO", _dap_hdr(field, "SPX_ELLCOO", "DATA", None,
                                       ["Elliptical radius", "R/R_e", "R h/kpc", "Elliptical azimuth"],
                                       err=False, qual=False, wcs_form=wcs_form))
    img(flux, "SPX_MFLUX", _dap_hdr(field, "SPX_MFLUX", "DATA", "1E-17 erg/s/cm^2/ang/spaxel",
                                    qual=False, wcs_form=wcs_form))
    if with_ivar:
        name = ivar_as or "SPX_MFLUX_IVAR"
        img(ivar_f, name, _dap_hdr(field, "SPX_MFLUX", "ERROR", None, qual=False, wcs_form=wcs_form))
    img(np.where(inside, flux_snr, 0.0), "SPX_SNR", _dap_hdr(field, "SPX_SNR", "DATA", None, err=False,
                                                               qual=False, wcs_form=wcs_form))
    spx = np.where(ids >= 0, np.arange(nx * ny).reshape(ny, nx), -1)
    binid = np.array([ids, ids, spx, spx, spx], dtype=np.int32)
    img(binid, "BINID", _dap_hdr(field, "BINID", "DATA", None,
                                 ["BINNED_SPECTRA", "STELLAR_CONTINUA", "EMLINE_MOMENTS",
                                  "EMLINE_MODELS", "SPECTRAL_INDICES"], err=False, qual=False,
                                 wcs_form=wcs_form), dtype=np.int32)
    lw = np.zeros((2, ny, nx))
    for b in np.unique(ids[ids >= 0]):
        sel = ids == b
        for c in range(2):
            lw[c][sel] = np.sum(flux[sel] * skycoo[c][sel]) / max(np.sum(flux[sel]), 1e-30)
    img(lw, "BIN_LWSKYCOO", _dap_hdr(field, "BIN_LWSKYCOO", "DATA", "arcsec",
                                     ["Lum. weighted on-sky X", "Lum. weighted on-sky Y"], err=False,
                                     qual=False, wcs_form=wcs_form))
    img(np.where(ids >= 0, 0.25, 0.0), "BIN_AREA", _dap_hdr(field, "BIN_AREA", "DATA", "arcsec^2",
                                                            err=False, qual=False, wcs_form=wcs_form))
    img(vel, "STELLAR_VEL", _dap_hdr(field, "STELLAR_VEL", "DATA", "km/s", wcs_form=wcs_form))
    if with_ivar:
        img(ivar_v, "STELLAR_VEL_IVAR", _dap_hdr(field, "STELLAR_VEL", "ERROR", "(km/s)^{-2}",
                                                 wcs_form=wcs_form))
    img(mask, "STELLAR_VEL_MASK", _dap_hdr(field, "STELLAR_VEL", "QUALITY", None, wcs_form=wcs_form),
        dtype=np.int32)
    sig = np.where(good, 120.0, 0.0)
    img(sig, "STELLAR_SIGMA", _dap_hdr(field, "STELLAR_SIGMA", "DATA", "km/s", wcs_form=wcs_form))
    img(np.where(good, 1 / 8.0 ** 2, 0.0), "STELLAR_SIGMA_IVAR",
        _dap_hdr(field, "STELLAR_SIGMA", "ERROR", "(km/s)^{-2}", wcs_form=wcs_form))
    img(mask, "STELLAR_SIGMA_MASK", _dap_hdr(field, "STELLAR_SIGMA", "QUALITY", None, wcs_form=wcs_form),
        dtype=np.int32)
    img(np.where(good, 30.0, 0.0), "STELLAR_SIGMACORR",
        _dap_hdr(field, "STELLAR_SIGMACORR", "DATA", "km/s", err=False, qual=False, wcs_form=wcs_form))
    # Emission lines, 35 channels: the gas on the spaxels (HYB10), its
    # velocity the same for every line (tied in the fit).
    n = len(DR17_EMLINES)
    gvel_sp = np.where(inside & (flux > 0), field.vel + vel_offset, 0.0)
    gmask = np.where(inside & (flux > 0), 0, NOCOV | DONOTUSE).astype(np.int32)
    gflux = np.zeros((n, ny, nx))
    gflux[DR17_EMLINES.index("Ha-6564")] = 0.3 * flux
    gflux[DR17_EMLINES.index("NII-6585")] = 0.1 * flux
    gferr = np.maximum(0.03 * gflux, 1e-3 * np.max(gflux))
    for ext, data, unit, ivar in (("EMLINE_GFLUX", gflux, "1E-17 erg/s/cm^2/spaxel", 1.0 / gferr ** 2),
                                  ("EMLINE_GVEL", np.repeat(gvel_sp[None], n, 0), "km/s",
                                   np.full((n, ny, nx), 1 / 3.0 ** 2)),
                                  ("EMLINE_GSIGMA", np.full((n, ny, nx), 60.0), "km/s",
                                   np.full((n, ny, nx), 1 / 4.0 ** 2))):
        img(data, ext, _dap_hdr(field, ext, "DATA", unit, DR17_EMLINES, wcs_form=wcs_form))
        img(np.where(gmask[None] == 0, ivar, 0.0), ext + "_IVAR",
            _dap_hdr(field, ext, "ERROR", None, DR17_EMLINES, wcs_form=wcs_form))
        img(np.repeat(gmask[None], n, 0), ext + "_MASK",
            _dap_hdr(field, ext, "QUALITY", None, DR17_EMLINES, wcs_form=wcs_form), dtype=np.int32)
    fits.HDUList(hdus).writeto(path, overwrite=True, checksum=True)
    return {"flux": flux, "vel": vel, "good": good, "ids": ids}


# ---- nGIST ------------------------------------------------------------------

def write_ngist_run(dirpath, run_id, field, vel_offset=0.0, origin=None, vel_err=5.0, bins=None,
                    outside=None, maps=True, tables=True, lower_case_maps=False, shuffle_seed=None,
                    drop_wcs_hdu=False):
    """An nGIST output directory of `field`.

    origin: the ORIGIN of the nGIST config (0-based pixels; default the galaxy).
    bins: (ids, vbin) per spaxel; default one bin per valid spaxel.
    outside: spaxels masked by the spatial masking (not binned).
    shuffle_seed: renumber the bins at random (nGIST bins come out of vorbin
    in no spatial order).
    """
    import os
    os.makedirs(dirpath, exist_ok=True)
    ny, nx = field.shape
    pix = field.spaxel
    ox, oy = field.centre if origin is None else origin
    valid = field.valid & (field.flux > 0)
    if outside is not None:
        valid &= ~outside
    if bins is None:
        ids = np.where(valid, 0, -1)
        ids[valid] = np.arange(np.count_nonzero(valid))
        vb = field.vel
    else:
        ids, vb = bins
        ids = np.where(valid, ids, -1)
        # renumber 0..n-1
        uniq, inv = np.unique(ids[ids >= 0], return_inverse=True)
        ids[ids >= 0] = inv
    nb = int(ids.max() + 1)
    if shuffle_seed is not None:
        perm = np.random.default_rng(shuffle_seed).permutation(nb)
        ids = np.where(ids >= 0, perm[np.maximum(ids, 0)], -1)
    # Per-bin results (V relative to the configured redshift).
    vbin = np.zeros(nb)
    for b in range(nb):
        sel = ids == b
        vbin[b] = vb[sel][0]
    vbin = vbin + vel_offset
    # Spaxels outside: -(nearest bin), by bin node distance.
    yy, xx = np.indices(field.shape)
    xbin = np.zeros(nb)
    ybin = np.zeros(nb)
    for b in range(nb):
        sel = ids == b
        xbin[b], ybin[b] = np.mean((xx[sel] - ox) * pix), np.mean((yy[sel] - oy) * pix)
    X = ((xx - ox) * pix).ravel()
    Y = ((yy - oy) * pix).ravel()
    idl = ids.ravel().copy()
    out = idl < 0
    if np.any(out):
        d = (X[out, None] - xbin[None]) ** 2 + (Y[out, None] - ybin[None]) ** 2
        idl[out] = -np.argmin(d, axis=1)
    flux = field.flux.ravel()
    snr = np.where(flux > 0, 30.0, 0.0)
    nsp = np.array([np.count_nonzero(ids == b) for b in range(nb)])
    tab_cols = [
        fits.Column(name="ID", format="J", array=np.arange(nx * ny)),
        fits.Column(name="BIN_ID", format="J", array=idl),
        fits.Column(name="X", format="D", array=X),
        fits.Column(name="Y", format="D", array=Y),
        fits.Column(name="FLUX", format="D", array=flux),
        fits.Column(name="SNR", format="D", array=snr),
        fits.Column(name="XBIN", format="D", array=xbin[np.abs(idl)]),
        fits.Column(name="YBIN", format="D", array=ybin[np.abs(idl)]),
        fits.Column(name="SNRBIN", format="D", array=np.full(nx * ny, 30.0)),
        fits.Column(name="NSPAX", format="J", array=nsp[np.abs(idl)]),
    ]
    base = os.path.join(dirpath, run_id)
    cube_wcs = field.wcs_cards("CD")
    if tables:
        prim = fits.PrimaryHDU()
        prim.header["PIXSIZE"] = pix
        t = fits.BinTableHDU.from_columns(fits.ColDefs(tab_cols))
        t.name = "TABLE"
        hl = [prim, t]
        if not drop_wcs_hdu:
            hl.append(fits.ImageHDU(header=cube_wcs))
        fits.HDUList(hl).writeto(base + "_table.fits", overwrite=True)
        kin = fits.BinTableHDU.from_columns(fits.ColDefs([
            fits.Column(name="V", format="D", array=vbin),
            fits.Column(name="SIGMA", format="D", array=np.full(nb, 110.0)),
            fits.Column(name="H3", format="D", array=np.full(nb, 0.01)),
            fits.Column(name="H4", format="D", array=np.full(nb, -0.02)),
            fits.Column(name="FORM_ERR_V", format="D", array=np.full(nb, vel_err)),
            fits.Column(name="FORM_ERR_SIGMA", format="D", array=np.full(nb, 7.0)),
            fits.Column(name="FORM_ERR_H3", format="D", array=np.full(nb, 0.02)),
            fits.Column(name="FORM_ERR_H4", format="D", array=np.full(nb, 0.02)),
            fits.Column(name="SNR_POSTFIT", format="D", array=np.full(nb, 28.0)),
        ]))
        kin.name = "KIN_DATA"
        kp = fits.PrimaryHDU()
        kp.header["MOM"] = 4
        kp.header["REDSHIFT"] = 0.0076
        fits.HDUList([kp, kin]).writeto(base + "_kin.fits", overwrite=True)
        # MASK = 1: spaxels the spatial masking removed (whatever their -nearest
        # bin id; -0 reads as 0, GIST's own ambiguity).
        mcols = [fits.Column(name="MASK", format="J", array=(ids.ravel() < 0).astype(int)),
                 fits.Column(name="MASK_DEFUNCT", format="J", array=(flux <= 0).astype(int))]
        fits.HDUList([fits.PrimaryHDU(), fits.BinTableHDU.from_columns(mcols)]).writeto(
            base + "_mask.fits", overwrite=True)
    if maps:
        # savefitsmaps: the WCS turned into CDELT form, NaN outside the bins.
        mh = field.wcs_cards("PC")
        inside = ids >= 0
        p = fits.HDUList([fits.PrimaryHDU()])
        for name, per_bin in (("V", vbin), ("SIGMA", np.full(nb, 110.0)), ("H3", np.full(nb, 0.01)),
                              ("H4", np.full(nb, -0.02)), ("FORM_ERR_V", np.full(nb, vel_err)),
                              ("FORM_ERR_SIGMA", np.full(nb, 7.0)), ("SNR_POSTFIT", np.full(nb, 28.0))):
            im = np.full(field.shape, np.nan)
            im[inside] = per_bin[ids[inside]]
            p.append(fits.ImageHDU(im, header=mh, name=name))
        suffix = "_kin_maps.fits" if lower_case_maps else "_KIN_maps.fits"
        p.writeto(base + suffix, overwrite=True)
        s = fits.HDUList([fits.PrimaryHDU()])
        bid = np.where(np.isfinite(field.flux), idl.reshape(ny, nx), np.nan).astype(float)
        for name, im in (("BINID", bid), ("FLUX", np.where(field.flux > 0, field.flux, np.nan)),
                         ("SNR", snr.reshape(ny, nx)), ("SNRBIN", np.full(field.shape, 30.0)),
                         ("XBIN", xbin[np.abs(idl)].reshape(ny, nx)),
                         ("YBIN", ybin[np.abs(idl)].reshape(ny, nx))):
            s.append(fits.ImageHDU(im, header=mh, name=name))
        suffix = "_spatial_binning_maps.fits" if lower_case_maps else "_SPATIAL_BINNING_maps.fits"
        s.writeto(base + suffix, overwrite=True)
    return {"ids": ids, "vbin": vbin}


# ---- PHANGS-MUSE ------------------------------------------------------------

def write_phangs_maps(path, field, vsys=0.0, vel_err=4.0, with_flux=True, bins=None, nan_outside=None):
    """A PHANGS-MUSE MAPS file (absolute velocities: + vsys)."""
    ny, nx = field.shape
    ok = field.valid & (field.flux > 0)
    if nan_outside is not None:
        ok &= ~nan_outside
    hdr = field.wcs_cards("CD")
    prim = fits.Header()
    prim["OBJECT"] = "NGC0000"
    prim["TELESCOP"] = "ESO-VLT-U4"
    prim["INSTRUME"] = "MUSE"
    prim["RA"], prim["DEC"] = field.crval  # pointing, not the galaxy centre
    hdus = [fits.PrimaryHDU(header=prim)]

    def add(name, data, unit):
        h = hdr.copy()
        if unit:
            h["BUNIT"] = unit
        hdus.append(fits.ImageHDU(np.where(ok, data, np.nan), header=h, name=name))

    if bins is None:
        ids = np.where(ok, np.arange(nx * ny).reshape(ny, nx), -1)
        vstar = field.vel
    else:
        ids, vstar = bins
    add("BIN_ID", ids.astype(float), None)
    if with_flux:
        add("FLUX", field.flux, "1e-20 erg/(s cm2 Angstrom)")
        add("SNR", np.full(field.shape, 40.0), None)
    add("V_STARS", vstar + vsys, "km/s")
    add("FORM_ERR_V_STARS", np.full(field.shape, vel_err), "km/s")
    add("SIGMA_STARS", np.full(field.shape, 90.0), "km/s")
    add("FORM_ERR_SIGMA_STARS", np.full(field.shape, 6.0), "km/s")
    for line in PHANGS_LINES:
        scale = {"HA6562": 0.3, "NII6583": 0.1}.get(line, 0.02)
        add(line + "_FLUX", scale * field.flux, "1e-20 erg/(s cm2)")
        add(line + "_FLUX_ERR", 0.02 * scale * field.flux, "1e-20 erg/(s cm2)")
        add(line + "_VEL", field.vel + vsys, "km/s")
        add(line + "_VEL_ERR", np.full(field.shape, 3.0), "km/s")
        add(line + "_SIGMA", np.full(field.shape, 40.0), "km/s")
        add(line + "_SIGMA_ERR", np.full(field.shape, 3.0), "km/s")
    fits.HDUList(hdus).writeto(path, overwrite=True)


def write_twmock_reference(path, flux, vel, valid, spaxel, centre, pa_disk, incl, distance,
                           vel_err=None, flux_err=None):
    """The same pixels in twmock's documented layout (docs/FORMATS.md 1.1-1.3),
    the reference measurement for a survey file: FLUX, VEL, MASK (1 = masked)."""
    def hdr(name, unit):
        h = fits.Header()
        h["BUNIT"] = unit
        h["CTYPE1"], h["CTYPE2"] = "OFFSET-X", "OFFSET-Y"
        h["CUNIT1"], h["CUNIT2"] = "arcsec", "arcsec"
        h["CRPIX1"], h["CRPIX2"] = centre[0] + 1.0, centre[1] + 1.0
        h["CRVAL1"], h["CRVAL2"] = 0.0, 0.0
        h["CDELT1"], h["CDELT2"] = spaxel, spaxel
        h["ORIGIN"] = "twmock"
        h["INCL"], h["PA"] = incl, pa_disk
        h["SPAXSIZE"], h["DISTMPC"] = spaxel, distance
        return h
    good = valid & np.isfinite(flux) & np.isfinite(vel)
    hl = [fits.PrimaryHDU(header=fits.Header([("ORIGIN", "twmock")])),
          fits.ImageHDU(np.where(good, flux, 0.0), header=hdr("FLUX", "solMass"), name="FLUX"),
          fits.ImageHDU(np.where(good, vel, 0.0), header=hdr("VEL", "km/s"), name="VEL")]
    if flux_err is not None:
        hl.append(fits.ImageHDU(np.where(good, flux_err, 0.0), header=hdr("FLUX_ERR", "solMass"),
                                name="FLUX_ERR"))
    if vel_err is not None:
        hl.append(fits.ImageHDU(np.where(good, vel_err, 0.0), header=hdr("VEL_ERR", "km/s"),
                                name="VEL_ERR"))
    hl.append(fits.ImageHDU((~good).astype(np.uint8), header=hdr("MASK", ""), name="MASK"))
    fits.HDUList(hl).writeto(path, overwrite=True, checksum=True)
