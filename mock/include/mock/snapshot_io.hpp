#pragma once
// Reading N-body snapshots into a ParticleSet, and writing Gadget-style HDF5.
// docs/SNAPSHOTS.md describes the formats, the detection rule, the units and
// the type selection in words.
//
// Readers are chosen by the file's content (magic bytes), never its name:
//   HDF5       "\x89HDF\r\n\x1a\n" at offset 0 (Gadget-4, AREPO, GIZMO, SWIFT)
//   Gadget-2   first 4-byte record marker = 256 (format 1) or 8 followed by
//              "HEAD" (format 2), in either byte order
//   tipsy      a header (double time; int nbodies, ndim = 3, nsph, ndark,
//              nstar, pad) in either byte order whose counts add up and,
//              checked before Gadget-2, whose records fill the file exactly
//   NEMO       an item magic number 0x0992 or 0x0b92 (either byte order)
//              followed by a one-letter type and its NUL
//   RAMSES     a directory holding info_NNNNN.txt, or a file of one: its
//              info or descriptor text, or a Fortran-unformatted file
//              whose first records are ncpu and ndim (4-byte markers)
//   ASCII      anything else that is printable text (x y z vx vy vz m [type])
// Everything is converted on the way in to kpc, km/s, Msun.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mock/particles.hpp"
#include "twcore/enum_names.hpp"

namespace mock {

enum class SnapshotFormat { automatic, hdf5, gadget2, ascii, tipsy, nemo, ramses };

// The names of a format (twcore/enum_names.hpp): the first of each value is
// the one written out (snapshot.format in resolved_config.yaml), the others
// are accepted.
inline constexpr twcore::EnumName<SnapshotFormat> snapshot_format_names[] = {
    {"auto", SnapshotFormat::automatic},      {"hdf5", SnapshotFormat::hdf5},
    {"gadget", SnapshotFormat::gadget2},      {"ascii", SnapshotFormat::ascii},
    {"automatic", SnapshotFormat::automatic}, {"h5", SnapshotFormat::hdf5},
    {"gadget2", SnapshotFormat::gadget2},     {"csv", SnapshotFormat::ascii},
    {"text", SnapshotFormat::ascii},          {"tipsy", SnapshotFormat::tipsy},
    {"nemo", SnapshotFormat::nemo},           {"ramses", SnapshotFormat::ramses}};
constexpr std::span<const twcore::EnumName<SnapshotFormat>> enum_names(SnapshotFormat) {
  return snapshot_format_names;
}
using twcore::to_string;

// A name of the table, in any case; anything else is a ConfigError naming
// the value.
SnapshotFormat parse_snapshot_format(std::string_view name);

// The particle types read when SnapshotReadOptions::types is empty: those of
// 2 (disk), 3 (bulge) and 4 (stars) that the file has. Gas (0), dark matter
// (1) and black holes (5) are read only when asked for, or when the file
// holds that one type and nothing else (SnapshotInfo::selection_note says so).
inline constexpr int default_snapshot_types[] = {2, 3, 4};

// One code unit expressed in internal units, before any h or a scaling.
// Unset: taken from the file (dataset attributes, then header unit attributes),
// else Gadget's defaults (1 kpc, 1e10 Msun, 1 km/s, each "/h" for length and mass).
struct SnapshotUnits {
  std::optional<double> length_kpc;
  std::optional<double> velocity_kms;
  std::optional<double> mass_msun;
  bool operator==(const SnapshotUnits&) const = default;
};

struct SnapshotReadOptions {
  SnapshotFormat format = SnapshotFormat::automatic;
  std::vector<int> types;  // empty: default_snapshot_types present in the file
  SnapshotUnits units;     // overrides of the file's units
  // Multiply by h^h_exponent (Gadget: lengths and masses are in units/h, so
  // they are divided by h). h is hubble_param if set, else the file's
  // HubbleParam (SWIFT: Cosmology/h); a missing or non-positive h counts as 1.
  bool divide_by_h = true;
  std::optional<double> hubble_param;
  // Multiply by a^a_exponent (comoving -> physical; a = EAGLE's
  // ExpansionFactor, SWIFT's Scale-factor or the header's Time). Off by
  // default for isolated galaxies (not comoving); always on for a file the
  // HDF5 reader recognises as cosmological (SnapshotInfo::cosmological).
  bool comoving_to_physical = false;
  // tipsy: the ChaNGa/Gasoline .param file holding dKpcUnit and dMsolUnit;
  // empty = <base>.param beside <base>.<digits>, or the directory's one
  // .param file. units override it per quantity.
  std::string param_file;
  // Which snapshot of a file holding several (NEMO): 0 the first, -1 the
  // last. Other formats hold one: an index other than 0 or -1 is an error.
  int index = -1;
  // Particles per read: bounds the memory of one chunk (the streamed
  // selection). 65536 keeps a chunk's buffers (~8 MB at most) few pages to
  // fault in and mostly in cache: 1.5x faster reads than 262144
  // (docs/PERFORMANCE.md, "Reading").
  std::size_t chunk_particles = std::size_t{1} << 16;

  void validate() const;  // ConfigError on a bad value
  bool operator==(const SnapshotReadOptions&) const = default;
};

// What was found in a snapshot and how it was converted.
struct SnapshotInfo {
  std::filesystem::path path;  // the file read (first file of a multi-file set)
  SnapshotFormat format = SnapshotFormat::automatic;
  std::string flavour;  // e.g. "HDF5 (SWIFT)", "Gadget-2 format 2, big-endian, float"
  int num_files = 1;
  std::vector<std::uint64_t> npart;     // per type, summed over files
  std::vector<double> mass_table_msun;  // per type (0: individual masses), internal units
  double time = 0.0;                    // header Time (code units)
  // The unit of `time` in Gyr where the file records one (a UnitTime string
  // naming it, Header/UnitTime_in_s, SWIFT's Units "Unit time in cgs
  // (U_t)"), and where it came from; nullopt: not recorded (Gadget's
  // convention, code length / code velocity, then applies).
  std::optional<double> time_unit_gyr;
  std::string time_unit_source;
  // Non-empty when the file names a unit of Time that is not a time (a
  // UnitTime string of another kind): the one-line message for whoever
  // needs the time.
  std::string time_unit_error;
  double redshift = 0.0;
  double hubble_param = 1.0;   // the h used for scaling (1 when none)
  double length_to_kpc = 1.0;  // factor applied to the first selected type's data
  double velocity_to_kms = 1.0;
  double mass_to_msun = 1.0;
  std::string units_source;  // where those factors came from
  std::vector<int> types;    // the selected types
  // Non-empty when the default rule picked a type outside 2, 3, 4 because it
  // is the only one in the file: one line for the user.
  std::string selection_note;
  // A cosmological run (HDF5: EAGLE, IllustrisTNG/Illustris/Auriga, Gadget-4,
  // AREPO or SWIFT with comoving integration; docs/SNAPSHOTS.md): positions,
  // velocities and masses were made physical (a^a_exponent applied), stars
  // (type 4) are the default selection, and positions were unwrapped across
  // the periodic box about the galaxy (box_size_kpc > 0).
  bool cosmological = false;
  std::string cosmology_reason;  // what in the file said so
  double scale_factor = 1.0;     // the a used
  double box_size_kpc = 0.0;     // physical box side (0: no periodic unwrapping)
  // Star-type entries that are not stars and were not read: TNG/Illustris
  // wind-phase gas cells (PartType4 with GFM_StellarFormationTime <= 0).
  std::uint64_t wind_cells_excluded = 0;
  // Other entries of the file that are not particles of any type and were
  // not read (RAMSES: tracers, debris, undefined families), in words.
  std::string excluded_note;
  // The optional columns (ParticleSet::age, metallicity): where each came
  // from and how it was converted, in words; empty: not read. columns_note:
  // why a column the file holds for some selected types was not read.
  std::string age_source;
  std::string metallicity_source;
  std::string columns_note;
};

// A time unit by name, in Gyr: Gyr, Myr, kyr, yr, s, or kpc/(km/s) (Gadget's
// code unit for kpc and km/s, 0.977792 Gyr); nullopt when `name` is not one
// (it is not a time, or not known). Case-sensitive except for the year
// units (gyr, myr, ...).
std::optional<double> time_unit_in_gyr(const std::string& name);
// The names time_unit_in_gyr() knows, for messages.
const char* time_unit_names();

// The format of a file from its first bytes; InputError when the path does
// not exist, is not a regular file, or matches no format.
SnapshotFormat detect_snapshot_format(const std::filesystem::path& path);

// The files a snapshot path names (for identifying a run's inputs): the file
// the readers open (after the suffixes they try), or, for a numbered name of
// a multi-file set (base.<k>, base.<k>.hdf5, base.<k>.h5), every
// base.0, base.1, ... that exists. InputError when the path names no file.
std::vector<std::filesystem::path> snapshot_files(const std::filesystem::path& path);

// Header only: counts, mass table, units and the selection, no particle data.
SnapshotInfo read_snapshot_info(const std::filesystem::path& path, const SnapshotReadOptions& options = {});

// Calls sink with successive chunks (at most options.chunk_particles each) of
// the selected particles, converted and checked; memory stays bounded by the
// chunk size. Returns what read_snapshot_info returns.
using ParticleChunkSink = std::function<void(const ParticleSet& chunk)>;
SnapshotInfo stream_snapshot(const std::filesystem::path& path, const SnapshotReadOptions& options,
                             const ParticleChunkSink& sink);

// The whole selection in memory. A multi-file snapshot (snap.0, snap.1, ...)
// may be named by any of its files or by its base name. Every problem is an
// InputError of one line naming the file, the dataset/block, the value and
// the index.
ParticleSet read_snapshot(const std::filesystem::path& path, const SnapshotReadOptions& options = {},
                          SnapshotInfo* info = nullptr);

struct SnapshotWriteOptions {
  double time = 0.0;
  double redshift = 0.0;
  double box_size_kpc = 0.0;
  double hubble_param = 1.0;  // written as HubbleParam; the data carry h_scaling = 0
};

// Gadget-style HDF5 (Header attributes, PartTypeN/Coordinates, Velocities,
// Masses, ParticleIDs) in internal units, with Gadget-4 unit attributes
// (to_cgs, h_scaling = a_scaling = 0) on every dataset, so read_snapshot
// returns exactly what was written. Written to a temporary name in the same
// directory and renamed when complete.
void write_snapshot_hdf5(const ParticleSet& particles, const std::filesystem::path& path,
                         const SnapshotWriteOptions& options = {});

}  // namespace mock
