// HDF5 snapshots as written by Gadget-4, AREPO, GIZMO, SWIFT, EAGLE and
// IllustrisTNG: PartTypeN groups with Coordinates, Velocities and Masses
// (EAGLE: Velocity and Mass; or Header/MassTable), read in hyperslab chunks
// and converted with the files' unit attributes. Cosmological runs are made
// physical (a-scaling), unwrapped across the periodic box and, in TNG and
// Illustris, cleared of wind-phase cells (docs/SNAPSHOTS.md cites the
// documents each layout follows).
#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "snapshot/hdf5_handle.hpp"
#include "snapshot/isolated_check.hpp"
#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace mock::detail {

namespace fs = std::filesystem;
using h5::Handle;

namespace {

enum class Quantity { length, velocity, mass };

// Units declared for the whole file (code unit in cgs), if any.
struct FileUnits {
  std::optional<double> length_cgs, velocity_cgs, mass_cgs;
  std::optional<double> time_cgs;  // UnitTime_in_s, or SWIFT's U_t
  bool swift = false;              // SWIFT's Units group: its units carry no h
  std::string where;               // the group they came from
};

struct Header {
  std::vector<std::uint64_t> npart_this, npart_total;
  std::vector<double> mass_table;  // code units
  int num_files = 1;
  double time = 0.0, redshift = 0.0;
  std::optional<double> scale_factor, hubble;
  std::vector<double> box_size;  // Header/BoxSize: 1 value, or 3 (SWIFT); code units
  std::optional<double> omega0;
  // The cosmology for formation scale factors -> ages, and where it was.
  std::optional<double> clock_om, clock_ol;
  std::string clock_where;
  bool cosmological = false;
  std::string cosmology_reason;
  std::optional<double> time_unit_gyr;  // of Time, where the file says
  std::string time_unit_source;
  std::string time_unit_error;  // a UnitTime that names no time unit
  FileUnits units;
  std::string flavour;
};

Handle open_file(const fs::path& path) {
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid())
    throw twcore::InputError(cat(path.string(), ": cannot open as HDF5 (corrupt or truncated file?)"));
  return f;
}

// The group `name`, or an invalid handle when there is none; a link of that
// name that is not a group (a dataset called Header) is an error.
Handle open_group(hid_t file, const fs::path& path, const std::string& name) {
  if (!h5::link_exists(file, name)) return {};
  Handle g(H5Gopen2(file, name.c_str(), H5P_DEFAULT), H5Gclose);
  h5::check_id(g.get(), cat(path.string(), ": ", name, ": not a group"));
  return g;
}

// A unit attribute: absent, or a finite number > 0 (a code unit in cgs).
std::optional<double> unit_attribute(hid_t g, const std::string& name, const std::string& where) {
  const auto v = h5::attribute_double(g, name, where + "/" + name);
  if (v && !(*v > 0.0))
    throw twcore::InputError(cat(where, "/", name, " = ", *v, ": expected a unit in cgs > 0"));
  return v;
}

FileUnits read_file_units(hid_t file, const fs::path& path) {
  FileUnits u;
  // Gadget-2/3, GIZMO and AREPO put the units in Header; Gadget-4 in Parameters.
  for (const char* group : {"Header", "Parameters", "Units"}) {
    Handle g = open_group(file, path, group);
    if (!g.valid()) continue;
    const std::string where = cat(path.string(), ": ", group);
    const auto l = unit_attribute(g.get(), "UnitLength_in_cm", where);
    const auto m = unit_attribute(g.get(), "UnitMass_in_g", where);
    const auto v = unit_attribute(g.get(), "UnitVelocity_in_cm_per_s", where);
    if (l || m || v) {
      u.length_cgs = l;
      u.mass_cgs = m;
      u.velocity_cgs = v;
      u.time_cgs = unit_attribute(g.get(), "UnitTime_in_s", where);
      u.where = std::string(group) + " unit attributes";
      return u;
    }
  }
  // SWIFT: Units group, velocity = length / time.
  Handle g = open_group(file, path, "Units");
  if (g.valid()) {
    const std::string where = path.string() + ": Units";
    const auto l = unit_attribute(g.get(), "Unit length in cgs (U_L)", where);
    const auto m = unit_attribute(g.get(), "Unit mass in cgs (U_M)", where);
    const auto t = unit_attribute(g.get(), "Unit time in cgs (U_t)", where);
    if (l || m || t) {
      u.length_cgs = l;
      u.mass_cgs = m;
      if (l && t) u.velocity_cgs = *l / *t;
      u.time_cgs = t;
      u.swift = true;
      u.where = "SWIFT Units group";
    }
  }
  return u;
}

std::string part_group(int t) { return "PartType" + std::to_string(t); }

// Whether the run integrated in comoving coordinates, and what said so.
// An explicit flag wins: Gadget-4/AREPO/IllustrisTNG Parameters/
// ComovingIntegrationOn, EAGLE RuntimePars/ComovingIntegrationOn, SWIFT
// Cosmology/"Cosmological run"; then EAGLE's Header/ExpansionFactor; then
// a header whose Time is the scale factor of its Redshift, Time = 1/(1+z),
// with Omega0 > 0 (TNG and Illustris cutouts from the web API keep only
// the Header). An isolated run's Time is a time: the shared Gadget-4 bar
// (Time 1.56, Redshift 0) is not taken as cosmological.
void detect_cosmology(hid_t file, const fs::path& path, Header& h) {
  const std::pair<const char*, const char*> flags[] = {{"Parameters", "ComovingIntegrationOn"},
                                                       {"RuntimePars", "ComovingIntegrationOn"},
                                                       {"Cosmology", "Cosmological run"}};
  for (const auto& [group, name] : flags) {
    Handle g = open_group(file, path, group);
    if (!g.valid()) continue;
    const auto v = h5::attribute_double(g.get(), name, cat(path.string(), ": ", group, "/", name));
    if (!v) continue;
    h.cosmological = *v != 0.0;
    h.cosmology_reason = cat(group, "/", name, " = ", *v);
    return;
  }
  Handle g = open_group(file, path, "Header");
  if (g.valid() && h5::attribute_exists(g.get(), "ExpansionFactor")) {
    h.cosmological = true;
    h.cosmology_reason = "Header/ExpansionFactor (EAGLE)";
    return;
  }
  const double a_of_z = 1.0 / (1.0 + h.redshift);
  if (h.omega0 && *h.omega0 > 0.0 && h.redshift >= 0.0 && h.time > 0.0 &&
      std::fabs(h.time - a_of_z) <= 1.0e-5 * a_of_z) {
    h.cosmological = true;
    h.cosmology_reason = cat("Header/Time = ", h.time, " = 1/(1 + Redshift) and Omega0 = ", *h.omega0);
  }
}

// Largest NumFilesPerSnapshot accepted: codes write at most a few thousand
// files per snapshot; a larger claim is a damaged header.
constexpr double max_files = 100000.0;

Header read_header(hid_t file, const fs::path& path) {
  Header h;
  const std::string where = path.string() + ": Header/";
  Handle g = open_group(file, path, "Header");
  if (g.valid()) {
    const hid_t gh = g.get();
    if (auto n = h5::attribute_counts(gh, "NumPart_ThisFile", where + "NumPart_ThisFile"))
      h.npart_this.assign(n->begin(), n->end());
    if (auto n = h5::attribute_counts(gh, "NumPart_Total", where + "NumPart_Total")) {
      h.npart_total.assign(n->begin(), n->end());
      if (auto hw = h5::attribute_counts(gh, "NumPart_Total_HighWord", where + "NumPart_Total_HighWord"))
        for (std::size_t t = 0; t < std::min(hw->size(), h.npart_total.size()); ++t) {
          if ((*hw)[t] >= (std::uint64_t{1} << 21))  // 2^53 particles in all
            throw twcore::InputError(cat(where, "NumPart_Total_HighWord[", t, "] = ", (*hw)[t],
                                         ": expected < 2^21 (more than 2^53 particles)"));
          h.npart_total[t] += (*hw)[t] << 32;
        }
    }
    if (auto m = h5::attribute_doubles(gh, "MassTable", where + "MassTable")) {
      for (std::size_t t = 0; t < m->size(); ++t)
        if (!std::isfinite((*m)[t]) || (*m)[t] < 0.0)
          throw twcore::InputError(
              cat(where, "MassTable[", t, "] = ", (*m)[t], ": expected a finite mass >= 0"));
      h.mass_table = *m;
    }
    if (auto n = h5::attribute_double(gh, "NumFilesPerSnapshot", where + "NumFilesPerSnapshot")) {
      if (!(*n >= 1.0 && *n <= max_files && *n == std::floor(*n)))
        throw twcore::InputError(
            cat(where, "NumFilesPerSnapshot = ", *n, ": expected a whole number in [1, ", max_files, "]"));
      h.num_files = static_cast<int>(*n);
    }
    if (auto v = h5::attribute_double(gh, "Time", where + "Time")) h.time = *v;
    // A UnitTime string naming the unit of Time ("Gyr", "Gyr (attribute
    // Time); ..."): its first word. A numeric UnitTime is not a convention
    // we know of and is left alone; UnitTime_in_s is read with the units.
    if (auto v = h5::attribute_string(gh, "UnitTime", where + "UnitTime")) {
      const std::size_t b = v->find_first_not_of(" \t");
      const std::string word =
          b == std::string::npos ? std::string() : v->substr(b, v->find_first_of(" \t;,", b) - b);
      const auto gyr = time_unit_in_gyr(word);
      // Not an error until a time is needed (a series): the message waits.
      if (!gyr)
        h.time_unit_error =
            cat(where, "UnitTime = '", *v, "': its first word '", word, "' is not a time unit: expected ",
                time_unit_names(), " (or give the times: --times, --time-unit)");
      else {
        h.time_unit_gyr = *gyr;
        h.time_unit_source = cat("Header/UnitTime '", word, "'");
      }
    }
    if (auto v = h5::attribute_double(gh, "Redshift", where + "Redshift")) h.redshift = *v;
    if (auto v = h5::attribute_double(gh, "Scale-factor", where + "Scale-factor")) h.scale_factor = *v;
    // EAGLE (McAlpine et al. 2016, Sect. 2.3.1): the scale factor as ExpansionFactor.
    if (auto v = h5::attribute_double(gh, "ExpansionFactor", where + "ExpansionFactor")) h.scale_factor = *v;
    if (h.scale_factor && !(*h.scale_factor > 0.0 && *h.scale_factor <= 1.0e3))
      throw twcore::InputError(cat(where, "Scale-factor / ExpansionFactor = ", *h.scale_factor,
                                   ": expected a scale factor in (0, 1000]"));
    if (auto v = h5::attribute_double(gh, "HubbleParam", where + "HubbleParam")) h.hubble = *v;
    if (auto v = h5::attribute_double(gh, "Omega0", where + "Omega0")) h.omega0 = *v;
    if (auto b = h5::attribute_doubles(gh, "BoxSize", where + "BoxSize")) {
      if (b->size() != 1 && b->size() != 3)
        throw twcore::InputError(cat(where, "BoxSize: ", b->size(), " values: expected 1 or 3"));
      for (const double v : *b)
        if (!(std::isfinite(v) && v >= 0.0))
          throw twcore::InputError(cat(where, "BoxSize = ", v, ": expected a finite box side >= 0"));
      h.box_size = *b;
    }
  }
  // Omega_m and Omega_Lambda: Header (EAGLE, TNG, GIZMO), Gadget-4's
  // Parameters, SWIFT's Cosmology group.
  const std::tuple<const char*, const char*, const char*> omegas[] = {
      {"Header", "Omega0", "OmegaLambda"},
      {"Parameters", "Omega0", "OmegaLambda"},
      {"Cosmology", "Omega_m", "Omega_lambda"}};
  for (const auto& [group, om, ol] : omegas) {
    Handle c = open_group(file, path, group);
    if (!c.valid()) continue;
    const std::string w = cat(path.string(), ": ", group, "/");
    const auto m = h5::attribute_double(c.get(), om, w + om);
    const auto l = h5::attribute_double(c.get(), ol, w + ol);
    if (!m || !l) continue;
    h.clock_om = m;
    h.clock_ol = l;
    h.clock_where = cat(group, "/", om, " = ", *m, ", ", ol, " = ", *l);
    break;
  }
  if (!h.hubble) {  // Gadget-4 keeps it with the run parameters
    Handle p = open_group(file, path, "Parameters");
    if (p.valid())
      h.hubble = h5::attribute_double(p.get(), "HubbleParam", path.string() + ": Parameters/HubbleParam");
  }
  if (!h.hubble) {  // SWIFT
    Handle c = open_group(file, path, "Cosmology");
    if (c.valid()) h.hubble = h5::attribute_double(c.get(), "h", path.string() + ": Cosmology/h");
  }
  if (h.npart_this.empty()) {
    // No header counts: take them from the Coordinates datasets present.
    for (int t = 0; t < 16; ++t) {
      std::uint64_t n = 0;
      const std::string name = part_group(t) + "/Coordinates";
      if (h5::link_exists(file, part_group(t)) && h5::link_exists(file, name)) {
        const std::string what = cat(path.string(), ": ", name);
        Handle d(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
        h5::check_id(d.get(), what + ": cannot open the dataset");
        Handle sp(H5Dget_space(d.get()), H5Sclose);
        h5::check_id(sp.get(), what + ": cannot read the dataspace");
        const std::vector<hsize_t> dims = h5::extents(sp.get(), what);
        if (dims.size() != 2 || dims[1] != 3)
          throw twcore::InputError(cat(what, ": shape ", h5::shape_text(dims), ": expected (N, 3)"));
        n = dims[0];
      }
      h.npart_this.push_back(n);
    }
    while (!h.npart_this.empty() && h.npart_this.back() == 0 && h.npart_this.size() > 6)
      h.npart_this.pop_back();
  }
  if (h.npart_total.empty()) h.npart_total = h.npart_this;
  if (h.npart_total.size() != h.npart_this.size())
    throw twcore::InputError(cat(path.string(), ": Header: NumPart_Total has ", h.npart_total.size(),
                                 " entries but NumPart_ThisFile has ", h.npart_this.size()));
  h.mass_table.resize(h.npart_this.size(), 0.0);
  h.units = read_file_units(file, path);
  detect_cosmology(file, path, h);
  if (!h.time_unit_gyr && h.time_unit_error.empty() && h.units.time_cgs) {
    h.time_unit_gyr = *h.units.time_cgs / twcore::units::s_per_gyr;
    h.time_unit_source =
        h.units.swift ? "SWIFT Units/Unit time in cgs (U_t)" : h.units.where + ": UnitTime_in_s";
  }
  if (h.units.swift)
    h.flavour = "HDF5 (SWIFT)";
  else if (h5::link_exists(file, "RuntimePars") ||
           (g.valid() && h5::attribute_exists(g.get(), "ExpansionFactor")))
    h.flavour = "HDF5 (EAGLE)";
  else if (h5::link_exists(file, "Config") || h5::link_exists(file, "Parameters"))
    h.flavour = "HDF5 (Gadget-4 / AREPO)";
  else
    h.flavour = "HDF5 (Gadget / GIZMO)";
  return h;
}

double internal_cgs(Quantity q) {
  switch (q) {
    case Quantity::length:
      return cm_per_kpc;
    case Quantity::velocity:
      return cm_per_s_per_kms;
    case Quantity::mass:
      return g_per_msun;
  }
  return 1.0;
}

// Resolves how a quantity converts: option override, then the dataset's own
// attributes (Gadget-4/AREPO "to_cgs", SWIFT "Conversion factor to CGS ..."),
// then the file's units, then Gadget's defaults. dset < 0: no dataset
// (masses from the mass table).
// Exponents of h and a beyond this are not units but a damaged attribute
// (SWIFT and Gadget-4 write small integers and halves: -3 ... 3).
constexpr double max_scale_exponent = 10.0;

Scaling resolve_scaling(hid_t dset, const std::string& what, Quantity q, const FileUnits& fu,
                        const SnapshotReadOptions& o, std::string* source) {
  Scaling s;
  // Gadget convention: lengths kpc/h (comoving), masses 1e10 Msun/h,
  // velocities km/s times sqrt(a).
  s.h_exp = q == Quantity::velocity ? 0.0 : -1.0;
  s.a_exp = q == Quantity::length ? 1.0 : (q == Quantity::velocity ? 0.5 : 0.0);
  if (fu.swift) {
    s.h_exp = 0.0;
    s.a_exp = q == Quantity::length ? 1.0 : 0.0;
  }
  const std::optional<double> override_value =
      q == Quantity::length ? o.units.length_kpc
                            : (q == Quantity::velocity ? o.units.velocity_kms : o.units.mass_msun);
  const std::optional<double> file_cgs =
      q == Quantity::length ? fu.length_cgs : (q == Quantity::velocity ? fu.velocity_cgs : fu.mass_cgs);
  std::optional<double> dset_cgs;
  if (dset >= 0) {
    if (auto v = unit_attribute(dset, "to_cgs", what)) dset_cgs = v;
    if (auto v =
            unit_attribute(dset, "Conversion factor to CGS (not including cosmological corrections)", what))
      dset_cgs = v;
    // EAGLE (McAlpine et al. 2016, Sect. 2.3.1 and Table 2).
    if (auto v = unit_attribute(dset, "CGSConversionFactor", what)) dset_cgs = v;
    const auto exponent = [&](const char* name, double& out) {
      const auto v = h5::attribute_double(dset, name, what + "/" + name);
      if (!v) return;
      if (std::fabs(*v) > max_scale_exponent)
        throw twcore::InputError(cat(what, "/", name, " = ", *v, ": expected an exponent in [-",
                                     max_scale_exponent, ", ", max_scale_exponent, "]"));
      out = *v;
    };
    exponent("h_scaling", s.h_exp);
    exponent("h-scale exponent", s.h_exp);
    exponent("a_scaling", s.a_exp);
    exponent("a-scale exponent", s.a_exp);
    exponent("h-scale-exponent", s.h_exp);
    exponent("aexp-scale-exponent", s.a_exp);
  }
  const double gadget = q == Quantity::mass ? gadget_mass_msun : 1.0;
  if (override_value) {
    s.to_internal = *override_value;
    if (source) *source = "option overrides";
  } else if (dset_cgs) {
    s.to_internal = *dset_cgs / internal_cgs(q);
    if (source) *source = "dataset unit attributes";
  } else if (file_cgs) {
    s.to_internal = *file_cgs / internal_cgs(q);
    if (source) *source = fu.where;
  } else {
    s.to_internal = gadget;
    if (source) *source = "Gadget default units (kpc/h, 1e10 Msun/h, km/s)";
  }
  return s;
}

// One type's datasets in one file, checked.
struct TypeData {
  Handle pos, vel, mass;  // mass invalid: constant mass from the table
  Handle formation;       // TNG/Illustris PartType4/GFM_StellarFormationTime, if read
  Handle age, metal;      // formation times and metallicities, where the type has them
  std::string age_name, metal_name;
  int metal_cols = 1;  // FIRE: (N, 11), total metallicity first
  std::string vel_name, mass_name;
  Scaling pos_s, vel_s, mass_s;
  std::string units_source;
};

// The dataset names of each layout: Gadget, AREPO, GIZMO, SWIFT and TNG write
// Velocities and Masses; EAGLE Velocity and Mass (McAlpine et al. 2016,
// Table 2). The first that exists, else the first name (for the message).
std::string dataset_name(hid_t file, const std::string& group, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (h5::link_exists(file, group + "/" + n)) return group + "/" + n;
  return group + "/" + *names.begin();
}

// Deflate, the filter HDF5 snapshots use, cannot compress by more than about
// 1032:1 (RFC 1951: a match of 258 bytes costs at least 2 bits); a dataset
// claiming more rows than that of its stored bytes is damaged or hostile.
constexpr double max_compression_ratio = 1100.0;

// cols = 0: (n) or (n, k) with any k >= 1, k returned in *cols_found.
Handle open_dataset(hid_t file, const fs::path& path, const std::string& name, std::uint64_t n, int cols,
                    int* cols_found = nullptr) {
  if (!h5::link_exists(file, name.substr(0, name.find('/'))) || !h5::link_exists(file, name))
    throw twcore::InputError(
        cat(path.string(), ": missing dataset ", name, " (the header lists ", n, " particles of that type)"));
  const std::string what = cat(path.string(), ": ", name);
  Handle d(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  h5::check_id(d.get(), what + ": cannot open the dataset");
  Handle space(H5Dget_space(d.get()), H5Sclose);
  h5::check_id(space.get(), what + ": cannot read the dataspace");
  const std::vector<hsize_t> dims = h5::extents(space.get(), what);
  if (cols == 0 && dims.size() == 2 && dims[1] >= 1 && dims[1] <= 1000) cols = static_cast<int>(dims[1]);
  if (cols == 0 && dims.size() == 1) cols = 1;
  const bool shape_ok =
      !dims.empty() && dims[0] == n &&
      (dims.size() == 1 ? cols == 1 : dims.size() == 2 && dims[1] == static_cast<hsize_t>(cols));
  if (!shape_ok)
    throw twcore::InputError(cat(what, ": shape ", h5::shape_text(dims), ": expected (", n,
                                 cols == 1   ? ""
                                 : cols == 0 ? ", k"
                                             : cat(", ", cols),
                                 ") from the header"));
  if (cols_found) *cols_found = cols;
  Handle type(H5Dget_type(d.get()), H5Tclose);
  h5::check_id(type.get(), what + ": cannot read the datatype");
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) throw twcore::InputError(cat(what, ": not a numeric dataset"));
  // The rows the header claims must be in this file: no storage elsewhere,
  // and (uncompressed) every byte allocated, so nothing is read as a fill
  // value or allocated for data the file does not hold.
  Handle dcpl(H5Dget_create_plist(d.get()), H5Pclose);
  h5::check_id(dcpl.get(), what + ": cannot read the storage properties");
  if (H5Pget_layout(dcpl.get()) == H5D_VIRTUAL || H5Pget_external_count(dcpl.get()) != 0)
    throw twcore::InputError(cat(
        what, ": data stored in other files (external or virtual dataset): expected the data in this file"));
  const double claimed = static_cast<double>(n) * cols * static_cast<double>(H5Tget_size(type.get()));
  const double stored = static_cast<double>(H5Dget_storage_size(d.get()));
  const bool filtered = H5Pget_nfilters(dcpl.get()) > 0;
  if (filtered ? claimed > max_compression_ratio * stored : claimed > stored)
    throw twcore::InputError(
        cat(what, ": ", n, " rows need ", claimed, " bytes but the file stores ", stored,
            filtered ? cat(" (compressed; more than ", max_compression_ratio, ":1)") : "",
            ": truncated or damaged dataset"));
  return d;
}

TypeData open_type(hid_t file, const fs::path& path, const Header& h, int t, const SnapshotReadOptions& o) {
  TypeData td;
  const std::uint64_t n = h.npart_this[static_cast<std::size_t>(t)];
  const std::string g = part_group(t);
  td.pos = open_dataset(file, path, g + "/Coordinates", n, 3);
  td.vel_name = dataset_name(file, g, {"Velocities", "Velocity"});
  td.vel = open_dataset(file, path, td.vel_name, n, 3);
  const std::string where = path.string() + ": ";
  td.pos_s = resolve_scaling(td.pos.get(), where + g + "/Coordinates", Quantity::length, h.units, o,
                             &td.units_source);
  td.vel_s = resolve_scaling(td.vel.get(), where + td.vel_name, Quantity::velocity, h.units, o, nullptr);
  td.mass_name = dataset_name(file, g, {"Masses", "Mass"});
  if (t == 4 && h5::link_exists(file, g) && h5::link_exists(file, g + "/GFM_StellarFormationTime"))
    td.formation = open_dataset(file, path, g + "/GFM_StellarFormationTime", n, 1);
  // Formation times: TNG/Illustris/Auriga GFM_StellarFormationTime (a);
  // EAGLE (McAlpine et al. 2016, Table 2), GIZMO/FIRE and Gadget-4
  // StellarFormationTime (a when comoving, else code time); SWIFT
  // BirthScaleFactors / BirthTimes. Metallicities (mass fractions): TNG
  // GFM_Metallicity, EAGLE SmoothedMetallicity (else Metallicity), GIZMO/FIRE
  // Metallicity ((N, 11) in FIRE: column 0 the total; Hopkins 2015 GIZMO
  // user guide, "Snapshot fields").
  if (h5::link_exists(file, g)) {
    td.age_name = dataset_name(
        file, g, {"GFM_StellarFormationTime", "StellarFormationTime", "BirthScaleFactors", "BirthTimes"});
    if (h5::link_exists(file, td.age_name)) td.age = open_dataset(file, path, td.age_name, n, 1);
    td.metal_name = dataset_name(file, g, {"GFM_Metallicity", "SmoothedMetallicity", "Metallicity"});
    if (h5::link_exists(file, td.metal_name))
      td.metal = open_dataset(file, path, td.metal_name, n, 0, &td.metal_cols);
  }
  if (h5::link_exists(file, td.mass_name)) {
    td.mass = open_dataset(file, path, td.mass_name, n, 1);
    td.mass_s = resolve_scaling(td.mass.get(), where + td.mass_name, Quantity::mass, h.units, o, nullptr);
  } else {
    if (!(h.mass_table[static_cast<std::size_t>(t)] > 0.0))
      throw twcore::InputError(cat(path.string(), ": missing dataset ", g, "/Masses and Header/MassTable[", t,
                                   "] = ", h.mass_table[static_cast<std::size_t>(t)],
                                   ": expected individual masses or a positive table mass"));
    td.mass_s = resolve_scaling(-1, where, Quantity::mass, h.units, o, nullptr);
  }
  return td;
}

// The checked unit factors of one type's datasets.
struct Factors {
  double pos = 1.0, vel = 1.0, mass = 1.0;
};
Factors factors(const TypeData& td, const SnapshotReadOptions& o, double h, double a, const fs::path& file,
                int t) {
  const std::string f = cat(file.string(), ": ");
  return {scaling_factor(td.pos_s, o, h, a, f + part_group(t) + "/Coordinates"),
          scaling_factor(td.vel_s, o, h, a, f + td.vel_name),
          scaling_factor(
              td.mass_s, o, h, a,
              td.mass.valid() ? f + td.mass_name : cat(f, part_group(t), " masses (Header/MassTable)"))};
}

void read_rows(hid_t dset, const fs::path& path, const std::string& name, hsize_t offset, hsize_t count,
               int cols, double* out) {
  Handle fspace(H5Dget_space(dset), H5Sclose);
  h5::check_id(fspace.get(), cat(path.string(), ": ", name, ": cannot read the dataspace"));
  const int rank = H5Sget_simple_extent_ndims(fspace.get());
  const hsize_t start[2] = {offset, 0};
  const hsize_t cnt[2] = {count, static_cast<hsize_t>(cols)};
  h5::check_status(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, cnt, nullptr),
                   cat(path.string(), ": ", name, ": cannot select rows ", offset, "-", offset + count));
  const hsize_t mdims[2] = {count, static_cast<hsize_t>(cols)};
  Handle mspace(H5Screate_simple(rank, mdims, nullptr), H5Sclose);
  h5::check_id(mspace.get(), cat(path.string(), ": ", name, ": cannot create a memory space"));
  h5::check_status(H5Dread(dset, H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, out),
                   cat(path.string(), ": ", name, ": read failed at rows ", offset, "-", offset + count,
                       " (truncated or corrupt file?)"));
}

std::vector<fs::path> file_list(const fs::path& path, const Header& h) {
  if (h.num_files == 1) return {path};
  for (const char* ext : {".hdf5", ".h5"}) {
    const NumberedName nn = split_numbered_name(path, ext);
    if (nn.index < 0) continue;
    // One at a time, each checked: the list never outgrows the files there are.
    std::vector<fs::path> files;
    for (int k = 0; k < h.num_files; ++k) {
      files.push_back(nn.base.string() + "." + std::to_string(k) + ext);
      std::error_code ec;
      if (!fs::is_regular_file(files.back(), ec))
        throw twcore::InputError(cat(files.back().string(), ": missing file ", k, " of the ", h.num_files,
                                     " of the snapshot (Header/NumFilesPerSnapshot of ", path.string(), ")"));
    }
    return files;
  }
  if (h.npart_this == h.npart_total) return {path};
  throw twcore::InputError(
      cat(path.string(), ": Header/NumFilesPerSnapshot = ", h.num_files,
          " but the name does not follow <base>.<k>.hdf5, so the other files cannot be found"));
}

// TNG and Illustris keep wind-phase gas cells among the stars: "The only
// differentiation between a real star (>0) and a wind phase gas cell (<=0)
// is the sign of" GFM_StellarFormationTime (TNG data specifications,
// PartType4; Nelson et al. 2019, ComAC 6, 2). keep[i] = 1 for a star.
void read_star_flags(const TypeData& td, const fs::path& file, hsize_t offset, hsize_t count,
                     std::vector<double>& buf, std::vector<unsigned char>& keep) {
  buf.resize(count);
  keep.resize(count);
  const std::string name = part_group(4) + "/GFM_StellarFormationTime";
  read_rows(td.formation.get(), file, name, offset, count, 1, buf.data());
  for (hsize_t i = 0; i < count; ++i) {
    if (!std::isfinite(buf[i]))
      throw twcore::InputError(cat(file.string(), ": ", name, ": non-finite value ", buf[i], " at index ",
                                   offset + i, ": expected a formation scale factor (<= 0: wind cell)"));
    keep[i] = buf[i] > 0.0 ? 1 : 0;
  }
}

// Drops the entries of chunk whose keep flag is 0, keeping the order.
void compact(ParticleSet& chunk, const std::vector<unsigned char>& keep) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < chunk.size(); ++i) {
    if (!keep[i]) continue;
    chunk.copy_entry(j++, i);
  }
  chunk.resize(j);
}

// Which of the selected types (with particles) hold a column.
struct ColumnPresence {
  std::vector<int> with, without;
  void add(bool has, int t) {
    auto& v = has ? with : without;
    if (std::find(v.begin(), v.end(), t) == v.end()) v.push_back(t);
  }
  bool all() const { return !with.empty() && without.empty(); }
  bool some() const { return !with.empty() && !without.empty(); }
};

std::string type_list(const std::vector<int>& types) {
  std::string s;
  for (const int t : types) s += cat(s.empty() ? "" : ", ", part_group(t));
  return s;
}

std::string columns_note(const ColumnPresence& a, const char* a_name, const std::string& a_problem,
                         const ColumnPresence& b, const char* b_name) {
  std::string note;
  const auto add = [&](const std::string& s) { note += (note.empty() ? "" : "; ") + s; };
  for (const auto& [c, name] : {std::pair{&a, a_name}, std::pair{&b, b_name}})
    if (c->some())
      add(cat(name, " not read: ", type_list(c->with), " ha", c->with.size() > 1 ? "ve" : "s", " them but ",
              type_list(c->without), " not (choose the types with snapshot.types)"));
  if (!a_problem.empty()) add(cat(a_name, " not read: ", a_problem));
  return note;
}

// How formation times become ages: scale factors through the header's
// cosmology in a comoving run (SWIFT's BirthTimes excepted), else code
// times in the time unit the file records or Gadget's code unit (code
// length / code velocity, as `twmock intrinsic` uses). False, with the
// reason, when the file does not give what that needs.
bool age_ready(const Header& first, const SnapshotInfo& info, double a, double h, const std::string& name,
               AgeConversion& c, std::string& problem) {
  const bool scale_factor = first.cosmological && name.find("BirthTimes") == std::string::npos;
  if (scale_factor) {
    if (!first.clock_om || !first.clock_ol) {
      problem = cat(name,
                    " holds scale factors, and ages need the run's cosmology: the file has no Omega0 and "
                    "OmegaLambda (Header or Parameters) or Cosmology/Omega_m and Omega_lambda");
      return false;
    }
    try {
      c.clock.emplace(*first.clock_om, *first.clock_ol, h, a);
    } catch (const twcore::InputError& e) {
      throw twcore::InputError(cat(info.path.string(), ": ", first.clock_where, ": ", e.what()));
    }
    c.now = a;
    c.how = cat("formation scale factor; age = t(a = ", a, ") - t(a_form) from the Friedmann integral with ",
                first.clock_where, ", h = ", h, ", Omega_k = 1 - Omega_m - Omega_Lambda, no radiation");
    return true;
  }
  if (!first.time_unit_error.empty()) {
    problem = first.time_unit_error;
    return false;
  }
  c.now = first.time;
  c.unit_gyr = first.time_unit_gyr
                   ? *first.time_unit_gyr
                   : info.length_to_kpc / info.velocity_to_kms / twcore::units::per_gyr_per_kms_per_kpc;
  c.how = cat("formation time in code units; age = (Time - t_form) x ", c.unit_gyr, " Gyr (",
              first.time_unit_gyr ? first.time_unit_source : "code length / code velocity", ")");
  return true;
}

SnapshotInfo read_in_process(const fs::path& path, const SnapshotReadOptions& options,
                             const ParticleChunkSink* sink) {
  const h5::ErrorSilencer silence;
  SnapshotInfo info;
  info.path = path;
  info.format = SnapshotFormat::hdf5;

  Header first;
  {
    Handle f = open_file(path);
    first = read_header(f.get(), path);
  }
  const std::vector<fs::path> files = file_list(path, first);
  info.flavour = first.flavour;
  info.num_files = static_cast<int>(files.size());
  info.time = first.time;
  info.time_unit_gyr = first.time_unit_gyr;
  info.time_unit_source = first.time_unit_source;
  info.time_unit_error = first.time_unit_error;
  info.redshift = first.redshift;
  const double h = options.hubble_param ? *options.hubble_param
                                        : (first.hubble && *first.hubble > 0.0 ? *first.hubble : 1.0);
  const double a = first.scale_factor ? *first.scale_factor : (first.time > 0.0 ? first.time : 1.0);
  info.hubble_param = h;
  // A cosmological run is always made physical: a comoving kpc is not a kpc.
  SnapshotReadOptions eff = options;
  if (first.cosmological) eff.comoving_to_physical = true;
  info.cosmological = first.cosmological;
  info.cosmology_reason = first.cosmology_reason;
  info.scale_factor = eff.comoving_to_physical ? a : 1.0;

  // Per-file headers, and their sum against NumPart_Total.
  std::vector<Header> headers;
  std::vector<std::uint64_t> sum(first.npart_this.size(), 0);
  for (const fs::path& file : files) {
    Handle f = open_file(file);
    Header hk = read_header(f.get(), file);
    if (hk.npart_this.size() != sum.size())
      throw twcore::InputError(cat(file.string(), ": Header/NumPart_ThisFile has ", hk.npart_this.size(),
                                   " types but ", path.string(), " has ", sum.size()));
    for (std::size_t t = 0; t < sum.size(); ++t) sum[t] += hk.npart_this[t];
    headers.push_back(std::move(hk));
  }
  for (std::size_t t = 0; t < sum.size(); ++t)
    if (sum[t] != first.npart_total[t])
      throw twcore::InputError(cat(path.string(), ": the ", files.size(), " file(s) hold ", sum[t],
                                   " particles of type ", t, " but Header/NumPart_Total says ",
                                   first.npart_total[t]));
  info.npart = sum;
  if (first.cosmological && options.types.empty()) {
    // Cosmological runs keep their stars in PartType4; 2 and 3 are other
    // things (TNG: PartType3 = tracers, with no coordinates).
    if (sum.size() <= 4 || sum[4] == 0)
      throw twcore::InputError(cat(path.string(), ": a cosmological snapshot (", first.cosmology_reason,
                                   ") without star particles (PartType4); the file has ", types_summary(sum),
                                   ": choose the types explicitly"));
    info.types = {4};
  } else {
    info.types = select_types(path, sum, options.types);
  }

  // Mass table and reported factors from the first file holding the first
  // type; every selected type's datasets in every file checked (shapes
  // against the headers, bytes against the file) before anything is read.
  const Scaling table_s =
      resolve_scaling(-1, path.string() + ": Header/MassTable", Quantity::mass, first.units, eff, nullptr);
  const double table_factor = scaling_factor(table_s, eff, h, a, path.string() + ": Header/MassTable");
  for (const double m : first.mass_table) info.mass_table_msun.push_back(m * table_factor);
  const std::size_t chunk_n = options.chunk_particles;
  std::vector<double> buf_sft;
  std::vector<unsigned char> keep;
  bool reported = false;
  // The optional columns: read only when every selected type that has
  // particles has them in every file (ParticleSet keeps a column for all
  // particles or none).
  ColumnPresence ages, metals;
  std::string age_name, metal_name;
  int metal_cols = 1;
  for (std::size_t k = 0; k < files.size(); ++k) {
    Handle f = open_file(files[k]);
    for (const int t : info.types) {
      const std::uint64_t n = headers[k].npart_this[static_cast<std::size_t>(t)];
      if (n == 0) continue;
      const TypeData td = open_type(f.get(), files[k], headers[k], t, eff);
      ages.add(td.age.valid(), t);
      metals.add(td.metal.valid(), t);
      if (td.age.valid() && age_name.empty()) age_name = td.age_name;
      if (td.metal.valid() && metal_name.empty()) {
        metal_name = td.metal_name;
        metal_cols = td.metal_cols;
      }
      const Factors fac = factors(td, eff, h, a, files[k], t);
      if (td.formation.valid())  // wind cells counted (and their flags checked) here
        for (std::uint64_t off = 0; off < n; off += chunk_n) {
          const std::size_t m = static_cast<std::size_t>(std::min<std::uint64_t>(chunk_n, n - off));
          read_star_flags(td, files[k], off, m, buf_sft, keep);
          info.wind_cells_excluded += static_cast<std::uint64_t>(std::count(keep.begin(), keep.end(), 0));
        }
      if (reported) continue;
      info.length_to_kpc = fac.pos;
      info.velocity_to_kms = fac.vel;
      info.mass_to_msun = fac.mass;
      info.units_source = td.units_source;
      reported = true;
    }
  }
  if (info.wind_cells_excluded > 0 && info.types == std::vector<int>{4} && info.wind_cells_excluded == sum[4])
    throw twcore::InputError(
        cat(path.string(), ": all ", sum[4],
            " PartType4 entries are wind-phase cells (GFM_StellarFormationTime <= 0): no stars"));
  AgeConversion age_conv;
  std::string age_problem;
  const bool read_ages = ages.all() && age_ready(first, info, a, h, age_name, age_conv, age_problem);
  const bool read_metals = metals.all();
  if (read_ages) info.age_source = cat(age_name, " (", age_conv.how, ")");
  if (read_metals)
    info.metallicity_source = cat(metal_name, " (mass fraction",
                                  metal_cols > 1 ? cat(", column 0 (the total) of ", metal_cols) : "", ")");
  info.columns_note = columns_note(ages, "ages", age_problem, metals, "metallicities");
  // The periodic box, in the code units of Coordinates (as BoxSize is).
  Unwrap unwrap;
  if (first.cosmological && !first.box_size.empty())
    for (int k = 0; k < 3; ++k)
      unwrap.side[static_cast<std::size_t>(k)] = first.box_size[first.box_size.size() == 3 ? k : 0];
  info.box_size_kpc = unwrap.active() ? unwrap.side[0] * info.length_to_kpc : 0.0;
  if (sink == nullptr) return info;

  std::vector<double> buf3, buf1, buf_col;
  ParticleSet chunk;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const fs::path& file = files[k];
    const Header& hk = headers[k];
    Handle f = open_file(file);
    for (const int t : info.types) {
      const std::uint64_t n = hk.npart_this[static_cast<std::size_t>(t)];
      if (n == 0) continue;
      const TypeData td = open_type(f.get(), file, hk, t, eff);
      const std::string g = part_group(t);
      const Factors fac = factors(td, eff, h, a, file, t);
      for (std::uint64_t off = 0; off < n; off += chunk_n) {
        const std::size_t m = static_cast<std::size_t>(std::min<std::uint64_t>(chunk_n, n - off));
        buf3.resize(3 * m);
        chunk.resize(m);
        read_rows(td.pos.get(), file, g + "/Coordinates", off, m, 3, buf3.data());
        unwrap.apply(buf3.data(), m);
        store_vectors(chunk, Vector3Field::position, buf3.data(), m, fac.pos, file.string(),
                      g + "/Coordinates", off);
        read_rows(td.vel.get(), file, td.vel_name, off, m, 3, buf3.data());
        store_vectors(chunk, Vector3Field::velocity, buf3.data(), m, fac.vel, file.string(), td.vel_name,
                      off);
        if (td.mass.valid()) {
          buf1.resize(m);
          read_rows(td.mass.get(), file, td.mass_name, off, m, 1, buf1.data());
          store_masses(chunk, buf1.data(), m, fac.mass, file.string(), td.mass_name, off);
        } else {
          fill_masses(chunk, hk.mass_table[static_cast<std::size_t>(t)], fac.mass, m, file.string(),
                      cat("Header/MassTable[", t, "]"));
        }
        std::fill(chunk.type.begin(), chunk.type.end(), static_cast<std::uint8_t>(t));
        if (td.formation.valid()) read_star_flags(td, file, off, m, buf_sft, keep);
        const unsigned char* kept = td.formation.valid() ? keep.data() : nullptr;
        if (read_ages) {
          buf_col.resize(m);
          read_rows(td.age.get(), file, td.age_name, off, m, 1, buf_col.data());
          store_ages(chunk, age_conv, buf_col.data(), m, file.string(), td.age_name, off, kept);
        }
        if (read_metals) {
          buf_col.resize(m * static_cast<std::size_t>(td.metal_cols));
          read_rows(td.metal.get(), file, td.metal_name, off, m, td.metal_cols, buf_col.data());
          store_metallicities(chunk, buf_col.data(), m, static_cast<std::size_t>(td.metal_cols),
                              file.string(), td.metal_name, off, kept);
        }
        if (kept) compact(chunk, keep);
        if (!chunk.empty()) (*sink)(chunk);
      }
    }
  }
  return info;
}

}  // namespace

SnapshotInfo read_hdf5(const fs::path& path, const SnapshotReadOptions& options,
                       const ParticleChunkSink* sink) {
  // libhdf5 1.10 reads freed memory on some damaged object headers (a heap
  // use-after-free in H5O__msg_iterate_real under H5Aexists, found by
  // fuzzing: tests/fuzz/corpus/hdf5/finding-libhdf5-attribute-use-after-free)
  // before any check of ours can see them. So the metadata pass (every
  // header, unit attribute and dataset shape of every file, no particle
  // data) runs first in a child process; only if the child lived does this
  // process repeat it and read the particles.
  if (const auto failure = run_isolated([&] { (void)read_in_process(path, options, nullptr); }))
    throw twcore::InputError(cat(path.string(), ": libhdf5 failed on this file's metadata (", *failure,
                                 ", in a child process): a corrupt or crafted HDF5 file, not read"));
  return read_in_process(path, options, sink);
}

}  // namespace mock::detail
