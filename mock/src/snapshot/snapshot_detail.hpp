#pragma once
// Internals shared by the snapshot readers: unit constants, the selection of
// types, the per-chunk checks and conversion, and the reader entry points.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mock/cosmic_time.hpp"
#include "mock/snapshot_io.hpp"
#include "twcore/units.hpp"

namespace mock::detail {

// A binary snapshot file open for reading, with its size.
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
struct OpenFile {
  std::unique_ptr<std::FILE, FileCloser> file;
  std::uintmax_t size = 0;
};
// InputError naming the file when it is not a regular file, its size cannot
// be read or it cannot be opened.
OpenFile open_binary(const std::filesystem::path& path);

// One-line messages without fmt (mock does not link it): streams the pieces.
template <class... Args>
std::string cat(const Args&... args) {
  std::ostringstream s;
  (s << ... << args);
  return s.str();
}

using twcore::units::cm_per_kpc;
using twcore::units::cm_per_s_per_kms;
using twcore::units::g_per_msun;

// Gadget's default code units in internal units (before h-scaling).
inline constexpr double gadget_length_kpc = 1.0;
inline constexpr double gadget_mass_msun = 1.0e10;
inline constexpr double gadget_velocity_kms = 1.0;

// How one quantity is converted: value * to_internal * h^h_exp * a^a_exp.
struct Scaling {
  double to_internal = 1.0;
  double h_exp = 0.0;
  double a_exp = 0.0;
};
// The factor, which must be finite and > 0 (InputError naming `what`).
double scaling_factor(const Scaling& s, const SnapshotReadOptions& options, double h, double a,
                      const std::string& what);

// The selected types given per-type totals; InputError naming the file when
// the selection is empty or an asked-for type has no particles.
std::vector<int> select_types(const std::filesystem::path& file, const std::vector<std::uint64_t>& npart,
                              const std::vector<int>& asked);

// Fills out[offset...] (3 floats per particle in x/y/z or vx/vy/vz of chunk)
// from n rows of 3 doubles in code units, times factor; InputError naming
// file, what and the global index of a non-finite value.
enum class Vector3Field { position, velocity };
void store_vectors(ParticleSet& chunk, Vector3Field field, const double* values, std::size_t n, double factor,
                   const std::string& file, const std::string& what, std::uint64_t first_index);
// Same for masses: non-finite or negative values are errors.
void store_masses(ParticleSet& chunk, const double* values, std::size_t n, double factor,
                  const std::string& file, const std::string& what, std::uint64_t first_index);
// A constant mass (a mass table's, in code units, times factor) for n particles.
void fill_masses(ParticleSet& chunk, double table_mass, double factor, std::size_t n, const std::string& file,
                 const std::string& what);

// How a column of formation times becomes ages in Gyr at the snapshot's
// time (star_columns.cpp). Scale factor (cosmological runs: TNG, EAGLE,
// FIRE, Gadget-4/AREPO with ComovingIntegrationOn): age = t(a_now) -
// t(a_form) through the header's cosmology (CosmicClock). Time (isolated
// runs, tipsy, RAMSES): age = (now - t_form) * unit_gyr.
struct AgeConversion {
  std::optional<CosmicClock> clock;  // set: formation scale factors
  double now = 0.0;                  // the snapshot's a, or its time in code units
  double unit_gyr = 1.0;             // code time unit (time kind)
  std::string how;                   // for SnapshotInfo::age_source
};
// Fills chunk.age (resized to n) from n formation times. keep (if given)
// marks the entries that will be kept; the others (TNG wind cells) get age
// 0 and are not checked. InputError naming file, what, the global index and
// the value for a non-finite value, a scale factor <= 0, or a formation
// after the snapshot's time (beyond float rounding: 1e-5 relative).
void store_ages(ParticleSet& chunk, const AgeConversion& c, const double* tform, std::size_t n,
                const std::string& file, const std::string& what, std::uint64_t first_index,
                const unsigned char* keep = nullptr);
// Fills chunk.metallicity (resized to n) from n mass fractions taken every
// `stride` values (FIRE: column 0 of (N, 11)); InputError for a value that
// is not finite or outside [0, 1].
void store_metallicities(ParticleSet& chunk, const double* z, std::size_t n, std::size_t stride,
                         const std::string& file, const std::string& what, std::uint64_t first_index,
                         const unsigned char* keep = nullptr);

// Periodic unwrapping of a galaxy that straddles the box edge: every
// position (code units) is moved by whole box sides to within half a side
// of a reference point, per axis. The reference is the circular mean of
// the first chunk given (Bai & Breen 2008, J. Graphics Tools 13, 53: the
// mean of x mapped onto a circle of circumference L), which lies inside the
// galaxy wherever the box cuts it. Valid for a galaxy (or cutout) smaller
// than half the box, which every cutout of one galaxy is.
struct Unwrap {
  std::array<double, 3> side{0.0, 0.0, 0.0};  // 0: that axis is not periodic
  std::array<double, 3> centre{0.0, 0.0, 0.0};
  bool centred = false;

  bool active() const { return side[0] > 0.0 || side[1] > 0.0 || side[2] > 0.0; }
  // n rows of x, y, z in place.
  void apply(double* xyz, std::size_t n);
};

// The reader entry points. With sink == nullptr only the header is read.
SnapshotInfo read_hdf5(const std::filesystem::path& path, const SnapshotReadOptions& options,
                       const ParticleChunkSink* sink);
SnapshotInfo read_gadget2(const std::filesystem::path& path, const SnapshotReadOptions& options,
                          const ParticleChunkSink* sink);
SnapshotInfo read_ascii(const std::filesystem::path& path, const SnapshotReadOptions& options,
                        const ParticleChunkSink* sink);
SnapshotInfo read_tipsy(const std::filesystem::path& path, const SnapshotReadOptions& options,
                        const ParticleChunkSink* sink);
SnapshotInfo read_nemo(const std::filesystem::path& path, const SnapshotReadOptions& options,
                       const ParticleChunkSink* sink);
// A RAMSES output directory, or any of its files (read_ramses.cpp).
SnapshotInfo read_ramses(const std::filesystem::path& path, const SnapshotReadOptions& options,
                         const ParticleChunkSink* sink);
// The first bytes of a NEMO structured file (read_nemo.cpp): an item's magic
// number in either byte order, then a one-letter type string.
bool nemo_signature(const unsigned char* head, std::size_t n);

// A tipsy header read from the first bytes of a file (read_tipsy.cpp): the
// byte order whose ndim is 3 and whose counts add up to nbodies, and the
// precision of positions and velocities whose records fill the file.
inline constexpr std::size_t tipsy_header_bytes = 32;
struct TipsyLayout {
  bool big_endian = true;
  double time = 0.0;
  std::array<std::uint64_t, 3> count{};  // gas, dark, star
  int pos_bytes = 4, vel_bytes = 4;
  bool size_matches = false;  // the records fill the file exactly
};
// nullopt: not a tipsy header. exact_size_only: also nullopt unless the
// records fill the file exactly.
std::optional<TipsyLayout> tipsy_layout(const unsigned char* head, std::size_t n, std::uintmax_t file_size,
                                        bool exact_size_only);

// "a.b" for a path whose last component is "a.b.<digits>" (else empty), and
// the number of that file.
struct NumberedName {
  std::filesystem::path base;  // snapshot_000 of snapshot_000.3
  int index = -1;
};
NumberedName split_numbered_name(const std::filesystem::path& path, const std::string& suffix = "");

std::string types_summary(const std::vector<std::uint64_t>& npart);  // "type 1: 100, type 2: 50"

}  // namespace mock::detail
