#pragma once
// Why a TW quantity is flagged or undefined, or what a reader should know of
// it: a typed list. Code branches and counts on the Reason; the text (with
// its numbers) is what files and the terminal show, joined only when they
// are written (Reasons::text()). Each Reason's name is its stable id in
// results.csv's reason_codes column (docs/OUTPUTS.md).
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "twcore/enum_names.hpp"

namespace twcore {

enum class Reason {
  // A slit (paper Sect. 2.1, 4.1).
  empty_slit,
  no_flux,
  truncated_slit,
  zero_denominator,
  denominator_in_noise,
  zero_inclination,
  negative_omega,
  weak_moments,
  profile_not_converged,
  // A TW variant.
  no_usable_slit,
  slits_flagged,
  slits_left_out,
  empty_spectra,
  no_cube,
  xc_vsys,
  too_few_points,
  degenerate_x,
  two_points,
  odr_unavailable,
  monte_carlo_failures,
  profile_drift,
  slit_chi2,
  fit_scatter,
  thin_disk,
  minor_axis_bar,
  slit_error_bar,
  too_few_pairs,
  one_pair,
  no_error_bar,
  monte_carlo_footprint,
  two_patterns,
  // Xc/Vsys (paper Sect. 3.4).
  xc_vsys_fixed,
  xc_vsys_undetermined,
  xc_vsys_on_bound,
  xc_out_of_range,
  vsys_out_of_range,
  // Whole views and rows.
  too_few_slits,
  no_opposite_pair,
  no_break,
  field_of_view,
  not_measurable,
  non_finite,
  no_truth,
  vertical_structure,
  not_measured,
  survey_geometry,
};

inline constexpr EnumName<Reason> reason_names[] = {
    {"empty_slit", Reason::empty_slit},
    {"no_flux", Reason::no_flux},
    {"truncated_slit", Reason::truncated_slit},
    {"zero_denominator", Reason::zero_denominator},
    {"denominator_in_noise", Reason::denominator_in_noise},
    {"zero_inclination", Reason::zero_inclination},
    {"negative_omega", Reason::negative_omega},
    {"weak_moments", Reason::weak_moments},
    {"profile_not_converged", Reason::profile_not_converged},
    {"no_usable_slit", Reason::no_usable_slit},
    {"slits_flagged", Reason::slits_flagged},
    {"slits_left_out", Reason::slits_left_out},
    {"empty_spectra", Reason::empty_spectra},
    {"no_cube", Reason::no_cube},
    {"xc_vsys", Reason::xc_vsys},
    {"too_few_points", Reason::too_few_points},
    {"degenerate_x", Reason::degenerate_x},
    {"two_points", Reason::two_points},
    {"odr_unavailable", Reason::odr_unavailable},
    {"monte_carlo_failures", Reason::monte_carlo_failures},
    {"profile_drift", Reason::profile_drift},
    {"slit_chi2", Reason::slit_chi2},
    {"fit_scatter", Reason::fit_scatter},
    {"thin_disk", Reason::thin_disk},
    {"minor_axis_bar", Reason::minor_axis_bar},
    {"slit_error_bar", Reason::slit_error_bar},
    {"too_few_pairs", Reason::too_few_pairs},
    {"one_pair", Reason::one_pair},
    {"no_error_bar", Reason::no_error_bar},
    {"monte_carlo_footprint", Reason::monte_carlo_footprint},
    {"two_patterns", Reason::two_patterns},
    {"xc_vsys_fixed", Reason::xc_vsys_fixed},
    {"xc_vsys_undetermined", Reason::xc_vsys_undetermined},
    {"xc_vsys_on_bound", Reason::xc_vsys_on_bound},
    {"xc_out_of_range", Reason::xc_out_of_range},
    {"vsys_out_of_range", Reason::vsys_out_of_range},
    {"too_few_slits", Reason::too_few_slits},
    {"no_opposite_pair", Reason::no_opposite_pair},
    {"no_break", Reason::no_break},
    {"field_of_view", Reason::field_of_view},
    {"not_measurable", Reason::not_measurable},
    {"non_finite", Reason::non_finite},
    {"no_truth", Reason::no_truth},
    {"vertical_structure", Reason::vertical_structure},
    {"not_measured", Reason::not_measured},
    {"survey_geometry", Reason::survey_geometry},
};
constexpr std::span<const EnumName<Reason>> enum_names(Reason) { return reason_names; }

// An ordered list of reasons, each with the text a reader sees.
class Reasons {
 public:
  struct Entry {
    Reason code;
    std::string text;
    bool operator==(const Entry&) const = default;
  };

  Reasons() = default;
  Reasons(Reason code, std::string text) { add(code, std::move(text)); }

  void add(Reason code, std::string text) { entries_.push_back({code, std::move(text)}); }
  void add(const Reasons& more) { entries_.insert(entries_.end(), more.entries_.begin(), more.entries_.end()); }
  bool has(Reason code) const {
    return std::any_of(entries_.begin(), entries_.end(), [code](const Entry& e) { return e.code == code; });
  }
  void remove(Reason code) {
    std::erase_if(entries_, [code](const Entry& e) { return e.code == code; });
  }
  bool empty() const { return entries_.empty(); }
  void clear() { entries_.clear(); }
  const std::vector<Entry>& entries() const { return entries_; }
  bool operator==(const Reasons&) const = default;

  // The texts, "; "-separated (results.csv's reason and notes columns).
  std::string text() const {
    std::string out;
    for (const Entry& e : entries_) out += (out.empty() ? "" : "; ") + e.text;
    return out;
  }
  // The distinct ids, in order of first appearance, joined by `sep`.
  std::string codes(const char* sep = ";") const {
    std::vector<Reason> seen;
    std::string out;
    for (const Entry& e : entries_) {
      if (std::find(seen.begin(), seen.end(), e.code) != seen.end()) continue;
      seen.push_back(e.code);
      out += (out.empty() ? "" : sep) + std::string(to_string(e.code));
    }
    return out;
  }

 private:
  std::vector<Entry> entries_;
};

}  // namespace twcore
