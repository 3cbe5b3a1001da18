// A map set as an nGIST run's <RUN>_table.fits and <RUN>_KIN_maps.fits
// (nGIST, Fraser-McKelvie et al. 2025, A&A 700, A237; geckos-survey/gist-geckos):
//  - _table.fits [VT]: spatialBinning/voronoi.py save_table: an empty
//    primary HDU with PIXSIZE [arcsec]; binary table TABLE, one row per
//    spaxel of the cube, x running fastest, columns ID (J), BIN_ID (J; >= 0
//    the bin, < 0 outside: -(nearest bin)), X, Y (D, arcsec: (pixel - ORIGIN)
//    * PIXSIZE, readData/MUSE_WFM.py [RD]), FLUX, SNR, XBIN, YBIN, SNRBIN
//    (D), NSPAX (J); HDU 3 an empty image carrying the cube's WCS, as
//    astropy's WCS.to_header() writes it (CDELTi with PCi_j);
//  - _KIN_maps.fits [KM]: one image per stellar-kinematics column (V,
//    SIGMA, FORM_ERR_V) on the cube's grid with its WCS, NaN outside the
//    bins (the maps nGIST's savefitsmaps writes from _kin.fits).
// Velocities are relative to the galaxy (nGIST's: to the configured redshift).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fits/fits_cards.hpp"
#include "fits/layout_sky_grid.hpp"
#include "twcore/error.hpp"

namespace twcore::detail {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Bins of the sky grid: the mock's Voronoi bins, else one per valid spaxel.
struct SkyBins {
  std::vector<int> id;       // per sky pixel, -1 = outside (masked)
  std::vector<double> x, y;  // per bin: the mean X, Y of its spaxels (the bin's node)
  std::vector<double> flux, var;
  std::vector<int> n;
  std::vector<double> v, sigma, err;  // the bin's values (every spaxel of a bin has them)
};

SkyBins sky_bins(const MapSet& m, const LayoutSkyGrid& g, const std::string& where) {
  SkyBins b;
  const std::size_t npix = m.flux.size();
  b.id.assign(npix, -1);
  std::vector<int> renumber;  // mock bin -> sky bin, in sky-row order
  for (int iy = 0; iy < g.ny; ++iy)
    for (int sx = 0; sx < g.nx; ++sx) {
      const int ix = g.nx - 1 - sx;
      if (!m.valid(ix, iy)) continue;
      const std::size_t k = m.flux.index(ix, iy), s = static_cast<std::size_t>(iy) * g.nx + sx;
      int bin = -1;
      if (m.bin_id && (*m.bin_id)[k] >= 0) {
        const auto mb = static_cast<std::size_t>((*m.bin_id)[k]);
        if (mb >= renumber.size()) renumber.resize(mb + 1, -1);
        if (renumber[mb] < 0) renumber[mb] = static_cast<int>(b.n.size());
        bin = renumber[mb];
      } else {
        bin = static_cast<int>(b.n.size());
      }
      if (bin == static_cast<int>(b.n.size())) {
        for (auto* col : {&b.x, &b.y, &b.flux, &b.var}) col->push_back(0.0);
        b.n.push_back(0);
        b.v.push_back(m.velocity.data()[k]);
        b.sigma.push_back(m.dispersion ? m.dispersion->data()[k] : nan);
        b.err.push_back(m.velocity_err->data()[k]);
      }
      b.id[s] = bin;
      const auto u = static_cast<std::size_t>(bin);
      // [VT] a bin has one V and one error: a mock whose bins keep each
      // spaxel's velocity (observation.binning.average: flux) has no such value.
      if (m.velocity.data()[k] != b.v[u] || m.velocity_err->data()[k] != b.err[u]) {
        throw InputError(where + ": layout gist holds one velocity per bin, but Voronoi bin " +
                         std::to_string((*m.bin_id)[k]) +
                         " of the mock has several (observation.binning.average: flux keeps each spaxel's)");
      }
      b.x[u] += (sx - g.centre_x) * g.spaxel_arcsec;
      b.y[u] += (iy - g.centre_y) * g.spaxel_arcsec;
      b.flux[u] += m.flux.data()[k];
      if (m.flux_err) b.var[u] += m.flux_err->data()[k] * m.flux_err->data()[k];
      b.n[u] += 1;
    }
  for (std::size_t u = 0; u < b.n.size(); ++u) {
    b.x[u] /= b.n[u];
    b.y[u] /= b.n[u];
  }
  return b;
}

void write_table(const MapSet& m, const LayoutSkyGrid& g, const SkyBins& b, const std::filesystem::path& temp,
                 const std::string& where) {
  FitsHandle f = FitsHandle::create(temp, where);
  int status = 0;
  fits_create_img(f.get(), BYTE_IMG, 0, nullptr, &status);
  f.check(status, "creating the primary HDU");
  write_double(f, "PIXSIZE", g.spaxel_arcsec, "[VT] [arcsec] spaxel side");
  write_string(f, "AUTHOR", "twmock mock in the nGIST layout", "");
  write_checksum_cards(f.get(), &status);

  const std::size_t npix = b.id.size();
  const long long nbins = static_cast<long long>(b.n.size());
  std::vector<int> id(npix), bin_id(npix), nspax(npix);
  std::vector<double> x(npix), y(npix), flux(npix), snr(npix), xbin(npix), ybin(npix), snrbin(npix);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int sx = 0; sx < g.nx; ++sx) {
      const std::size_t s = static_cast<std::size_t>(iy) * g.nx + sx;
      const std::size_t k = m.flux.index(g.nx - 1 - sx, iy);
      id[s] = static_cast<int>(s);
      x[s] = (sx - g.centre_x) * g.spaxel_arcsec;  // [RD] (pixel - ORIGIN) * PIXSIZE
      y[s] = (iy - g.centre_y) * g.spaxel_arcsec;
      flux[s] = m.flux.data()[k];
      const double fe = m.flux_err ? m.flux_err->data()[k] : 0.0;
      snr[s] = fe > 0.0 ? flux[s] / fe : 0.0;
      int bin = b.id[s];
      if (bin < 0 && nbins > 0) {
        // [VT] outside the Voronoi region: minus the nearest bin (its node).
        double best = std::numeric_limits<double>::max();
        for (long long u = 0; u < nbins; ++u) {
          const double d = std::hypot(x[s] - b.x[u], y[s] - b.y[u]);
          if (d < best) best = d, bin = static_cast<int>(u);
        }
        bin_id[s] = -bin;
      } else {
        bin_id[s] = bin;
      }
      if (bin >= 0) {
        const auto u = static_cast<std::size_t>(bin);
        xbin[s] = b.x[u];
        ybin[s] = b.y[u];
        snrbin[s] = b.var[u] > 0.0 ? b.flux[u] / std::sqrt(b.var[u]) : 0.0;
        nspax[s] = b.n[u];
      }
    }
  const char* names[] = {"ID", "BIN_ID", "X", "Y", "FLUX", "SNR", "XBIN", "YBIN", "SNRBIN", "NSPAX"};
  const char* forms[] = {"J", "J", "D", "D", "D", "D", "D", "D", "D", "J"};
  const char* units[] = {"", "", "arcsec", "arcsec", "", "", "arcsec", "arcsec", "", ""};
  fits_create_tbl(f.get(), BINARY_TBL, static_cast<LONGLONG>(npix), 10, const_cast<char**>(names),
                  const_cast<char**>(forms), const_cast<char**>(units), "TABLE", &status);
  f.check(status, "creating the binary table TABLE");
  const auto n = static_cast<LONGLONG>(npix);
  fits_write_col(f.get(), TINT, 1, 1, 1, n, id.data(), &status);
  fits_write_col(f.get(), TINT, 2, 1, 1, n, bin_id.data(), &status);
  int col = 3;
  for (auto* v : {&x, &y, &flux, &snr, &xbin, &ybin, &snrbin})
    fits_write_col(f.get(), TDOUBLE, col++, 1, 1, n, v->data(), &status);
  fits_write_col(f.get(), TINT, 10, 1, 1, n, nspax.data(), &status);
  f.check(status, "TABLE: writing " + std::to_string(npix) + " rows");
  write_checksum_cards(f.get(), &status);
  // [VT] HDU 3: no data, the cube's WCS.
  fits_create_img(f.get(), BYTE_IMG, 0, nullptr, &status);
  f.check(status, "creating the WCS HDU");
  write_sky_wcs(f, g, false);
  write_checksum_cards(f.get(), &status);
  f.check(status, "writing CHECKSUM/DATASUM");
  f.close();
}

void write_kin_maps(const LayoutSkyGrid& g, const SkyBins& b, const std::filesystem::path& temp,
                    const std::string& where) {
  FitsHandle f = FitsHandle::create(temp, where);
  int status = 0;
  fits_create_img(f.get(), BYTE_IMG, 0, nullptr, &status);
  f.check(status, "creating the primary HDU");
  write_string(f, "AUTHOR", "twmock mock in the nGIST layout", "");
  write_checksum_cards(f.get(), &status);
  const bool with_sigma = !b.sigma.empty() && std::isfinite(b.sigma[0]);
  const std::pair<const char*, const std::vector<double>*> planes[] = {
      {"V", &b.v}, {"SIGMA", &b.sigma}, {"FORM_ERR_V", &b.err}};
  for (const auto& [name, per_bin] : planes) {
    if (per_bin == &b.sigma && !with_sigma) continue;
    std::vector<double> image(b.id.size(), nan);
    for (std::size_t s = 0; s < b.id.size(); ++s)
      if (b.id[s] >= 0) image[s] = (*per_bin)[static_cast<std::size_t>(b.id[s])];
    long naxes[2] = {g.nx, g.ny};
    fits_create_img(f.get(), DOUBLE_IMG, 2, naxes, &status);
    f.check(status, std::string("HDU ") + name + ": creating the image");
    write_string(f, "EXTNAME", name, "");
    write_string(f, "BUNIT", "km/s", "");
    write_sky_wcs(f, g, false);
    fits_write_img(f.get(), TDOUBLE, 1, static_cast<LONGLONG>(image.size()), image.data(), &status);
    f.check(status, std::string("HDU ") + name + ": writing the image");
    write_checksum_cards(f.get(), &status);
    f.check(status, std::string("HDU ") + name + ": writing CHECKSUM/DATASUM");
  }
  f.close();
}

}  // namespace

void write_gist_files(const MapSet& maps, const LayoutSkyGrid& g, const std::filesystem::path& table_temp,
                      const std::filesystem::path& kin_maps_temp, const std::string& where) {
  const SkyBins b = sky_bins(maps, g, where);
  write_table(maps, g, b, table_temp, where);
  write_kin_maps(g, b, kin_maps_temp, where);
}

}  // namespace twcore::detail
