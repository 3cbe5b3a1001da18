#pragma once
// One task's observation once its maps are assembled (DESIGN.md, "The data
// flow"): the instrument's field of view as a mask, photometry and noise,
// recasting to the major axis, Voronoi binning; and the verdict of the
// convergence test at the field's edge (observation.fov, docs/INSTRUMENTS.md;
// paper Sect. 4.1 and 4.9: does Omega_p converge inside the field?). The
// campaign executor (executor.cpp, run_task) and the Python module's observe
// and measure call these, so that both give the same maps and rows.
#include <optional>
#include <string>
#include <vector>

#include "mock/voronoi.hpp"
#include "pipelines/campaign.hpp"
#include "pipelines/run_config.hpp"
#include "twcore/field_of_view.hpp"
#include "twcore/maps.hpp"
#include "twcore/tw_method.hpp"

namespace pipelines {

struct ObservedTask {
  twcore::MapSet maps;
  std::optional<mock::VoronoiResult> bins;   // observation.binning.target_sn > 0
  std::optional<twcore::FieldOfView> field;  // the instrument's field, when it has one
  std::string no_field;                      // why a field the task asks for could not be made
};

// The stages after PSF + rebin, in this order: the field of view (size_re
// resolved with re_kpc), photometry and noise (observation.noise), recasting
// (observation.recast), Voronoi binning.
// Adds the seconds of each stage to *times ("observe", "binning") if given.
ObservedTask observe_task(twcore::MapSet maps, const RunConfig& config, std::optional<double> re_kpc,
                          StageTimes* times = nullptr);

// The bar angle a mock's TW measurement is given (tw.phi_bar_deg, which sets
// the projected bar extent): view.phi_bar modulo 180, a bar being the same
// bar after a half turn.
double task_phi_bar_deg(const RunConfig& config);

// Whether the task has an instrument field (a shape or a preset).
bool has_field_of_view(const RunConfig& config);

// Cross-checks of the observation.fov keys (a size, Re for size_re); throws ConfigError.
void check_field_of_view(const RunConfig& config);

// The field in arcsec, size_re resolved with re_kpc at the task's distance;
// nullopt (with `why`) when size_re needs an Re the task does not have.
std::optional<twcore::FieldOfView> task_field_of_view(const RunConfig& config, std::optional<double> re_kpc,
                                                      std::string& why);

struct FovVerdict {
  bool converged = false;
  std::optional<double> drift;  // |Omega(L) - Omega(3L/4)| / |Omega(L)|, slit means
  double edge_kpc = 0.0;        // the longest usable half-length of the used slits
  std::string reason;           // why not converged ("" when converged)
};

// The convergence test at the field's edge: the mean over the used slits of
// Omega_p at their usable half-length L against its mean at 3L/4 (the
// profiles, linearly interpolated). A profile still moving by more than
// observation.fov.edge_tolerance over the outer quarter of the field has not
// converged inside it.
FovVerdict fov_verdict(const twcore::TwResult& result, const RunConfig& config, std::optional<double> re_kpc);

// Flags every ok method of an unconverged verdict and adds its reason (the
// campaign's rows and `twmock.measure` then carry it alike).
void apply_fov_verdict(const FovVerdict& verdict, twcore::TwResult& result);

}  // namespace pipelines
