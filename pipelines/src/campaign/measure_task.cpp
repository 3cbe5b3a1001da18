// The per-task runner after observation (measure_task.hpp).
#include "pipelines/measure_task.hpp"

#include <chrono>
#include <mutex>

#include "intrinsic_truth.hpp"
#include "twcore/error.hpp"

namespace pipelines {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

TruthSource memoized_truth(const RunConfig& config, std::shared_ptr<const mock::ParticleSet> particles) {
  struct Memo {
    std::mutex mutex;
    std::shared_ptr<const IntrinsicTruth> truth;
  };
  auto memo = std::make_shared<Memo>();
  return [memo, config, particles = std::move(particles)]() {
    const std::lock_guard<std::mutex> lock(memo->mutex);
    if (!memo->truth)
      memo->truth = std::make_shared<const IntrinsicTruth>(
          detail::compute_intrinsic_truth(config, *particles, {}, "", ""));
    return memo->truth;
  };
}

std::optional<double> task_re_kpc(const RunConfig& c, const TruthSource& truth, StageTimes* times) {
  if (!(has_field_of_view(c) && c.snapshot.re_intrinsic)) return c.snapshot.re_kpc;
  twcore::require(static_cast<bool>(truth), "internal: re_kpc: intrinsic without a truth source");
  const auto t0 = Clock::now();  // once per source, the first time; a lookup after
  const std::optional<double> re = truth()->re_kpc;
  if (times) (*times)["intrinsic"] += seconds_since(t0);
  return re;
}

TaskMeasurement measure_task(const twcore::MapSet& maps, const std::string& no_field, const RunConfig& c,
                             twcore::TwOptions tw, std::optional<double> re_kpc, const TaskSource& source,
                             ParticleResampler& resampler, StageTimes* times) {
  TaskMeasurement out;
  const auto add_time = [times](const char* stage, double s) {
    if (times) (*times)[stage] += s;
  };
  if (!tw.phi_bar_deg) tw.phi_bar_deg = task_phi_bar_deg(c);  // known for a mock
  out.truth.bar_half_length_source = "config";
  if (c.bar_length_auto && c.uses_model()) {  // the built-in model's own bar
    tw.bar_half_length_kpc = c.model.bar_half_length_kpc;
    out.truth.bar_half_length_source = "model";
  }
  if (c.uses_intrinsic()) {
    twcore::require(static_cast<bool>(source.truth), "internal: intrinsic keys without a truth source");
    const auto t0 = Clock::now();  // once per source, the first time; a lookup after
    detail::apply_intrinsic_truth(*source.truth(), c, tw, out.truth);
    add_time("intrinsic", seconds_since(t0));
  }
  out.truth.bar_half_length_kpc = tw.bar_half_length_kpc;
  const auto t0 = Clock::now();
  double resampling_s = 0.0;
  try {
    if (!no_field.empty()) throw twcore::NumericalError(no_field);
    // Particle-noise error bars (particle_resampling.hpp): replicas
    // re-observed on this view's grid, in the resampler's own buffers.
    std::vector<twcore::Resampling> resamplings;
    if (source.particles)
      resamplings = resampler.resamplings(source.particles, source.observation, tw.uncertainty, tw.methods,
                                          &resampling_s);
    out.tw = twcore::measure_tw(maps, tw, resamplings);
    if (has_field_of_view(c)) apply_fov_verdict(fov_verdict(*out.tw, c, re_kpc), *out.tw);
    // Why a truth the keys ask for is missing: said on every row, the status kept.
    if (!out.truth.note.empty())
      for (auto& m : out.tw->methods) m.reason.add(twcore::Reason::no_truth, out.truth.note);
    if (!out.truth.vertical_note.empty())
      for (auto& m : out.tw->methods) m.notes.add(twcore::Reason::vertical_structure, out.truth.vertical_note);
  } catch (const twcore::NumericalError& e) {
    // An undefined measurement is a row with a reason, not a failed campaign.
    out.tw.reset();
    out.why_not = e.what();
  }
  add_time("tw", seconds_since(t0) - resampling_s);
  if (resampling_s > 0.0) add_time("particle_resampling", resampling_s);
  out.options = std::move(tw);
  return out;
}

}  // namespace pipelines
