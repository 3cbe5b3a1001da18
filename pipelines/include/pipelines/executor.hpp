#pragma once
// The executor of real tasks: particles (snapshot or built-in model) ->
// fine-grid projection (once per group) -> per task: PSF + rebin, photometry
// and noise, recast, Voronoi binning -> TW measurement -> rows.
#include <filesystem>
#include <memory>

#include "pipelines/campaign.hpp"

namespace pipelines {

// Particle sets shared by the executors of one process (each is read or
// sampled once and kept while a thread uses it).
class ParticleCache;

struct ExecutorSettings {
  std::filesystem::path out_dir;  // for maps/ when output.maps
  // FFTW_MEASURE plans (2-3x faster transforms than FFTW_ESTIMATE at the
  // campaign's sizes, docs/PERFORMANCE.md) pick their algorithm by timing;
  // prepare() plans them all before any group runs and hands the wisdom to
  // the MPI ranks and a --resume, so a run's numbers do not depend on the
  // process. false: FFTW_ESTIMATE, the same plans in every process.
  bool measure_fft = true;
  // For the intrinsic analyses' files (intrinsic/<source>/intrinsic.json).
  std::string version = "unknown";
  std::string git_hash = "unknown";
};

// A factory making one executor per thread, all sharing one particle cache.
ExecutorFactory make_pipeline_executor_factory(const ExecutorSettings& settings);

}  // namespace pipelines
