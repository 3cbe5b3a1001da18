// Plain-text snapshots: one particle per line, columns x y z vx vy vz m and
// optionally a type, separated by whitespace or commas; '#' starts a comment;
// an optional header line names the columns (any order).
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"

namespace mock::detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* column_names[] = {"x", "y", "z", "vx", "vy", "vz", "m", "type"};
constexpr int type_column = 7;

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  const auto is_sep = [](char c) {
    return c == ',' || c == ';' || std::isspace(static_cast<unsigned char>(c));
  };
  while (i < line.size()) {
    while (i < line.size() && is_sep(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_sep(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// Longest line accepted: eight numbers at full precision with comments fit
// in a few hundred characters; a longer "line" (a binary file, a file with
// no newlines) is refused before it is held in memory.
constexpr std::size_t max_line_chars = 4096;

// One line without its '\n' into `line`; false at the end of the input.
// Stops reading at max_line_chars + 1 characters (`too_long`).
bool read_line(std::streambuf& in, std::string& line, bool& too_long) {
  line.clear();
  too_long = false;
  for (;;) {
    const int c = in.sbumpc();
    if (c == std::char_traits<char>::eof()) return !line.empty();
    if (c == '\n') return true;
    if (line.size() == max_line_chars) {
      too_long = true;
      return true;
    }
    line.push_back(static_cast<char>(c));
  }
}

// A whole field as a double; `out_of_range` when it is a number beyond a
// double (1e400), which from_chars reports apart from text that is no number.
bool parse_double(std::string_view s, double& v, bool* out_of_range = nullptr) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (out_of_range) *out_of_range = r.ec == std::errc::result_out_of_range && r.ptr == s.data() + s.size();
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Column index (0-7) of a header name, or -1.
int column_of(std::string_view name) {
  std::string s(name);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (s == "mass") s = "m";
  if (s == "ptype" || s == "particle_type") s = "type";
  for (int k = 0; k < 8; ++k)
    if (s == column_names[k]) return k;
  return -1;
}

}  // namespace

SnapshotInfo read_ascii(const fs::path& path, const SnapshotReadOptions& options,
                        const ParticleChunkSink* sink) {
  SnapshotInfo info;
  info.path = path;
  info.format = SnapshotFormat::ascii;
  info.flavour = "ASCII columns";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw twcore::InputError(cat(path.string(), ": cannot open for reading"));

  const double fl = options.units.length_kpc.value_or(1.0);
  const double fv = options.units.velocity_kms.value_or(1.0);
  const double fm = options.units.mass_msun.value_or(1.0);
  info.length_to_kpc = fl;
  info.velocity_to_kms = fv;
  info.mass_to_msun = fm;
  info.units_source = options.units.length_kpc || options.units.velocity_kms || options.units.mass_msun
                          ? "option overrides (kpc, km/s, Msun for the rest)"
                          : "ASCII: kpc, km/s, Msun";

  // Which types pass the filter while streaming (the counts decide at the end).
  std::array<bool, 256> wanted{};
  if (options.types.empty())
    for (const int t : default_snapshot_types) wanted[static_cast<std::size_t>(t)] = true;
  else
    for (const int t : options.types) wanted[static_cast<std::size_t>(t)] = true;

  std::vector<std::uint64_t> counts(256, 0);
  std::array<int, 8> map{0, 1, 2, 3, 4, 5, 6, 7};  // field k of a line -> column map[k]
  int n_fields = -1;                               // fixed by the header or the first data line
  bool seen_data = false;
  std::string line;
  std::uint64_t line_no = 0, index = 0;
  ParticleSet chunk;
  chunk.reserve(std::min<std::size_t>(options.chunk_particles, 1 << 16));
  const std::string file = path.string();
  bool too_long = false;
  while (read_line(*in.rdbuf(), line, too_long)) {
    ++line_no;
    if (too_long)
      throw twcore::InputError(cat(file, ": line ", line_no, ": longer than ", max_line_chars,
                                   " characters: expected columns x y z vx vy vz m [type]"));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const std::vector<std::string_view> fields = split_fields(line);
    if (fields.empty()) continue;
    std::array<double, 8> v{};
    double probe = 0.0;
    if (!seen_data && n_fields < 0 && !parse_double(fields[0], probe)) {
      // A header line: names the columns.
      if (fields.size() != 7 && fields.size() != 8)
        throw twcore::InputError(cat(file, ": line ", line_no, ": header with ", fields.size(),
                                     " names: expected x y z vx vy vz m [type]"));
      std::array<bool, 8> used{};
      for (std::size_t k = 0; k < fields.size(); ++k) {
        const int c = column_of(fields[k]);
        if (c < 0 || used[static_cast<std::size_t>(c)])
          throw twcore::InputError(
              cat(file, ": line ", line_no, ": header column '", fields[k],
                  "': expected each of x y z vx vy vz m (mass) once, and optionally type"));
        used[static_cast<std::size_t>(c)] = true;
        map[k] = c;
      }
      if (fields.size() == 8 && !used[type_column])
        throw twcore::InputError(cat(file, ": line ", line_no, ": header: 8 columns but no 'type' column"));
      n_fields = static_cast<int>(fields.size());
      continue;
    }
    if (n_fields < 0) n_fields = static_cast<int>(fields.size());
    seen_data = true;
    if (static_cast<int>(fields.size()) != n_fields || (n_fields != 7 && n_fields != 8))
      throw twcore::InputError(cat(file, ": line ", line_no, ": ", fields.size(), " columns: expected ",
                                   n_fields == 7 || n_fields == 8 ? n_fields : 7,
                                   " (x y z vx vy vz m [type])"));
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const int c = map[k];
      double value = 0.0;
      bool out_of_range = false;
      if (!parse_double(fields[k], value, &out_of_range))
        throw twcore::InputError(cat(file, ": line ", line_no, ": column ", column_names[c], ": '", fields[k],
                                     out_of_range ? "' is outside the range of a double (magnitudes 2.2e-308 to 1.8e308, or 0)"
                                                  : "' is not a number"));
      if (!std::isfinite(value))
        throw twcore::InputError(cat(file, ": line ", line_no, ": column ", column_names[c],
                                     ": non-finite value ", fields[k], " (particle ", index,
                                     "): expected finite numbers"));
      v[static_cast<std::size_t>(c)] = value;
    }
    if (v[6] < 0.0)
      throw twcore::InputError(cat(file, ": line ", line_no, ": negative mass ", v[6], " (particle ", index,
                                   "): masses must be >= 0"));
    int t = 2;  // no type column: every particle is a disk particle
    if (n_fields == 8) {
      if (v[type_column] != std::floor(v[type_column]) || v[type_column] < 0.0 || v[type_column] > 255.0)
        throw twcore::InputError(
            cat(file, ": line ", line_no, ": type ", v[type_column], ": expected an integer in [0, 255]"));
      t = static_cast<int>(v[type_column]);
    }
    ++counts[static_cast<std::size_t>(t)];
    ++index;
    if (sink == nullptr || !wanted[static_cast<std::size_t>(t)]) continue;
    const double lim = static_cast<double>(std::numeric_limits<float>::max());
    for (int k = 0; k < 7; ++k) {
      const double f = k < 3 ? fl : (k < 6 ? fv : fm);
      if (std::fabs(v[static_cast<std::size_t>(k)] * f) > lim)
        throw twcore::InputError(cat(file, ": line ", line_no, ": column ", column_names[k], ": value ",
                                     v[static_cast<std::size_t>(k)], " is out of float range"));
    }
    chunk.push_back(static_cast<float>(v[0] * fl), static_cast<float>(v[1] * fl),
                    static_cast<float>(v[2] * fl), static_cast<float>(v[3] * fv),
                    static_cast<float>(v[4] * fv), static_cast<float>(v[5] * fv),
                    static_cast<float>(v[6] * fm), static_cast<std::uint8_t>(t));
    if (chunk.size() >= options.chunk_particles) {
      (*sink)(chunk);
      chunk.resize(0);
    }
  }
  if (in.bad()) throw twcore::InputError(cat(file, ": read error at line ", line_no));
  while (counts.size() > 6 && counts.back() == 0) counts.pop_back();
  info.npart = counts;
  info.mass_table_msun.assign(counts.size(), 0.0);
  if (index == 0)
    throw twcore::InputError(cat(file, ": no particle lines: expected columns x y z vx vy vz m [type]"));
  if (n_fields == 7 && !options.types.empty() &&
      std::any_of(options.types.begin(), options.types.end(), [](int t) { return t != 2; }))
    throw twcore::InputError(
        cat(file, ": no type column, so every particle is type 2; asked for types other than 2"));
  info.types = select_types(path, counts, options.types);
  if (sink != nullptr && !chunk.empty()) (*sink)(chunk);
  return info;
}

}  // namespace mock::detail
