// The particles of a campaign's sources (particle_cache.hpp).
#include "particle_cache.hpp"

#include <cstdio>

#include "mock/response_model.hpp"
#include "mock/snapshot_io.hpp"
#include "mock/snapshot_tools.hpp"
#include "pipelines/config_schema.hpp"
#include "pipelines/config_value.hpp"
#include "mock/particle_order.hpp"
#include "twcore/error.hpp"

namespace pipelines {

namespace {

std::string source_key(const RunConfig& config) {
  std::string key;
  for (const auto& f : config_schema())
    if (f.stage == Stage::source) key += f.path + "=" + f.emit(config).to_text() + ";";
  return key;
}

void to_frame(mock::ParticleSet& p, const RunConfig& c) {
  if (c.snapshot.centre && c.snapshot.align_bar) {
    mock::to_disk_frame(p);
  } else if (c.snapshot.centre) {
    const mock::Vec3 centre = mock::find_centre(p);
    mock::recentre(p, centre, mock::systemic_velocity(p, centre, 2.0));
    mock::make_prograde(p);
  } else if (c.snapshot.align_bar) {
    const mock::A2Annulus peak = mock::a2_maximum(p, 10.0, 20);
    mock::align_bar(p, peak.n > 0 ? peak.r_outer_kpc : 5.0);
  }
}

mock::ParticleSet load(const RunConfig& c) {
  if (c.uses_model()) return mock::sample_builtin_galaxy(c.model);  // already in the disk frame
  mock::SnapshotInfo info;
  mock::ParticleSet p = mock::read_snapshot(c.snapshot.path, detail::snapshot_read_options(c), &info);
  if (!info.selection_note.empty()) std::fprintf(stderr, "twmock: note: %s\n", info.selection_note.c_str());
  try {
    to_frame(p, c);
  } catch (const twcore::Error& e) {
    // The centring and bar steps know no file: name it here.
    throw twcore::InputError(c.snapshot.path + ": " + e.what());
  }
  return p;
}

}  // namespace

std::shared_ptr<const detail::IntrinsicTruth> ParticleCache::truth(const RunConfig& config,
                                                                   const ExecutorSettings& settings) {
  const std::shared_ptr<Entry> e = entry(config);
  std::lock_guard<std::mutex> lock(e->mutex);
  if (!e->truth)
    e->truth = std::make_shared<const detail::IntrinsicTruth>(detail::compute_intrinsic_truth(
        config, *e->particles, settings.out_dir, settings.version, settings.git_hash));
  return e->truth;
}

double ParticleCache::check(const RunConfig& c) {
  if (c.uses_model()) return static_cast<double>(c.model.n_particles);
  const mock::SnapshotInfo info = mock::read_snapshot_info(c.snapshot.path, detail::snapshot_read_options(c));
  double n = 0.0;
  for (const int t : info.types) n += static_cast<double>(info.npart[static_cast<std::size_t>(t)]);
  return n;
}

std::shared_ptr<ParticleCache::Entry> ParticleCache::entry(const RunConfig& config) {
  const std::string key = source_key(config);
  std::shared_ptr<Entry> entry;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if ((*it)->key == key) {
        entry = *it;
        entries_.splice(entries_.begin(), entries_, it);
        break;
      }
    }
    if (!entry) {
      entry = std::make_shared<Entry>();
      entry->key = key;
      entries_.push_front(entry);
      // Keep a few sources: memory stays bounded however many snapshots.
      while (entries_.size() > 2) entries_.pop_back();
    }
  }
  // Load outside the cache lock; the entry's own mutex makes others wait.
  std::lock_guard<std::mutex> lock(entry->mutex);
  if (!entry->particles) {
    mock::ParticleSet p = load(config);
    mock::sort_for_locality(p);
    entry->particles = std::make_shared<const mock::ParticleSet>(std::move(p));
  }
  return entry;
}

}  // namespace pipelines
