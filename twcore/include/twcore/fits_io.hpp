#pragma once
// FITS I/O of map sets (CFITSIO). Layout of a twmock mock (one file per mock):
// primary HDU with the view and observation cards; image HDUs FLUX, VEL,
// SIGMA, FLUX_ERR, optional VEL_ERR, BINID (binned only), MASK (1 = masked),
// LOSVD (cube mode); header cards PHIBAR, INCL (assumed), INCLTRUE, PA
// (assumed), PATRUE, DPA, SEEING, SPAXSIZE [arcsec], DISTMPC, NPART, OMEGATRU,
// NBINS, and a linear WCS in arcsec with the galaxy centre at CRPIX1/CRPIX2.
// The reader also takes real data products whose extensions are named by the
// user (e.g. a MaNGA DAP MAPS file). docs/FORMATS.md describes every card.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "twcore/maps.hpp"
#include "twcore/sky_wcs.hpp"

namespace twcore {

struct FitsReadOptions {
  // Extension names (EXTNAME) of each plane; an empty name means "absent".
  // FLUX and VEL are required; the others are read when present.
  std::string flux_ext = "FLUX";
  std::string velocity_ext = "VEL";
  std::string dispersion_ext = "SIGMA";
  std::string flux_err_ext = "FLUX_ERR";
  std::string binid_ext = "BINID";
  std::string cube_ext = "LOSVD";
  std::string velocity_err_ext = "VEL_ERR";
  // Non-zero = masked (twcore's MASK and MaNGA DAP's *_MASK bitmasks alike).
  std::string mask_ext = "MASK";
  // Which bits of the mask extension mask a spaxel; nullopt = any non-zero
  // value. MaNGA DAP: only DONOTUSE (bit 30), plus bits the user names.
  std::optional<std::uint64_t> mask_bits;
  // For 3-D extensions holding several planes (MaNGA DAP), the plane to take
  // (0-based). FLUX_ERR follows flux_plane; SIGMA and VEL_ERR follow
  // velocity_plane; the mask takes mask_plane, or velocity_plane if unset.
  int flux_plane = 0;
  int velocity_plane = 0;
  int binid_plane = 0;
  std::optional<int> mask_plane;
  // What the error extensions hold. The header says it when it can: the
  // HDUCLASS convention (HDUCLAS2 = 'ERROR', HDUCLAS3 = 'INVMSE' / 'MSE' /
  // 'RMSE', as in MaNGA DAP and ESO products), else an EXTNAME ending in
  // _IVAR or _VAR. Otherwise `errors_are_ivar` decides (unset = 1-sigma
  // errors); set against what the header says, it is an error. Inverse
  // variances become 1-sigma errors and ivar <= 0 masks the spaxel.
  std::optional<bool> errors_are_ivar;
  // Values that override (or supply) the header's geometry.
  std::optional<double> incl_deg;
  std::optional<double> pa_disk_deg;
  std::optional<double> spaxel_arcsec;
  std::optional<double> distance_mpc;
  std::optional<double> centre_x_pix;  // 0-based; the header gives CRPIX1 - 1
  std::optional<double> centre_y_pix;
  // Names under which the caller shows these options in messages (e.g.
  // "flux_ext" -> "--flux-ext" for the command line); absent = the field name.
  std::map<std::string, std::string> option_names;
  std::string name_of(const std::string& field) const {
    const auto it = option_names.find(field);
    return it == option_names.end() ? field : it->second;
  }
};

// Reads a map set; throws InputError naming the file, the HDU or card, and
// what was expected (e.g. a missing VEL extension, mismatched shapes, no
// spaxel size). Non-finite FLUX or VEL values are masked and set to 0.
MapSet read_maps(const std::filesystem::path& path, const FitsReadOptions& options = {});

struct FitsWriteOptions {
  // Sky position of the galaxy centre: the primary WCS of every image becomes
  // celestial (RA---TAN / DEC--TAN, +X_grid East, +Y_grid North: twmock's
  // grid handedness, twcore/sky_wcs.hpp) and the arcsec offsets move to the
  // alternate WCS 'A'. Absent: the offsets are the primary WCS.
  std::optional<SkyCoord> centre_sky;
};

// Writes a map set to `path` atomically (a temporary name in the same
// directory, renamed when complete; removed on any error). Images are written
// as doubles (BITPIX -64), so read_maps(write_maps(m)) reproduces m exactly.
// BUNIT is a unit astropy parses (Lsun/spaxel -> 'solLum' with the spaxel
// area in SPAXAREA); FLUXUNIT keeps MapSet::flux_unit as written.
void write_maps(const MapSet& maps, const std::filesystem::path& path, const FitsWriteOptions& options = {});

}  // namespace twcore
