// A map set as a MaNGA DAP MAPS file, laid out as the DR17 DAP data model
// (DAP 3.1.0; Westfall et al. 2019, AJ 158, 231). Sources, cited per card
// below as [DM] sdss/mangadap docs/datamodel.rst "DAP MAPS file" (extension
// names, channels, BUNIT, float32 data, int32 masks, the SDSS HDUCLASS
// cards), [MD] docs/metadatamodel.rst (primary cards) and [BM]
// docs/tables/dapmapsbitmask.rst (MANGA_DAPPIXMASK bits), all of
// sdss/mangadap 3.1.2 (the DR17 documentation release of the 3.1.0 code).
//
// Written: SPX_SKYCOO, SPX_MFLUX(_IVAR), SPX_SNR, BINID, STELLAR_VEL(_IVAR,
// _MASK), STELLAR_SIGMA(_IVAR, _MASK) when the mock has a dispersion. Not
// written (a mock has no spectra): SPX_ELLCOO, the BIN_* maps, STELLAR_FOM,
// EMLINE_*, SPECINDEX_*.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "fits/fits_cards.hpp"
#include "fits/layout_sky_grid.hpp"
#include "twcore/error.hpp"
#include "twcore/survey_maps.hpp"

namespace twcore::detail {

namespace {

constexpr double c_kms = 299792.458;
// [BM] MANGA_DAPPIXMASK: bit 4 NOVALUE ("spaxel was not fit because it was
// excluded by the binning"), bit 30 DONOTUSE ("do not use this spaxel for science").
constexpr std::int32_t novalue = 1 << 4;
constexpr std::int32_t donotuse = 1 << 30;

// The input redshift whose angular-diameter distance (the distance the
// readers of this layout derive from SCINPVEL, survey_maps.hpp) is the
// mock's: D_A rises monotonically to z ~ 1.6.
double redshift_of_distance(double distance_mpc, const std::string& where) {
  double lo = 0.0, hi = 1.5;
  if (!(distance_mpc > 0.0 && distance_mpc < angular_diameter_distance_mpc(hi))) {
    throw InputError(where + ": distance " + std::to_string(distance_mpc) +
                     " Mpc: layout manga_dap writes it as an input redshift (SCINPVEL), which needs a "
                     "distance below the angular-diameter distance at z = 1.5");
  }
  for (int k = 0; k < 100 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    (mid > 0.0 && angular_diameter_distance_mpc(mid) < distance_mpc ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

enum class HduClass { data, error, quality };

struct Plane {
  const char* extname;
  const char* base;  // the property: STELLAR_VEL for STELLAR_VEL_IVAR
  HduClass kind;
  bool has_ivar;                      // the property has an _IVAR extension (ERRDATA)
  bool has_mask;                      // ... and a _MASK extension (QUALDATA)
  const char* bunit;                  // nullptr: no BUNIT (dimensionless, masks, ids)
  std::vector<const char*> channels;  // C01, C02, ... of a 3-D extension
};

void write_plane(const FitsHandle& f, const LayoutSkyGrid& g, const Plane& p, int bitpix, int datatype,
                 const void* data, const std::string& fluxunit = "") {
  const long nch = p.channels.empty() ? 1 : static_cast<long>(p.channels.size());
  long naxes[3] = {g.nx, g.ny, nch};
  int status = 0;
  fits_create_img(f.get(), bitpix, p.channels.empty() ? 2 : 3, naxes, &status);
  f.check(status, std::string("HDU ") + p.extname + ": creating the image");
  write_string(f, "EXTNAME", p.extname, "");
  if (p.bunit != nullptr) write_string(f, "BUNIT", p.bunit, "[DM] unit of pixel value");
  if (!fluxunit.empty())
    write_string(f, "FLUXUNIT", fluxunit,
                 "twmock's flux unit (BUNIT of the DAP: 1E-17 erg/s/cm^2/ang/spaxel)");
  // [DM] "HDUCLASS": SDSS; HDUCLAS1 IMAGE (2-D) or CUBE (3-D); HDUCLAS2 DATA,
  // ERROR or QUALITY; errors HDUCLAS3 INVMSE (inverse variance), masks
  // FLAG32BIT; each HDU names its partners in ERRDATA, QUALDATA, SCIDATA.
  write_string(f, "HDUCLASS", "SDSS", "SDSS format class");
  write_string(f, "HDUCLAS1", p.channels.empty() ? "IMAGE" : "CUBE", "Data format");
  const std::string base = p.base, ivar = base + "_IVAR", mask = base + "_MASK";
  switch (p.kind) {
    case HduClass::data:
      write_string(f, "HDUCLAS2", "DATA", "");
      if (p.has_ivar) write_string(f, "ERRDATA", ivar, "Associated inv. variance extension");
      if (p.has_mask) write_string(f, "QUALDATA", mask, "Associated quality extension");
      break;
    case HduClass::error:
      write_string(f, "HDUCLAS2", "ERROR", "");
      write_string(f, "HDUCLAS3", "INVMSE", "Value is inverse mean-square error");
      write_string(f, "SCIDATA", base, "Associated data extension");
      if (p.has_mask) write_string(f, "QUALDATA", mask, "Associated quality extension");
      break;
    case HduClass::quality:
      write_string(f, "HDUCLAS2", "QUALITY", "");
      write_string(f, "HDUCLAS3", "FLAG32BIT", "");
      write_string(f, "SCIDATA", base, "Associated data extension");
      if (p.has_ivar) write_string(f, "ERRDATA", ivar, "Associated inv. variance extension");
      write_string(f, "MASKNAME", "MANGA_DAPPIXMASK", "[BM] bits of the mask");
      break;
  }
  for (std::size_t k = 0; k < p.channels.size(); ++k) {
    char key[24];
    std::snprintf(key, sizeof key, "C%02zu", k + 1);
    write_string(f, key, p.channels[k], ("Data in channel " + std::to_string(k + 1)).c_str());
  }
  write_sky_wcs(f, g, true);  // [DM] each map carries the DRP cube's spatial WCS (CD form)
  const LONGLONG n = static_cast<LONGLONG>(g.nx) * g.ny * nch;
  fits_write_img(f.get(), datatype, 1, n, const_cast<void*>(data), &status);
  f.check(status, std::string("HDU ") + p.extname + ": writing " + std::to_string(n) + " pixels");
  write_checksum_cards(f.get(), &status);
  f.check(status, std::string("HDU ") + p.extname + ": writing CHECKSUM/DATASUM");
}

// 1 / sigma^2 at valid spaxels, 0 elsewhere ([DM]: an inverse variance of 0
// is no measurement).
std::vector<double> inverse_variance(const MapSet& m, const Image& err) {
  std::vector<double> out(m.flux.size(), 0.0);
  for (int iy = 0; iy < m.ny(); ++iy)
    for (int ix = 0; ix < m.nx(); ++ix)
      if (m.valid(ix, iy)) out[m.flux.index(ix, iy)] = 1.0 / (err(ix, iy) * err(ix, iy));
  return out;
}

}  // namespace

void write_dap_maps(const MapSet& m, const LayoutSkyGrid& g, const std::filesystem::path& temp,
                    const std::string& where) {
  FitsHandle f = FitsHandle::create(temp, where);
  int status = 0;
  fits_create_img(f.get(), BYTE_IMG, 0, nullptr, &status);
  f.check(status, "creating the primary HDU");
  // [MD] primary header: DAPFRMT (MAPS), DAPTYPE ([BINTYPE]-[SCTPL]-[ELTPL]),
  // VERSDAP, OBJRA/OBJDEC (the galaxy), IFURA/IFUDEC (the bundle centre),
  // SCINPVEL (cz of the input redshift; velocities are relative to it),
  // DAPQUAL (DAP_QUAL bits, 0 = good), BINKEY, SCKEY.
  write_string(f, "AUTHOR", "twmock mock in the MaNGA DAP DR17 layout", "");
  write_string(f, "DAPFRMT", "MAPS", "[MD] DAP file format");
  write_string(f, "DAPTYPE", m.bin_id ? "VOR-MOCK-NONE" : "SPX-MOCK-NONE", "[MD] binning-template-lines");
  write_string(f, "VERSDAP", "3.1.0", "[MD] data model followed (DR17); written by twmock");
  write_string(f, "BINKEY", m.bin_id ? "VOR" : "SPX", "[MD] spatial binning: twmock's Voronoi, or none");
  write_string(f, "SCKEY", "MOCK", "[MD] no template fit: twmock's moments");
  write_long(f, "DAPQUAL", 0, "[MD] DAP_QUAL: no flags");
  write_double(f, "OBJRA", g.centre_sky.ra_deg, "[MD] [deg] galaxy centre");
  write_double(f, "OBJDEC", g.centre_sky.dec_deg, "[MD] [deg] galaxy centre");
  write_double(f, "IFURA", g.centre_sky.ra_deg, "[MD] [deg] bundle centre (the galaxy's)");
  write_double(f, "IFUDEC", g.centre_sky.dec_deg, "[MD] [deg] bundle centre (the galaxy's)");
  const double z = redshift_of_distance(m.geometry.distance_mpc, where);
  write_double(f, "SCINPVEL", c_kms * z,
               "[MD] [km/s] cz; D_A(z) = DISTMPC (flat LCDM, H0 = 67.7, Om = 0.31)");
  write_double(f, "DISTMPC", m.geometry.distance_mpc, "[Mpc] twmock: the mock's distance");
  if (m.provenance.omega_true_kms_kpc)
    write_double(f, "OMEGATRU", *m.provenance.omega_true_kms_kpc, "[km/s/kpc] twmock: true pattern speed");
  write_string(f, "MASKNAME", "MANGA_DAPPIXMASK", "[BM]");
  write_checksum_cards(f.get(), &status);
  f.check(status, "primary HDU: writing CHECKSUM/DATASUM");

  const std::size_t n = m.flux.size();
  // BINID: the mock's Voronoi bins, else one bin per valid spaxel; -1 = in
  // no bin ([DM]). The same binning in all five channels (a mock has one).
  std::vector<double> ids(n, -1.0);
  std::vector<double> mask(n, 0.0);
  int next = 0;
  if (m.bin_id)
    for (const int id : *m.bin_id) next = std::max(next, id + 1);
  for (int iy = 0; iy < m.ny(); ++iy)
    for (int ix = 0; ix < m.nx(); ++ix) {
      const std::size_t k = m.flux.index(ix, iy);
      if (!m.valid(ix, iy)) {
        mask[k] = static_cast<double>(novalue | donotuse);
        continue;
      }
      // A valid spaxel in no bin of the mock is a bin of its own.
      ids[k] = m.bin_id && (*m.bin_id)[k] >= 0 ? (*m.bin_id)[k] : next++;
    }
  const auto sky_int = [&](const std::vector<double>& v) {
    const std::vector<double> s = g.sky(v);
    return std::vector<std::int32_t>(s.begin(), s.end());
  };
  const std::vector<std::int32_t> mask32 = sky_int(mask);
  // [DM] SPX_SKYCOO: "sky-right offsets -- +x toward +RA and +y toward +DEC
  // -- of each spaxel from the galaxy center", arcsec: the gnomonic standard
  // coordinates of the WCS above, tangent at the galaxy.
  std::vector<double> skycoo(2 * n);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy) * g.nx + ix;
      skycoo[k] = -(ix - g.centre_x) * g.spaxel_arcsec;
      skycoo[n + k] = (iy - g.centre_y) * g.spaxel_arcsec;
    }
  write_plane(f, g,
              {"SPX_SKYCOO", "SPX_SKYCOO", HduClass::data, false, false, "arcsec", {"On-sky X", "On-sky Y"}},
              FLOAT_IMG, TDOUBLE, skycoo.data());
  // [DM] SPX_MFLUX is the g-band-weighted mean flux density in
  // 1E-17 erg/s/cm^2/ang/spaxel; a mock's flux is its own (MapSet::flux_unit,
  // also in FLUXUNIT): TW needs the light's distribution, not its scale.
  const std::string flux_unit = m.flux_unit.empty() ? std::string("unknown") : m.flux_unit;
  const std::string flux_ivar_unit = "(" + flux_unit + ")^{-2}";
  std::vector<double> plane = g.sky(m.flux);
  write_plane(f, g, {"SPX_MFLUX", "SPX_MFLUX", HduClass::data, true, false, flux_unit.c_str(), {}}, FLOAT_IMG,
              TDOUBLE, plane.data(), flux_unit);
  plane = g.sky(inverse_variance(m, *m.flux_err));
  write_plane(f, g,
              {"SPX_MFLUX_IVAR", "SPX_MFLUX", HduClass::error, false, false, flux_ivar_unit.c_str(), {}},
              FLOAT_IMG, TDOUBLE, plane.data());
  std::vector<double> snr(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    if ((*m.flux_err).data()[k] > 0.0) snr[k] = m.flux.data()[k] / (*m.flux_err).data()[k];
  plane = g.sky(snr);
  write_plane(f, g, {"SPX_SNR", "SPX_SNR", HduClass::data, false, false, nullptr, {}}, FLOAT_IMG, TDOUBLE,
              plane.data());
  std::vector<std::int32_t> binid;
  const std::vector<std::int32_t> one = sky_int(ids);
  for (int c = 0; c < 5; ++c) binid.insert(binid.end(), one.begin(), one.end());
  write_plane(f, g,
              {"BINID",
               "BINID",
               HduClass::data,
               false,
               false,
               nullptr,
               {"BINNED_SPECTRA", "STELLAR_CONTINUA", "EMLINE_MOMENTS", "EMLINE_MODELS", "SPECTRAL_INDICES"}},
              LONG_IMG, TINT, binid.data());
  // Velocities relative to SCINPVEL ([DM]); 0 where not measured.
  std::vector<double> vel(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    if (ids[k] >= 0.0) vel[k] = m.velocity.data()[k];
  plane = g.sky(vel);
  write_plane(f, g, {"STELLAR_VEL", "STELLAR_VEL", HduClass::data, true, true, "km/s", {}}, FLOAT_IMG,
              TDOUBLE, plane.data());
  plane = g.sky(inverse_variance(m, *m.velocity_err));
  write_plane(f, g, {"STELLAR_VEL_IVAR", "STELLAR_VEL", HduClass::error, false, true, "(km/s)^{-2}", {}},
              FLOAT_IMG, TDOUBLE, plane.data());
  write_plane(f, g, {"STELLAR_VEL_MASK", "STELLAR_VEL", HduClass::quality, true, false, nullptr, {}},
              LONG_IMG, TINT, mask32.data());
  if (m.dispersion) {
    // The mock's dispersion has no error: its inverse variance is 0 (unknown).
    std::vector<double> sig(n, 0.0);
    for (std::size_t k = 0; k < n; ++k)
      if (ids[k] >= 0.0) sig[k] = m.dispersion->data()[k];
    plane = g.sky(sig);
    write_plane(f, g, {"STELLAR_SIGMA", "STELLAR_SIGMA", HduClass::data, true, true, "km/s", {}}, FLOAT_IMG,
                TDOUBLE, plane.data());
    const std::vector<double> zero(n, 0.0);
    write_plane(f, g,
                {"STELLAR_SIGMA_IVAR", "STELLAR_SIGMA", HduClass::error, false, true, "(km/s)^{-2}", {}},
                FLOAT_IMG, TDOUBLE, zero.data());
    write_plane(f, g, {"STELLAR_SIGMA_MASK", "STELLAR_SIGMA", HduClass::quality, true, false, nullptr, {}},
                LONG_IMG, TINT, mask32.data());
  }
  f.close();
}

}  // namespace twcore::detail
