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
  // false (the default): FFTW_ESTIMATE plans, the same in every process and
  // every run, so the same inputs give the same bytes. true: FFTW_MEASURE
  // plans (faster transforms, docs/PERFORMANCE.md), picked by timing;
  // prepare() plans them all before any group runs and hands the wisdom to
  // the MPI ranks and a --resume, so one run's numbers do not depend on the
  // process (separate runs agree only when they share wisdom).
  bool measure_fft = false;
  // For the intrinsic analyses' files (intrinsic/<source>/intrinsic.json).
  std::string version = "unknown";
  std::string git_hash = "unknown";
};

// A factory making one executor per thread, all sharing one particle cache.
ExecutorFactory make_pipeline_executor_factory(const ExecutorSettings& settings);

}  // namespace pipelines
