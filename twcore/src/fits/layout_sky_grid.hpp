#pragma once
// The sky grid of the survey-layout writers (write_dap.cpp, write_gist.cpp):
// a mock's grid mirrored in X so that North is up and East left, with a
// gnomonic WCS about the galaxy centre (twcore/survey_write.hpp).
#include <cstddef>
#include <filesystem>
#include <vector>

#include "fits/fits_handle.hpp"
#include "twcore/maps.hpp"
#include "twcore/sky_wcs.hpp"

namespace twcore::detail {

struct LayoutSkyGrid {
  int nx = 0, ny = 0;
  double centre_x = 0.0, centre_y = 0.0;  // 0-based, on the sky grid
  double spaxel_arcsec = 0.0;
  SkyCoord centre_sky;
  // A plane of the mock on the sky grid, row-major, x fastest.
  std::vector<double> sky(const Image& image) const;
  std::vector<double> sky(const std::vector<double>& values) const;  // values on the mock's grid
};

LayoutSkyGrid layout_sky_grid(const MapSet& maps, const SkyCoord& centre_sky);

// Celestial WCS cards (RA---TAN / DEC--TAN, CRVAL the galaxy centre at its
// pixel) in the CD form the MaNGA DRP and DAP write (cd = true), or as
// CDELTi with PCi_j, the form astropy's WCS.to_header() gives nGIST (cd = false).
void write_sky_wcs(const FitsHandle& f, const LayoutSkyGrid& g, bool cd);

// The layouts' files, written to the temporaries given (write_layout renames them).
void write_dap_maps(const MapSet& maps, const LayoutSkyGrid& g, const std::filesystem::path& temp,
                    const std::string& where);
void write_gist_files(const MapSet& maps, const LayoutSkyGrid& g, const std::filesystem::path& table_temp,
                      const std::filesystem::path& kin_maps_temp, const std::string& where);

}  // namespace twcore::detail
