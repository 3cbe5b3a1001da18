#pragma once
// The image planes of a map file (flux, velocity, errors, mask, bins, cube),
// read by extension name: the part of read_maps that the survey layouts
// share. Geometry (spaxel, centre, PA, distance) is the caller's.
#include <optional>
#include <string>
#include <vector>

#include "fits/fits_handle.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/maps.hpp"

namespace twcore::detail {

struct MapPlanes {
  MapSet maps;                         // geometry left at its defaults
  int flux_hdu = 0, velocity_hdu = 0;  // CFITSIO numbers (1 = primary)
  std::string flux_ext, velocity_ext;
  int n_masked_by_mask_ext = 0;          // spaxels the mask extension masks
  std::vector<std::string> error_kinds;  // "STELLAR_VEL_IVAR: inverse variances", ...
};

// Throws InputError naming the file, the HDU and the option (options.name_of).
MapPlanes read_planes(const FitsHandle& f, const FitsReadOptions& options);

// Spaxel side (arcsec) from the linear part of the WCS of HDU `number`: the CD
// matrix, or CDELTi with PCi_j (Greisen & Calabretta 2002, Sect. 2.1);
// nullopt if it has neither.
std::optional<double> wcs_spaxel_arcsec(const FitsHandle& f, int number, const std::string& name);

}  // namespace twcore::detail
