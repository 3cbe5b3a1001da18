// The real task pipeline (DESIGN.md, "The data flow"): one projection per
// group of tasks sharing a view, then per task the seeing, noise, recasting,
// binning and TW stages. Stage times are summed per group.
#include "pipelines/executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "intrinsic_truth.hpp"
#include "mock/cube.hpp"
#include "mock/galaxy_model.hpp"
#include "mock/observe.hpp"
#include "mock/response_model.hpp"
#include "mock/voronoi.hpp"
#include "particle_cache.hpp"
#include "pipelines/config_schema.hpp"
#include "pipelines/config_value.hpp"
#include "pipelines/measure_task.hpp"
#include "pipelines/observe_task.hpp"
#include "pipelines/particle_resampling.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"
#include "twcore/field_of_view.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/survey_write.hpp"
#include "twcore/pa_diagnostic.hpp"
#include "twcore/tw_method.hpp"
#include "twcore/tw_tables.hpp"

namespace pipelines {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}


const char* method_name(twcore::TwMethod m) { return twcore::to_string(m); }

// What a map FFT plan depends on: the fine grid, the deposit and the seeing.
struct PlanKey {
  double distance_mpc, spaxel_arcsec;
  int ratio, n_spaxels, margin_spaxels;
  mock::DepositScheme deposit;
  mock::PsfType psf;
  double fwhm_arcsec, beta;
  auto operator<=>(const PlanKey&) const = default;
};

class PipelineExecutor : public TaskExecutor {
 public:
  PipelineExecutor(std::shared_ptr<ParticleCache> cache, std::shared_ptr<mock::PsfConvolver> convolver,
                   std::shared_ptr<mock::PsfConvolver> cube_convolver, const ExecutorSettings& settings)
      : cache_(std::move(cache)),
        settings_(settings),
        convolver_(std::move(convolver)),
        cube_convolver_(std::move(cube_convolver)) {}

  // Plans every map FFT of the campaign now, from `stored` wisdom if given:
  // one zero-flux convolution per distinct fine grid and seeing (the plans
  // depend on shapes only), then FFTW's wisdom for the other processes.
  // Every snapshot's header and every group's fine grid, before the output
  // directory is touched.
  // Also the memory a run needs at least (one executor; each thread holds
  // its own fine grid): the cache's two largest sources (~64 bytes per
  // particle: the set, its sort keys and a copy while it is permuted) and
  // the largest fine grid (~128 bytes per pixel: the maps, the integer
  // deposits and the padded FFT arrays; measured ~120 at 2000-4500 pixels
  // per side).
  void check(const CampaignPlan& plan) override {
    std::map<std::string, double> particles;  // per source key
    double largest_grid = 0.0;
    for (const TaskGroup& g : plan.groups) {
      const RunConfig& c = plan.tasks[g.first].config;
      const std::string key = c.uses_model() ? "model " + std::to_string(c.model.n_particles) : c.snapshot.path;
      if (!particles.count(key)) particles[key] = ParticleCache::check(c);
      std::vector<mock::PsfOptions> psfs;
      for (std::size_t k = g.first; k < g.last; ++k) psfs.push_back(plan.tasks[k].config.observation.psf);
      const double n = mock::make_fine_grid(c.observation, psfs).n_fine();
      largest_grid = std::max(largest_grid, n * n);
    }
    std::vector<double> counts;
    for (const auto& [key, n] : particles) counts.push_back(n);
    std::sort(counts.rbegin(), counts.rend());
    const double n_particles = counts.empty() ? 0.0 : counts[0] + (counts.size() > 1 ? counts[1] : 0.0);
    const double need = 64.0 * n_particles + 128.0 * largest_grid;
    const double available = available_memory_bytes();
    if (need > available)
      throw twcore::ConfigError(plan.config.source + ": the run needs at least " + gigabytes(need) + " of memory (" +
                                twcore::format_number(n_particles) + " particles, a fine grid of " +
                                twcore::format_number(std::sqrt(largest_grid)) + "^2 pixels), more than the " +
                                gigabytes(available) + " available");
  }

  std::string prepare(const CampaignPlan& plan, const std::string& stored) override {
    if (!settings_.measure_fft) return {};  // FFTW_ESTIMATE plans are the same in every process
    if (!stored.empty()) mock::PsfConvolver::import_wisdom(stored);
    std::set<PlanKey> seen;
    const mock::ParticleSet none;
    for (const TaskGroup& g : plan.groups) {
      std::vector<mock::PsfOptions> psfs;
      for (std::size_t k = g.first; k < g.last; ++k) psfs.push_back(plan.tasks[k].config.observation.psf);
      const mock::ObservationOptions& obs0 = plan.tasks[g.first].config.observation;
      // One zero-flux convolution per distinct grid and seeing. The particle
      // jackknife observes its replicas on the spaxel grid (ratio 1,
      // particle_resampling.cpp): those shapes are planned too, or a resumed
      // run plans them under another load and differs in the last bits.
      auto plan_grid = [&](const mock::FineGrid& grid) {
        bool projected = false;
        for (const mock::PsfOptions& psf : psfs) {
          const PlanKey key{grid.distance_mpc, grid.spaxel_arcsec, grid.ratio, grid.n_spaxels,
                            grid.margin_spaxels, obs0.deposit, psf.type, psf.fwhm_arcsec, psf.beta};
          if (!seen.insert(key).second) continue;
          if (!projected) {
            projector_.project(none, plan.tasks[g.first].config.view, grid, obs0.deposit, false, fine_);
            projected = true;
          }
          mock::convolve_and_rebin(fine_, psf, *convolver_);
        }
      };
      const mock::FineGrid grid = mock::make_fine_grid(obs0, psfs);
      plan_grid(grid);
      bool jackknife = false;
      for (std::size_t k = g.first; k < g.last; ++k)
        jackknife = jackknife || plan.tasks[k].config.tw.uncertainty.particle_groups > 0;
      if (jackknife) {
        mock::FineGrid coarse = grid;
        coarse.ratio = 1;
        plan_grid(coarse);
      }
    }
    return mock::PsfConvolver::export_wisdom();
  }

  // The columns `twmock measure` writes (twcore::slits_table).
  std::vector<std::string> slit_columns() const override {
    return twcore::slits_table(twcore::TwResult{}).columns();
  }
  std::vector<std::string> profile_columns() const override { return convergence_profile_columns(); }

  std::vector<TaskResult> run_group(const CampaignPlan& plan, const TaskGroup& group,
                                    StageTimes& times) override {
    const Task& first = plan.tasks[group.first];
    auto t0 = Clock::now();
    const std::shared_ptr<const mock::ParticleSet> particles = cache_->get(first.config);
    times["load"] += seconds_since(t0);

    // One fine grid whose margin serves every seeing of the group.
    std::vector<mock::PsfOptions> psfs;
    for (std::size_t k = group.first; k < group.last; ++k)
      psfs.push_back(plan.tasks[k].config.observation.psf);
    const mock::ObservationOptions& obs0 = first.config.observation;
    const mock::FineGrid grid = mock::make_fine_grid(obs0, psfs);
    t0 = Clock::now();
    projector_.project(*particles, first.config.view, grid, obs0.deposit, false, fine_);
    times["project"] += seconds_since(t0);

    std::vector<TaskResult> out;
    for (std::size_t k = group.first; k < group.last; ++k)
      out.push_back(run_task(plan.tasks[k], particles, grid, times));
    return out;
  }

 private:
  TaskResult run_task(const Task& task, const std::shared_ptr<const mock::ParticleSet>& particle_set,
                      const mock::FineGrid& grid, StageTimes& times) {
    const mock::ParticleSet& particles = *particle_set;
    const RunConfig& c = task.config;
    TaskResult result;
    auto t0 = Clock::now();
    const mock::SpaxelSums sums = mock::convolve_and_rebin(fine_, c.observation.psf, *convolver_);
    twcore::MapSet assembled =
        mock::assemble_maps(sums, grid, c.view, c.observation.psf, static_cast<long long>(particles.size()));
    times["psf"] += seconds_since(t0);
    if (c.observation.cube.enabled) {
      t0 = Clock::now();
      assembled.losvd = mock::observe_cube(particles, c.view, grid, c.observation.deposit, c.observation.cube,
                                           c.observation.psf, *cube_convolver_);
      times["cube"] += seconds_since(t0);
    }
    assembled.provenance.omega_true_kms_kpc = task.omega_true;
    const TruthSource truth = [&] { return cache_->truth(c, settings_); };
    const std::optional<double> re_kpc = task_re_kpc(c, truth, &times);  // the field's size_re
    const ObservedTask observed = observe_task(std::move(assembled), c, re_kpc, &times);
    const twcore::MapSet& maps = observed.maps;
    const std::optional<mock::VoronoiResult>& bins = observed.bins;
    const std::optional<twcore::FieldOfView>& field = observed.field;
    if (bins) result.n_bins = bins->n_bins();
    if (c.output.maps) {
      t0 = Clock::now();
      std::filesystem::create_directories(settings_.out_dir / "maps");
      char name[32];
      std::snprintf(name, sizeof name, "task_%06zu", task.id);
      twcore::FitsWriteOptions fits;  // a celestial WCS when the sky centre is given (tasks.cpp checks both)
      if (c.output.ra_deg && c.output.dec_deg)
        fits.centre_sky = twcore::SkyCoord{*c.output.ra_deg, *c.output.dec_deg};
      twcore::write_layout(maps, settings_.out_dir / "maps" / name, c.output.layout, fits);
      times["write_maps"] += seconds_since(t0);
    }

    TaskSource source{particle_set,
                      {&c.view, &grid, &c.observation, convolver_.get(), bins ? &*bins : nullptr,
                       field ? &*field : nullptr},
                      truth};
    const TaskMeasurement measured = measure_task(maps, observed.no_field, c, c.tw, re_kpc, source, resampler_, &times);
    result.truth = measured.truth;
    if (measured.tw) {
      fill(result, *measured.tw, c);
    } else {
      for (const auto m : c.tw.methods) {
        if (m == twcore::TwMethod::twr) {
          twcore::RadialTwResult none;
          none.reason = measured.why_not;
          result.radial_rows = twcore::radial_tw_table(none).rows();
          continue;
        }
        MethodResult mr;
        mr.tw.name = method_name(m);
        mr.tw.reason = {twcore::Reason::not_measurable, measured.why_not};
        if (!measured.truth.note.empty()) mr.tw.reason.add(twcore::Reason::no_truth, measured.truth.note);
        result.methods.push_back(mr);
      }
    }
    if (c.pa_scan.enabled) {
      t0 = Clock::now();
      result.pa_rows = pa_rows(maps, measured.options, c.pa_scan.range);
      times["pa_scan"] += seconds_since(t0);
    }
    return result;
  }

  // The PA diagnostic's rows (pa_scan_columns()): one per trial dPA, each
  // carrying the scan's preferred dPA per scatter.
  static std::vector<std::vector<std::string>> pa_rows(const twcore::MapSet& maps,
                                                       const twcore::TwOptions& tw,
                                                       const twcore::PaScanOptions& range) {
    try {
      // The rows `twmock measure --pa-scan` writes (twcore::pa_scan_table).
      return twcore::pa_scan_table(twcore::pa_diagnostic(maps, tw, range)).rows();
    } catch (const twcore::NumericalError& e) {
      // As for the TW rows: an undefined scan is a row with a reason.
      std::vector<std::string> row(pa_scan_columns().size());
      row[row.size() - 2] = "undefined";
      row.back() = e.what();
      return {row};
    }
  }

  static void fill(TaskResult& result, const twcore::TwResult& r, const RunConfig& c) {
    std::optional<double> converge;
    for (const auto& s : r.slits)
      if (s.used && s.converge_dist_kpc) converge = std::max(converge.value_or(0.0), *s.converge_dist_kpc);
    const bool centre_ok = r.xc_vsys.status != twcore::TwStatus::undefined;
    for (const auto m : c.tw.methods) {
      if (m == twcore::TwMethod::twr) {  // its rows are radial_tw.csv's
        if (r.radial_tw) result.radial_rows = twcore::radial_tw_table(*r.radial_tw).rows();
        continue;
      }
      MethodResult mr;
      if (const twcore::MethodResult* x = r.method(method_name(m))) {
        mr.tw = *x;
      } else {
        mr.tw.name = method_name(m);
        mr.tw.reason = {twcore::Reason::not_measured, "method not measured"};
      }
      if (centre_ok) {
        mr.xc_kpc = r.xc_vsys.xc_kpc;
        mr.vsys_kms = r.xc_vsys.vsys_kms;
      }
      mr.xc_vsys_mode = r.xc_vsys.mode;
      mr.converge_dist_kpc = converge;
      result.methods.push_back(mr);
    }
    // slits.csv rows exactly as `twmock measure` writes them.
    result.slit_rows = twcore::slits_table(r).rows();
    if (c.output.profiles)
      for (const auto& s : r.slits)
        for (const auto& p : s.profile) result.profile_rows.push_back({s.spec, p});
  }

  std::shared_ptr<ParticleCache> cache_;
  ExecutorSettings settings_;
  // Shared by every thread: its kernel transforms and plans serve every view.
  std::shared_ptr<mock::PsfConvolver> convolver_;
  // The LOSVD cube's channel maps: FFTW_ESTIMATE plans (the same in every
  // process without wisdom; prepare() does not plan the cube's shapes).
  std::shared_ptr<mock::PsfConvolver> cube_convolver_;
  mock::Projector projector_;
  mock::FineMaps fine_;
  ParticleResampler resampler_;  // its own buffers, and the split of the last particle set
};

}  // namespace

ExecutorFactory make_pipeline_executor_factory(const ExecutorSettings& settings) {
  auto cache = std::make_shared<ParticleCache>();
  auto convolver = std::make_shared<mock::PsfConvolver>(mock::ConvolverOptions{settings.measure_fft, 1});
  auto cube_convolver = std::make_shared<mock::PsfConvolver>(mock::ConvolverOptions{false, 1});
  return [cache, convolver, cube_convolver, settings]() -> std::unique_ptr<TaskExecutor> {
    return std::make_unique<PipelineExecutor>(cache, convolver, cube_convolver, settings);
  };
}

}  // namespace pipelines
