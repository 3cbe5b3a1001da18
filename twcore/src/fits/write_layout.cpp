// write_layout: a map set in twmock's layout or a survey's (survey_write.hpp).
#include <cmath>
#include <string>

#include "fits/atomic_output.hpp"
#include "fits/fits_cards.hpp"
#include "fits/layout_sky_grid.hpp"
#include "twcore/error.hpp"
#include "twcore/survey_write.hpp"

namespace twcore {

namespace detail {

std::vector<double> LayoutSkyGrid::sky(const std::vector<double>& values) const {
  std::vector<double> out(values.size());
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy) * nx + ix;
      out[static_cast<std::size_t>(iy) * nx + (nx - 1 - ix)] = values[k];
    }
  return out;
}

std::vector<double> LayoutSkyGrid::sky(const Image& image) const {
  return sky(std::vector<double>(image.values().begin(), image.values().end()));
}

LayoutSkyGrid layout_sky_grid(const MapSet& maps, const SkyCoord& centre_sky) {
  LayoutSkyGrid g;
  g.nx = maps.nx();
  g.ny = maps.ny();
  g.centre_x = g.nx - 1 - maps.geometry.centre_x_pix;
  g.centre_y = maps.geometry.centre_y_pix;
  g.spaxel_arcsec = maps.geometry.spaxel_arcsec;
  g.centre_sky = centre_sky;
  return g;
}

void write_sky_wcs(const FitsHandle& f, const LayoutSkyGrid& g, bool cd) {
  const double step = g.spaxel_arcsec / 3600.0;
  write_long(f, "WCSAXES", 2, "number of WCS axes");
  write_string(f, "RADESYS", "ICRS", "");
  write_string(f, "CTYPE1", "RA---TAN", "");
  write_string(f, "CTYPE2", "DEC--TAN", "");
  write_string(f, "CUNIT1", "deg", "");
  write_string(f, "CUNIT2", "deg", "");
  write_double(f, "CRPIX1", g.centre_x + 1.0, "galaxy centre (1-based pixel)");
  write_double(f, "CRPIX2", g.centre_y + 1.0, "galaxy centre (1-based pixel)");
  write_double(f, "CRVAL1", g.centre_sky.ra_deg, "[deg] RA of the galaxy centre");
  write_double(f, "CRVAL2", g.centre_sky.dec_deg, "[deg] Dec of the galaxy centre");
  if (cd) {
    write_double(f, "CD1_1", -step, "[deg] East to the left: RA falls along +x");
    write_double(f, "CD1_2", 0.0, "");
    write_double(f, "CD2_1", 0.0, "");
    write_double(f, "CD2_2", step, "[deg] North up");
  } else {
    write_double(f, "CDELT1", -step, "[deg] East to the left: RA falls along +x");
    write_double(f, "CDELT2", step, "[deg] North up");
    write_double(f, "PC1_1", 1.0, "");
    write_double(f, "PC1_2", 0.0, "");
    write_double(f, "PC2_1", 0.0, "");
    write_double(f, "PC2_2", 1.0, "");
  }
}

}  // namespace detail

namespace {

std::filesystem::path with_suffix(const std::filesystem::path& stem, const char* suffix) {
  std::filesystem::path p = stem;
  p += suffix;
  return p;
}

// Every valid spaxel needs a finite error > 0 in each plane its layout turns
// into an inverse variance (1 / sigma^2 of an exact value is infinite).
void require_errors(const MapSet& m, const std::optional<Image>& err, const char* plane, const char* layout,
                    const std::string& where) {
  bool ok = err.has_value();
  for (int iy = 0; ok && iy < m.ny(); ++iy)
    for (int ix = 0; ok && ix < m.nx(); ++ix)
      if (m.valid(ix, iy) && !(std::isfinite((*err)(ix, iy)) && (*err)(ix, iy) > 0.0)) ok = false;
  if (!ok) {
    throw InputError(
        where + ": layout " + layout + " stores " + plane +
        " as inverse variances (1/sigma^2), but the maps have no error > 0 at every valid spaxel: "
        "a mock needs noise (observation.noise.enabled: true, and "
        "observation.noise.velocity_noise_kms > 0 for the velocity errors)");
  }
}

}  // namespace

std::vector<std::filesystem::path> layout_files(const std::filesystem::path& stem, WriteLayout layout) {
  switch (layout) {
    case WriteLayout::manga_dap:
      return {with_suffix(stem, "-MAPS.fits")};
    case WriteLayout::gist:
      return {with_suffix(stem, "_table.fits"), with_suffix(stem, "_KIN_maps.fits")};
    case WriteLayout::twmock:
      break;
  }
  return {with_suffix(stem, ".fits")};
}

std::vector<std::filesystem::path> write_layout(const MapSet& maps, const std::filesystem::path& stem,
                                                WriteLayout layout, const FitsWriteOptions& options) {
  const std::vector<std::filesystem::path> files = layout_files(stem, layout);
  if (layout == WriteLayout::twmock) {
    write_maps(maps, files[0], options);
    return files;
  }
  const std::string where = files[0].string();
  maps.validate(where);
  if (!options.centre_sky) {
    throw InputError(where + ": layout " + std::string(to_string(layout)) +
                     " has a celestial WCS: give the sky position of the galaxy centre (output.ra_deg, "
                     "output.dec_deg)");
  }
  const SkyCoord& c = *options.centre_sky;
  if (!(std::isfinite(c.ra_deg) && c.ra_deg >= 0.0 && c.ra_deg < 360.0 && std::isfinite(c.dec_deg) &&
        c.dec_deg > -90.0 && c.dec_deg < 90.0)) {
    throw InputError(where + ": sky centre RA, Dec = " + std::to_string(c.ra_deg) + ", " +
                     std::to_string(c.dec_deg) + " deg: expected RA in [0, 360) and Dec in (-90, 90)");
  }
  require_errors(maps, maps.velocity_err, "the velocity errors", to_string(layout), where);
  if (layout == WriteLayout::manga_dap)
    require_errors(maps, maps.flux_err, "the flux errors", "manga_dap", where);
  const detail::LayoutSkyGrid g = detail::layout_sky_grid(maps, c);
  detail::write_atomically(files, [&](const std::vector<std::filesystem::path>& temp) {
    if (layout == WriteLayout::manga_dap) {
      detail::write_dap_maps(maps, g, temp[0], where);
    } else {
      detail::write_gist_files(maps, g, temp[0], temp[1], where);
    }
  });
  return files;
}

}  // namespace twcore
