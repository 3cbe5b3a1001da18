#pragma once
// SUBFIND / FoF group catalogues (read_catalogue.cpp): the subhaloes of a
// snapshot, their positions, stellar masses and where their particles are
// in the snapshot's order. Layouts (docs/SNAPSHOTS.md, "Group catalogues"):
//   Gadget-4 fof_subhalo_tab_NNN[.K].hdf5 (the Gadget-4 documentation,
//     "Group catalogues"): Subhalo/SubhaloPos, SubhaloLenType,
//     SubhaloOffsetType, SubhaloMassType; Header Nsubhalos_Total, NumFiles;
//   IllustrisTNG / Illustris groups_NNN/fof_subhalo_tab_NNN.K.hdf5 (the TNG
//     data specifications, "Group catalogs"; Nelson et al. 2019, Sect. 3):
//     the same without SubhaloOffsetType, which follows from the order of
//     the snapshot: FoF groups contiguous (Group/GroupLenType), within each
//     the subhaloes GroupFirstSub ... + GroupNsubs - 1 in order
//     (Subhalo/SubhaloLenType), then the group's unbound "fuzz";
//     Header Nsubgroups_Total.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mock/snapshot_io.hpp"

namespace mock {

struct Subhalo {
  std::uint64_t index = 0;
  std::array<double, 3> pos_kpc{};  // physical: SubhaloPos in the snapshot's Coordinates units
  std::array<std::uint64_t, 6> len_type{};
  std::array<std::uint64_t, 6> offset_type{};  // its first particle of each type, in the snapshot's order
  std::optional<double> stellar_mass_msun;     // SubhaloMassType[4], where the catalogue has it
};

struct SubhaloCatalogue {
  std::filesystem::path path;  // the first file
  std::string flavour;         // "Gadget-4 (SubhaloOffsetType)", "IllustrisTNG (offsets from the lengths)"
  int num_files = 1;
  std::vector<Subhalo> subhaloes;
};

// The catalogue at `path` (any file of a multi-file set) for the snapshot
// described by `snapshot` (read_snapshot_info): positions and masses in
// its units (length_to_kpc, mass_to_msun: comoving, h), every subhalo's
// particle range checked against the snapshot's counts (snapshot.npart).
// InputError naming the file, dataset, subhalo and value.
SubhaloCatalogue read_subhalo_catalogue(const std::filesystem::path& path, const SnapshotInfo& snapshot);

}  // namespace mock
