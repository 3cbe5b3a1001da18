// RAMSES particle outputs: output_NNNNN/ with info_NNNNN.txt (units) and one
// Fortran-unformatted file part_NNNNN.outCCCCC per CPU.
//
// Each particle file (RAMSES pm/output_part.f90, backup_part) is a sequence
// of records, each framed by its length in bytes as a 4-byte integer before
// and after it, in the writing machine's byte order: eight header records
// ncpu, ndim, npart, localseed(4), nstar_tot, mstar_tot, mstar_lost, nsink,
// then one record per field holding that field for the file's npart
// particles: position_x/y/z, velocity_x/y/z, mass (real*8), identity,
// levelp, and, since stable_17_09, family and tag (int8), then birth_time
// and metallicity when the run forms stars. part_file_descriptor.txt (when
// present) names the records in order with their kinds
// (amr/dump_utils.f90); without it (outputs before 2017), the records are
// told apart by their lengths and stars are the particles whose birth
// epoch is not 0 (dark matter has tp = 0; RAMSES user's guide, "Star
// formation").
//
// Families (pm/pm_commons.f90, the RAMSES wiki "Particle Families"): 1 dark
// matter, 2 stars, 3 sink clouds, 4 debris, 5 other, 0 and negative:
// tracers, 127 undefined. They become the Gadget types of SnapshotInfo::npart
// as dark matter 1, stars 4, sink clouds 5; the others are not read (and
// counted in SnapshotInfo::excluded_note).
//
// Units (amr/units.f90): code length unit_l cm, density unit_d g/cm^3, time
// unit_t s, so mass unit_d unit_l^3 g and velocity unit_l / unit_t cm/s. In
// a cosmological run these already include the scale factor (unit_l =
// aexp boxlen_ini Mpc/h, ...), so the same products are physical there too.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "snapshot/ramses_output.hpp"
#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace mock::detail {

namespace fs = std::filesystem;

namespace {

using ramses::Field;
using ramses::Output;

constexpr int header_records = 8;
// A particle file holds 8 header records and one per field; more than this
// is not a particle file.
constexpr std::size_t max_records = 300;

constexpr int type_of_family(int family) {
  switch (family) {
    case 1:
      return 1;  // dark matter
    case 2:
      return 4;  // stars
    case 3:
      return 5;  // sink clouds
    default:
      return -1;  // tracers, debris, other, undefined: not read
  }
}

std::uint32_t bswap32(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

struct Record {
  std::uint64_t offset = 0;  // of the data
  std::uint64_t bytes = 0;
};

// One particle file: its records (every marker pair checked), byte order
// and the fields found in it.
class PartFile {
 public:
  explicit PartFile(const fs::path& path) : path_(path) {
    OpenFile o = open_binary(path);
    size_ = o.size;
    f_ = std::move(o.file);
    scan();
  }
  const fs::path& path() const { return path_; }
  const std::vector<Record>& records() const { return records_; }
  std::uint64_t size() const { return size_; }
  bool swap() const { return swap_; }

  void read_at(std::uint64_t offset, void* out, std::uint64_t n, const std::string& what) const {
    if (fseeko(f_.get(), static_cast<off_t>(offset), SEEK_SET) != 0 || std::fread(out, 1, n, f_.get()) != n)
      throw twcore::InputError(cat(path_.string(), ": read error in ", what, " at offset ", offset));
  }
  // A header record holding one integer of 4 or 8 bytes.
  std::int64_t integer(int index, const char* name, bool allow8) const {
    const Record& r = records_[static_cast<std::size_t>(index)];
    if (r.bytes != 4 && !(allow8 && r.bytes == 8))
      throw twcore::InputError(cat(path_.string(), ": header record ", index + 1, " (", name, "): ", r.bytes,
                                   " bytes: expected ", allow8 ? "4 or 8" : "4", " (one integer)"));
    unsigned char b[8] = {};
    read_at(r.offset, b, r.bytes, name);
    std::uint64_t v = 0;
    for (std::uint64_t k = 0; k < r.bytes; ++k) {
      const std::uint64_t byte = b[swap_ ? k : r.bytes - 1 - k];
      v = (v << 8) | byte;
    }
    return r.bytes == 4 ? static_cast<std::int64_t>(static_cast<std::int32_t>(v))
                        : static_cast<std::int64_t>(v);
  }

 private:
  void scan() {
    std::uint32_t first = 0;
    if (size_ < 4)
      throw twcore::InputError(cat(path_.string(), ": ", size_, " bytes: not a RAMSES particle file"));
    read_at(0, &first, 4, "the first record marker");
    if (first != 4u && bswap32(first) != 4u)
      throw twcore::InputError(cat(path_.string(), ": first record marker ", first,
                                   ": expected 4 (the record holding ncpu), either byte order"));
    swap_ = first != 4u;
    std::uint64_t pos = 0;
    while (pos < size_) {
      const std::string what = cat("record ", records_.size() + 1, " at offset ", pos);
      if (pos + 4 > size_)
        throw twcore::InputError(cat(path_.string(), ": truncated file: ", what, ": ", size_ - pos,
                                     " trailing byte(s), not a record marker"));
      std::uint32_t m = 0;
      read_at(pos, &m, 4, what);
      if (swap_) m = bswap32(m);
      // gfortran splits records over 2 GB into subrecords with negative markers.
      if (m > 0x7fffffffu)
        throw twcore::InputError(cat(path_.string(), ": ", what, ": record marker ",
                                     static_cast<std::int32_t>(m),
                                     ": a record of more than 2 GB (Fortran subrecords), not read"));
      if (pos + 8 + m > size_)
        throw twcore::InputError(cat(path_.string(), ": truncated file: ", what, ": record of ", m,
                                     " bytes runs past the end of the file (", size_, " bytes)"));
      std::uint32_t m2 = 0;
      read_at(pos + 4 + m, &m2, 4, what);
      if (swap_) m2 = bswap32(m2);
      if (m2 != m)
        throw twcore::InputError(
            cat(path_.string(), ": ", what, ": record marker mismatch: leading ", m, ", trailing ", m2));
      records_.push_back({pos + 4, m});
      if (records_.size() > max_records)
        throw twcore::InputError(
            cat(path_.string(), ": more than ", max_records, " records: not a RAMSES particle file"));
      pos += 8 + std::uint64_t{m};
    }
  }

  fs::path path_;
  std::uint64_t size_ = 0;
  std::unique_ptr<std::FILE, FileCloser> f_;
  std::vector<Record> records_;
  bool swap_ = false;
};

// Where each field the reader uses is in one file: a record index and the
// bytes per value (-1: absent).
struct FieldPlan {
  std::array<int, 3> pos{-1, -1, -1}, vel{-1, -1, -1};
  int mass = -1, family = -1, birth = -1, metal = -1;
  int real_bytes = 8;   // of positions, velocities, masses
  int birth_bytes = 8;  // of birth_time (and metallicity)
  int metal_bytes = 8;
};

struct FileLayout {
  std::uint64_t npart = 0;
  FieldPlan plan;
};

std::string kind_name(int bytes) { return bytes == 8 ? "real*8" : "real*4"; }

// The fields of one file, from the descriptor or (without one) from the
// record lengths of the pre-2017 layout; every record's length checked
// against npart.
FileLayout layout_of(const PartFile& f, const Output& out) {
  const auto& rec = f.records();
  if (rec.size() < header_records)
    throw twcore::InputError(cat(f.path().string(), ": ", rec.size(), " records: expected at least ",
                                 header_records,
                                 " header records (ncpu, ndim, npart, localseed, nstar_tot, "
                                 "mstar_tot, mstar_lost, nsink)"));
  const std::int64_t ncpu = f.integer(0, "ncpu", false);
  const std::int64_t ndim = f.integer(1, "ndim", false);
  const std::int64_t npart = f.integer(2, "npart", true);
  if (ncpu != out.info.ncpu)
    throw twcore::InputError(cat(f.path().string(), ": ncpu = ", ncpu, " but ", out.info_file.string(),
                                 " says ", out.info.ncpu, ": the files are not of one output"));
  if (ndim != 3) throw twcore::InputError(cat(f.path().string(), ": ndim = ", ndim, ": expected 3"));
  // Each particle takes at least 8 bytes of a position record: a larger
  // npart is a lie (and npart x a width must not wrap around).
  if (npart < 0 || static_cast<std::uint64_t>(npart) > f.size() / 8)
    throw twcore::InputError(cat(f.path().string(), ": npart = ", npart, ": expected 0 to ", f.size() / 8,
                                 " (the file has ", f.size(), " bytes)"));
  for (const auto& [index, name, bytes] : {std::tuple{5, "mstar_tot", 8}, std::tuple{6, "mstar_lost", 8}})
    if (rec[static_cast<std::size_t>(index)].bytes != static_cast<std::uint64_t>(bytes))
      throw twcore::InputError(cat(f.path().string(), ": header record ", index + 1, " (", name, "): ",
                                   rec[static_cast<std::size_t>(index)].bytes, " bytes: expected ", bytes));
  FileLayout lay;
  lay.npart = static_cast<std::uint64_t>(npart);
  const std::uint64_t n = lay.npart;
  const auto wrong = [&](std::size_t r, const std::string& field, std::uint64_t want_bytes) {
    return twcore::InputError(cat(f.path().string(), ": record ", r + 1, " (", field, "): ", rec[r].bytes,
                                  " bytes: expected ", n * want_bytes, " (", n, " particles x ", want_bytes,
                                  ")"));
  };
  FieldPlan& p = lay.plan;
  if (!out.fields.empty()) {
    if (rec.size() != header_records + out.fields.size())
      throw twcore::InputError(cat(f.path().string(), ": ", rec.size() - header_records,
                                   " field records but ", out.descriptor_file.string(), " lists ",
                                   out.fields.size()));
    int real_bytes = 0;
    for (std::size_t k = 0; k < out.fields.size(); ++k) {
      const Field& fd = out.fields[k];
      const std::size_t r = header_records + k;
      if (rec[r].bytes != n * static_cast<std::uint64_t>(fd.bytes))
        throw wrong(r, cat(fd.name, ", ", fd.kind), static_cast<std::uint64_t>(fd.bytes));
      const auto real = [&](int& slot) {
        if (fd.kind != 'd' && fd.kind != 'f')
          throw twcore::InputError(cat(out.descriptor_file.string(), ": field ", fd.name, ": type ", fd.kind,
                                       ": expected d or f (a real)"));
        if (real_bytes != 0 && real_bytes != fd.bytes)
          throw twcore::InputError(cat(out.descriptor_file.string(), ": field ", fd.name, " is ",
                                       kind_name(fd.bytes), " but the earlier ones are ",
                                       kind_name(real_bytes)));
        real_bytes = fd.bytes;
        slot = static_cast<int>(r);
      };
      static const char* const axes[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        if (fd.name == cat("position_", axes[a])) real(p.pos[static_cast<std::size_t>(a)]);
        if (fd.name == cat("velocity_", axes[a])) real(p.vel[static_cast<std::size_t>(a)]);
      }
      if (fd.name == "mass") real(p.mass);
      if (fd.name == "family") {
        if (fd.kind != 'b')
          throw twcore::InputError(
              cat(out.descriptor_file.string(), ": field family: type ", fd.kind, ": expected b (int8)"));
        p.family = static_cast<int>(r);
      }
      if (fd.name == "birth_time" || fd.name == "birth_epoch") {
        if (fd.kind != 'd' && fd.kind != 'f')
          throw twcore::InputError(cat(out.descriptor_file.string(), ": field ", fd.name, ": type ", fd.kind,
                                       ": expected d or f"));
        p.birth = static_cast<int>(r);
        p.birth_bytes = fd.bytes;
      }
      if (fd.name == "metallicity") {
        if (fd.kind != 'd' && fd.kind != 'f')
          throw twcore::InputError(cat(out.descriptor_file.string(), ": field ", fd.name, ": type ", fd.kind,
                                       ": expected d or f"));
        p.metal = static_cast<int>(r);
        p.metal_bytes = fd.bytes;
      }
    }
    p.real_bytes = real_bytes == 0 ? 8 : real_bytes;
    for (const auto& [slot, name] :
         {std::pair{p.pos[0], "position_x"}, std::pair{p.pos[1], "position_y"},
          std::pair{p.pos[2], "position_z"}, std::pair{p.vel[0], "velocity_x"},
          std::pair{p.vel[1], "velocity_y"}, std::pair{p.vel[2], "velocity_z"}, std::pair{p.mass, "mass"}})
      if (slot < 0)
        throw twcore::InputError(cat(out.descriptor_file.string(), ": no field ", name,
                                     ": expected position_x/y/z, velocity_x/y/z and mass"));
    return lay;
  }
  // Pre-2017 layout (no descriptor): x, y, z, vx, vy, vz, mass (real*8, or
  // real*4 in a single-precision build), identity (4 or 8 bytes), levelp
  // (4), then [family, tag (1 byte each), since 2017 without a descriptor],
  // then [birth epoch, [metallicity]] when the run forms stars.
  const std::size_t first = header_records;
  const std::size_t need = first + 9;
  if (rec.size() < need)
    throw twcore::InputError(cat(f.path().string(), ": ", rec.size() - first,
                                 " field records: expected at least 9 (x, y, z, vx, vy, vz, mass, identity, "
                                 "level) without a part_file_descriptor.txt"));
  if (n > 0) {
    const std::uint64_t w = rec[first].bytes / n;
    if ((w != 8 && w != 4) || rec[first].bytes != n * w) throw wrong(first, "position_x", 8);
    p.real_bytes = static_cast<int>(w);
  }
  static const char* const names[7] = {"position_x", "position_y", "position_z", "velocity_x",
                                       "velocity_y", "velocity_z", "mass"};
  for (std::size_t k = 0; k < 7; ++k)
    if (rec[first + k].bytes != n * static_cast<std::uint64_t>(p.real_bytes))
      throw wrong(first + k, names[k], static_cast<std::uint64_t>(p.real_bytes));
  for (int a = 0; a < 3; ++a) {
    p.pos[static_cast<std::size_t>(a)] = static_cast<int>(first) + a;
    p.vel[static_cast<std::size_t>(a)] = static_cast<int>(first) + 3 + a;
  }
  p.mass = static_cast<int>(first) + 6;
  if (rec[first + 7].bytes != 4 * n && rec[first + 7].bytes != 8 * n) throw wrong(first + 7, "identity", 8);
  if (rec[first + 8].bytes != 4 * n) throw wrong(first + 8, "levelp", 4);
  std::size_t r = first + 9;
  if (n > 0 && rec.size() >= r + 2 && rec[r].bytes == n && rec[r + 1].bytes == n) {
    p.family = static_cast<int>(r);
    r += 2;
  }
  std::size_t extra = 0;
  for (; r < rec.size(); ++r, ++extra) {
    if (rec[r].bytes != n * static_cast<std::uint64_t>(p.real_bytes) || extra >= 2)
      throw twcore::InputError(cat(f.path().string(), ": record ", r + 1, ": ", rec[r].bytes,
                                   " bytes after the particle fields of the pre-2017 layout (birth epoch, "
                                   "metallicity): without a part_file_descriptor.txt it cannot be named"));
    if (extra == 0) {
      p.birth = static_cast<int>(r);
      p.birth_bytes = p.real_bytes;
    } else {
      p.metal = static_cast<int>(r);
      p.metal_bytes = p.real_bytes;
    }
  }
  return lay;
}

// n values of `bytes` (4 or 8) each, as doubles.
void load_reals(const PartFile& f, const Record& rec, std::uint64_t first, std::size_t n, int bytes,
                std::vector<unsigned char>& raw, double* out, const char* what) {
  raw.resize(n * static_cast<std::size_t>(bytes));
  f.read_at(rec.offset + first * static_cast<std::uint64_t>(bytes), raw.data(), raw.size(), what);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* b = raw.data() + i * static_cast<std::size_t>(bytes);
    if (bytes == 8) {
      std::uint64_t u = 0;
      std::memcpy(&u, b, 8);
      if (f.swap())
        u = (std::uint64_t{bswap32(static_cast<std::uint32_t>(u))} << 32) |
            bswap32(static_cast<std::uint32_t>(u >> 32));
      out[i] = std::bit_cast<double>(u);
    } else {
      std::uint32_t u = 0;
      std::memcpy(&u, b, 4);
      if (f.swap()) u = bswap32(u);
      out[i] = static_cast<double>(std::bit_cast<float>(u));
    }
  }
}

// The Gadget type of each of n particles from `first` (-1: not read).
void types_of(const PartFile& f, const FieldPlan& p, std::uint64_t first, std::size_t n,
              std::vector<unsigned char>& raw, std::vector<double>& birth, std::vector<int>& type) {
  type.assign(n, 1);
  if (p.family >= 0) {
    raw.resize(n);
    f.read_at(f.records()[static_cast<std::size_t>(p.family)].offset + first, raw.data(), n, "family");
    for (std::size_t i = 0; i < n; ++i) type[i] = type_of_family(static_cast<signed char>(raw[i]));
    return;
  }
  if (p.birth < 0) return;  // no star formation: all dark matter
  birth.resize(n);
  load_reals(f, f.records()[static_cast<std::size_t>(p.birth)], first, n, p.birth_bytes, raw, birth.data(),
             "birth epoch");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(birth[i]))
      throw twcore::InputError(cat(f.path().string(), ": birth epoch: non-finite value ", birth[i],
                                   " at index ", first + i, ": expected finite numbers"));
    type[i] = birth[i] != 0.0 ? 4 : 1;
  }
}

}  // namespace

SnapshotInfo read_ramses(const fs::path& path, const SnapshotReadOptions& options,
                         const ParticleChunkSink* sink) {
  const Output out = ramses::locate(path);
  const ramses::Info& ri = out.info;
  SnapshotInfo info;
  info.path = out.info_file;
  info.format = SnapshotFormat::ramses;
  info.num_files = static_cast<int>(out.part_files.size());
  info.flavour = out.fields.empty()
                     ? std::string("RAMSES (no part_file_descriptor.txt: the pre-2017 layout)")
                     : cat("RAMSES (part_file_descriptor.txt version ", out.descriptor_version, ")");
  info.time = ri.time;
  info.scale_factor = ri.aexp;
  info.redshift = 1.0 / ri.aexp - 1.0;
  info.hubble_param = 1.0;  // RAMSES's units carry no h
  const std::string info_name = out.info_file.filename().string();
  if (ri.aexp != 1.0) {
    info.cosmological = true;
    info.cosmology_reason = cat(info_name, " aexp = ", ri.aexp, " != 1");
    info.time_unit_error = cat(out.info_file.string(), ": a cosmological RAMSES run (aexp = ", ri.aexp,
                               "): its time is a conformal time, not read as a time");
  } else {
    info.time_unit_gyr = ri.unit_t / twcore::units::s_per_gyr;
    info.time_unit_source = cat(info_name, " unit_t");
  }
  info.length_to_kpc = options.units.length_kpc.value_or(ri.unit_l / cm_per_kpc);
  info.mass_to_msun =
      options.units.mass_msun.value_or(ri.unit_d * ri.unit_l * ri.unit_l * ri.unit_l / g_per_msun);
  info.velocity_to_kms = options.units.velocity_kms.value_or(ri.unit_l / ri.unit_t / cm_per_s_per_kms);
  info.units_source = cat(options.units.length_kpc || options.units.mass_msun || options.units.velocity_kms
                              ? "snapshot.units with "
                              : "",
                          info_name, " (unit_l, unit_d, unit_t)");
  for (const auto& [v, name] : {std::pair{info.length_to_kpc, "length"}, std::pair{info.mass_to_msun, "mass"},
                                std::pair{info.velocity_to_kms, "velocity"}})
    if (!(std::isfinite(v) && v >= std::numeric_limits<double>::min()))
      throw twcore::InputError(cat(out.info_file.string(), ": the ", name,
                                   " unit from unit_l, unit_d, unit_t is ", v,
                                   ": expected a finite factor > 0"));

  // Every file's records checked, and its particles counted by type, before
  // anything is read.
  std::vector<FileLayout> layouts;
  info.npart.assign(6, 0);
  std::uint64_t excluded = 0;
  const std::size_t chunk_n = options.chunk_particles;
  std::vector<unsigned char> raw;
  std::vector<double> birth;
  std::vector<int> type;
  for (const fs::path& file : out.part_files) {
    const PartFile f(file);
    layouts.push_back(layout_of(f, out));
    const FileLayout& lay = layouts.back();
    for (std::uint64_t i0 = 0; i0 < lay.npart; i0 += chunk_n) {
      const std::size_t m = static_cast<std::size_t>(std::min<std::uint64_t>(chunk_n, lay.npart - i0));
      types_of(f, lay.plan, i0, m, raw, birth, type);
      for (const int t : type) t < 0 ? ++excluded : ++info.npart[static_cast<std::size_t>(t)];
    }
  }
  if (excluded > 0)
    info.excluded_note =
        cat(excluded, " particles of other RAMSES families (tracers, debris, other, undefined)");
  info.types = select_types(out.info_file, info.npart, options.types);
  info.mass_table_msun.assign(6, 0.0);
  // Birth epochs and metallicities (RAMSES pm/output_part.f90: tp, zp) of
  // star particles: read when only stars are selected (dark matter carries
  // tp = zp = 0, which are not its age and metallicity) and every file has
  // the record. An isolated run's tp is a code time (age = (time - tp)
  // unit_t); a cosmological run's is a conformal time, not converted here.
  const bool stars_only = std::all_of(info.types.begin(), info.types.end(), [&](int t) {
    return t == 4 || info.npart[static_cast<std::size_t>(t)] == 0;
  });
  const bool all_birth = std::all_of(layouts.begin(), layouts.end(),
                                     [](const FileLayout& l) { return l.npart == 0 || l.plan.birth >= 0; });
  const bool all_metal = std::all_of(layouts.begin(), layouts.end(),
                                     [](const FileLayout& l) { return l.npart == 0 || l.plan.metal >= 0; });
  const bool read_ages = stars_only && all_birth && !info.cosmological;
  const bool read_metals = stars_only && all_metal;
  AgeConversion age_conv;
  age_conv.now = ri.time;
  age_conv.unit_gyr = ri.unit_t / twcore::units::s_per_gyr;
  if (read_ages)
    info.age_source = cat("birth_time (code time; age = (time - birth_time) x unit_t = ", age_conv.unit_gyr,
                          " Gyr, ", info_name, ")");
  if (read_metals) info.metallicity_source = "metallicity (mass fraction)";
  if (stars_only && all_birth && info.cosmological)
    info.columns_note =
        "ages not read: a cosmological RAMSES run's birth_time is a conformal time, which "
        "twmock does not convert";
  else if (!stars_only && (all_birth || all_metal))
    info.columns_note = "ages and metallicities read for star particles alone (snapshot.types: [4])";
  Unwrap unwrap;
  if (info.cosmological) unwrap.side = {ri.boxlen, ri.boxlen, ri.boxlen};
  info.box_size_kpc = unwrap.active() ? ri.boxlen * info.length_to_kpc : 0.0;
  if (sink == nullptr) return info;

  std::array<bool, 6> wanted{};
  for (const int t : info.types) wanted[static_cast<std::size_t>(t)] = true;
  std::vector<double> col, pos, vel, mass;
  std::vector<std::size_t> keep;
  std::vector<unsigned char> kept;
  ParticleSet chunk, block;  // block: an optional column of a whole block, before the selection
  for (std::size_t k = 0; k < out.part_files.size(); ++k) {
    const PartFile f(out.part_files[k]);
    const FileLayout& lay = layouts[k];
    const FieldPlan& p = lay.plan;
    const std::string name = out.part_files[k].string();
    for (std::uint64_t i0 = 0; i0 < lay.npart; i0 += chunk_n) {
      const std::size_t m = static_cast<std::size_t>(std::min<std::uint64_t>(chunk_n, lay.npart - i0));
      types_of(f, p, i0, m, raw, birth, type);
      keep.clear();
      for (std::size_t i = 0; i < m; ++i)
        if (type[i] >= 0 && wanted[static_cast<std::size_t>(type[i])]) keep.push_back(i);
      if (keep.empty()) continue;
      const std::size_t nk = keep.size();
      pos.resize(3 * nk);
      vel.resize(3 * nk);
      mass.resize(nk);
      col.resize(m);
      // Columns, each read as one block: a record holds one field for all
      // the file's particles. Non-finite values are named here, by the
      // particle's index in the file (store_vectors sees only the kept ones).
      const auto column = [&](int record, const char* field, double* to, std::size_t stride) {
        load_reals(f, f.records()[static_cast<std::size_t>(record)], i0, m, p.real_bytes, raw, col.data(),
                   field);
        for (std::size_t j = 0; j < nk; ++j) {
          const double v = col[keep[j]];
          if (!std::isfinite(v))
            throw twcore::InputError(cat(name, ": ", field, ": non-finite value ", v, " of particle ",
                                         i0 + keep[j], ": expected finite numbers"));
          to[stride * j] = v;
        }
      };
      static const char* const pos_names[3] = {"position_x", "position_y", "position_z"};
      static const char* const vel_names[3] = {"velocity_x", "velocity_y", "velocity_z"};
      for (std::size_t a = 0; a < 3; ++a) {
        column(p.pos[a], pos_names[a], pos.data() + a, 3);
        column(p.vel[a], vel_names[a], vel.data() + a, 3);
      }
      column(p.mass, "mass", mass.data(), 1);
      unwrap.apply(pos.data(), nk);
      chunk.resize(nk);
      store_vectors(chunk, Vector3Field::position, pos.data(), nk, info.length_to_kpc, name, "position", i0);
      store_vectors(chunk, Vector3Field::velocity, vel.data(), nk, info.velocity_to_kms, name, "velocity",
                    i0);
      store_masses(chunk, mass.data(), nk, info.mass_to_msun, name, "mass", i0);
      for (std::size_t j = 0; j < nk; ++j) chunk.type[j] = static_cast<std::uint8_t>(type[keep[j]]);
      // An optional record, checked for all m particles of the block (so
      // that a message names the particle's index in the file), then the
      // kept ones' values moved into chunk.
      if (read_ages || read_metals) {
        kept.assign(m, 0);
        for (const std::size_t i : keep) kept[i] = 1;
      }
      const auto optional_column = [&](int record, int bytes, const char* field,
                                       std::vector<float> ParticleSet::*to, bool ages_column) {
        load_reals(f, f.records()[static_cast<std::size_t>(record)], i0, m, bytes, raw, col.data(), field);
        if (ages_column)
          store_ages(block, age_conv, col.data(), m, name, field, i0, kept.data());
        else
          store_metallicities(block, col.data(), m, 1, name, field, i0, kept.data());
        (chunk.*to).resize(nk);
        for (std::size_t j = 0; j < nk; ++j) (chunk.*to)[j] = (block.*to)[keep[j]];
      };
      if (read_ages) optional_column(p.birth, p.birth_bytes, "birth_time", &ParticleSet::age, true);
      if (read_metals)
        optional_column(p.metal, p.metal_bytes, "metallicity", &ParticleSet::metallicity, false);
      (*sink)(chunk);
    }
  }
  return info;
}

}  // namespace mock::detail
