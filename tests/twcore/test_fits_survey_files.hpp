#pragma once
// Writers of survey products laid out from their published data models, for
// the tests (never from twmock's own writer):
//  - MaNGA DAP MAPS: the DR17 DAP data model (sdss/mangadap docs/datamodel.rst,
//    "DAP MAPS file" and "HDUCLASS"; Westfall et al. 2019, AJ 158, 231):
//    primary DAPFRMT = 'MAPS', DAPTYPE, PLATEIFU, OBJRA, OBJDEC, SCINPVEL;
//    SPX_SKYCOO (2 channels, arcsec, +x toward +RA, +y toward +DEC from the
//    galaxy centre), SPX_ELLCOO, SPX_MFLUX(_IVAR), SPX_SNR, BINID (5 channels:
//    binned spectra, stellar continuum, emission-line moments, emission-line
//    models, spectral indices; -1 outside), STELLAR_VEL(_IVAR, _MASK),
//    STELLAR_SIGMA(_IVAR, _MASK), EMLINE_GFLUX / EMLINE_GVEL / EMLINE_GSIGMA
//    (35 channels named by C01..C35, MPL-9/DR17 list) with _IVAR and _MASK;
//    float32 maps, int32 MANGA_DAPPIXMASK masks (bit 0 NOCOV, 3 FORESTAR,
//    5 UNRELIABLE, 30 DONOTUSE), ivar = 0 and value 0 where there is no data;
//    HDUCLASS = 'SDSS', HDUCLAS2 = DATA / ERROR (HDUCLAS3 = 'INVMSE') / QUALITY;
//    a RA---TAN / DEC--TAN WCS with a CD matrix in every map;
//  - GIST / nGIST runs (geckos-survey/gist-geckos: spatialBinning/voronoi.py
//    save_table, stellarKinematics/ppxf_kin_wrapper.py save_ppxf, utils
//    savefitsmaps): <RUN>_table.fits (PIXSIZE; TABLE: ID, BIN_ID, X, Y, FLUX,
//    SNR, XBIN, YBIN, SNRBIN, NSPAX; an empty image HDU with the cube's WCS),
//    <RUN>_kin.fits (KIN_DATA: V, SIGMA, FORM_ERR_V, FORM_ERR_SIGMA, one row
//    per bin), <RUN>_mask.fits (MASK, MASK_DEFUNCT), <RUN>_KIN_maps.fits and
//    <RUN>_SPATIAL_BINNING_maps.fits (one image per quantity, NaN outside the
//    bins, the WCS in CDELT/PC form);
//  - PHANGS-MUSE DR1 MAPS (Emsellem et al. 2022, A&A 659, A191, Sect. 6):
//    FLUX, SNR, V_STARS, FORM_ERR_V_STARS, SIGMA_STARS, FORM_ERR_SIGMA_STARS,
//    HA6562_FLUX(_ERR), HA6562_VEL(_ERR), HA6562_SIGMA(_ERR), NaN where no
//    value, with the mosaic's celestial WCS.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "test_fits_raw.hpp"

namespace twmock_test {

// A celestial TAN WCS: reference pixel (1-based), its RA/Dec, the CD matrix
// (deg/pixel; rows: East, North components of the +x and +y pixel steps).
struct CelestialCards {
  double crpix[2] = {1.0, 1.0};
  double crval[2] = {150.0, 30.0};
  double cd[2][2] = {{-0.5 / 3600.0, 0.0}, {0.0, 0.5 / 3600.0}};
};

// North at grid angle north_deg from +X_grid; East 90 deg counterclockwise
// from North (the sky as seen, e.g. North up East left) or clockwise.
inline CelestialCards field_wcs(double spaxel_arcsec, double north_deg, bool east_ccw, double crpix1,
                                double crpix2, double ra = 150.0, double dec = 30.0) {
  const double d = 3.14159265358979323846 / 180.0;
  const double s = spaxel_arcsec / 3600.0;
  const double e = north_deg + (east_ccw ? 90.0 : -90.0);
  CelestialCards w;
  w.crpix[0] = crpix1;
  w.crpix[1] = crpix2;
  w.crval[0] = ra;
  w.crval[1] = dec;
  w.cd[0][0] = s * std::cos(e * d);
  w.cd[0][1] = s * std::sin(e * d);
  w.cd[1][0] = s * std::cos(north_deg * d);
  w.cd[1][1] = s * std::sin(north_deg * d);
  return w;
}

// RA, Dec (deg) of the 0-based pixel (x, y): the gnomonic inverse written out
// (Calabretta & Greisen 2002, Sect. 5.1.3), independent of wcslib.
inline std::array<double, 2> tan_pixel_to_sky(const CelestialCards& w, double x, double y) {
  const double d = 3.14159265358979323846 / 180.0;
  const double dx = x + 1.0 - w.crpix[0], dy = y + 1.0 - w.crpix[1];
  const double xi = (w.cd[0][0] * dx + w.cd[0][1] * dy) * d;
  const double eta = (w.cd[1][0] * dx + w.cd[1][1] * dy) * d;
  const double a0 = w.crval[0] * d, d0 = w.crval[1] * d;
  const double den = std::cos(d0) - eta * std::sin(d0);
  const double ra = a0 + std::atan2(xi, den);
  const double dec = std::atan2(std::sin(d0) + eta * std::cos(d0), std::hypot(xi, den));
  return {ra / d, dec / d};
}

inline void write_celestial(RawFits& f, const CelestialCards& w, bool cdelt_pc = false, int wcsaxes = 2) {
  f.key_lng("WCSAXES", wcsaxes);
  f.key_str("CTYPE1", "RA---TAN");
  f.key_str("CTYPE2", "DEC--TAN");
  f.key_str("CUNIT1", "deg");
  f.key_str("CUNIT2", "deg");
  f.key_dbl("CRPIX1", w.crpix[0]);
  f.key_dbl("CRPIX2", w.crpix[1]);
  f.key_dbl("CRVAL1", w.crval[0]);
  f.key_dbl("CRVAL2", w.crval[1]);
  if (!cdelt_pc) {
    f.key_dbl("CD1_1", w.cd[0][0]);
    f.key_dbl("CD1_2", w.cd[0][1]);
    f.key_dbl("CD2_1", w.cd[1][0]);
    f.key_dbl("CD2_2", w.cd[1][1]);
    return;
  }
  // CDELTi with PCi_j = CD / CDELT row by row (astropy's to_header form).
  const double c1 = std::hypot(w.cd[0][0], w.cd[0][1]) * (w.cd[0][0] < 0.0 ? -1.0 : 1.0);
  const double c2 = std::hypot(w.cd[1][0], w.cd[1][1]);
  f.key_dbl("CDELT1", c1);
  f.key_dbl("CDELT2", c2);
  f.key_dbl("PC1_1", w.cd[0][0] / c1);
  f.key_dbl("PC1_2", w.cd[0][1] / c1);
  f.key_dbl("PC2_1", w.cd[1][0] / c2);
  f.key_dbl("PC2_2", w.cd[1][1] / c2);
}

// Maps on the file's grid, row-major (ix fastest); `covered` false = no data.
struct SurveyField {
  int nx = 0, ny = 0;
  std::vector<double> flux, vel, sigma;
  std::vector<char> covered;
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
};

// ---- MaNGA DAP MAPS --------------------------------------------------------

struct DapFile {
  SurveyField maps;
  CelestialCards wcs;
  double objra = 150.0, objdec = 30.0;
  double scinpvel = 6000.0;         // cz of the input redshift, km/s
  std::vector<std::uint32_t> bits;  // extra MANGA_DAPPIXMASK bits per spaxel (size 0 = none)
  double vel_err_kms = 5.0;
  double skycoo_nucleus[2] = {0.0, 0.0};  // where SPX_SKYCOO = 0 (0-based pixel)
  int line_channel = 23;                  // Ha-6564 is C24 in MPL-9/DR17
};

inline const std::array<const char*, 35>& dap_line_names() {
  static const std::array<const char*, 35> names = {
      "OII-3727",   "OII-3729",   "H12-3751",   "H11-3771",  "Hthe-3798", "Heta-3836", "NeIII-3869",
      "HeI-3889",   "Hzet-3890",  "NeIII-3968", "Heps-3971", "Hdel-4102", "Hgam-4341", "HeII-4687",
      "Hb-4862",    "OIII-4960",  "OIII-5008",  "NI-5199",   "NI-5201",   "HeI-5877",  "OI-6302",
      "OI-6365",    "NII-6549",   "Ha-6564",    "NII-6585",  "SII-6718",  "SII-6732",  "HeI-7067",
      "ArIII-7137", "ArIII-7753", "Peta-9017",  "SIII-9071", "Pzet-9231", "SIII-9533", "Peps-9548"};
  return names;
}

inline void write_manga_dap(const std::filesystem::path& path, const DapFile& d) {
  const SurveyField& m = d.maps;
  const std::size_t n = m.size();
  const long nx = m.nx, ny = m.ny;
  constexpr std::uint32_t nocov = 1u << 0, donotuse = 1u << 30;
  RawFits f(path);
  f.key_str("DAPFRMT", "MAPS");
  f.key_str("DAPTYPE", "HYB10-MILESHC-MASTARHC2");
  f.key_str("PLATEIFU", "8138-12704");
  f.key_dbl("OBJRA", d.objra);
  f.key_dbl("OBJDEC", d.objdec);
  f.key_dbl("SCINPVEL", d.scinpvel);
  f.key_lng("DAPQUAL", 0);
  auto hduclass = [&](const char* clas1, const char* clas2, const std::string& err, const std::string& qual) {
    f.key_str("HDUCLASS", "SDSS");
    f.key_str("HDUCLAS1", clas1);
    f.key_str("HDUCLAS2", clas2);
    if (std::string(clas2) == "ERROR") f.key_str("HDUCLAS3", "INVMSE");
    if (!err.empty()) f.key_str("ERRDATA", err);
    if (!qual.empty()) f.key_str("QUALDATA", qual);
  };
  auto channels = [&](const std::vector<std::string>& names) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      char key[32];
      std::snprintf(key, sizeof(key), "C%02zu", c + 1);
      f.key_str(key, names[c]);
    }
  };
  auto covered = [&](std::size_t k) { return m.covered[k] != 0; };
  std::vector<double> mask(n), ivar_v(n), ivar_f(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t b = covered(k) ? 0u : (nocov | donotuse);
    if (!d.bits.empty()) b |= d.bits[k];
    mask[k] = static_cast<double>(b);
    ivar_v[k] = covered(k) ? 1.0 / (d.vel_err_kms * d.vel_err_kms) : 0.0;
    ivar_f[k] = covered(k) && m.flux[k] > 0.0 ? 1.0 / std::pow(0.01 * m.flux[k], 2) : 0.0;
  }
  auto or_zero = [&](const std::vector<double>& v) {
    std::vector<double> out(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = covered(k) ? v[k] : 0.0;
    return out;
  };
  // SPX_SKYCOO: the tangent-plane offsets of each spaxel from the nucleus.
  std::vector<double> sky(2 * n);
  for (long iy = 0; iy < ny; ++iy) {
    for (long ix = 0; ix < nx; ++ix) {
      const double dx = ix - d.skycoo_nucleus[0], dy = iy - d.skycoo_nucleus[1];
      sky[static_cast<std::size_t>(iy * nx + ix)] = (d.wcs.cd[0][0] * dx + d.wcs.cd[0][1] * dy) * 3600.0;
      sky[n + static_cast<std::size_t>(iy * nx + ix)] = (d.wcs.cd[1][0] * dx + d.wcs.cd[1][1] * dy) * 3600.0;
    }
  }
  f.image("SPX_SKYCOO", nx, ny, 2, sky, FLOAT_IMG);
  f.key_str("BUNIT", "arcsec");
  hduclass("CUBE", "DATA", "", "");
  channels({"On-sky X", "On-sky Y"});
  write_celestial(f, d.wcs);
  f.image("SPX_ELLCOO", nx, ny, 4, std::vector<double>(4 * n, 0.0), FLOAT_IMG);
  hduclass("CUBE", "DATA", "", "");
  channels({"Elliptical radius", "R/Re", "R h/kpc", "Elliptical azimuth"});
  write_celestial(f, d.wcs);
  f.image("SPX_MFLUX", nx, ny, 1, or_zero(m.flux), FLOAT_IMG);
  f.key_str("BUNIT", "1E-17 erg/s/cm^2/ang/spaxel");
  hduclass("IMAGE", "DATA", "SPX_MFLUX_IVAR", "");
  write_celestial(f, d.wcs);
  f.image("SPX_MFLUX_IVAR", nx, ny, 1, ivar_f, FLOAT_IMG);
  f.key_str("BUNIT", "(1E-17 erg/s/cm^2/ang/spaxel)^{-2}");
  hduclass("IMAGE", "ERROR", "", "");
  f.key_str("SCIDATA", "SPX_MFLUX");
  write_celestial(f, d.wcs);
  f.image("SPX_SNR", nx, ny, 1, std::vector<double>(n, 30.0), FLOAT_IMG);
  write_celestial(f, d.wcs);
  std::vector<double> binid(5 * n);
  for (std::size_t c = 0; c < 5; ++c)
    for (std::size_t k = 0; k < n; ++k) binid[c * n + k] = covered(k) ? static_cast<double>(k) : -1.0;
  f.image("BINID", nx, ny, 5, binid, LONG_IMG);
  hduclass("CUBE", "DATA", "", "");
  channels({"BINNED_SPECTRA", "STELLAR_CONTINUA", "EMLINE_MOMENTS", "EMLINE_MODELS", "SPECTRAL_INDICES"});
  write_celestial(f, d.wcs);
  f.image("STELLAR_VEL", nx, ny, 1, or_zero(m.vel), FLOAT_IMG);
  f.key_str("BUNIT", "km/s");
  hduclass("IMAGE", "DATA", "STELLAR_VEL_IVAR", "STELLAR_VEL_MASK");
  write_celestial(f, d.wcs);
  f.image("STELLAR_VEL_IVAR", nx, ny, 1, ivar_v, FLOAT_IMG);
  f.key_str("BUNIT", "(km/s)^{-2}");
  hduclass("IMAGE", "ERROR", "", "");
  f.key_str("SCIDATA", "STELLAR_VEL");
  write_celestial(f, d.wcs);
  f.image("STELLAR_VEL_MASK", nx, ny, 1, mask, LONG_IMG);
  hduclass("IMAGE", "QUALITY", "", "");
  f.key_str("SCIDATA", "STELLAR_VEL");
  write_celestial(f, d.wcs);
  f.image("STELLAR_SIGMA", nx, ny, 1, or_zero(m.sigma), FLOAT_IMG);
  f.key_str("BUNIT", "km/s");
  hduclass("IMAGE", "DATA", "STELLAR_SIGMA_IVAR", "STELLAR_SIGMA_MASK");
  write_celestial(f, d.wcs);
  f.image("STELLAR_SIGMA_IVAR", nx, ny, 1, ivar_v, FLOAT_IMG);
  hduclass("IMAGE", "ERROR", "", "");
  write_celestial(f, d.wcs);
  f.image("STELLAR_SIGMA_MASK", nx, ny, 1, mask, LONG_IMG);
  hduclass("IMAGE", "QUALITY", "", "");
  write_celestial(f, d.wcs);
  // Emission lines: the model in the H-alpha channel, a value that would
  // show in every other channel.
  const std::size_t nl = dap_line_names().size();
  std::vector<std::string> names(dap_line_names().begin(), dap_line_names().end());
  auto stack = [&](const std::vector<double>& line, double other) {
    std::vector<double> v(nl * n);
    for (std::size_t c = 0; c < nl; ++c)
      for (std::size_t k = 0; k < n; ++k)
        v[c * n + k] = !covered(k) ? 0.0 : (static_cast<int>(c) == d.line_channel ? line[k] : other + c);
    return v;
  };
  std::vector<double> lmask(nl * n), livar_v(nl * n), livar_f(nl * n);
  for (std::size_t c = 0; c < nl; ++c)
    for (std::size_t k = 0; k < n; ++k) {
      lmask[c * n + k] = mask[k];
      livar_v[c * n + k] = ivar_v[k];
      livar_f[c * n + k] = ivar_f[k];
    }
  const std::pair<const char*, std::vector<double>> groups[] = {{"EMLINE_GFLUX", stack(m.flux, 1.0)},
                                                                {"EMLINE_GVEL", stack(m.vel, 900.0)},
                                                                {"EMLINE_GSIGMA", stack(m.sigma, 50.0)}};
  for (const auto& [name, values] : groups) {
    const std::string base = name;
    f.image(base, nx, ny, static_cast<long>(nl), values, FLOAT_IMG);
    if (base != "EMLINE_GFLUX") f.key_str("BUNIT", "km/s");
    hduclass("CUBE", "DATA", base + "_IVAR", base + "_MASK");
    channels(names);
    write_celestial(f, d.wcs);
    f.image(base + "_IVAR", nx, ny, static_cast<long>(nl), base == "EMLINE_GFLUX" ? livar_f : livar_v,
            FLOAT_IMG);
    hduclass("CUBE", "ERROR", "", "");
    channels(names);
    write_celestial(f, d.wcs);
    f.image(base + "_MASK", nx, ny, static_cast<long>(nl), lmask, LONG_IMG);
    hduclass("CUBE", "QUALITY", "", "");
    channels(names);
    write_celestial(f, d.wcs);
  }
  f.close();
}

// ---- GIST / nGIST ----------------------------------------------------------

struct GistRun {
  SurveyField maps;
  CelestialCards wcs;
  double pixsize = 0.2;
  double origin[2] = {0.0, 0.0};  // ORIGIN of the GIST config (0-based pixel of the centre)
  int zero_bin_masked = -1;       // a spaxel outside the bins whose BIN_ID is -0 (MASK = 1 tells it)
};

// Bin number of each covered spaxel: a fixed permutation, so that the kin
// table's row order differs from the spaxels'.
inline std::vector<long> gist_bins(const SurveyField& m) {
  std::vector<long> order;
  for (std::size_t k = 0; k < m.size(); ++k)
    if (m.covered[k] != 0) order.push_back(static_cast<long>(k));
  std::vector<long> bin(m.size(), -1);
  const std::size_t nb = order.size();
  for (std::size_t j = 0; j < nb; ++j)
    bin[static_cast<std::size_t>(order[j])] = static_cast<long>((j * 7919) % nb);
  return bin;
}

inline void write_gist_tables(const std::filesystem::path& dir, const std::string& run, const GistRun& g) {
  const SurveyField& m = g.maps;
  const std::vector<long> bin = gist_bins(m);
  std::size_t nb = 0;
  for (const long b : bin) nb += b >= 0 ? 1 : 0;
  std::vector<double> id, bid, x, y, flux, snr, xbin, ybin, snrbin, nspax, mask, defunct;
  for (long iy = 0; iy < m.ny; ++iy) {
    for (long ix = 0; ix < m.nx; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy * m.nx + ix);
      id.push_back(static_cast<double>(k));
      const bool zero_masked = static_cast<long>(k) == g.zero_bin_masked;
      // Outside the bins GIST stores minus the nearest bin (here bin 3, or -0).
      bid.push_back(bin[k] >= 0 ? static_cast<double>(bin[k]) : (zero_masked ? 0.0 : -3.0));
      x.push_back((ix - g.origin[0]) * g.pixsize);
      y.push_back((iy - g.origin[1]) * g.pixsize);
      flux.push_back(m.covered[k] != 0 ? m.flux[k] : 0.0);
      snr.push_back(40.0);
      xbin.push_back(x.back());
      ybin.push_back(y.back());
      snrbin.push_back(40.0);
      nspax.push_back(1.0);
      mask.push_back(m.covered[k] != 0 ? 0.0 : 1.0);
      defunct.push_back(0.0);
    }
  }
  {
    RawFits f(dir / (run + "_table.fits"));
    f.key_dbl("PIXSIZE", g.pixsize);
    f.table("TABLE", {"ID", "BIN_ID", "X", "Y", "FLUX", "SNR", "XBIN", "YBIN", "SNRBIN", "NSPAX"},
            {"J", "J", "D", "D", "D", "D", "D", "D", "D", "J"},
            {id, bid, x, y, flux, snr, xbin, ybin, snrbin, nspax});
    // The cube's WCS (three axes, the third the wavelength), on an empty image.
    f.empty_image();
    write_celestial(f, g.wcs, true, 3);
    f.key_str("CTYPE3", "AWAV");
    f.key_str("CUNIT3", "Angstrom");
    f.key_dbl("CRPIX3", 1.0);
    f.key_dbl("CRVAL3", 4750.0);
    f.key_dbl("CDELT3", 1.25);
    f.close();
  }
  {
    std::vector<double> v(nb), s(nb), ev(nb, 3.0), es(nb, 4.0);
    for (std::size_t k = 0; k < m.size(); ++k) {
      if (bin[k] < 0) continue;
      v[static_cast<std::size_t>(bin[k])] = m.vel[k];
      s[static_cast<std::size_t>(bin[k])] = m.sigma[k];
    }
    RawFits f(dir / (run + "_kin.fits"));
    f.table("KIN_DATA", {"V", "SIGMA", "FORM_ERR_V", "FORM_ERR_SIGMA"}, {"D", "D", "D", "D"}, {v, s, ev, es});
    f.close();
  }
  {
    RawFits f(dir / (run + "_mask.fits"));
    f.table("MASKFILE", {"MASK", "MASK_DEFUNCT"}, {"I", "I"}, {mask, defunct});
    f.close();
  }
}

inline void write_gist_maps(const std::filesystem::path& dir, const std::string& run, const GistRun& g) {
  const SurveyField& m = g.maps;
  const std::vector<long> bin = gist_bins(m);
  const double nan = std::nan("");
  auto image = [&](const std::vector<double>& v) {
    std::vector<double> out(m.size());
    for (std::size_t k = 0; k < m.size(); ++k) out[k] = m.covered[k] != 0 ? v[k] : nan;
    return out;
  };
  {
    RawFits f(dir / (run + "_KIN_maps.fits"));
    const std::vector<std::pair<const char*, std::vector<double>>> planes = {
        {"V", image(m.vel)},
        {"SIGMA", image(m.sigma)},
        {"FORM_ERR_V", image(std::vector<double>(m.size(), 3.0))},
        {"FORM_ERR_SIGMA", image(std::vector<double>(m.size(), 4.0))}};
    for (const auto& [name, v] : planes) {
      f.image(name, m.nx, m.ny, 1, v);
      write_celestial(f, g.wcs, true);
    }
    f.close();
  }
  {
    RawFits f(dir / (run + "_SPATIAL_BINNING_maps.fits"));
    std::vector<double> b(m.size());
    for (std::size_t k = 0; k < m.size(); ++k) b[k] = static_cast<double>(bin[k]);
    const std::vector<std::pair<const char*, std::vector<double>>> planes = {
        {"BINID", image(b)},
        {"FLUX", image(m.flux)},
        {"SNR", image(std::vector<double>(m.size(), 40.0))},
        {"SNRBIN", image(std::vector<double>(m.size(), 40.0))}};
    for (const auto& [name, v] : planes) {
      f.image(name, m.nx, m.ny, 1, v);
      write_celestial(f, g.wcs, true);
    }
    f.close();
  }
}

// ---- PHANGS-MUSE MAPS ------------------------------------------------------

inline void write_phangs(const std::filesystem::path& path, const SurveyField& m, const CelestialCards& wcs) {
  const double nan = std::nan("");
  auto image = [&](const std::vector<double>& v) {
    std::vector<double> out(m.size());
    for (std::size_t k = 0; k < m.size(); ++k) out[k] = m.covered[k] != 0 ? v[k] : nan;
    return out;
  };
  const std::vector<double> err_v(m.size(), 4.0), err_f(m.size(), 0.5);
  RawFits f(path);
  f.key_str("OBJECT", "NGC0000");
  const std::vector<std::tuple<const char*, std::vector<double>, const char*>> planes = {
      {"FLUX", image(m.flux), "1e-20 erg/(s cm2 Angstrom)"},
      {"SNR", image(std::vector<double>(m.size(), 30.0)), ""},
      {"V_STARS", image(m.vel), "km/s"},
      {"FORM_ERR_V_STARS", image(err_v), "km/s"},
      {"SIGMA_STARS", image(m.sigma), "km/s"},
      {"FORM_ERR_SIGMA_STARS", image(err_v), "km/s"},
      {"HA6562_FLUX", image(m.flux), "1e-20 erg/(s cm2)"},
      {"HA6562_FLUX_ERR", image(err_f), "1e-20 erg/(s cm2)"},
      {"HA6562_VEL", image(m.vel), "km/s"},
      {"HA6562_VEL_ERR", image(err_v), "km/s"},
      {"HA6562_SIGMA", image(m.sigma), "km/s"},
      {"HA6562_SIGMA_ERR", image(err_v), "km/s"}};
  for (const auto& [name, v, unit] : planes) {
    f.image(name, m.nx, m.ny, 1, v, FLOAT_IMG);
    if (*unit != '\0') f.key_str("BUNIT", unit);
    write_celestial(f, wcs);
  }
  f.close();
}

}  // namespace twmock_test
