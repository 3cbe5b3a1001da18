// The intrinsic truth of a campaign's source (intrinsic_truth.hpp).
#include "intrinsic_truth.hpp"

#include <cstdio>

#include "pipelines/config_schema.hpp"
#include "pipelines/intrinsic.hpp"
#include "pipelines/tasks.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"

namespace pipelines::detail {

namespace {

// "<stem>_<hash>": one directory per source, named for people, unique by the hash.
std::string source_dir(const RunConfig& c) {
  std::string key;
  for (const auto& f : config_schema())
    if (f.stage == Stage::source) key += f.path + "=" + f.emit(c).to_text() + ";";
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a64(key)));
  const std::string stem = c.uses_model() ? "model" : std::filesystem::path(c.snapshot.path).stem().string();
  return stem + "_" + std::string(hash, 8);
}

// The analysis options the config's intrinsic: section asks for.
mock::IntrinsicOptions intrinsic_options(const RunConfig& c) {
  mock::IntrinsicOptions o;
  o.gravity = c.intrinsic.gravity;
  if (!c.intrinsic.external_potential.empty())
    o.external_potential = mock::parse_external_potential(c.intrinsic.external_potential, "intrinsic.external_potential");
  o.gravity_softening_kpc = c.intrinsic.gravity_softening_kpc;
  return o;
}

}  // namespace

IntrinsicTruth compute_intrinsic_truth(const RunConfig& c, const mock::ParticleSet& particles,
                                       const std::filesystem::path& out_dir, const std::string& version,
                                       const std::string& git_hash) {
  IntrinsicTruth t;
  if (!out_dir.empty()) t.dir = "intrinsic/" + source_dir(c);
  const mock::IntrinsicOptions options = intrinsic_options(c);
  IntrinsicProvenance pv;
  pv.program_version = version;
  pv.git_hash = git_hash;
  pv.command = "twmock run (snapshot.omega_true / tw.bar_half_length_kpc / snapshot.re_kpc: intrinsic)";
  pv.snapshots = {c.uses_model() ? std::string("model") : c.snapshot.path};
  // The observed snapshot itself: bar lengths, Re and the single-snapshot Omega_p.
  std::optional<mock::IntrinsicReport> own;
  try {
    own =
        mock::analyse_snapshot(particles, options, mock::PatternSpeedMethod::automatic, pv.snapshots.front());
    if (!out_dir.empty()) write_intrinsic_outputs(*own, options, out_dir / t.dir, pv);
  } catch (const twcore::Error& e) {
    t.omega_error = t.bar_error = e.what();
  }
  const auto take_lengths = [&](const mock::IntrinsicReport& r) {
    for (const auto& crit : r.last.lengths.criteria) t.bar_lengths_kpc[crit.name] = crit.kpc;
    const auto a = t.bar_lengths_kpc["ellipse_min"], b = t.bar_lengths_kpc["contrast"];
    t.bar_lengths_kpc["paper"] = a && b ? std::optional<double>(0.5 * (*a + *b)) : std::nullopt;
    t.bar_lengths_kpc["consensus"] = r.bar_length_consensus_kpc;
    t.re_kpc = r.last.re_kpc;
    t.bar_ellipticity = r.last.lengths.ellipticity_max;
    const mock::VerticalStructure& v = r.last.vertical;
    if (v.significant) {
      char text[200];
      std::snprintf(text, sizeof text, "m = 2 of <z> %.3g kpc (noise %.2g), of <v_z> %.3g km/s (noise %.2g) over R = %.3g-%.3g kpc",
                    v.z_m2_kpc, v.z_m2_noise_kpc, v.vz_m2_kms, v.vz_m2_noise_kms, v.r_inner_kpc, v.r_outer_kpc);
      t.vertical_structure = text;
    }
    t.bar_error.clear();
  };
  if (own) {
    take_lengths(*own);
    t.omega_kms_kpc = own->omega_p_kms_kpc;
    t.omega_source = "intrinsic:single";
  }
  if (!c.snapshot.series.empty()) {
    IntrinsicInputs in;
    for (const auto& s : c.snapshot.series)
      for (const auto& f : expand_snapshot_glob(s)) in.snapshots.push_back(f);
    in.read = c.snapshot.read;
    in.time_unit = c.snapshot.time_unit;
    in.method = mock::PatternSpeedMethod::series;
    in.options = options;
    try {
      const mock::IntrinsicReport series = run_intrinsic(in);
      IntrinsicProvenance spv = pv;
      spv.snapshots = in.snapshots;
      if (!out_dir.empty()) write_intrinsic_outputs(series, options, out_dir / t.dir / "series", spv);
      t.omega_kms_kpc = series.omega_p_kms_kpc;
      t.omega_source = "intrinsic:series";
      t.omega_error.clear();
      if (!own) take_lengths(series);
    } catch (const twcore::Error& e) {
      t.omega_kms_kpc.reset();
      t.omega_error = std::string("snapshot.series: ") + e.what();
    }
  }
  return t;
}

void apply_intrinsic_truth(const IntrinsicTruth& t, const RunConfig& c, twcore::TwOptions& tw, TaskTruth& r) {
  const auto note = [&](const std::string& s) { r.note += (r.note.empty() ? "" : "; ") + s; };
  if (c.snapshot.omega_true_intrinsic) {
    r.omega_true = t.omega_kms_kpc;
    r.omega_true_source = t.omega_kms_kpc ? t.omega_source : "intrinsic";
    if (!t.omega_kms_kpc) note("omega_true: intrinsic: " + t.omega_error);
  }
  // The auto defaults of a snapshot ask for what intrinsic would, and fall
  // back without a note: the source column says what was used.
  const bool bar_auto = c.bar_length_auto && !c.uses_model();
  if (bar_auto || !c.bar_length_intrinsic.empty()) {
    const std::string criterion = bar_auto ? "consensus" : c.bar_length_intrinsic;
    const auto it = t.bar_lengths_kpc.find(criterion);
    if (it != t.bar_lengths_kpc.end() && it->second) {
      tw.bar_half_length_kpc = *it->second;
      r.bar_half_length_source = "intrinsic:" + criterion;
    } else {
      tw.bar_half_length_kpc = 0.0;  // data-driven inner slits
      r.bar_half_length_source = "data-driven";
      if (!bar_auto)
        note("tw.bar_half_length_kpc: intrinsic:" + criterion + " has no value (" +
             (t.bar_error.empty() ? std::string("criterion undefined; ") + t.dir + "/intrinsic.json says why"
                                  : t.bar_error) +
             "): data-driven inner slits");
    }
  }
  if (c.bar_ellipticity_intrinsic) {
    if (t.bar_ellipticity) {
      tw.bar_ellipticity = *t.bar_ellipticity;
    } else {
      note("tw.bar_ellipticity: intrinsic has no value (" +
           (t.bar_error.empty() ? std::string("no ellipticity maximum") : t.bar_error) + "): a thin bar (1)");
    }
  } else if (c.bar_ellipticity_auto && !c.uses_model() && t.bar_ellipticity) {
    tw.bar_ellipticity = *t.bar_ellipticity;
  }
  // Where the analysis found the bar bent or buckling, the inclinations at
  // which that biases TW say so (on the shared N-body bar: vertical motions
  // at i 15, thickness at i 60-70; docs/VALIDATION.md).
  const double incl = c.view.incl_deg;
  if (!t.vertical_structure.empty() && (incl <= 30.0 || incl >= 60.0))
    r.vertical_note = std::string("the snapshot's bar has vertical structure (") + t.vertical_structure + "): at i = " +
                      twcore::format_number(incl, twcore::Digits::config) +
                      (incl <= 30.0 ? " deg its vertical motions" : " deg its thickness") +
                      " bias TW; omega_p_thin_disk shows by how much";
  if (c.snapshot.re_intrinsic) {
    r.re_kpc = t.re_kpc;
    if (!t.re_kpc) note("snapshot.re_kpc: intrinsic: " + t.bar_error);
  }
}

}  // namespace pipelines::detail
