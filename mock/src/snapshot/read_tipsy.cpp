// tipsy standard binary snapshots (ChaNGa, Gasoline, PKDGRAV, NIHAO): a
// header, then the gas, dark and star particles as fixed-size records,
// big-endian (XDR, the "standard" format) or native little-endian.
//
// Layout, from the tipsy file format of the N-body shop (tipsy's
// tipsydefs.h, as documented by pynbody's tipsy reader and ChaNGa's wiki,
// "Tipsy file format"):
//   header: double time; int nbodies, ndim, nsph, ndark, nstar, pad  (32 bytes)
//   gas:    float mass, pos[3], vel[3], rho, temp, hsmooth, metals, phi  (48)
//   dark:   float mass, pos[3], vel[3], eps, phi                        (36)
//   star:   float mass, pos[3], vel[3], metals, tform, eps, phi         (44)
// ChaNGa may write positions and/or velocities in double precision (its
// -DDOUBLEPOS / bDoubleVel outputs); those are told apart by the file size.
// Units: G = 1 with the dKpcUnit and dMsolUnit of the run's .param file
// (ChaNGa's units.h and parameter docs): velocity unit
// sqrt(G dMsolUnit Msun / (dKpcUnit kpc)), with ChaNGa's own constants.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"

namespace mock::detail {

namespace fs = std::filesystem;

namespace {

// tipsy's particle families as Gadget types (SnapshotInfo::npart): gas 0,
// dark 1, star 4; stars are the default selection (default_snapshot_types).
constexpr int family_type[3] = {0, 1, 4};
const char* const family_name[3] = {"gas", "dark", "star"};
// Floats after mass, pos and vel in each family's record.
constexpr int extra_floats[3] = {5, 2, 4};

// ChaNGa's units.h: MSOLG 1.99e33, GCGS 6.67e-8, KPCCM 3.085678e21; its
// dKmPerSecUnit = sqrt(GCGS dMsolUnit MSOLG / (dKpcUnit KPCCM)) / 1e5.
constexpr double changa_msol_g = 1.99e33;
constexpr double changa_g_cgs = 6.67e-8;
constexpr double changa_kpc_cm = 3.085678e21;

std::uint32_t load_u32(const unsigned char* p, bool big) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v = (v << 8) | p[big ? k : 3 - k];
  return v;
}
std::uint64_t load_u64(const unsigned char* p, bool big) {
  std::uint64_t v = 0;
  for (int k = 0; k < 8; ++k) v = (v << 8) | p[big ? k : 7 - k];
  return v;
}
double load_f32(const unsigned char* p, bool big) {
  return static_cast<double>(std::bit_cast<float>(load_u32(p, big)));
}
double load_f64(const unsigned char* p, bool big) { return std::bit_cast<double>(load_u64(p, big)); }

}  // namespace

std::optional<TipsyLayout> tipsy_layout(const unsigned char* head, std::size_t n, std::uintmax_t file_size,
                                        bool exact_size_only) {
  if (n < tipsy_header_bytes) return std::nullopt;
  for (const bool big : {true, false}) {
    TipsyLayout l;
    l.big_endian = big;
    l.time = load_f64(head, big);
    const auto i32 = [&](int k) { return static_cast<std::int32_t>(load_u32(head + 8 + 4 * k, big)); };
    const std::int64_t nbodies = i32(0), ndim = i32(1), nsph = i32(2), ndark = i32(3), nstar = i32(4);
    if (!std::isfinite(l.time) || ndim != 3 || nsph < 0 || ndark < 0 || nstar < 0 ||
        nbodies != nsph + ndark + nstar || nbodies <= 0)
      continue;
    l.count = {static_cast<std::uint64_t>(nsph), static_cast<std::uint64_t>(ndark),
               static_cast<std::uint64_t>(nstar)};
    // The precision of positions and velocities: the one whose records fill
    // the file exactly (float first, the standard).
    // (Double velocities with float positions would have the size of double
    // positions with float velocities; ChaNGa writes double velocities only
    // with double positions, so that reading is taken.)
    for (const auto& [pb, vb] : {std::pair{4, 4}, std::pair{8, 4}, std::pair{8, 8}}) {
      std::uintmax_t total = tipsy_header_bytes;
      for (int f = 0; f < 3; ++f)
        total += l.count[f] * static_cast<std::uintmax_t>(4 + 3 * pb + 3 * vb + 4 * extra_floats[f]);
      if (total == file_size) {
        l.pos_bytes = pb;
        l.vel_bytes = vb;
        l.size_matches = true;
        return l;
      }
    }
    if (!exact_size_only) return l;  // a tipsy header; the reader says what is wrong with the size
  }
  return std::nullopt;
}

namespace {

// `name = value` lines of a ChaNGa/Gasoline .param file (# comments).
std::optional<double> param_value(const fs::path& file, const std::string& text, const std::string& key) {
  std::optional<double> found;
  std::size_t line_no = 0, start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const auto trim = [](std::string s) {
      const auto b = s.find_first_not_of(" \t\r");
      const auto e = s.find_last_not_of(" \t\r");
      return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    };
    if (trim(line.substr(0, eq)) != key) continue;
    const std::string v = trim(line.substr(eq + 1));
    char* endp = nullptr;
    const double d = std::strtod(v.c_str(), &endp);
    if (v.empty() || endp != v.c_str() + v.size() || !std::isfinite(d))
      throw twcore::InputError(
          cat(file.string(), ": line ", line_no, ": ", key, " = '", v, "': expected a number"));
    found = d;
  }
  return found;
}

// The .param file of a tipsy output: snapshot.param_file if given; else,
// beside the snapshot, <base>.param for <base>.<digits>, or the one .param
// file of the directory.
std::optional<fs::path> find_param_file(const fs::path& snapshot, const SnapshotReadOptions& o) {
  std::error_code ec;
  if (!o.param_file.empty()) {
    if (!fs::is_regular_file(o.param_file, ec))
      throw twcore::InputError(cat(o.param_file, ": no such file (snapshot.param_file)"));
    return fs::path(o.param_file);
  }
  const fs::path dir = snapshot.has_parent_path() ? snapshot.parent_path() : fs::path(".");
  const NumberedName nn = split_numbered_name(snapshot);
  if (nn.index >= 0) {
    const fs::path cand = nn.base.string() + ".param";
    if (fs::is_regular_file(cand, ec)) return cand;
  }
  std::vector<fs::path> params;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".param" && e.is_regular_file(ec)) params.push_back(e.path());
    if (params.size() > 16) break;
  }
  if (params.size() == 1) return params.front();
  if (params.size() > 1)
    throw twcore::InputError(cat(snapshot.string(), ": several .param files beside the tipsy snapshot (",
                                 params[0].filename().string(), ", ", params[1].filename().string(),
                                 ", ...): name one with snapshot.param_file (--param-file)"));
  return std::nullopt;
}

struct TipsyUnits {
  double length_kpc = 1.0, velocity_kms = 1.0, mass_msun = 1.0;
  std::string source;
};

// Largest .param file read: they are a few kB of text.
constexpr std::uintmax_t max_param_bytes = std::uintmax_t{1} << 20;

TipsyUnits resolve_units(const fs::path& snapshot, const SnapshotReadOptions& o) {
  TipsyUnits u;
  std::optional<double> l = o.units.length_kpc, m = o.units.mass_msun;
  const std::optional<double> v = o.units.velocity_kms;
  std::string source = "snapshot.units";
  std::string param_name;  // the .param file read, if any
  // The .param is needed for length and mass only: the velocity unit follows from them (G = 1).
  if (!l || !m) {
    if (const auto pf = find_param_file(snapshot, o)) {
      std::error_code ec;
      const std::uintmax_t size = fs::file_size(*pf, ec);
      if (ec || size > max_param_bytes)
        throw twcore::InputError(cat(pf->string(), ": ", ec ? ec.message() : cat(size, " bytes"),
                                     ": expected a ChaNGa/Gasoline .param file (at most 1 MB)"));
      std::ifstream in(*pf, std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      param_name = pf->string();
      const auto pk = param_value(*pf, text, "dKpcUnit");
      const auto pm = param_value(*pf, text, "dMsolUnit");
      if (const auto comove = param_value(*pf, text, "bComove"); comove && *comove != 0.0)
        throw twcore::InputError(
            cat(pf->string(), ": bComove = ", *comove,
                ": a cosmological (comoving) tipsy run, which twmock does not read yet"));
      for (const auto& [val, key] : {std::pair{pk, "dKpcUnit"}, std::pair{pm, "dMsolUnit"}})
        if (val && !(*val > 0.0))
          throw twcore::InputError(cat(pf->string(), ": ", key, " = ", *val, ": expected a unit > 0"));
      if (!l && pk) l = pk;
      if (!m && pm) m = pm;
      if (pk || pm) source = cat(pf->filename().string(), " (dKpcUnit, dMsolUnit; G = 1)");
    }
  }
  if (!l || !m) {
    const char* key = !l ? "length_kpc" : "mass_msun";
    if (!param_name.empty())
      throw twcore::InputError(cat(param_name, ": no ", !l ? "dKpcUnit" : "dMsolUnit",
                                   " (a tipsy snapshot stores no units): add it, or set snapshot.units.", key,
                                   " (for ", snapshot.string(), ")"));
    throw twcore::InputError(
        cat(snapshot.string(),
            ": a tipsy snapshot stores no units and no .param file was found beside it: set "
            "snapshot.param_file, or snapshot.units.",
            key, " (--param-file, --length-unit-kpc, --mass-unit-msun)"));
  }
  u.length_kpc = *l;
  u.mass_msun = *m;
  // G = 1 in code units.
  u.velocity_kms =
      v ? *v : std::sqrt(changa_g_cgs * u.mass_msun * changa_msol_g / (u.length_kpc * changa_kpc_cm)) / 1.0e5;
  u.source = o.units.length_kpc || o.units.mass_msun || o.units.velocity_kms
                 ? cat("snapshot.units with ", source)
                 : source;
  return u;
}

}  // namespace

SnapshotInfo read_tipsy(const fs::path& path, const SnapshotReadOptions& options,
                        const ParticleChunkSink* sink) {
  const auto [f, size] = open_binary(path);
  std::array<unsigned char, tipsy_header_bytes> head{};
  const std::size_t got = std::fread(head.data(), 1, head.size(), f.get());
  const auto lay = tipsy_layout(head.data(), got, size, false);
  if (!lay)
    throw twcore::InputError(cat(path.string(), ": not a tipsy file: the header (", got,
                                 " bytes) does not hold ndim = 3 and nbodies = nsph + ndark + nstar >= 1 in "
                                 "either byte order"));
  if (!lay->size_matches) {
    std::uintmax_t want = tipsy_header_bytes;
    for (int fam = 0; fam < 3; ++fam)
      want += lay->count[fam] * static_cast<std::uintmax_t>(28 + 4 * extra_floats[fam]);
    throw twcore::InputError(cat(path.string(), ": tipsy header (", lay->big_endian ? "big" : "little",
                                 "-endian) lists ", lay->count[0], " gas, ", lay->count[1], " dark, ",
                                 lay->count[2], " star particles: ", want,
                                 " bytes in float (more with double positions or "
                                 "velocities), but the file has ",
                                 size, ": truncated or not a tipsy file"));
  }
  SnapshotInfo info;
  info.path = path;
  info.format = SnapshotFormat::tipsy;
  info.flavour =
      cat("tipsy standard binary, ", lay->big_endian ? "big-endian (XDR)" : "little-endian (native)", ", ",
          lay->pos_bytes == 8 ? "double" : "float", " positions, ", lay->vel_bytes == 8 ? "double" : "float",
          " velocities");
  info.time = lay->time;
  info.npart.assign(6, 0);
  for (int fam = 0; fam < 3; ++fam) info.npart[family_type[fam]] = lay->count[fam];
  info.types = select_types(path, info.npart, options.types);
  info.mass_table_msun.assign(6, 0.0);
  const TipsyUnits u = resolve_units(path, options);
  info.length_to_kpc = u.length_kpc;
  info.velocity_to_kms = u.velocity_kms;
  info.mass_to_msun = u.mass_msun;
  info.units_source = u.source;
  // Optional columns (tipsydefs.h): metals in gas and star records, tform
  // in star records only; read when every selected family has them. tform
  // is a code time like the header's (bComove = 0: cosmological runs are
  // refused above), in units of code length / code velocity (G = 1:
  // sqrt(L^3 / (G M))).
  bool with_metals = false, with_ages = false, dark_selected = false, gas_selected = false;
  for (const int t : info.types) {
    if (t == 0 && lay->count[0] > 0) gas_selected = true;
    if (t == 1 && lay->count[1] > 0) dark_selected = true;
  }
  const bool stars_selected =
      lay->count[2] > 0 && std::find(info.types.begin(), info.types.end(), 4) != info.types.end();
  with_metals = (stars_selected || gas_selected) && !dark_selected;
  with_ages = stars_selected && !gas_selected && !dark_selected;
  AgeConversion age_conv;
  age_conv.now = lay->time;
  age_conv.unit_gyr = u.length_kpc / u.velocity_kms / twcore::units::per_gyr_per_kms_per_kpc;
  if (with_ages)
    info.age_source = cat("star tform (code time; age = (time - tform) x ", age_conv.unit_gyr,
                          " Gyr, code length / code velocity)");
  if (with_metals) info.metallicity_source = "metals of the gas and star records (mass fraction)";
  if (stars_selected && !with_ages)
    info.columns_note = cat("ages not read: only star records have tform, and ",
                            gas_selected ? "gas" : "dark", " particles are selected too",
                            with_metals ? "" : "; metallicities not read: dark particles have no metals");
  if (sink == nullptr) return info;

  const std::size_t chunk_n = options.chunk_particles;
  std::vector<unsigned char> raw;
  std::vector<double> pos, vel, mass, metals, tform;
  ParticleSet chunk;
  std::uint64_t offset = tipsy_header_bytes;
  for (int fam = 0; fam < 3; ++fam) {
    const std::size_t rec =
        static_cast<std::size_t>(4 + 3 * lay->pos_bytes + 3 * lay->vel_bytes + 4 * extra_floats[fam]);
    const std::uint64_t n = lay->count[fam];
    const int t = family_type[fam];
    const bool wanted = std::find(info.types.begin(), info.types.end(), t) != info.types.end();
    if (!wanted || n == 0) {
      offset += n * rec;
      continue;
    }
    const std::string what = cat(family_name[fam], " particles");
    for (std::uint64_t i0 = 0; i0 < n; i0 += chunk_n) {
      const std::size_t m = static_cast<std::size_t>(std::min<std::uint64_t>(chunk_n, n - i0));
      raw.resize(m * rec);
      const std::uint64_t at = offset + i0 * rec;
      if (fseeko(f.get(), static_cast<off_t>(at), SEEK_SET) != 0 ||
          std::fread(raw.data(), 1, raw.size(), f.get()) != raw.size())
        throw twcore::InputError(cat(path.string(), ": read error in the ", what, " at offset ", at));
      pos.resize(3 * m);
      vel.resize(3 * m);
      mass.resize(m);
      metals.resize(m);
      tform.resize(m);
      // metals: gas record's 4th float after the velocities, star record's first; tform after it.
      const std::size_t extras = static_cast<std::size_t>(4 + 3 * lay->pos_bytes + 3 * lay->vel_bytes);
      const std::size_t metals_at = extras + (fam == 0 ? 12 : 0);
      for (std::size_t i = 0; i < m; ++i) {
        const unsigned char* r = raw.data() + i * rec;
        if (with_metals && fam != 1) metals[i] = load_f32(r + metals_at, lay->big_endian);
        if (with_ages && fam == 2) tform[i] = load_f32(r + extras + 4, lay->big_endian);
        mass[i] = load_f32(r, lay->big_endian);
        for (int k = 0; k < 3; ++k) {
          const unsigned char* p = r + 4 + k * lay->pos_bytes;
          const unsigned char* v = r + 4 + 3 * lay->pos_bytes + k * lay->vel_bytes;
          pos[3 * i + k] = lay->pos_bytes == 8 ? load_f64(p, lay->big_endian) : load_f32(p, lay->big_endian);
          vel[3 * i + k] = lay->vel_bytes == 8 ? load_f64(v, lay->big_endian) : load_f32(v, lay->big_endian);
        }
      }
      chunk.resize(m);
      store_vectors(chunk, Vector3Field::position, pos.data(), m, u.length_kpc, path.string(), what + " pos",
                    i0);
      store_vectors(chunk, Vector3Field::velocity, vel.data(), m, u.velocity_kms, path.string(),
                    what + " vel", i0);
      store_masses(chunk, mass.data(), m, u.mass_msun, path.string(), what + " mass", i0);
      if (with_ages) store_ages(chunk, age_conv, tform.data(), m, path.string(), what + " tform", i0);
      if (with_metals) store_metallicities(chunk, metals.data(), m, 1, path.string(), what + " metals", i0);
      std::fill(chunk.type.begin(), chunk.type.end(), static_cast<std::uint8_t>(t));
      (*sink)(chunk);
    }
    offset += n * rec;
  }
  return info;
}

}  // namespace mock::detail
