// twmock info SNAPSHOT: what a snapshot holds, per particle type: counts,
// mass, extent, centre, mean velocity and a quick bar diagnostic. Reads only.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/snapshot_read_args.hpp"
#include "mock/snapshot_io.hpp"
#include "mock/snapshot_tools.hpp"
#include "mock/subhalo_catalogue.hpp"
#include "twcore/error.hpp"
#include "twcore/units.hpp"

namespace pipelines::cli {

namespace {

struct InfoArgs {
  std::string snapshot;
  SnapshotReadArgs read;
  double velocity_radius_kpc = 2.0;
  std::string catalogue;  // a SUBFIND group catalogue: list its largest subhaloes
  int largest = 10;
};

const char* type_name(int t) {
  switch (t) {
    case 0:
      return "gas";
    case 1:
      return "dark matter";
    case 2:
      return "disk";
    case 3:
      return "bulge";
    case 4:
      return "stars";
    case 5:
      return "black holes";
    default:
      return "other";
  }
}

mock::ParticleSet subset(const mock::ParticleSet& p, const std::vector<int>& types) {
  mock::ParticleSet out;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::find(types.begin(), types.end(), static_cast<int>(p.type[i])) != types.end())
      out.append_entry(p, i);
  return out;
}

// Range and mass-weighted mean of an optional column (ages, metallicities).
void print_column(const char* label, const std::vector<float>& v, const mock::ParticleSet& p,
                  const char* unit) {
  if (v.empty()) return;
  double lo = v[0], hi = v[0], mw = 0.0, m = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    lo = std::min(lo, static_cast<double>(v[i]));
    hi = std::max(hi, static_cast<double>(v[i]));
    mw += static_cast<double>(p.mass[i]) * v[i];
    m += p.mass[i];
  }
  std::printf("  %-17s [%.6g, %.6g]%s%s", label, lo, hi, unit[0] ? " " : "", unit);
  if (m > 0.0) std::printf(", mass-weighted mean %.6g%s%s", mw / m, unit[0] ? " " : "", unit);
  std::printf("\n");
}

void print_summary(const std::string& title, const mock::ParticleSet& p, double velocity_radius_kpc) {
  std::printf("%s\n", title.c_str());
  double mass = 0.0, mvx = 0.0, mvy = 0.0, mvz = 0.0;
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                 std::numeric_limits<float>::lowest()};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = p.mass[i];
    mass += m;
    mvx += m * p.vx[i];
    mvy += m * p.vy[i];
    mvz += m * p.vz[i];
    const float c[3] = {p.x[i], p.y[i], p.z[i]};
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
  }
  std::printf("  N                 %zu\n", p.size());
  std::printf("  total mass        %.7e Msun\n", mass);
  print_column("age", p.age, p, "Gyr");
  print_column("metallicity Z", p.metallicity, p, "");
  const char* axes = "xyz";
  for (int k = 0; k < 3; ++k)
    std::printf("  extent %c          [%.3f, %.3f] kpc\n", axes[k], static_cast<double>(lo[k]),
                static_cast<double>(hi[k]));
  if (!(mass > 0.0)) {
    std::printf("  (zero total mass: no centre, velocities or bar diagnostic)\n\n");
    return;
  }
  std::printf("  mean velocity     (%.3f, %.3f, %.3f) km/s (mass-weighted, all particles)\n", mvx / mass,
              mvy / mass, mvz / mass);
  const mock::Vec3 c = mock::find_centre(p);
  std::printf("  centre            (%.4f, %.4f, %.4f) kpc (shrinking spheres)\n", c.x, c.y, c.z);
  std::printf("  R50, R90, R99     %.3f, %.3f, %.3f kpc (spherical, about the centre, by mass)\n",
              mock::mass_radius(p, c, 0.5), mock::mass_radius(p, c, 0.9), mock::mass_radius(p, c, 0.99));
  mock::ParticleSet centred = p;
  try {
    const mock::Vec3 v = mock::systemic_velocity(p, c, velocity_radius_kpc);
    std::printf("  systemic velocity (%.3f, %.3f, %.3f) km/s (within %.3g kpc of the centre)\n", v.x, v.y,
                v.z, velocity_radius_kpc);
    mock::recentre(centred, c, v);
  } catch (const twcore::InputError&) {
    std::printf("  systemic velocity (no mass within %.3g kpc of the centre)\n", velocity_radius_kpc);
    mock::recentre(centred, c, {});
  }
  const double lz = mock::angular_momentum_z(centred);
  std::printf("  spin              Lz = %.4e Msun kpc km/s: %s\n", lz,
              lz >= 0.0 ? "prograde about +z" : "retrograde about +z (twmock flips it by 180 deg about x)");
  const double r90 = mock::mass_radius(centred, {}, 0.9);
  const mock::A2Annulus peak = r90 > 0.0 ? mock::a2_maximum(centred, r90, 20, 200) : mock::A2Annulus{};
  if (peak.n == 0) {
    std::printf("  bar (m = 2)       too few particles for A2 (fewer than 200 per annulus)\n\n");
    return;
  }
  const mock::BarPhase inner = mock::bar_phase(centred, peak.r_outer_kpc);
  std::printf("  bar (m = 2)       A2 max %.3f at R = %.2f-%.2f kpc (20 annuli to R90, face-on x-y)\n",
              peak.a2, peak.r_inner_kpc, peak.r_outer_kpc);
  std::printf("                    phase %.2f deg at the max; %.2f deg within R < %.2f kpc (A2 = %.3f)\n\n",
              twcore::units::rad_to_deg(peak.phase_rad), twcore::units::rad_to_deg(inner.phase_rad),
              peak.r_outer_kpc, inner.a2);
}

// The largest subhaloes of a group catalogue, by stellar mass (SubhaloMassType[4],
// else the number of star particles).
void print_subhaloes(const InfoArgs& a, const mock::SnapshotInfo& info) {
  const mock::SubhaloCatalogue c = mock::read_subhalo_catalogue(a.catalogue, info);
  std::vector<const mock::Subhalo*> order;
  for (const mock::Subhalo& h : c.subhaloes) order.push_back(&h);
  const auto key = [](const mock::Subhalo* h) {
    return h->stellar_mass_msun ? *h->stellar_mass_msun : static_cast<double>(h->len_type[4]);
  };
  std::stable_sort(order.begin(), order.end(), [&](auto* l, auto* r) { return key(l) > key(r); });
  const std::size_t n = std::min(order.size(), static_cast<std::size_t>(std::max(a.largest, 0)));
  std::printf("subhaloes (%s)\n", c.path.string().c_str());
  std::printf("  catalogue         %s, %d file(s), %zu subhaloes; the %zu largest by %s:\n",
              c.flavour.c_str(), c.num_files, c.subhaloes.size(), n,
              !c.subhaloes.empty() && c.subhaloes.front().stellar_mass_msun ? "stellar mass" : "star count");
  std::printf("  %8s  %14s  %12s  %12s  %s\n", "index", "M* [Msun]", "N stars", "first star",
              "SubhaloPos (physical kpc)");
  for (std::size_t k = 0; k < n; ++k) {
    const mock::Subhalo& h = *order[k];
    std::printf("  %8llu  %14s  %12llu  %12llu  (%.4f, %.4f, %.4f)\n",
                static_cast<unsigned long long>(h.index),
                h.stellar_mass_msun ? fmt::format("{:.6e}", *h.stellar_mass_msun).c_str() : "-",
                static_cast<unsigned long long>(h.len_type[4]),
                static_cast<unsigned long long>(h.offset_type[4]), h.pos_kpc[0], h.pos_kpc[1], h.pos_kpc[2]);
  }
  std::printf("\n");
}

void run_info(const InfoArgs& a) {
  const mock::SnapshotReadOptions o = a.read.options();
  mock::SnapshotInfo info;
  const mock::ParticleSet all = mock::read_snapshot(a.snapshot, o, &info);

  std::string selected;
  for (const int t : info.types) selected += fmt::format("{}{}", selected.empty() ? "" : ", ", t);
  std::printf("%s\n", info.path.string().c_str());
  std::printf("  format            %s, %d file(s)\n", info.flavour.c_str(), info.num_files);
  std::printf("  header            time %.6g, redshift %.6g, h used %.6g%s\n", info.time, info.redshift,
              info.hubble_param, o.divide_by_h ? "" : " (h-scaling off)");
  std::printf("  units             %s: 1 code length = %.6g kpc, velocity = %.6g km/s, mass = %.6g Msun\n",
              info.units_source.c_str(), info.length_to_kpc, info.velocity_to_kms, info.mass_to_msun);
  if (info.cosmological)
    std::printf(
        "  cosmology         comoving run (%s): physical units at a = %.6g; %s\n",
        info.cosmology_reason.c_str(), info.scale_factor,
        info.box_size_kpc > 0.0
            ? fmt::format("periodic box {:.6g} kpc, unwrapped about the galaxy", info.box_size_kpc).c_str()
            : "no periodic box");
  // Every type the file holds, selected or not.
  bool first = true;
  for (std::size_t t = 0; t < info.npart.size(); ++t) {
    if (info.npart[t] == 0) continue;
    const bool used =
        std::find(info.types.begin(), info.types.end(), static_cast<int>(t)) != info.types.end();
    std::printf("  %-17s type %zu (%s): %llu%s\n", first ? "particles" : "", t,
                type_name(static_cast<int>(t)), static_cast<unsigned long long>(info.npart[t]),
                used ? "  [selected]" : "  [not selected]");
    first = false;
  }
  std::printf("  selected types    %s\n", selected.c_str());
  if (info.wind_cells_excluded > 0)
    std::printf(
        "  excluded          %llu wind-phase cells of type 4 (GFM_StellarFormationTime <= 0: not stars)\n",
        static_cast<unsigned long long>(info.wind_cells_excluded));
  if (!info.excluded_note.empty())
    std::printf("  excluded          %s (not read)\n", info.excluded_note.c_str());
  if (!info.selection_note.empty()) std::printf("  note              %s\n", info.selection_note.c_str());
  std::printf("  ages              %s\n", info.age_source.empty() ? "not read" : info.age_source.c_str());
  std::printf("  metallicities     %s\n",
              info.metallicity_source.empty() ? "not read" : info.metallicity_source.c_str());
  if (!info.columns_note.empty()) std::printf("  columns note      %s\n", info.columns_note.c_str());
  std::printf("\n");
  if (!a.catalogue.empty()) print_subhaloes(a, info);
  for (const int t : info.types)
    print_summary(fmt::format("type {} ({})", t, type_name(t)), subset(all, {t}), a.velocity_radius_kpc);
  if (info.types.size() > 1)
    print_summary(fmt::format("all selected types ({})", selected), all, a.velocity_radius_kpc);
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  auto* cmd = app.add_subcommand(
      "info",
      "Describe a snapshot: per particle type N, mass, extent, centre (shrinking spheres), velocities and a\n"
      "quick bar diagnostic (A2 maximum, its radius, the m = 2 phase). Writes nothing.");
  cmd->add_option("snapshot", args->snapshot,
                  "Snapshot file: HDF5 (Gadget-4/AREPO/GIZMO/SWIFT, EAGLE, TNG), Gadget-2 binary (format 1\n"
                  "or 2; a multi-file set by any of its names), tipsy, NEMO, a RAMSES output_NNNNN/ (or any\n"
                  "of its files) or ASCII columns x y z vx vy vz m [type]")
      ->required();
  args->read.add_to(cmd);
  cmd->add_option("--catalogue", args->catalogue,
                  "SUBFIND group catalogue of this snapshot (Gadget-4 or TNG fof_subhalo_tab_NNN[.K].hdf5):\n"
                  "list its largest subhaloes (index, stellar mass, star count, position)");
  cmd->add_option("--largest", args->largest, "How many subhaloes --catalogue lists")->capture_default_str();
  cmd->add_option("--velocity-radius-kpc", args->velocity_radius_kpc,
                  "Sphere about the centre for the systemic velocity")
      ->capture_default_str();
  cmd->callback([args] { run_info(*args); });
}

}  // namespace pipelines::cli
