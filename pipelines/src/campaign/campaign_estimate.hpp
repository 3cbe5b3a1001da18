#pragma once
// What a campaign will cost before it runs (`twmock plan`, `twmock run
// --dry-run`, run.max_memory): a few of its task groups are run on this
// machine, one thread, into a temporary directory that is removed after, and
// their time, rows and this process's peak memory are scaled to the whole
// plan, its threads and its ranks (docs/PERFORMANCE.md, "Planning a
// campaign"). Nothing is written in the run's output directory.
#include <cstddef>
#include <map>
#include <string>

#include "pipelines/campaign.hpp"
#include "pipelines/executor.hpp"

namespace pipelines {

struct EstimateOptions {
  int ranks = 1;                    // MPI ranks (each holds its own particles)
  int threads = 0;                  // per rank, as --threads (0: OpenMP's default)
  double min_sample_seconds = 3.0;  // groups are added, 3 at a time, until the sample took this long
  std::size_t max_sample_groups = 12;
};

struct CampaignEstimate {
  std::size_t tasks = 0, groups = 0;
  int ranks = 1, threads = 1;  // threads: the ones that run groups at once, per rank
  // What each rank holds.
  double particles = 0.0;          // of the largest source
  double fine_grid_pixels = 0.0;   // the largest fine grid (per thread)
  int jackknife_groups = 0;        // tw.uncertainty.particle_groups (largest)
  double per_thread_bytes = 0.0;   // one more thread's fine grids and group numbers
  double rows_bytes = 0.0;         // every group's rows, held by rank 0 until the end
  double sample_peak_bytes = 0.0;  // this process's peak RSS after the sample (one thread)
  double peak_memory_bytes = 0.0;  // per rank (rank 0, the largest)
  // On disk, per file name (the journal included), and their sum.
  std::map<std::string, double> file_bytes;
  double output_bytes = 0.0;
  // Time.
  std::size_t sampled_groups = 0;
  double load_seconds = 0.0;   // reading and preparing the sources
  double group_seconds = 0.0;  // one group, one thread (mean of the sample)
  double speedup = 1.0;        // over one thread, for the group work
  double wall_seconds = 0.0;
};

// Runs the sample (`settings.out_dir` is ignored: a temporary directory)
// and scales it. Throws what the run would throw on a bad input.
CampaignEstimate estimate_campaign(const CampaignPlan& plan, const ExecutorSettings& settings,
                                   const EstimateOptions& options);

}  // namespace pipelines
