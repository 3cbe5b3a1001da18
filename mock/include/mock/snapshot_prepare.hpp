#pragma once
// A snapshot file made ready to observe, in one call: read (snapshot_io.hpp),
// put into the disk frame (snapshot_tools.hpp, to_disk_frame, with its
// recentre / align_bar switches) and kept in twmock's particle order
// (particle_order.hpp). The campaign and the Python package's read_snapshot
// both load snapshots through it, so both see the same particles.
#include <filesystem>

#include "mock/particles.hpp"
#include "mock/snapshot_io.hpp"
#include "mock/snapshot_tools.hpp"

namespace mock {

struct PreparedSnapshot {
  ParticleSet particles;
  SnapshotInfo info;      // what the reader found (info.selection_note: one line for the user)
  DiskFrameReport frame;  // what to_disk_frame did
};

// The readers' errors as they are; an error of the frame steps (no mass
// inside the centring sphere, no bar region) becomes an InputError naming
// the file, as those steps know none.
PreparedSnapshot prepare_snapshot(const std::filesystem::path& path, const SnapshotReadOptions& read,
                                  const DiskFrameOptions& frame);

}  // namespace mock
