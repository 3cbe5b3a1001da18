// SUBFIND / FoF group catalogues (subhalo_catalogue.hpp).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mock/subhalo_catalogue.hpp"
#include "snapshot/hdf5_handle.hpp"
#include "snapshot/isolated_check.hpp"
#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"

namespace mock {

namespace fs = std::filesystem;
using detail::cat;
using detail::h5::Handle;

namespace {

// Largest catalogue file count and subhalo count accepted: more is a damaged header.
constexpr double max_files = 100000.0;
constexpr double max_subhaloes = 1.0e10;

Handle open_file(const fs::path& path) {
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw twcore::InputError(cat(path.string(), ": cannot open as HDF5 (a group catalogue)"));
  return f;
}

std::optional<double> header_number(hid_t file, const fs::path& path, const char* name) {
  if (!detail::h5::link_exists(file, "Header")) return std::nullopt;
  Handle g(H5Gopen2(file, "Header", H5P_DEFAULT), H5Gclose);
  detail::h5::check_id(g.get(), cat(path.string(), ": Header: not a group"));
  return detail::h5::attribute_double(g.get(), name, cat(path.string(), ": Header/", name));
}

// A count of the header: a whole number in [0, max].
std::uint64_t header_count(hid_t file, const fs::path& path, std::initializer_list<const char*> names,
                           double max, bool required) {
  for (const char* n : names)
    if (const auto v = header_number(file, path, n)) {
      if (!(*v >= 0.0 && *v <= max && *v == std::floor(*v)))
        throw twcore::InputError(
            cat(path.string(), ": Header/", n, " = ", *v, ": expected a whole number in [0, ", max, "]"));
      return static_cast<std::uint64_t>(*v);
    }
  if (required)
    throw twcore::InputError(cat(path.string(), ": no Header/", *names.begin(),
                                 ": expected a SUBFIND group catalogue (fof_subhalo_tab)"));
  return 0;
}

// A dataset of `rows` x `cols` numbers as doubles (exact for counts below
// 2^53); shape and stored bytes checked before anything is allocated.
std::vector<double> read_table(hid_t file, const fs::path& path, const std::string& name, std::uint64_t rows,
                               int cols) {
  const std::string what = cat(path.string(), ": ", name);
  if (!detail::h5::link_exists(file, name.substr(0, name.find('/'))) || !detail::h5::link_exists(file, name))
    throw twcore::InputError(cat(what, ": missing (the header lists ", rows, " entries)"));
  Handle d(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  detail::h5::check_id(d.get(), what + ": cannot open the dataset");
  Handle space(H5Dget_space(d.get()), H5Sclose);
  detail::h5::check_id(space.get(), what + ": cannot read the dataspace");
  const std::vector<hsize_t> dims = detail::h5::extents(space.get(), what);
  const bool ok = !dims.empty() && dims[0] == rows &&
                  (dims.size() == 1 ? cols == 1 : dims.size() == 2 && dims[1] == static_cast<hsize_t>(cols));
  if (!ok)
    throw twcore::InputError(cat(what, ": shape ", detail::h5::shape_text(dims), ": expected (", rows,
                                 cols == 1 ? "" : cat(", ", cols), ") from the header"));
  Handle type(H5Dget_type(d.get()), H5Tclose);
  detail::h5::check_id(type.get(), what + ": cannot read the datatype");
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) throw twcore::InputError(what + ": not a numeric dataset");
  Handle dcpl(H5Dget_create_plist(d.get()), H5Pclose);
  detail::h5::check_id(dcpl.get(), what + ": cannot read the storage properties");
  const double claimed = static_cast<double>(rows) * cols * static_cast<double>(H5Tget_size(type.get()));
  const double stored = static_cast<double>(H5Dget_storage_size(d.get()));
  if (H5Pget_layout(dcpl.get()) == H5D_VIRTUAL || H5Pget_external_count(dcpl.get()) != 0 ||
      claimed > (H5Pget_nfilters(dcpl.get()) > 0 ? 1100.0 : 1.0) * stored)
    throw twcore::InputError(cat(what, ": ", rows, " rows need ", claimed, " bytes but the file stores ",
                                 stored, ": truncated or damaged dataset"));
  std::vector<double> out(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  if (!out.empty())
    detail::h5::check_status(H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
                             what + ": read failed (truncated or corrupt file?)");
  return out;
}

// Counts read from a table: whole numbers >= 0 (GroupFirstSub: >= -1).
void check_counts(const std::vector<double>& v, const std::string& what, double lowest) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] >= lowest && v[i] <= 9.0e15 && v[i] == std::floor(v[i])))
      throw twcore::InputError(cat(what, "[", i, "] = ", v[i], ": expected a whole number >= ", lowest));
}

std::vector<fs::path> catalogue_files(const fs::path& path, std::uint64_t num_files) {
  if (num_files <= 1) return {path};
  const detail::NumberedName nn = detail::split_numbered_name(path, ".hdf5");
  if (nn.index < 0)
    throw twcore::InputError(
        cat(path.string(), ": Header/NumFiles = ", num_files,
            " but the name does not follow <base>.<k>.hdf5, so the other files cannot be found"));
  std::vector<fs::path> files;
  for (std::uint64_t k = 0; k < num_files; ++k) {
    files.push_back(nn.base.string() + "." + std::to_string(k) + ".hdf5");
    std::error_code ec;
    if (!fs::is_regular_file(files.back(), ec))
      throw twcore::InputError(cat(files.back().string(), ": missing file ", k, " of the ", num_files,
                                   " of the catalogue (Header/NumFiles of ", path.string(), ")"));
  }
  return files;
}

SubhaloCatalogue read_in_process(const fs::path& path, const SnapshotInfo& snap) {
  const detail::h5::ErrorSilencer silence;
  SubhaloCatalogue c;
  c.path = path;
  std::uint64_t num_files = 1, n_sub_total = 0, n_grp_total = 0;
  {
    Handle f = open_file(path);
    num_files = std::max<std::uint64_t>(1, header_count(f.get(), path, {"NumFiles"}, max_files, false));
    n_sub_total = header_count(f.get(), path, {"Nsubhalos_Total", "Nsubgroups_Total"}, max_subhaloes, true);
    n_grp_total = header_count(f.get(), path, {"Ngroups_Total"}, max_subhaloes, true);
  }
  const std::vector<fs::path> files = catalogue_files(path, num_files);
  c.num_files = static_cast<int>(files.size());
  // Concatenated over the files, in file order (the catalogue's order).
  std::vector<double> pos, len, off, mass, glen, gfirst, gnsub;
  bool has_offsets = true, has_mass = true;
  std::uint64_t n_sub = 0, n_grp = 0;
  for (const fs::path& file : files) {
    Handle f = open_file(file);
    const std::uint64_t ns =
        header_count(f.get(), file, {"Nsubhalos_ThisFile", "Nsubgroups_ThisFile"}, max_subhaloes, true);
    const std::uint64_t ng = header_count(f.get(), file, {"Ngroups_ThisFile"}, max_subhaloes, true);
    n_sub += ns;
    n_grp += ng;
    if (n_sub > n_sub_total || n_grp > n_grp_total)
      throw twcore::InputError(cat(file.string(), ": the files hold more subhaloes (", n_sub, ") or groups (",
                                   n_grp, ") than Header/N*_Total of ", path.string(), " (", n_sub_total,
                                   ", ", n_grp_total, ")"));
    const auto append = [](std::vector<double>& to, const std::vector<double>& from) {
      to.insert(to.end(), from.begin(), from.end());
    };
    if (ns > 0) {
      append(pos, read_table(f.get(), file, "Subhalo/SubhaloPos", ns, 3));
      append(len, read_table(f.get(), file, "Subhalo/SubhaloLenType", ns, 6));
      has_offsets = has_offsets && detail::h5::link_exists(f.get(), "Subhalo/SubhaloOffsetType");
      if (has_offsets) append(off, read_table(f.get(), file, "Subhalo/SubhaloOffsetType", ns, 6));
      has_mass = has_mass && detail::h5::link_exists(f.get(), "Subhalo/SubhaloMassType");
      if (has_mass) append(mass, read_table(f.get(), file, "Subhalo/SubhaloMassType", ns, 6));
    }
    if (ng > 0 && detail::h5::link_exists(f.get(), "Group") &&
        detail::h5::link_exists(f.get(), "Group/GroupLenType")) {
      append(glen, read_table(f.get(), file, "Group/GroupLenType", ng, 6));
      append(gfirst, read_table(f.get(), file, "Group/GroupFirstSub", ng, 1));
      append(gnsub, read_table(f.get(), file, "Group/GroupNsubs", ng, 1));
    }
  }
  if (n_sub != n_sub_total || n_grp != n_grp_total)
    throw twcore::InputError(cat(path.string(), ": the ", files.size(), " file(s) hold ", n_sub,
                                 " subhaloes and ", n_grp, " groups but the header says ", n_sub_total,
                                 " and ", n_grp_total));
  const std::string where = path.string() + ": ";
  check_counts(len, where + "Subhalo/SubhaloLenType", 0.0);
  if (has_offsets) {
    check_counts(off, where + "Subhalo/SubhaloOffsetType", 0.0);
    c.flavour = "Gadget-4 layout (Subhalo/SubhaloOffsetType)";
  } else {
    // TNG data specifications: groups contiguous by type, each group's
    // subhaloes first and in order, then its fuzz.
    if (n_sub > 0 && glen.size() != 6 * n_grp)
      throw twcore::InputError(cat(where,
                                   "no Subhalo/SubhaloOffsetType and no Group/GroupLenType: the subhaloes' "
                                   "particles cannot be located"));
    check_counts(glen, where + "Group/GroupLenType", 0.0);
    check_counts(gfirst, where + "Group/GroupFirstSub", -1.0);
    check_counts(gnsub, where + "Group/GroupNsubs", 0.0);
    off.assign(len.size(), 0.0);
    std::array<double, 6> group_start{};
    for (std::uint64_t g = 0; g < n_grp; ++g) {
      const double first = gfirst[g], nsub = gnsub[g];
      if (nsub > 0 && !(first >= 0.0 && first + nsub <= static_cast<double>(n_sub)))
        throw twcore::InputError(cat(where, "Group ", g, ": GroupFirstSub = ", first, ", GroupNsubs = ", nsub,
                                     ": expected subhaloes within the catalogue's ", n_sub));
      std::array<double, 6> at = group_start;
      for (std::uint64_t s = static_cast<std::uint64_t>(std::max(first, 0.0));
           nsub > 0 && s < static_cast<std::uint64_t>(first + nsub); ++s)
        for (int t = 0; t < 6; ++t) {
          off[6 * s + t] = at[t];
          at[t] += len[6 * s + t];
        }
      for (int t = 0; t < 6; ++t) {
        if (at[t] > group_start[t] + glen[6 * g + t])
          throw twcore::InputError(cat(where, "Group ", g, ": its subhaloes hold ", at[t] - group_start[t],
                                       " particles of type ", t, " but GroupLenType says ", glen[6 * g + t]));
        group_start[t] += glen[6 * g + t];
      }
    }
    for (int t = 0; t < 6; ++t) {
      const std::uint64_t have =
          static_cast<std::size_t>(t) < snap.npart.size() ? snap.npart[static_cast<std::size_t>(t)] : 0;
      if (group_start[static_cast<std::size_t>(t)] > static_cast<double>(have))
        throw twcore::InputError(cat(where, "Group/GroupLenType: the groups hold ",
                                     group_start[static_cast<std::size_t>(t)], " particles of type ", t,
                                     " but the snapshot has ", have, " (", snap.path.string(),
                                     "): not this snapshot's catalogue?"));
    }
    c.flavour =
        "IllustrisTNG layout (offsets from Group/GroupLenType, GroupFirstSub and Subhalo/SubhaloLenType)";
  }
  c.subhaloes.resize(n_sub);
  for (std::uint64_t s = 0; s < n_sub; ++s) {
    Subhalo& h = c.subhaloes[s];
    h.index = s;
    for (int k = 0; k < 3; ++k) {
      const double v = pos[3 * s + k];
      if (!std::isfinite(v))
        throw twcore::InputError(cat(where, "Subhalo/SubhaloPos[", s, "]: non-finite value ", v));
      h.pos_kpc[static_cast<std::size_t>(k)] = v * snap.length_to_kpc;
    }
    for (int t = 0; t < 6; ++t) {
      h.len_type[static_cast<std::size_t>(t)] = static_cast<std::uint64_t>(len[6 * s + t]);
      h.offset_type[static_cast<std::size_t>(t)] = static_cast<std::uint64_t>(off[6 * s + t]);
      const std::uint64_t have =
          static_cast<std::size_t>(t) < snap.npart.size() ? snap.npart[static_cast<std::size_t>(t)] : 0;
      if (h.offset_type[static_cast<std::size_t>(t)] + h.len_type[static_cast<std::size_t>(t)] > have)
        throw twcore::InputError(
            cat(where, "Subhalo ", s, ": particles ", h.offset_type[static_cast<std::size_t>(t)], " + ",
                h.len_type[static_cast<std::size_t>(t)], " of type ", t, " overrun the snapshot's ", have,
                " (", snap.path.string(), "): not this snapshot's catalogue?"));
    }
    if (has_mass) {
      const double m = mass[6 * s + 4];
      if (!(std::isfinite(m) && m >= 0.0))
        throw twcore::InputError(
            cat(where, "Subhalo/SubhaloMassType[", s, "][4] = ", m, ": expected a mass >= 0"));
      h.stellar_mass_msun = m * snap.mass_to_msun;
    }
  }
  return c;
}

}  // namespace

SubhaloCatalogue read_subhalo_catalogue(const fs::path& path, const SnapshotInfo& snap) {
  // As the snapshot reader does (read_hdf5.cpp): libhdf5 can crash on a
  // damaged file before any check of ours, so a child process tries first.
  if (const auto failure = detail::run_isolated([&] { (void)read_in_process(path, snap); }))
    throw twcore::InputError(cat(path.string(), ": libhdf5 failed on this catalogue (", *failure,
                                 ", in a child process): a corrupt or crafted HDF5 file, not read"));
  return read_in_process(path, snap);
}

}  // namespace mock
