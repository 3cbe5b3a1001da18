#pragma once
// Projection of a particle set onto the fine grid of one view: the rotation
// twcore::view_matrix(phi_bar, i, PA, dPA) applied on the fly while
// depositing (no copy of the snapshot per view), positions relative to the
// (already centred) galaxy centre, V_los = v_z of the view frame.
//
// Deposits mass (Sigma, Msun per fine pixel), mass*V_los and mass*V_los^2
// with NGP (the paper's) or CIC. The sums are order-independent: the maps
// are bit-identical for any number of OpenMP threads, and Sigma conserves
// mass exactly but for one rounding of each particle's share to the
// fixed-point resolution, ~2^-61 of the largest possible total (projector.cpp).
// Particles outside the fine grid (NGP: centre outside; CIC: any of the four
// cells outside) are dropped and counted.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mock/fine_grid.hpp"
#include "mock/observation_options.hpp"
#include "mock/particles.hpp"
#include "mock/view.hpp"
#include "twcore/maps.hpp"

namespace mock {

// Deposited fine maps of one view.
struct FineMaps {
  FineGrid grid;
  twcore::Image sigma;                   // Msun per fine pixel
  twcore::Image vsigma;                  // Msun km/s per fine pixel
  std::optional<twcore::Image> v2sigma;  // Msun (km/s)^2 per fine pixel, when asked for
  long long n_deposited = 0;
  long long n_dropped = 0;  // outside the fine grid
};

// Owns the integer deposit grids, reused from view to view (allocating and
// faulting in a fresh 10 MB grid per view costs as much as the deposit).
// One Projector per calling thread: project() itself runs OpenMP threads.
// Each group's particle count and largest |m| and |v| (hence its
// fixed-point scales): they do not depend on the view, so a caller
// depositing many views of one grouping counts once (count_groups).
struct GroupCounts {
  int n_groups = 0;
  std::vector<std::size_t> count;
  std::vector<float> max_m, max_v;
};
// Throws InputError for a group number >= n_groups or a size mismatch.
GroupCounts count_groups(const ParticleSet& particles, std::span<const std::uint8_t> group, int n_groups);

class Projector {
 public:
  void project(const ParticleSet& particles, const ViewParams& view, const FineGrid& grid,
               DepositScheme scheme, bool with_v2, FineMaps& out);
  FineMaps project(const ParticleSet& particles, const ViewParams& view, const FineGrid& grid,
                   DepositScheme scheme, bool with_v2 = false);

  // The particles split into n_groups (<= 256) groups, particle i in
  // group[i], deposited in one pass: out[g] is bit for bit what project()
  // gives for group g's particles alone (each group keeps its own
  // fixed-point scales; integer sums do not depend on the order). For the
  // particle jackknife: one read of the particles instead of a copy per group.
  void project_groups(const ParticleSet& particles, std::span<const std::uint8_t> group, int n_groups,
                      const ViewParams& view, const FineGrid& grid, DepositScheme scheme, bool with_v2,
                      std::vector<FineMaps>& out);
  // The same with the groups' counts made before by count_groups(particles, group, n_groups).
  void project_groups(const ParticleSet& particles, std::span<const std::uint8_t> group,
                      const GroupCounts& counts, const ViewParams& view, const FineGrid& grid,
                      DepositScheme scheme, bool with_v2, std::vector<FineMaps>& out);

  // The OpenMP threads of a deposit (mock/threads.hpp: 0 = OpenMP's
  // default). Fewer with fewer particles (one per 1e5), and at most 16, as
  // each holds its own grid.
  void set_threads(int threads) { threads_ = threads; }

 private:
  std::vector<std::vector<std::int64_t>> grids_;        // per thread, kept zeroed between calls
  std::vector<std::vector<std::int64_t>> group_grids_;  // the same for project_groups
  int threads_ = 0;
};

}  // namespace mock
