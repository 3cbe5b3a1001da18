// twmock.measure: the TW method on a Maps object with the tw: section's keys,
// and the map-dependent choices `twmock measure` makes when a key is not
// given (pipelines/src/cli/cmd_measure.cpp, run_measure): the slit width is
// the whole number of spaxels nearest 1.2", the footprint aligned where whole
// spaxel rows tile the slits and exact otherwise. The tables are twcore's
// (results_table, slits_table): new columns reach Python by themselves, as
// typed numpy columns (no CSV text to parse back).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <variant>

#include "maps.hpp"
#include "mock/fine_grid.hpp"
#include "module.hpp"
#include "pipelines/campaign.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/measure_task.hpp"
#include "pipelines/observe_task.hpp"
#include "pipelines/output_columns.hpp"
#include "pipelines/particle_resampling.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"
#include "twcore/pa_diagnostic.hpp"
#include "twcore/slits.hpp"
#include "twcore/tw_method.hpp"
#include "twcore/tw_tables.hpp"

namespace twmock_python {

namespace {

py::object opt(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

// A table as typed columns, [(name, column), ...] in column order, from the
// cells as twcore added them: a column holding any text is a list of str
// (an empty cell ""), a column of integers only (flags are 0/1) int64, any
// other float64 (an empty cell, an undefined number, is NaN).
py::list typed_columns(const twcore::CsvTable& t) {
  const auto& rows = t.cells();
  const auto n = static_cast<py::ssize_t>(rows.size());
  py::list out;
  for (std::size_t k = 0; k < t.columns().size(); ++k) {
    bool text = false, integers = !rows.empty();
    for (const auto& row : rows) {
      text = text || std::holds_alternative<std::string>(row[k].value());
      integers = integers && std::holds_alternative<long long>(row[k].value());
    }
    py::object column;
    if (text) {
      py::list cells;
      for (const auto& row : rows) cells.append(row[k].text());
      column = cells;
    } else if (integers) {
      py::array_t<std::int64_t> a(n);
      auto v = a.mutable_unchecked<1>();
      for (py::ssize_t i = 0; i < n; ++i) v(i) = std::get<long long>(rows[i][k].value());
      column = a;
    } else {
      py::array_t<double> a(n);
      auto v = a.mutable_unchecked<1>();
      for (py::ssize_t i = 0; i < n; ++i) {
        const auto& cell = rows[i][k].value();
        v(i) = std::holds_alternative<double>(cell)      ? std::get<double>(cell)
               : std::holds_alternative<long long>(cell) ? static_cast<double>(std::get<long long>(cell))
                                                         : std::numeric_limits<double>::quiet_NaN();
      }
      column = a;
    }
    out.append(py::make_tuple(t.columns()[k], column));
  }
  return out;
}

// The slits' convergence profiles (Omega_p against half-length, paper
// Fig. 6) in profiles.csv's columns (pipelines::convergence_profile_columns).
twcore::CsvTable profiles_table(const twcore::TwResult& r) {
  twcore::CsvTable t(pipelines::convergence_profile_columns());
  for (const auto& s : r.slits)
    for (const auto& p : s.profile)
      t.add_row({s.spec.pair, s.spec.side, s.spec.offset_arcsec, p.half_length_kpc, p.num, p.den, p.omega_p});
  return t;
}

// A campaign task's results rows (maps made by observe()): the cells
// results.csv leaves empty are empty here too (run_group_rows,
// campaign_outputs.cpp): Xc and Vsys when their fit is undefined (the TW
// sums then use Xc = Vsys = 0, as the reason says), an error bar and how it
// was obtained for an undefined Omega_p, the method without an error bar.
twcore::CsvTable campaign_results(const twcore::CsvTable& t, bool centre_defined) {
  const auto& cols = t.columns();
  auto index = [&](const char* name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  const std::size_t omega = index("omega_p"), err = index("omega_err"), method = index("omega_err_method"),
                    noise = index("omega_err_noise"), xc = index("xc"), vsys = index("vsys");
  twcore::CsvTable out(cols);
  for (std::vector<twcore::CsvValue> row : t.cells()) {
    auto empty = [&](std::size_t k) { return std::holds_alternative<std::monostate>(row[k].value()); };
    if (!centre_defined) row[xc] = row[vsys] = std::nullopt;
    if (empty(omega)) row[err] = row[noise] = std::nullopt;
    if (empty(omega) || empty(err)) row[method] = std::string();
    out.add_row(std::move(row));
  }
  return out;
}

}  // namespace

void bind_measure(py::module_& m) {
  // The columns' datatypes, units and descriptions (pipelines/output_columns.hpp):
  // what an ECSV table carries, and to_table()'s units.
  m.def(
      "_column_spec",
      [](const std::string& table, const std::string& name) {
        const twcore::ColumnSpec c = pipelines::column_spec(table, name);
        return py::make_tuple(c.datatype, c.unit, c.description);
      },
      py::arg("table"), py::arg("name"));
  m.def("_output_columns", [] {
    py::list out;
    for (const auto& c : pipelines::output_columns())
      out.append(py::make_tuple(c.table, c.name, c.datatype, c.unit, c.description));
    return out;
  });
  m.def(
      "_measure",
      [](const Maps& maps, const std::vector<std::string>& sets, bool methods_given, bool width_given,
         bool footprint_given, int threads) {
        // The planner checks an aligned footprint against the config's own
        // grid; here the grid is the maps', checked when the slits are laid
        // (twcore::check_slit_footprint, the same check): plan with exact
        // slits, then take the footprint given.
        // Observed maps: the snapshot's and observe()'s keys as well, as a
        // campaign task has them all (snapshot.omega_true: intrinsic, the
        // field of view).
        std::vector<std::string> planning = maps.observed ? maps.observed->sets : std::vector<std::string>{};
        planning.insert(planning.end(), sets.begin(), sets.end());
        planning.push_back("tw.footprint=exact");
        const pipelines::RunConfig c = resolve_config(planning, "twmock.measure");
        if (c.uses_intrinsic() && !maps.observed)
          throw twcore::ConfigError(
              "twmock.measure: a key set to intrinsic (tw.bar_half_length_kpc, tw.bar_ellipticity) needs the "
              "simulation's particles: measure maps made by twmock.observe");
        twcore::TwOptions o = c.tw;
        for (const auto& s : sets)
          if (s.rfind("tw.footprint=", 0) == 0)
            o.footprint = resolve_config({s}, "twmock.measure").tw.footprint;
        // A copy taken with the GIL held: the planes are writable numpy views
        // (maps.vel[...] = ...) and the geometry settable (maps.incl = ...),
        // so another Python thread could change them while TW runs without
        // the GIL; the measurement is of the maps as they were at the call.
        const twcore::MapSet ms = *maps.maps;
        if (!ms.geometry.incl_deg)
          throw twcore::ConfigError(
              "twmock.measure: the maps have no inclination: set maps.incl (or give "
              "incl to read_maps / Maps.from_arrays)");
        if (!maps.observed) {
          // Maps not made by observe(): the seed as given, as `twmock measure`
          // uses it (a campaign task's seed is derived from it, plan_campaign).
          pipelines::ConfigOverrides given;
          given.sets = planning;
          o.uncertainty.seed = pipelines::load_campaign_config(std::nullopt, given).base.tw.uncertainty.seed;
        }
        // Methods not given: a campaign's (tw.methods' default) for maps made
        // by observe(), as `twmock run` measures them; `twmock measure`'s
        // (MK added with an LOSVD cube) for maps read from a file or arrays.
        if (!methods_given && !maps.observed) o.methods = twcore::default_methods(ms);
        if (!width_given) o.slit_width_arcsec = twcore::default_slit_width_arcsec(ms.geometry.spaxel_arcsec);
        if (!footprint_given)
          o.footprint = twcore::default_footprint(ms, o.slit_width_arcsec, c.pa_scan.enabled);
        o.validate("tw");
        pipelines::TaskMeasurement measured;
        std::optional<twcore::CsvTable> pa;
        {
          py::gil_scoped_release release;
          ThreadsGuard guard(threads);
          // The executor's steps after observation (pipelines::measure_task):
          // the truth, the particle resamplings of observed maps, TW, the
          // field-of-view verdict.
          pipelines::ParticleResampler resampler;
          mock::FineGrid grid;
          pipelines::TaskSource source;
          std::string no_field;
          std::optional<double> re_kpc = c.snapshot.re_kpc;
          if (maps.observed) {
            const Observation& ob = *maps.observed;
            grid = mock::make_fine_grid(ob.config.observation);  // the grid observe() projected on
            source = {ob.particles,
                      {&ob.config.view, &grid, &ob.config.observation, &shared_convolver(),
                       ob.bins ? &*ob.bins : nullptr, ob.field ? &*ob.field : nullptr},
                      ob.truth};
            no_field = ob.no_field;
            re_kpc = pipelines::task_re_kpc(c, ob.truth);
          }
          measured = pipelines::measure_task(ms, no_field, c, o, re_kpc, source, resampler);
          if (!measured.tw) throw twcore::NumericalError(measured.why_not);  // the executor's undefined rows
          if (c.pa_scan.enabled)
            pa = twcore::pa_scan_table(twcore::pa_diagnostic(ms, measured.options, c.pa_scan.range));
        }
        twcore::TwResult r = *measured.tw;
        if (maps.observed) {
          // A campaign task's rows: one per tw.methods entry (the executor's
          // fill), without the tw_fit_odr row twcore adds to tw_fit, which
          // `twmock measure` writes for maps read from a file.
          std::erase_if(r.methods, [&](const twcore::MethodResult& m) {
            return std::none_of(o.methods.begin(), o.methods.end(),
                                [&](twcore::TwMethod t) { return m.name == twcore::to_string(t); });
          });
        }
        py::dict d;
        const twcore::CsvTable results =
            maps.observed
                ? campaign_results(twcore::results_table(r), r.xc_vsys.status != twcore::TwStatus::undefined)
                : twcore::results_table(r);
        const twcore::CsvTable slits = twcore::slits_table(r);
        d["results"] = typed_columns(results);
        d["slits"] = typed_columns(slits);
        d["pa_scan"] = pa ? py::object(typed_columns(*pa)) : py::object(py::none());
        // methods with twr: radial_tw.csv's columns (twcore::radial_tw_table).
        d["radial_tw"] = r.radial_tw ? py::object(typed_columns(twcore::radial_tw_table(*r.radial_tw)))
                                     : py::object(py::none());
        d["profiles"] = typed_columns(profiles_table(r));
        d["results_csv"] = results.to_string();  // the text `twmock measure` writes
        d["slits_csv"] = slits.to_string();
        py::dict fit;
        fit["xc_kpc"] = r.xc_vsys.xc_kpc;
        fit["vsys_kms"] = r.xc_vsys.vsys_kms;
        fit["status"] = twcore::to_string(r.xc_vsys.status);
        fit["reason"] = r.xc_vsys.reason.text();
        d["xc_vsys"] = fit;
        d["footprint"] = twcore::to_string(r.footprint);
        py::dict truth;  // the simulation's own, where keys asked for it (results.csv's truth columns)
        truth["omega_true"] = opt(measured.truth.omega_true);
        truth["omega_true_source"] = measured.truth.omega_true_source;
        truth["bar_half_length_kpc"] = opt(measured.truth.bar_half_length_kpc);
        truth["bar_half_length_source"] = measured.truth.bar_half_length_source;
        truth["re_kpc"] = opt(measured.truth.re_kpc);
        truth["note"] = measured.truth.note;
        d["truth"] = truth;
        d["slit_width_arcsec"] = o.slit_width_arcsec;
        d["incl_deg"] = r.incl_deg;
        d["pa_disk_deg"] = r.pa_disk_deg;
        d["phi_bar_deg"] = opt(r.phi_bar_deg);
        d["phi_bar_source"] = r.phi_bar_source;
        d["inner_extent_kpc"] = opt(r.inner_extent_kpc);
        d["inner_rule"] = r.inner_rule;
        py::dict two;
        two["status"] = twcore::to_string(r.two_pattern.status);
        two["reason"] = r.two_pattern.reason.text();
        two["omega_inner"] = opt(r.two_pattern.omega_inner);
        two["omega_outer"] = opt(r.two_pattern.omega_outer);
        two["break_offset_arcsec"] = opt(r.two_pattern.break_offset_arcsec);
        two["preferred"] = r.two_pattern.preferred;
        d["two_pattern"] = two;
        return d;
      },
      py::arg("maps"), py::arg("sets"), py::arg("methods_given"), py::arg("width_given"),
      py::arg("footprint_given"), py::arg("threads") = 0);
}

}  // namespace twmock_python
