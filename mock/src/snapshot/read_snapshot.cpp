// The single entry point: option checks, path resolution, detection of the
// format from the file's first bytes, and dispatch to a reader.
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "snapshot/ramses_output.hpp"
#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace mock {

using detail::cat;
namespace fs = std::filesystem;

SnapshotFormat parse_snapshot_format(std::string_view name) {
  std::string s(name);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  SnapshotFormat format{};
  if (!twcore::lookup_enum(s, format))
    throw twcore::ConfigError(cat("snapshot format '", name, "': expected one of ",
                                  twcore::join_names(twcore::canonical_names<SnapshotFormat>(), ", ", ", ")));
  return format;
}

void SnapshotReadOptions::validate() const {
  for (const int t : types)
    twcore::require<twcore::ConfigError>(
        t >= 0 && t <= 255, cat("snapshot types: ", t, ": expected a particle type in [0, 255]"));
  const auto check_unit = [](const std::optional<double>& v, const char* name) {
    if (v)
      twcore::require<twcore::ConfigError>(
          std::isfinite(*v) && *v > 0.0, cat("snapshot units.", name, " = ", *v, ": must be finite and > 0"));
  };
  check_unit(units.length_kpc, "length_kpc");
  check_unit(units.velocity_kms, "velocity_kms");
  check_unit(units.mass_msun, "mass_msun");
  if (hubble_param)
    twcore::require<twcore::ConfigError>(
        std::isfinite(*hubble_param) && *hubble_param > 0.0,
        cat("snapshot hubble_param = ", *hubble_param, ": must be finite and > 0"));
  twcore::require<twcore::ConfigError>(chunk_particles >= 1, "snapshot chunk_particles = 0: must be >= 1");
  twcore::require<twcore::ConfigError>(index >= -1,
                                       cat("snapshot.index = ", index, ": must be >= 0, or -1 (the last)"));
}

namespace {

// A snapshot may be named by its base name when its files are base.0, base.1,
// ... (Gadget) or base.0.hdf5, ... (HDF5).
fs::path resolve_path(const fs::path& path) {
  std::error_code ec;
  if (fs::exists(path, ec)) {
    // A directory: a RAMSES output (detect_resolved checks it is one).
    if (!fs::is_regular_file(path, ec) && !fs::is_directory(path, ec))
      throw twcore::InputError(cat(path.string(), ": not a regular file: expected a snapshot file"));
    return path;
  }
  for (const char* suffix : {".0", ".0.hdf5", ".hdf5", ".0.h5"}) {
    const fs::path candidate = path.string() + suffix;
    if (fs::is_regular_file(candidate, ec)) return candidate;
  }
  throw twcore::InputError(cat(path.string(), ": no such file"));
}

constexpr std::array<unsigned char, 8> hdf5_signature = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

bool has_hdf5_signature_at(std::ifstream& in, std::uintmax_t offset, std::uintmax_t size) {
  if (offset + hdf5_signature.size() > size) return false;
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  std::array<unsigned char, 8> b{};
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  return in.gcount() == static_cast<std::streamsize>(b.size()) && b == hdf5_signature;
}

std::uint32_t bswap32(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

SnapshotFormat detect_resolved(const fs::path& path) {
  std::error_code dir_ec;
  if (fs::is_directory(path, dir_ec)) {
    (void)detail::ramses::locate(path);  // InputError unless it is a RAMSES output
    return SnapshotFormat::ramses;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw twcore::InputError(cat(path.string(), ": cannot open for reading"));
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw twcore::InputError(cat(path.string(), ": cannot read the file size: ", ec.message()));
  if (size == 0) throw twcore::InputError(cat(path.string(), ": empty file: expected a snapshot"));
  // HDF5 files may carry a user block of 512 * 2^k bytes before the signature.
  for (std::uintmax_t offset = 0; offset < size; offset = offset == 0 ? 512 : 2 * offset) {
    if (has_hdf5_signature_at(in, offset, size)) return SnapshotFormat::hdf5;
    if (offset >= (std::uintmax_t{1} << 20)) break;
  }
  in.clear();
  in.seekg(0);
  std::array<char, 4096> head{};
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  const auto n = static_cast<std::size_t>(in.gcount());
  const auto* bytes_u = reinterpret_cast<const unsigned char*>(head.data());
  // A tipsy header whose records fill the file exactly is tipsy, whatever
  // its first four bytes (half of a double time) happen to look like.
  if (detail::tipsy_layout(bytes_u, n, size, true)) return SnapshotFormat::tipsy;
  if (detail::nemo_signature(bytes_u, n)) return SnapshotFormat::nemo;
  if (detail::ramses::fortran_signature(bytes_u, n) || detail::ramses::text_signature(bytes_u, n))
    return SnapshotFormat::ramses;
  if (n >= 8) {
    std::uint32_t marker = 0;
    std::memcpy(&marker, head.data(), 4);
    if (marker == 256u || bswap32(marker) == 256u) return SnapshotFormat::gadget2;
    if ((marker == 8u || bswap32(marker) == 8u) && std::memcmp(head.data() + 4, "HEAD", 4) == 0)
      return SnapshotFormat::gadget2;
  }
  // A consistent tipsy header with the wrong size: tipsy, truncated or
  // damaged (read_tipsy says which).
  if (detail::tipsy_layout(bytes_u, n, size, false)) return SnapshotFormat::tipsy;
  const bool text = std::all_of(head.begin(), head.begin() + static_cast<std::ptrdiff_t>(n), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return std::isprint(c) || c == '\n' || c == '\r' || c == '\t';
  });
  if (text) return SnapshotFormat::ascii;
  std::string bytes;
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 8); ++i) {
    char hex[4];
    std::snprintf(hex, sizeof hex, "%02x", static_cast<unsigned char>(head[i]));
    if (i > 0) bytes += ' ';
    bytes += hex;
  }
  throw twcore::InputError(
      cat(path.string(), ": unknown snapshot format (first bytes ", bytes,
          "): expected HDF5, Gadget-2 binary (format 1 or 2), tipsy, NEMO, RAMSES or ASCII columns"));
}

// True when every selected type is one of the default ones (2, 3, 4).
bool is_default_selection(const std::vector<int>& types) {
  return std::all_of(types.begin(), types.end(), [](int t) {
    return std::find(std::begin(default_snapshot_types), std::end(default_snapshot_types), t) !=
           std::end(default_snapshot_types);
  });
}

SnapshotInfo dispatch(const fs::path& given, const SnapshotReadOptions& options,
                      const ParticleChunkSink* sink) {
  options.validate();
  const fs::path path = resolve_path(given);
  const SnapshotFormat format =
      options.format == SnapshotFormat::automatic ? detect_resolved(path) : options.format;
  SnapshotInfo info;
  switch (format) {
    case SnapshotFormat::hdf5:
      info = detail::read_hdf5(path, options, sink);
      break;
    case SnapshotFormat::gadget2:
      info = detail::read_gadget2(path, options, sink);
      break;
    case SnapshotFormat::tipsy:
      info = detail::read_tipsy(path, options, sink);
      break;
    case SnapshotFormat::nemo:
      info = detail::read_nemo(path, options, sink);
      break;
    case SnapshotFormat::ramses:
      info = detail::read_ramses(path, options, sink);
      break;
    case SnapshotFormat::ascii:
      info = detail::read_ascii(path, options, sink);
      // The ASCII reader filters while it streams, before it has counted the
      // types; when the counts then pick the file's single non-default type
      // (and so nothing was streamed), read again asking for that type.
      if (sink != nullptr && options.types.empty() && !is_default_selection(info.types)) {
        SnapshotReadOptions again = options;
        again.types = info.types;
        info = detail::read_ascii(path, again, sink);
      }
      break;
    case SnapshotFormat::automatic:
      throw twcore::InputError(cat(path.string(), ": unknown snapshot format"));
  }
  if (format != SnapshotFormat::nemo && options.index > 0)
    throw twcore::InputError(
        cat(path.string(), ": snapshot.index = ", options.index,
            ": this file holds one snapshot (an index applies to NEMO files holding several)"));
  if (options.types.empty() && !is_default_selection(info.types))
    info.selection_note =
        cat(path.string(), ": no particles of the default types 2, 3, 4; the file holds only ",
            detail::types_summary(info.npart), ", so that type is used");
  return info;
}

}  // namespace

SnapshotFormat detect_snapshot_format(const fs::path& path) { return detect_resolved(resolve_path(path)); }

SnapshotInfo read_snapshot_info(const fs::path& path, const SnapshotReadOptions& options) {
  return dispatch(path, options, nullptr);
}

SnapshotInfo stream_snapshot(const fs::path& path, const SnapshotReadOptions& options,
                             const ParticleChunkSink& sink) {
  return dispatch(path, options, &sink);
}

std::vector<fs::path> snapshot_files(const fs::path& path) {
  const fs::path first = resolve_path(path);
  bool ramses = false;
  try {
    ramses = detect_resolved(first) == SnapshotFormat::ramses;
  } catch (const twcore::InputError&) {
    // not a snapshot the readers know: they say so when they read it
  }
  if (ramses) {
    const detail::ramses::Output out = detail::ramses::locate(first);
    std::vector<fs::path> files{out.info_file};
    if (!out.descriptor_file.empty()) files.push_back(out.descriptor_file);
    files.insert(files.end(), out.part_files.begin(), out.part_files.end());
    return files;
  }
  for (const char* ext : {"", ".hdf5", ".h5"}) {
    const detail::NumberedName nn = detail::split_numbered_name(first, ext);
    if (nn.index < 0) continue;
    std::vector<fs::path> files;
    std::error_code ec;
    for (int k = 0; k < 100000; ++k) {  // the readers' limit on files per snapshot
      const fs::path f = nn.base.string() + "." + std::to_string(k) + ext;
      if (!fs::is_regular_file(f, ec)) break;
      files.push_back(f);
    }
    if (!files.empty()) return files;
  }
  return {first};
}

namespace {

// Asks the kernel for transparent huge pages on the untouched, reserved
// storage of `v` (the 2 MB-aligned part of it). Reading is dominated by the
// first touch of the result's memory: on this project's VMs a 4 kB page
// fault costs ~10 us, so 1e8 particles (2.9 GB) would spend minutes in the
// kernel; with 2 MB pages the same reads run ~3x faster
// (docs/PERFORMANCE.md, "Reading"). Only a hint: without THP (or where
// "never"), nothing changes.
template <class T>
void advise_huge_pages(std::vector<T>& v) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t end = begin + v.capacity() * sizeof(T);
  const std::uintptr_t a = (begin + huge - 1) & ~(huge - 1), b = end & ~(huge - 1);
  if (b > a) (void)::madvise(reinterpret_cast<void*>(a), b - a, MADV_HUGEPAGE);
#else
  (void)v;
#endif
}

}  // namespace

ParticleSet read_snapshot(const fs::path& path, const SnapshotReadOptions& options, SnapshotInfo* info) {
  ParticleSet all;
  // Appended (not resized, then copied): no pass zeroing memory that the
  // copy overwrites, which at 1e8 particles is 2.9 GB written twice.
  const ParticleChunkSink sink = [&](const ParticleSet& chunk) {
    const auto append = [](auto& to, const auto& from) { to.insert(to.end(), from.begin(), from.end()); };
    append(all.x, chunk.x);
    append(all.y, chunk.y);
    append(all.z, chunk.z);
    append(all.vx, chunk.vx);
    append(all.vy, chunk.vy);
    append(all.vz, chunk.vz);
    append(all.mass, chunk.mass);
    append(all.type, chunk.type);
    // The readers give a column for every chunk or for none (ParticleSet).
    if (chunk.has_ages() != all.has_ages() && all.size() != chunk.size())
      throw std::logic_error("read_snapshot: a reader gave ages for some chunks only");
    if (chunk.has_metallicities() != all.has_metallicities() && all.size() != chunk.size())
      throw std::logic_error("read_snapshot: a reader gave metallicities for some chunks only");
    append(all.age, chunk.age);
    append(all.metallicity, chunk.metallicity);
  };
  // Binary formats: reserve from the header so that chunks append without
  // reallocation (ASCII has no header: counting would mean parsing twice).
  const SnapshotFormat format =
      options.format == SnapshotFormat::automatic ? detect_snapshot_format(path) : options.format;
  if (format != SnapshotFormat::ascii) {
    const SnapshotInfo head = read_snapshot_info(path, options);
    std::uint64_t total = 0;
    for (const int t : head.types) total += head.npart[static_cast<std::size_t>(t)];
    if (!head.age_source.empty()) all.age.reserve(static_cast<std::size_t>(total));
    if (!head.metallicity_source.empty()) all.metallicity.reserve(static_cast<std::size_t>(total));
    all.reserve(static_cast<std::size_t>(total));
    for (auto* v : {&all.x, &all.y, &all.z, &all.vx, &all.vy, &all.vz, &all.mass}) advise_huge_pages(*v);
    advise_huge_pages(all.type);
  }
  const SnapshotInfo found = stream_snapshot(path, options, sink);
  if (info) *info = found;
  return all;
}

std::optional<double> time_unit_in_gyr(const std::string& name) {
  using twcore::units::s_per_gyr;
  static const std::pair<const char*, double> units[] = {
      {"Gyr", 1.0},
      {"Myr", 1.0e-3},
      {"kyr", 1.0e-6},
      {"yr", 1.0e-9},
      {"s", 1.0 / s_per_gyr},
      {"kpc/(km/s)", twcore::units::cm_per_kpc / twcore::units::cm_per_s_per_kms / s_per_gyr}};
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& [n, gyr] : units) {
    std::string ln = n;
    for (char& c : ln) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    // The year units in any case (GYR, gyr); s and kpc/(km/s) exactly.
    const bool year = ln.back() == 'r';
    if (year ? lower == ln : name == n) return gyr;
  }
  return std::nullopt;
}

const char* time_unit_names() { return "Gyr, Myr, kyr, yr, s or kpc/(km/s)"; }

}  // namespace mock
