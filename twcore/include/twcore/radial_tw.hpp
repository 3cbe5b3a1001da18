#pragma once
// The radial Tremaine-Weinberg method (TWR; Merrifield, Rand & Meidt 2006,
// MNRAS 366, L17; Meidt et al. 2008, ApJ 676, 899): Omega_p(R) piecewise
// constant in radial bins of the disk plane. For a thin disk whose tracer
// obeys continuity with a pattern Sigma(R, phi - Omega(R) t), each slit's TW
// integral is (docs/TW_METHOD.md, "Radial TW")
//   int (V - Vsys) Sigma dX = sin i int Omega(R) (X - Xc) Sigma dX,
//   R = sqrt((X - Xc)^2 + (Y / cos i)^2),
// so with Omega(R) = Omega_j in bin j every slit k gives one linear equation
//   A_k - Vsys S_k = sin i sum_j Omega_j K_kj,  K_kj = sum over the slit's
//   cells with R in bin j of w F (X - Xc),
// and the usable slits of a view give an over-determined system, solved by
// least squares with optional regularisation (Tikhonov or smoothness toward a
// constant, linear or quadratic Omega(R)), its strength chosen by generalised
// cross-validation (Golub, Heath & Wahba 1979) unless given. One bin over all
// the light is TW fitting through the adopted (Xc, Vsys).
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "twcore/enum_names.hpp"
#include "twcore/option_check.hpp"
#include "twcore/tw_status.hpp"

namespace twcore {

struct MapSet;
struct Slit;
struct SlitSums;

// The penalty ||L Omega||^2 added to the residuals: tikhonov (L = I: toward
// zero), constant / linear / quadratic (first, second, third differences of
// adjacent bins: toward an Omega(R) of that form, Meidt et al. 2008 Sect. 2).
enum class RadialRegularisation { none, tikhonov, constant, linear, quadratic };
inline constexpr EnumName<RadialRegularisation> radial_regularisation_names[] = {
    {"none", RadialRegularisation::none},
    {"tikhonov", RadialRegularisation::tikhonov},
    {"constant", RadialRegularisation::constant},
    {"linear", RadialRegularisation::linear},
    {"quadratic", RadialRegularisation::quadratic}};
constexpr std::span<const EnumName<RadialRegularisation>> enum_names(RadialRegularisation) {
  return radial_regularisation_names;
}

struct RadialTwOptions {
  // Bin edges in the disk plane (kpc, strictly increasing, >= 0); empty =
  // n_bins equal bins from 0 to the slits' usable half-length.
  std::vector<double> bins_kpc;
  int n_bins = 6;
  RadialRegularisation regularisation = RadialRegularisation::none;
  // Regularisation strength lambda (penalty lambda^2 ||L Omega||^2 in the
  // units of the normalised rows, docs/TW_METHOD.md); unset = generalised
  // cross-validation.
  std::optional<double> lambda;
  // A bin whose resolution-matrix diagonal (the share of its estimate that
  // the data, not the penalty, set) is below this is regularisation-dominated.
  double min_resolution = 0.5;
  static constexpr Bounds n_bins_bounds{1.0, 200.0};
  static constexpr Bounds bin_edge_bounds{0.0, 1.0e4};
  static constexpr Bounds lambda_bounds{0.0, 1.0e12};
  static constexpr Bounds min_resolution_bounds{0.0, 1.0, false, true};
  void validate(const std::string& path) const;  // path: "tw.twr"
};

// One radial bin's pattern speed (a row of radial_tw.csv).
struct RadialBin {
  double r_in_kpc = 0.0;
  double r_out_kpc = 0.0;
  std::optional<double> omega_p;  // km/s/kpc
  std::optional<double> omega_err;
  std::string omega_err_method;  // "least_squares", "particle_jackknife", ...
  std::optional<double> omega_err_least_squares;
  std::optional<double> omega_err_particle_jackknife;
  std::optional<double> omega_err_particle_bootstrap;
  std::optional<double> omega_err_monte_carlo;  // map noise (FLUX_ERR / VEL_ERR) and geometry sigmas
  std::optional<double> resolution;             // diagonal of the resolution matrix (1 = the data alone)
  int n_slits = 0;                              // slits with light in the bin
  double light = 0.0;                           // sum over slits of the flux in the bin (w F)
  TwStatus status = TwStatus::undefined;
  std::string reason;
};

struct RadialTwResult {
  std::vector<double> edges_kpc;  // the bins' edges (given or automatic), before any bin outside them
  std::vector<RadialBin> bins;    // in radius; a bin inside the first or beyond the last edge is flagged
  RadialRegularisation regularisation = RadialRegularisation::none;
  std::optional<double> lambda;            // the strength used (none: unset)
  std::string lambda_rule;                 // "none", "gcv", "given"
  double effective_dof = 0.0;              // trace of the hat matrix
  int n_slits = 0;                         // equations
  int rank = 0;                            // numerical rank of the unregularised system
  std::optional<double> rms_residual_kms;  // rms of the slits' <V> - Vsys about the model
  TwStatus status = TwStatus::undefined;
  std::string reason;
};

// radial_tw.csv after the task columns (and what `twmock measure` would
// write): radial_tw_columns(), one row per bin: method (twr), r_in_kpc,
// r_out_kpc, omega_p, omega_err, omega_err_method, status, reason, then
// regularisation, lambda, lambda_rule, resolution, n_slits, light,
// omega_err_least_squares, omega_err_particle_jackknife,
// omega_err_particle_bootstrap, omega_err_monte_carlo, effective_dof, rms_residual_kms, rank,
// n_equations. A result with no bin (no usable slit) is one row with the
// reason.
CsvTable radial_tw_table(const RadialTwResult& result);
const std::vector<std::string>& radial_tw_columns();

namespace detail {

// TWR on laid slits and their sums, about (xc_kpc, vsys_kms), at inclination
// incl_deg. `usable[k]` says whether slit k enters the system (defined sums).
RadialTwResult radial_tw(const MapSet& maps, std::span<const Slit> slits, std::span<const SlitSums> sums,
                         std::span<const char> usable, double xc_kpc, double vsys_kms, double incl_deg,
                         const RadialTwOptions& options);

// The spread of resampled replicas' bins into `res` (jackknife: sqrt((K - 1)/K
// sum (t - mean)^2); bootstrap: sample standard deviation); a bin undefined in
// any replica gets no resampled error.
void radial_tw_resamples(std::span<const RadialTwResult* const> draws, bool jackknife, RadialTwResult& res);
// The spread (sample standard deviation) of the Monte Carlo realisations' bins.
void radial_tw_monte_carlo(std::span<const RadialTwResult* const> draws, RadialTwResult& res);

// Two pattern speeds seen by the radial TW, for the single-speed rows: the
// pair of ok bins whose speeds differ most in units of their combined error,
// when by more than 4 sigma and 10% of their mean; empty otherwise. The text
// names both speeds, their bins and how far the second pattern's bins reach.
std::string radial_two_pattern_reason(const RadialTwResult& res);

// Chooses each bin's omega_err (once, after any resampling): the particle
// resampling if computed, with the Monte Carlo of the map noise added in
// quadrature when there is one (as the single-speed rows), else the Monte
// Carlo alone, else the least-squares covariance (flagged: untested); a
// defined bin without one is flagged.
void radial_tw_adopt_errors(RadialTwResult& res);

}  // namespace detail

}  // namespace twcore
