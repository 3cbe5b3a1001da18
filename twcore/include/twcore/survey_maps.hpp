#pragma once
// Real survey map products read as they are published, with the geometry an
// astronomer gives on the sky (docs/REAL_DATA.md):
//  - MaNGA DAP MAPS files (DAPFRMT = 'MAPS'; Westfall et al. 2019, the DR17
//    DAP data model): SPX_MFLUX(_IVAR), STELLAR_VEL(_IVAR, _MASK),
//    STELLAR_SIGMA, BINID channel 1 (stellar continuum) or, with a line,
//    EMLINE_G*(_IVAR, _MASK) channel by its C<n> name and BINID channel 3;
//    MANGA_DAPPIXMASK bit 30 (DONOTUSE) masks, plus bits the user names;
//    the centre from OBJRA/OBJDEC, checked against SPX_SKYCOO; SCINPVEL as cz;
//  - GIST / nGIST runs (Bittner et al. 2019; nGIST, Fraser-McKelvie et al.
//    2025): a run directory or its files: *_table.fits (spaxels -> BIN_ID,
//    X, Y in arcsec from the user's ORIGIN, FLUX, PIXSIZE) with *_kin.fits
//    (KIN_DATA, one row per bin: V, SIGMA, FORM_ERR_V, ERR_V), or the images
//    *_KIN_maps.fits and *_SPATIAL_BINNING_maps.fits (NaN outside the bins);
//  - PHANGS-MUSE DR1 MAPS (Emsellem et al. 2022): FLUX, V_STARS,
//    FORM_ERR_V_STARS, SIGMA_STARS, or <LINE>_FLUX/_VEL/_VEL_ERR (HA6562);
//  - twmock's own mocks (docs/FORMATS.md), and any file whose extensions the
//    user names (layout `user`, FitsReadOptions).
// The geometry is resolved once here: centre (pixel, or sky through the
// WCS), PA (the sky PA of the receding half, converted through the WCS to
// PA_disk), inclination, spaxel, distance (or a header redshift, see
// angular_diameter_distance_mpc), and the systemic velocity.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "twcore/enum_names.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/maps.hpp"
#include "twcore/sky_wcs.hpp"

namespace twcore {

enum class MapLayout { twmock, manga_dap, gist, phangs, user };

// Aliases: ngist (gist), dap and manga (manga-dap).
inline constexpr EnumName<MapLayout> map_layout_names[] = {
    {"twmock", MapLayout::twmock}, {"manga-dap", MapLayout::manga_dap}, {"gist", MapLayout::gist},
    {"phangs", MapLayout::phangs}, {"user", MapLayout::user},           {"ngist", MapLayout::gist},
    {"dap", MapLayout::manga_dap}, {"manga", MapLayout::manga_dap}};
constexpr std::span<const EnumName<MapLayout>> enum_names(MapLayout) { return map_layout_names; }
// Parses a layout name; throws ConfigError naming `what` (e.g. "--layout") otherwise.
MapLayout parse_layout(const std::string& name, const std::string& what);

struct SurveyReadOptions {
  std::optional<MapLayout> layout;  // nullopt: detected from the content
  std::string line;                 // emission line by the layout's name ("Ha-6564", "HA6562"); "" = stars
  std::vector<int> mask_bits;       // MaNGA DAP: bits that mask besides DONOTUSE (30)
  std::optional<double> incl_deg;
  std::optional<double> sky_pa_deg;   // PA of the receding half of the major axis, North through East
  std::optional<double> pa_disk_deg;  // or the grid's PA_disk directly (docs/CONVENTIONS.md)
  std::optional<SkyCoord> centre_sky;
  std::optional<PixelPoint> centre_pix;  // 0-based
  std::optional<double> spaxel_arcsec;
  std::optional<double> distance_mpc;
  // Systemic velocity in the file's frame, subtracted from the velocities.
  // Without it the reader estimates it (point-symmetric pairs about the
  // centre) and subtracts the estimate when it lies beyond +/-
  // vsys_tolerance_kms (the TW fit's Vsys range, which fits the rest).
  std::optional<double> vsys_kms;
  double vsys_tolerance_kms = 10.0;
  // Extension names and planes for layout `user` (and option_names for
  // messages in every layout).
  FitsReadOptions fits;
};

struct SurveyMaps {
  MapSet maps;  // geometry resolved; velocities relative to vsys_kms
  MapLayout layout = MapLayout::user;
  std::string description;  // what was read, from where
  std::optional<CelestialWcs> wcs;
  std::optional<SkyCoord> centre_sky;
  std::string centre_source;  // "OBJRA/OBJDEC", "--centre", "GIST ORIGIN (X = Y = 0)", ...
  std::optional<double> sky_pa_deg;
  std::string pa_source;
  double vsys_kms = 0.0;    // subtracted from the file's velocities
  std::string vsys_source;  // "kept: relative velocities", "--vsys", "estimated ...", ...
  std::optional<double> vsys_estimate_kms;
  std::string distance_source;  // "--distance", "DISTMPC", "z = ... (flat LCDM ...)"
  std::optional<double> redshift;
  int n_masked = 0;  // spaxels masked (mask bits, ivar <= 0, non-finite values, outside bins)
  std::vector<std::string> notes;
  // Non-empty when the geometry contradicts the data (the PA far from the
  // velocity field's own major axis): every result row is flagged with it.
  std::string geometry_flag;
};

// Reads `path` (a file, or a GIST run directory) with the layout given or
// detected. Throws InputError (a file that is not what the layout needs, a
// contradiction such as OBJRA/OBJDEC far from SPX_SKYCOO's zero) or
// ConfigError (contradictory options, e.g. a sky PA without a celestial WCS),
// each naming the file or the option as options.fits.name_of shows it.
SurveyMaps read_survey_maps(const std::filesystem::path& path, const SurveyReadOptions& options);

// The layout of `path` by its content (not its name); throws InputError
// listing what the file has when it matches none.
MapLayout detect_layout(const std::filesystem::path& path);

// Systemic velocity from point-symmetric pairs of valid spaxels about the
// centre: the median of (V(c + d) + V(c - d)) / 2 weighted by the smaller flux
// of the two (exact for a point-symmetric disk, robust to a bright outlier);
// nullopt with no valid pair.
std::optional<double> estimate_systemic_velocity(const MapSet& maps);

// The kinematic major axis about the map's centre, from the velocity field's
// mirror symmetries (V even about the major axis, odd about the minor axis),
// 1-deg scan refined by a parabola; nullopt with fewer than 20 mirror pairs.
struct KinematicAxis {
  double grid_angle_deg = 0.0;  // receding half, from +X_grid counterclockwise, [0, 360)
  double contrast = 1.0;        // mismatch on the axis / across it: << 1 for a rotating disk
  long n_pairs = 0;
};
std::optional<KinematicAxis> kinematic_major_axis(const MapSet& maps);

// Angular-diameter distance (Mpc) at redshift z in the flat LambdaCDM of
// Planck 2018 (H0 = 67.7 km/s/Mpc, Omega_m = 0.31; Planck Collaboration 2020,
// Table 2, TT,TE,EE+lowE+lensing+BAO), for arcsec -> kpc.
double angular_diameter_distance_mpc(double z);
inline constexpr double cosmology_h0 = 67.7;
inline constexpr double cosmology_omega_m = 0.31;
inline constexpr const char* cosmology_name = "flat LCDM, H0 = 67.7 km/s/Mpc, Omega_m = 0.31 (Planck 2018)";

}  // namespace twcore
