#pragma once
// Linear resampling (internal; tw_linear.cpp): replicas and the map noise
// through the slits' sums, the nominal measurement's nonlinear steps held.
#include <vector>

#include "tw/tw_stages.hpp"

namespace twcore::detail {

// One replica's measurement from its sums on the nominal slits (what
// apply_resamples reads of a replica: the variants, the slits' Omega_p,
// sums and moments, Xc).
TwResult linear_replica(const TwOptions& options, const Workspace& ws, const TwResult& nominal,
                        ReplicaSums sums);
std::vector<TwResult> linear_replicas(const TwOptions& options, const Workspace& ws, const TwResult& nominal,
                                      std::vector<ReplicaSums> sums);

// The map noise (FLUX_ERR, VEL_ERR) propagated to first order through the
// slits' sums into each variant's omega_err_monte_carlo and drift_err, in
// place of the Monte Carlo's draws; sets res.map_noise_linear.
void linear_map_noise(const TwOptions& options, const Workspace& ws, TwResult& res);

}  // namespace twcore::detail
