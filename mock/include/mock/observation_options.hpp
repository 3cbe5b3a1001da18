#pragma once
// Options of a mock IFS observation, with the paper's defaults (Zou et al.,
// Sect. 3.2). Plain structs: pipelines maps the YAML `observation:` section
// onto them (key names match the member names), and validate() rejects
// values out of range with the key path and the value.
#include <string>

#include "twcore/enum_names.hpp"
#include "twcore/option_check.hpp"

namespace mock {

using twcore::EnumName;
using twcore::to_string;

enum class DepositScheme { ngp, cic };
inline constexpr EnumName<DepositScheme> deposit_scheme_names[] = {{"ngp", DepositScheme::ngp},
                                                                   {"cic", DepositScheme::cic}};
constexpr std::span<const EnumName<DepositScheme>> enum_names(DepositScheme) { return deposit_scheme_names; }
enum class PsfType { none, gaussian, moffat, manga };
inline constexpr EnumName<PsfType> psf_type_names[] = {{"none", PsfType::none},
                                                       {"gaussian", PsfType::gaussian},
                                                       {"moffat", PsfType::moffat},
                                                       {"manga", PsfType::manga}};
constexpr std::span<const EnumName<PsfType>> enum_names(PsfType) { return psf_type_names; }

struct PsfOptions {
  PsfType type = PsfType::gaussian;
  double fwhm_arcsec = 2.0;                      // 0 = no convolution
  double beta = 4.765;                           // Moffat index (Trujillo et al. 2001 typical seeing)
  // The paper sweeps 0-5 arcsec; beyond 30 arcsec the PSF margin alone
  // would exceed any IFS field of view.
  static constexpr twcore::Bounds fwhm_arcsec_bounds{0.0, 30.0};
  // beta < 2: the Moffat wings hold more than 1% of the flux beyond the
  // 10 FWHM at which the kernel is truncated (psf.hpp).
  static constexpr twcore::Bounds beta_bounds{2.0, 1000.0};
  void validate(const std::string& path) const;  // path: "observation.psf"
};

// SDSS-like r-band imaging defaults (Gunn et al. 2006; SDSS DR7 imaging).
struct NoiseOptions {
  bool enabled = true;
  unsigned long long seed = 12345;
  double mass_to_light = 2.0;                    // M/L in Msun/Lsun,r
  double sky_mag_arcsec2 = 20.86;                // r-band sky surface brightness (SDSS mean dark sky)
  double zero_point_mag = 24.80;                 // magnitude giving 1 count/s (SDSS r, airmass ~1.2)
  double exposure_s = 53.9;                      // SDSS drift-scan exposure
  double gain_e_per_adu = 4.7;                   // SDSS r camcol mean gain
  double velocity_noise_kms = 0.0;               // optional Gaussian noise added to V per spaxel
  void validate(const std::string& path) const;  // path: "observation.noise"
};

// What a Voronoi bin averages (docs/BINNING.md, "Bin averages"): both the
// flux and the velocity (the paper's Sect. 4.3), only the flux (velocities
// kept per spaxel), or only the velocity (fluxes kept per spaxel, as in IFS
// data whose kinematics come from binned spectra).
enum class BinAverage { both, flux, velocity };
inline constexpr EnumName<BinAverage> bin_average_names[] = {
    {"both", BinAverage::both}, {"flux", BinAverage::flux}, {"velocity", BinAverage::velocity}};
constexpr std::span<const EnumName<BinAverage>> enum_names(BinAverage) { return bin_average_names; }
// The counts whose Poisson noise is the bin's S/N: detected electrons, or
// ADU (electrons / gain_e_per_adu), the scale of the paper's bin counts
// (docs/BINNING.md, "S/N scale").
enum class PoissonCounts { electrons, adu };
inline constexpr EnumName<PoissonCounts> poisson_counts_names[] = {{"electrons", PoissonCounts::electrons},
                                                                   {"adu", PoissonCounts::adu}};
constexpr std::span<const EnumName<PoissonCounts>> enum_names(PoissonCounts) { return poisson_counts_names; }

struct BinningOptions {
  double target_sn = 0.0;          // 0 = no Voronoi binning
  bool weighted = false;           // Diehl & Statler (2006) weighted Voronoi tessellation
  bool sn_from_noise_map = false;  // S/N from FLUX_ERR instead of Poisson counts
  BinAverage average = BinAverage::both;
  PoissonCounts counts = PoissonCounts::electrons;
  void validate(const std::string& path) const;
};

struct CubeOptions {
  bool enabled = false;
  double channel_kms = 10.0;
  double v_max_kms = 600.0;  // channels cover [-v_max, v_max]; particles outside are dropped
  // Number of channels: ceil(2 v_max / channel), centred on V = 0.
  int n_channels() const;
  void validate(const std::string& path) const;
};

struct ObservationOptions {
  double distance_mpc = 100.0;
  double fov_kpc = 24.0;        // side of the square field of view
  double fine_pixel_pc = 40.0;  // approximate; the fine pixel is the spaxel divided by an integer
  double spaxel_arcsec = 0.4;
  DepositScheme deposit = DepositScheme::ngp;
  bool dispersion = false;  // also deposit mass*V^2 and output the SIGMA map
  PsfOptions psf;
  NoiseOptions noise;
  bool recast = false;  // bilinear recast so the major axis lies on X_grid (paper 4.4)
  BinningOptions binning;
  CubeOptions cube;
  void validate(const std::string& path) const;  // path: "observation"
};

}  // namespace mock
