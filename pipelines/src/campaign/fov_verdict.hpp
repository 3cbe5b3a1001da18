#pragma once
// A task's instrument field of view (observation.fov, docs/INSTRUMENTS.md):
// its footprint on the sky, and the verdict of the convergence test at its
// edge (paper Sect. 4.1 and 4.9: does Omega_p converge inside the field?).
#include <optional>
#include <string>
#include <vector>

#include "pipelines/campaign.hpp"
#include "pipelines/run_config.hpp"
#include "twcore/field_of_view.hpp"
#include "twcore/tw_method.hpp"

namespace pipelines::detail {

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

// Flags every ok method row of an unconverged verdict and adds its reason.
void apply_fov_verdict(const FovVerdict& verdict, std::vector<MethodResult>& methods);

}  // namespace pipelines::detail
