// GIST / nGIST products (Bittner et al. 2019, A&A 628, A117; nGIST:
// Fraser-McKelvie et al. 2025, geckos-survey/gist-geckos), file names
// <RUN_ID>_<product>:
//  - _table.fits: primary card PIXSIZE [arcsec]; HDU TABLE, one row per
//    spaxel of the cube (x running fastest): ID, BIN_ID (>= 0: the Voronoi
//    bin; < 0: outside, -(nearest bin)), X, Y [arcsec, (pixel - ORIGIN) *
//    PIXSIZE, so X = Y = 0 at the centre the user gave], FLUX, SNR, XBIN,
//    YBIN, SNRBIN, NSPAX; HDU 2 an empty image with the cube's WCS
//    (spatialBinning/voronoi.py, save_table);
//  - _kin.fits: HDU KIN_DATA, one row per bin: V, SIGMA [km/s, relative to
//    the configured redshift], H3..., ERR_* (Monte Carlo), FORM_ERR_*
//    (stellarKinematics/ppxf_kin_wrapper.py, save_ppxf);
//  - _mask.fits: HDU 1, column MASK (1 = masked spaxel);
//  - _KIN_maps.fits: one image per _kin.fits column (EXTNAME = the column),
//    on the cube's pixel grid with its celestial WCS, NaN outside the bins;
//    _SPATIAL_BINNING_maps.fits likewise with FLUX, BINID, SNR, SNRBIN, XBIN,
//    YBIN (utils savefitsmaps).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "fits/fits_cards.hpp"
#include "fits/fits_probe.hpp"
#include "fits/map_planes.hpp"
#include "fits/survey_internal.hpp"
#include "twcore/error.hpp"

namespace twcore::detail {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> suffixes = {"_table.fits",
                                           "_kin.fits",
                                           "_KIN_maps.fits",
                                           "_kin_maps.fits",
                                           "_SPATIAL_BINNING_maps.fits",
                                           "_spatial_binning_maps.fits",
                                           "_mask.fits"};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

struct RunFiles {
  fs::path prefix;      // <dir>/<RUN_ID>
  bool images = false;  // read the _maps images, not the tables
};

fs::path existing(const fs::path& prefix, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    fs::path p = prefix;
    p += n;
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
  }
  return {};
}

// A run of _table.fits and _KIN_maps.fits alone (twmock's gist layout, or
// a run whose _kin.fits was not kept): the velocities come from the maps.
bool without_kin_table(const fs::path& prefix) {
  return existing(prefix, {"_kin.fits"}).empty() &&
         !existing(prefix, {"_KIN_maps.fits", "_kin_maps.fits"}).empty();
}

RunFiles run_files(const fs::path& path) {
  std::error_code ec;
  RunFiles r;
  if (fs::is_directory(path, ec)) {
    std::vector<fs::path> tables, maps;
    for (const auto& e : fs::directory_iterator(path, ec)) {
      const std::string name = e.path().filename().string();
      if (ends_with(name, "_table.fits")) tables.push_back(e.path());
      if (ends_with(name, "_KIN_maps.fits") || ends_with(name, "_kin_maps.fits")) maps.push_back(e.path());
    }
    const auto& found = tables.empty() ? maps : tables;
    if (found.size() != 1) {
      throw InputError(
          path.string() + ": a GIST run directory must hold exactly one <RUN_ID>_table.fits (or " +
          "one _KIN_maps.fits); found " + std::to_string(found.size()) + ": give the file instead");
    }
    const std::string name = found[0].filename().string();
    for (const auto& s : suffixes) {
      if (ends_with(name, s)) r.prefix = found[0].parent_path() / name.substr(0, name.size() - s.size());
    }
    r.images = tables.empty() || without_kin_table(r.prefix);
    return r;
  }
  const std::string name = path.filename().string();
  for (const auto& s : suffixes) {
    if (ends_with(name, s)) {
      r.prefix = path.parent_path() / name.substr(0, name.size() - s.size());
      r.images = s.find("maps") != std::string::npos || (s == "_table.fits" && without_kin_table(r.prefix));
      return r;
    }
  }
  throw InputError(path.string() +
                   ": a GIST product is named <RUN_ID>_table.fits, _kin.fits, _KIN_maps.fits " +
                   "or _SPATIAL_BINNING_maps.fits; this name is none of them");
}

// Spaxel grid of the table: (X, Y) = (pixel - ORIGIN) * PIXSIZE, every
// spaxel of the cube once.
struct Grid {
  long nx = 0, ny = 0;
  std::vector<std::size_t> index;  // row -> iy * nx + ix
  PixelPoint origin;
};

Grid table_grid(const std::string& where, const std::vector<double>& x, const std::vector<double>& y,
                double pix) {
  Grid g;
  double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!std::isfinite(x[k]) || !std::isfinite(y[k])) {
      throw InputError(where + ": row " + std::to_string(k) + " has a non-finite X or Y");
    }
    x0 = std::min(x0, x[k]);
    x1 = std::max(x1, x[k]);
    y0 = std::min(y0, y[k]);
    y1 = std::max(y1, y[k]);
  }
  const double fx = (x1 - x0) / pix + 1.0, fy = (y1 - y0) / pix + 1.0;
  // A rectangle of nx x ny spaxels needs nx * ny rows: bounded by the table.
  if (!(fx * fy <= static_cast<double>(x.size()) + 0.5)) {
    throw InputError(where + ": X and Y span " + std::to_string(fx) + " x " + std::to_string(fy) +
                     " spaxels of PIXSIZE " + std::to_string(pix) + "\" but the table has " +
                     std::to_string(x.size()) + " rows: expected every spaxel of the cube once");
  }
  g.nx = std::lround(fx);
  g.ny = std::lround(fy);
  g.index.resize(x.size());
  std::vector<char> seen(static_cast<std::size_t>(g.nx * g.ny), 0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double fxk = (x[k] - x0) / pix, fyk = (y[k] - y0) / pix;
    const long ix = std::lround(fxk), iy = std::lround(fyk);
    if (std::fabs(fxk - ix) > 0.01 || std::fabs(fyk - iy) > 0.01) {
      throw InputError(where + ": row " + std::to_string(k) + " at X, Y = " + std::to_string(x[k]) + ", " +
                       std::to_string(y[k]) + " is not on the PIXSIZE grid");
    }
    const std::size_t i = static_cast<std::size_t>(iy * g.nx + ix);
    if (seen[i] != 0)
      throw InputError(where + ": two rows at X, Y = " + std::to_string(x[k]) + ", " + std::to_string(y[k]));
    seen[i] = 1;
    g.index[k] = i;
  }
  g.origin = {-x0 / pix, -y0 / pix};
  return g;
}

std::vector<double> require_column(const FitsHandle& f, int hdu, const std::string& label,
                                   const std::string& col) {
  auto v = read_column(f, hdu, label, col);
  if (!v) throw InputError(f.name() + ": table " + label + " has no column " + col);
  return std::move(*v);
}

LayoutRead read_tables(const RunFiles& run) {
  fs::path table_path = run.prefix, kin_path = run.prefix, mask_path = run.prefix;
  table_path += "_table.fits";
  kin_path += "_kin.fits";
  mask_path += "_mask.fits";
  for (const auto& p : {table_path, kin_path}) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      throw InputError(p.string() + ": missing: a GIST run needs <RUN_ID>_table.fits and <RUN_ID>_kin.fits");
    }
  }
  probe_fits_file(table_path);
  FitsHandle t = FitsHandle::open_read(table_path);
  int thdu = hdu_number(t, "TABLE", BINARY_TBL);
  if (thdu == 0) thdu = 2;
  const auto bin_id = require_column(t, thdu, "TABLE", "BIN_ID");
  const auto x = require_column(t, thdu, "TABLE", "X");
  const auto y = require_column(t, thdu, "TABLE", "Y");
  const auto flux = require_column(t, thdu, "TABLE", "FLUX");
  const auto nspax = read_column(t, thdu, "TABLE", "NSPAX");
  const auto pix = primary_number(t, "PIXSIZE");
  if (!pix || !(*pix > 0.0)) {
    throw InputError(table_path.string() +
                     ": no PIXSIZE > 0 card in the primary header (the spaxel side, arcsec)");
  }
  const Grid grid = table_grid(table_path.string(), x, y, *pix);
  int nhdu = 0, status = 0;
  fits_get_num_hdus(t.get(), &nhdu, &status);
  std::optional<CelestialWcs> wcs;
  std::string wcs_source = table_path.filename().string() + " HDU #3";
  if (nhdu >= 3) wcs = read_celestial_wcs(t, 3, "#3 (the cube's WCS)");
  t.close();
  // A table without its WCS HDU: the _KIN_maps.fits beside it carry the
  // cube's WCS on the same grid (checked below).
  const fs::path kin_maps = existing(run.prefix, {"_KIN_maps.fits", "_kin_maps.fits"});
  if (!wcs && !kin_maps.empty()) {
    probe_fits_file(kin_maps);
    FitsHandle km = FitsHandle::open_read(kin_maps);
    const int vhdu = hdu_number(km, "V", IMAGE_HDU);
    if (vhdu != 0) {
      status = 0;
      long naxes[2] = {0, 0};
      fits_movabs_hdu(km.get(), vhdu, nullptr, &status);
      fits_get_img_size(km.get(), 2, naxes, &status);
      km.check(status, "HDU V: reading NAXISn");
      if (naxes[0] != grid.nx || naxes[1] != grid.ny) {
        throw InputError(kin_maps.string() + ": V is " + std::to_string(naxes[0]) + "x" +
                         std::to_string(naxes[1]) + " but the grid of " + table_path.filename().string() +
                         " is " + std::to_string(grid.nx) + "x" + std::to_string(grid.ny) +
                         ": not the same run");
      }
      wcs = read_celestial_wcs(km, vhdu, "V");
      wcs_source = kin_maps.filename().string() + " (" + table_path.filename().string() + " has no WCS HDU)";
    }
    km.close();
  }

  probe_fits_file(kin_path);
  FitsHandle k = FitsHandle::open_read(kin_path);
  const int khdu = hdu_number(k, "KIN_DATA", BINARY_TBL);
  if (khdu == 0)
    throw InputError(kin_path.string() + ": no binary table KIN_DATA; the file has: " + list_hdus(k));
  const auto v = require_column(k, khdu, "KIN_DATA", "V");
  const auto sigma = read_column(k, khdu, "KIN_DATA", "SIGMA");
  auto err = read_column(k, khdu, "KIN_DATA", "ERR_V");
  std::string err_name = "ERR_V (Monte Carlo)";
  if (!err ||
      std::any_of(err->begin(), err->end(), [](double e) { return !(std::isfinite(e) && e > 0.0); })) {
    err = read_column(k, khdu, "KIN_DATA", "FORM_ERR_V");
    err_name = "FORM_ERR_V (formal)";
  }
  k.close();

  std::vector<double> mask_col;
  {
    std::error_code ec;
    if (fs::is_regular_file(mask_path, ec)) {
      probe_fits_file(mask_path);
      FitsHandle mf = FitsHandle::open_read(mask_path);
      if (auto mc = read_column(mf, 2, "#2", "MASK")) mask_col = std::move(*mc);
      mf.close();
      if (!mask_col.empty() && mask_col.size() != x.size()) {
        throw InputError(mask_path.string() + ": " + std::to_string(mask_col.size()) + " rows, but " +
                         table_path.filename().string() + " has " + std::to_string(x.size()));
      }
    }
  }

  // BIN_ID is an integer column, so a spaxel outside the bins next to bin 0
  // (-0) reads as bin 0: more rows in bin 0 than its NSPAX says. The mask
  // file, or the _KIN_maps.fits (NaN outside the bins), tells them apart;
  // without either the run cannot be read right.
  std::string zero_note;
  if (mask_col.empty() && nspax) {
    long long in_zero = 0;
    double claimed = -1.0;
    for (std::size_t row = 0; row < bin_id.size(); ++row) {
      if (bin_id[row] != 0.0) continue;
      ++in_zero;
      claimed = (*nspax)[row];
    }
    if (claimed >= 0.0 && static_cast<double>(in_zero) > claimed) {
      const std::string what = "BIN_ID 0 holds " + std::to_string(in_zero) + " spaxels but NSPAX says " +
                               std::to_string(std::llround(claimed)) +
                               ": spaxels outside the bins next to bin 0 (BIN_ID -0) read as bin 0";
      if (kin_maps.empty()) {
        throw InputError(table_path.string() + ": " + what + "; put the run's " +
                         run.prefix.filename().string() + "_mask.fits or _KIN_maps.fits beside it to tell them apart");
      }
      probe_fits_file(kin_maps);
      FitsHandle km = FitsHandle::open_read(kin_maps);
      const auto vmap = read_image_plane(km, "V", 0, grid.nx, grid.ny);
      km.close();
      mask_col.assign(bin_id.size(), 0.0);
      for (std::size_t row = 0; row < bin_id.size(); ++row)
        if (bin_id[row] == 0.0 && !std::isfinite(vmap[grid.index[row]])) mask_col[row] = 1.0;
      zero_note = what + "; told apart by NaN in V of " + kin_maps.filename().string();
    }
  }

  LayoutRead r;
  r.layout = MapLayout::gist;
  r.where = table_path.string();
  if (!zero_note.empty()) r.notes.push_back(zero_note);
  MapSet& m = r.maps;
  const int nx = static_cast<int>(grid.nx), ny = static_cast<int>(grid.ny);
  m.flux = Image(nx, ny);
  m.velocity = Image(nx, ny);
  if (err) m.velocity_err = Image(nx, ny);
  if (sigma) m.dispersion = Image(nx, ny);
  m.mask.assign(static_cast<std::size_t>(nx) * ny, 0);
  m.bin_id = std::vector<int>(static_cast<std::size_t>(nx) * ny, -1);
  m.flux_unit = "";
  const long long nbins = static_cast<long long>(v.size());
  std::set<long long> used;
  for (std::size_t row = 0; row < x.size(); ++row) {
    const std::size_t i = grid.index[row];
    const double b = bin_id[row];
    if (!std::isfinite(b) || b != std::floor(b) || b >= static_cast<double>(nbins)) {
      throw InputError(table_path.string() + ": row " + std::to_string(row) +
                       ": BIN_ID = " + std::to_string(b) + " is not a bin of " +
                       kin_path.filename().string() + " (" + std::to_string(nbins) + " rows)");
    }
    // BIN_ID < 0: outside the Voronoi region (GIST stores minus the nearest
    // bin there). The mask file also catches masked spaxels next to bin 0,
    // whose -0 reads as 0.
    const bool outside = b < 0.0 || (!mask_col.empty() && mask_col[row] != 0.0);
    if (outside) continue;
    const auto bin = static_cast<std::size_t>(b);
    const double vb = v[bin], fb = flux[row];
    const double eb = err ? (*err)[bin] : 1.0;
    if (!std::isfinite(vb) || !std::isfinite(fb) || !std::isfinite(eb)) continue;
    m.flux.data()[i] = fb;
    m.velocity.data()[i] = vb;
    if (err) m.velocity_err->data()[i] = eb;
    if (sigma && std::isfinite((*sigma)[bin])) m.dispersion->data()[i] = (*sigma)[bin];
    m.mask[i] = 1;
    (*m.bin_id)[i] = static_cast<int>(bin);
    used.insert(static_cast<long long>(bin));
  }
  m.n_bins = static_cast<int>(used.size());
  r.spaxel_arcsec = *pix;
  if (wcs) r.notes.push_back("celestial WCS from " + wcs_source);
  r.wcs = std::move(wcs);
  r.centre = grid.origin;
  r.centre_source = "GIST ORIGIN (X = Y = 0 in " + table_path.filename().string() + ")";
  r.frame = "relative to the redshift of the GIST configuration";
  r.description = "GIST/nGIST run " + run.prefix.filename().string() + ": " + kin_path.filename().string() +
                  " (V, " + err_name + ") mapped to spaxels through BIN_ID of " +
                  table_path.filename().string() + ", flux FLUX of the table";
  r.n_masked = count_masked(m);
  return r;
}

LayoutRead read_images(const RunFiles& run, const SurveyReadOptions& options) {
  const fs::path kin = existing(run.prefix, {"_KIN_maps.fits", "_kin_maps.fits"});
  const fs::path sb = existing(run.prefix, {"_SPATIAL_BINNING_maps.fits", "_spatial_binning_maps.fits"});
  const fs::path table = existing(run.prefix, {"_table.fits"});
  if (kin.empty() || (sb.empty() && table.empty())) {
    throw InputError(
        run.prefix.string() +
        "_KIN_maps.fits with _SPATIAL_BINNING_maps.fits or _table.fits: missing: the GIST maps " +
        "need the velocities and the flux of the spatial binning");
  }
  probe_fits_file(kin);
  FitsHandle f = FitsHandle::open_read(kin);
  FitsReadOptions fo;
  fo.option_names = options.fits.option_names;
  // The flux comes from the spatial binning below; V stands in for it here.
  fo.velocity_ext.assign(1, 'V');  // assign(): GCC 12 warns falsely (-Wrestrict) on = "V"
  fo.flux_ext = fo.velocity_ext;
  fo.velocity_err_ext = has_hdu(f, "ERR_V", IMAGE_HDU) ? "ERR_V" : "FORM_ERR_V";
  fo.dispersion_ext = "SIGMA";
  fo.flux_err_ext = fo.mask_ext = fo.binid_ext = fo.cube_ext = "";
  MapPlanes planes = read_planes(f, fo);
  LayoutRead r;
  r.layout = MapLayout::gist;
  r.where = kin.string();
  r.maps = std::move(planes.maps);
  MapSet& m = r.maps;
  r.wcs = read_celestial_wcs(f, planes.velocity_hdu, "V");
  f.close();
  // The table's grid (the maps carry no X/Y): the centre is its ORIGIN, and
  // without the spatial-binning maps its FLUX and BIN_ID are the spaxels'.
  std::vector<double> flux, binid;
  std::string flux_source;
  if (!table.empty()) {
    probe_fits_file(table);
    FitsHandle t = FitsHandle::open_read(table);
    int thdu = hdu_number(t, "TABLE", BINARY_TBL);
    if (thdu == 0) thdu = 2;
    const auto x = require_column(t, thdu, "TABLE", "X");
    const auto y = require_column(t, thdu, "TABLE", "Y");
    const auto pix = primary_number(t, "PIXSIZE");
    if (sb.empty() && !(pix && *pix > 0.0)) {
      throw InputError(table.string() +
                       ": no PIXSIZE > 0 card in the primary header (the spaxel side, arcsec)");
    }
    if (pix && *pix > 0.0) {
      const Grid g = table_grid(table.string(), x, y, *pix);
      if (g.nx != m.nx() || g.ny != m.ny()) {
        throw InputError(table.string() + ": the table's grid is " + std::to_string(g.nx) + "x" +
                         std::to_string(g.ny) + " but " + kin.filename().string() + " is " +
                         std::to_string(m.nx()) + "x" + std::to_string(m.ny()));
      }
      r.centre = g.origin;
      r.centre_source = "GIST ORIGIN (X = Y = 0 in " + table.filename().string() + ")";
      r.spaxel_arcsec = *pix;
      if (sb.empty()) {
        const auto tflux = require_column(t, thdu, "TABLE", "FLUX");
        const auto tbin = require_column(t, thdu, "TABLE", "BIN_ID");
        flux.assign(m.flux.size(), 0.0);
        binid.assign(m.flux.size(), -1.0);
        for (std::size_t row = 0; row < g.index.size(); ++row) {
          flux[g.index[row]] = tflux[row];
          binid[g.index[row]] = tbin[row];
        }
        flux_source = "FLUX and BIN_ID of " + table.filename().string();
      }
    }
    t.close();
  }
  if (!sb.empty()) {
    probe_fits_file(sb);
    FitsHandle s = FitsHandle::open_read(sb);
    flux = read_image_plane(s, "FLUX", 0, m.nx(), m.ny());
    if (has_hdu(s, "BINID", IMAGE_HDU)) binid = read_image_plane(s, "BINID", 0, m.nx(), m.ny());
    s.close();
    flux_source = "FLUX of " + sb.filename().string();
  }
  if (m.mask.empty()) m.mask.assign(m.flux.size(), 1);
  for (std::size_t k = 0; k < m.mask.size(); ++k) {
    // BIN_ID < 0: outside the bins; its -0 next to bin 0 reads 0, but V is NaN there.
    const bool in_bin = binid.empty() || (std::isfinite(binid[k]) && binid[k] >= 0.0);
    if (!std::isfinite(flux[k]) || !in_bin) m.mask[k] = 0;
    m.flux.data()[k] = m.mask[k] != 0 ? flux[k] : 0.0;
    if (m.mask[k] == 0) m.velocity.data()[k] = 0.0;
  }
  m.flux_unit = "";
  r.frame = "relative to the redshift of the GIST configuration";
  r.description = "GIST/nGIST maps " + kin.filename().string() + " (V, " + fo.velocity_err_ext + ") with " +
                  flux_source + "; NaN = outside the bins";
  r.n_masked = count_masked(m);
  return r;
}

}  // namespace

LayoutRead read_gist(const std::filesystem::path& path, const SurveyReadOptions& options) {
  RunFiles run;
  try {
    run = run_files(path);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (" + layout_label(options, MapLayout::gist) + ")");
  }
  return run.images ? read_images(run, options) : read_tables(run);
}

}  // namespace twcore::detail
