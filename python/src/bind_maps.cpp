// twmock.Maps: observe (the campaign executor's per-view stages), read_maps
// (every layout `twmock measure` reads), Maps.from_arrays (numpy maps, NaN
// masked) and to_fits. Map planes are numpy views of shape (ny, nx), row iy
// = Y_grid, column ix = X_grid, as astropy shows a FITS image.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include "array_args.hpp"
#include "maps.hpp"
#include "mock/observe.hpp"
#include "mock/voronoi.hpp"
#include "module.hpp"
#include "pipelines/config_schema.hpp"
#include "pipelines/observe_task.hpp"
#include "snapshot.hpp"
#include "twcore/error.hpp"
#include "twcore/field_of_view.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/survey_write.hpp"
#include "twcore/tw_options.hpp"

namespace twmock_python {

// One PSF convolver for the process, as one campaign shares one between its
// threads: its kernel transforms and FFTW plans serve every later view.
// FFTW_ESTIMATE plans, the same in every process: numbers equal
// `twmock run` (FFTW_ESTIMATE by default) bit for bit (docs/PYTHON.md).
mock::PsfConvolver& shared_convolver() {
  static mock::PsfConvolver convolver(mock::ConvolverOptions{false, 1});
  return convolver;
}

namespace {

py::array image_view(const py::object& owner, twcore::Image& image) {
  return py::array_t<double>(
      {static_cast<py::ssize_t>(image.ny()), static_cast<py::ssize_t>(image.nx())},
      {static_cast<py::ssize_t>(sizeof(double) * image.nx()), static_cast<py::ssize_t>(sizeof(double))},
      image.data(), owner);
}

// An optional plane as a view, or None.
py::object optional_view(const py::object& owner, std::optional<twcore::Image>& image) {
  return image ? py::object(image_view(owner, *image)) : py::object(py::none());
}

// A 2-D array of real numbers (any dtype, byte order and strides; bool
// where `values` allows it: the mask) into an Image; non-finite values are
// reported in `bad`. Read with the GIL held: no other Python thread can
// resize or write the array while it is copied.
twcore::Image to_image(const py::object& obj, const char* name, int nx, int ny,
                       std::vector<std::uint8_t>& bad, Values values = Values::real) {
  const std::string arg = std::string("Maps.from_arrays: ") + name;
  const py::array a = checked_array(obj, arg, values);
  if (a.ndim() != 2)
    throw twcore::ConfigError(arg + " has shape " + shape_text(a) + ": expected a 2-D array (ny, nx)");
  if (a.shape(0) != ny || a.shape(1) != nx)
    throw twcore::ConfigError(arg + " has shape " + shape_text(a) + " but flux has (" + std::to_string(ny) +
                              ", " + std::to_string(nx) + ")");
  const py::array_t<double> d = as_float64(a, arg);
  twcore::Image out(nx, ny);
  const auto r = d.unchecked<2>();
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const double v = r(iy, ix);
      if (std::isfinite(v)) {
        out(ix, iy) = v;
      } else {
        bad[out.index(ix, iy)] = 1;
      }
    }
  }
  return out;
}

Maps from_arrays(const py::object& flux_obj, const py::object& vel, double spaxel_arcsec, double distance_mpc,
                 std::optional<double> incl_deg, double pa_disk_deg,
                 std::optional<std::pair<double, double>> centre_pix, const py::object& sigma,
                 const py::object& flux_err, const py::object& vel_err, const py::object& mask,
                 const py::object& binid) {
  const py::array flux = checked_array(flux_obj, "Maps.from_arrays: flux", Values::real);
  if (flux.ndim() != 2)
    throw twcore::ConfigError("Maps.from_arrays: flux has shape " + shape_text(flux) +
                              ": expected a 2-D array (ny, nx)");
  if (flux.shape(0) < 1 || flux.shape(1) < 1)
    throw twcore::ConfigError("Maps.from_arrays: flux has shape " + shape_text(flux) + ": the map is empty");
  // Image sizes are int; and every plane given, its mask and the TW sums'
  // per-spaxel arrays are a few doubles per spaxel (16 for a margin).
  constexpr py::ssize_t max_side = 1 << 20;
  if (flux.shape(0) > max_side || flux.shape(1) > max_side)
    throw twcore::ConfigError("Maps.from_arrays: flux has shape " + shape_text(flux) + ": at most " +
                              std::to_string(max_side) + " spaxels a side");
  check_fits_in_memory(static_cast<double>(flux.shape(0)) * static_cast<double>(flux.shape(1)) * 16.0 * 8.0,
                       "Maps.from_arrays: flux", "maps of shape " + shape_text(flux));
  const int ny = static_cast<int>(flux.shape(0));
  const int nx = static_cast<int>(flux.shape(1));
  Maps out;
  out.source = "arrays";
  twcore::MapSet& m = *out.maps;
  std::vector<std::uint8_t> bad(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0);
  m.flux = to_image(flux, "flux", nx, ny, bad);
  m.velocity = to_image(vel, "vel", nx, ny, bad);
  // Errors and dispersion are not measured where they are NaN, but they do
  // not mask the spaxel's flux and velocity: their own NaNs are kept as 0
  // only where the spaxel is masked anyway.
  if (!sigma.is_none()) m.dispersion = to_image(sigma, "sigma", nx, ny, bad);
  if (!flux_err.is_none()) m.flux_err = to_image(flux_err, "flux_err", nx, ny, bad);
  if (!vel_err.is_none()) m.velocity_err = to_image(vel_err, "vel_err", nx, ny, bad);
  if (!mask.is_none()) {
    // Non-zero = masked, as twmock's MASK extension and the survey masks.
    std::vector<std::uint8_t> none(bad.size(), 0);
    const twcore::Image mk = to_image(mask, "mask", nx, ny, none, Values::real_or_bool);
    for (std::size_t k = 0; k < bad.size(); ++k)
      if (mk.values()[k] != 0.0 || none[k]) bad[k] = 1;
  }
  if (!binid.is_none()) {
    std::vector<std::uint8_t> none(bad.size(), 0);
    const twcore::Image b = to_image(binid, "binid", nx, ny, none);  // integral values, checked below
    std::vector<int> ids(bad.size());
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const double v = b.values()[k];
      if (none[k] || v != std::floor(v) || v < -1.0 || v > 2.0e9)
        throw twcore::ConfigError("Maps.from_arrays: binid: value at index " + std::to_string(k) +
                                  " is not an integer >= -1");
      ids[k] = static_cast<int>(v);
    }
    m.bin_id = std::move(ids);
  }
  bool any_bad = false;
  for (const auto b : bad) any_bad = any_bad || b;
  if (any_bad) {
    m.mask.assign(bad.size(), 1);
    for (std::size_t k = 0; k < bad.size(); ++k) m.mask[k] = bad[k] ? 0 : 1;
  }
  twcore::SkyGeometry& g = m.geometry;
  g.spaxel_arcsec = spaxel_arcsec;
  g.distance_mpc = distance_mpc;
  g.incl_deg = incl_deg;
  g.pa_disk_deg = pa_disk_deg;
  g.centre_x_pix = centre_pix ? centre_pix->first : 0.5 * (nx - 1);
  g.centre_y_pix = centre_pix ? centre_pix->second : 0.5 * (ny - 1);
  if (incl_deg && !(std::isfinite(*incl_deg) && *incl_deg >= 0.0 && *incl_deg <= 90.0))
    throw twcore::ConfigError("Maps.from_arrays: incl = " + std::to_string(*incl_deg) +
                              ": must be in [0, 90]");
  if (!std::isfinite(pa_disk_deg))
    throw twcore::ConfigError("Maps.from_arrays: pa_disk: expected a finite angle");
  if (!(std::isfinite(g.centre_x_pix) && std::isfinite(g.centre_y_pix)))
    throw twcore::ConfigError("Maps.from_arrays: centre_pix: expected two finite numbers");
  m.flux_unit = "user";
  try {
    m.validate("Maps.from_arrays");
  } catch (const twcore::InputError& e) {
    throw twcore::ConfigError(e.what());  // the arrays are arguments, not a file: ValueError
  }
  return out;
}

// The projectors of observe() calls, kept between calls and lent to any
// thread: as many as calls have run at once.
class ProjectorLease {
 public:
  ProjectorLease() {
    Pool& p = pool();
    const std::lock_guard<std::mutex> lock(p.mutex);
    if (p.idle.empty()) {
      projector_ = std::make_unique<mock::Projector>();
    } else {
      projector_ = std::move(p.idle.back());
      p.idle.pop_back();
    }
  }
  ~ProjectorLease() {
    Pool& p = pool();
    const std::lock_guard<std::mutex> lock(p.mutex);
    p.idle.push_back(std::move(projector_));
  }
  ProjectorLease(const ProjectorLease&) = delete;
  ProjectorLease& operator=(const ProjectorLease&) = delete;
  mock::Projector& projector() const { return *projector_; }

 private:
  struct Pool {
    std::mutex mutex;
    std::vector<std::unique_ptr<mock::Projector>> idle;
  };
  static Pool& pool() {
    static auto* p = new Pool;  // never destroyed: no order of destruction at exit
    return *p;
  }
  std::unique_ptr<mock::Projector> projector_;
};

py::object opt(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

// The stages of the campaign executor's task: project + PSF + rebin (+ cube)
// in one call, then pipelines::observe_task, as executor.cpp's run_task
// (tests/python/test_cli_equality.py pins the two together).
twcore::MapSet observe_view(const mock::ParticleSet& particles, const pipelines::RunConfig& c,
                            std::optional<double> omega_true, const pipelines::TruthSource& truth,
                            std::optional<mock::VoronoiResult>* bins = nullptr,
                            std::string* no_field = nullptr,
                            std::optional<twcore::FieldOfView>* field = nullptr) {
  // A projector lent from the pool, its integer grids reused (zeroed, not
  // reallocated). A fresh projector per call made a second Python thread map
  // and unmap those grids on every view, and the unmapping stalled both
  // threads (4x slower per view); one per Python thread still made a new
  // thread's first view allocate and fault in its own (docs/PERFORMANCE.md,
  // "Python"). The deposit is exact, so which projector runs changes no number.
  const ProjectorLease lease;
  mock::Projector& projector = lease.projector();
  twcore::MapSet maps = mock::observe(particles, c.view, c.observation, shared_convolver(), projector);
  maps.provenance.omega_true_kms_kpc = omega_true;
  pipelines::ObservedTask observed =
      pipelines::observe_task(std::move(maps), c, pipelines::task_re_kpc(c, truth));
  if (bins) *bins = std::move(observed.bins);
  if (no_field) *no_field = observed.no_field;
  if (field) *field = observed.field;
  return std::move(observed.maps);
}

}  // namespace

void bind_maps(py::module_& m) {
  py::class_<Maps> maps_class(m, "Maps", "A set of IFS maps on one spaxel grid (arrays of shape (ny, nx)).");
  maps_class
      .def_property_readonly(
          "flux", [](py::object self) { return image_view(self, self.cast<Maps&>().maps->flux); },
          "surface brightness per spaxel (FLUX)")
      .def_property_readonly(
          "vel", [](py::object self) { return image_view(self, self.cast<Maps&>().maps->velocity); },
          "line-of-sight velocity [km/s] (VEL)")
      .def_property_readonly(
          "sigma", [](py::object self) { return optional_view(self, self.cast<Maps&>().maps->dispersion); })
      .def_property_readonly(
          "flux_err", [](py::object self) { return optional_view(self, self.cast<Maps&>().maps->flux_err); })
      .def_property_readonly(
          "vel_err",
          [](py::object self) { return optional_view(self, self.cast<Maps&>().maps->velocity_err); })
      .def_property_readonly("binid",
                             [](py::object self) -> py::object {
                               twcore::MapSet& s = *self.cast<Maps&>().maps;
                               if (!s.bin_id) return py::none();
                               return py::array_t<int>(
                                   {static_cast<py::ssize_t>(s.ny()), static_cast<py::ssize_t>(s.nx())},
                                   s.bin_id->data(), self);
                             })
      .def_property_readonly(
          "valid",
          [](const Maps& self) {
            const twcore::MapSet& s = *self.maps;
            py::array_t<bool> v({s.ny(), s.nx()});
            auto w = v.mutable_unchecked<2>();
            for (int iy = 0; iy < s.ny(); ++iy)
              for (int ix = 0; ix < s.nx(); ++ix) w(iy, ix) = s.valid(ix, iy);
            return v;
          },
          "True where the spaxel is used (a copy)")
      .def_property_readonly(
          "losvd",
          [](py::object self) -> py::object {
            auto& c = self.cast<Maps&>().maps->losvd;
            if (!c) return py::none();
            return py::array_t<double>({c->nchan, c->ny, c->nx}, c->data.data(), self);
          },
          "LOSVD cube (nchan, ny, nx), or None")
      .def_property_readonly("shape",
                             [](const Maps& s) { return py::make_tuple(s.maps->ny(), s.maps->nx()); })
      .def_property_readonly("source", [](const Maps& s) { return s.source; })
      .def_property_readonly("n_bins", [](const Maps& s) { return s.maps->n_bins; })
      .def_property_readonly("flux_unit", [](const Maps& s) { return s.maps->flux_unit; })
      .def_property(
          "incl", [](const Maps& s) { return s.maps->geometry.incl_deg; },
          [](Maps& s, std::optional<double> v) { s.maps->geometry.incl_deg = v; },
          "assumed inclination [deg]")
      .def_property(
          "pa_disk", [](const Maps& s) { return s.maps->geometry.pa_disk_deg; },
          [](Maps& s, double v) { s.maps->geometry.pa_disk_deg = v; },
          "assumed disk PA on the grid [deg] from +Y_grid towards +X_grid (90: major axis on X_grid)")
      .def_property(
          "centre_pix",
          [](const Maps& s) {
            return py::make_tuple(s.maps->geometry.centre_x_pix, s.maps->geometry.centre_y_pix);
          },
          [](Maps& s, std::pair<double, double> c) {
            s.maps->geometry.centre_x_pix = c.first;
            s.maps->geometry.centre_y_pix = c.second;
          },
          "galaxy centre (x, y), 0-based pixels")
      .def_property_readonly("spaxel_arcsec", [](const Maps& s) { return s.maps->geometry.spaxel_arcsec; })
      .def_property_readonly("distance_mpc", [](const Maps& s) { return s.maps->geometry.distance_mpc; })
      .def_property_readonly("spaxel_kpc", [](const Maps& s) { return s.maps->geometry.spaxel_kpc(); })
      .def_property_readonly(
          "provenance",
          [](const Maps& s) {
            const twcore::Provenance& p = s.maps->provenance;
            py::dict d;
            d["phi_bar_deg"] = opt(p.phi_bar_deg);
            d["incl_deg"] = opt(p.incl_deg);
            d["pa_disk_deg"] = opt(p.pa_disk_deg);
            d["dpa_deg"] = opt(p.dpa_deg);
            d["seeing_fwhm_arcsec"] = opt(p.seeing_fwhm_arcsec);
            d["omega_true_kms_kpc"] = opt(p.omega_true_kms_kpc);
            d["n_particles"] = p.n_particles ? py::object(py::int_(*p.n_particles)) : py::object(py::none());
            return d;
          },
          "how the mock was made (None for real data)")
      .def_property_readonly(
          "survey",
          [](const Maps& s) -> py::object {
            if (!s.survey) return py::none();
            const twcore::SurveyMaps& r = *s.survey;
            py::dict d;
            d["layout"] = twcore::to_string(r.layout);
            d["description"] = r.description;
            d["centre_source"] = r.centre_source;
            d["sky_pa_deg"] = opt(r.sky_pa_deg);
            d["pa_source"] = r.pa_source;
            d["vsys_subtracted_kms"] = r.vsys_kms;
            d["vsys_source"] = r.vsys_source;
            d["distance_source"] = r.distance_source;
            d["redshift"] = opt(r.redshift);
            d["n_masked"] = r.n_masked;
            d["notes"] = r.notes;
            if (r.centre_sky)
              d["centre_sky_deg"] = py::make_tuple(r.centre_sky->ra_deg, r.centre_sky->dec_deg);
            return d;
          },
          "what read_maps resolved (layout, centre, PA, Vsys, distance and their sources)")
      .def(
          "to_fits",
          [](const Maps& s, const std::filesystem::path& path,
             std::optional<std::pair<double, double>> centre_sky, const std::string& layout) {
            const auto l = twcore::parse_enum<twcore::WriteLayout>(layout, "Maps.to_fits: layout");
            twcore::FitsWriteOptions o;
            if (centre_sky) o.centre_sky = twcore::SkyCoord{centre_sky->first, centre_sky->second};
            std::vector<std::filesystem::path> written;
            {
              py::gil_scoped_release release;
              if (l == twcore::WriteLayout::twmock) {
                twcore::write_maps(*s.maps, path, o);
                written = {path};
              } else {
                // The writers name the files from a stem (survey_write.hpp):
                // any of the layout's own names gives it back.
                std::string stem = path.string();
                for (const char* end : {".fits", "-MAPS", "_table", "_KIN_maps"})
                  if (stem.size() > std::strlen(end) &&
                      stem.compare(stem.size() - std::strlen(end), std::string::npos, end) == 0)
                    stem.resize(stem.size() - std::strlen(end));
                written = twcore::write_layout(*s.maps, stem, l, o);
              }
            }
            py::list out;
            for (const auto& p : written) out.append(p.string());
            return out;
          },
          py::arg("path"), py::arg("centre_sky") = py::none(), py::arg("layout") = "twmock",
          "Write the maps as twmock FITS (docs/FORMATS.md), or as a MaNGA DAP MAPS file (layout='manga_dap': "
          "PATH-MAPS.fits) or nGIST's PATH_table.fits + PATH_KIN_maps.fits (layout='gist'), PATH without its "
          "ending (docs/OUTPUTS.md, \"Maps in survey layouts\"); centre_sky=(ra, dec) [deg] adds a celestial "
          "WCS (the survey layouts need it). Returns the files written.")
      .def_static("_from_arrays", &from_arrays, py::arg("flux"), py::arg("vel"), py::arg("spaxel_arcsec"),
                  py::arg("distance_mpc"), py::arg("incl_deg"), py::arg("pa_disk_deg"), py::arg("centre_pix"),
                  py::arg("sigma"), py::arg("flux_err"), py::arg("vel_err"), py::arg("mask"),
                  py::arg("binid"));

  m.def(
      "_observe",
      [](const Snapshot& snap, const std::vector<std::string>& sets, int threads) {
        auto observed = std::make_shared<Observation>();
        // The snapshot's own keys too (snapshot.re_kpc: intrinsic sizes a field).
        observed->sets = snap.sets;
        observed->sets.insert(observed->sets.end(), sets.begin(), sets.end());
        observed->config = resolve_config(observed->sets, "twmock.observe");
        observed->particles = snap.particles;  // alive while released, and for the resamplings
        observed->truth = snap.truth;
        Maps out;
        out.source = "observe";
        {
          py::gil_scoped_release release;
          ThreadsGuard guard(threads);
          *out.maps = observe_view(*observed->particles, observed->config, snap.omega_true, observed->truth,
                                   &observed->bins, &observed->no_field, &observed->field);
        }
        out.observed = std::move(observed);
        return out;
      },
      py::arg("snapshot"), py::arg("sets"), py::arg("threads") = 0);
  m.def(
      "_bench_observe",
      [](const Snapshot& snap, const std::vector<std::string>& sets, int threads, int reps) {
        // The C++ cost of the views observe() makes, with no Python between
        // them: the least wall time of `reps` (tests/python/bench_python.py).
        const pipelines::RunConfig c = resolve_config(sets, "twmock.observe");
        py::gil_scoped_release release;
        ThreadsGuard guard(threads);
        double best = 1e300;
        for (int r = 0; r < reps; ++r) {
          const auto t0 = std::chrono::steady_clock::now();
          const twcore::MapSet maps = observe_view(*snap.particles, c, snap.omega_true, snap.truth);
          best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          if (maps.flux.empty()) best = -1.0;  // keeps the work observable
        }
        return best;
      },
      py::arg("snapshot"), py::arg("sets"), py::arg("threads"), py::arg("reps"));

  m.def(
      "_read_maps",
      [](const std::string& path, const py::kwargs& kw) {
        // Keyword arguments named as twcore::SurveyReadOptions (and its
        // FitsReadOptions) name their fields, but for the angles, named as the
        // config keys (incl, pa_disk; sky_pa: the sky PA of --pa).
        twcore::SurveyReadOptions o;
        const twcore::TwOptions tw = resolve_config({}, "twmock.read_maps").tw;
        o.vsys_tolerance_kms =
            std::min(std::fabs(tw.xc_vsys.vsys_min_kms), std::fabs(tw.xc_vsys.vsys_max_kms));
        twcore::FitsReadOptions& f = o.fits;
        const std::vector<std::string> names = {
            "layout",           "line",           "mask_bits",      "incl",
            "sky_pa",           "pa_disk",        "centre_sky",     "centre_pix",
            "spaxel_arcsec",    "distance_mpc",   "vsys_kms",       "vsys_tolerance_kms",
            "flux_ext",         "velocity_ext",   "dispersion_ext", "flux_err_ext",
            "velocity_err_ext", "mask_ext",       "binid_ext",      "cube_ext",
            "flux_plane",       "velocity_plane", "binid_plane",    "mask_plane",
            "errors_are_ivar"};
        for (const auto& item : kw) {
          const std::string k = py::str(item.first);
          const py::handle v = item.second;
          if (v.is_none()) continue;
          if (k == "layout") {
            const std::string s = v.cast<std::string>();
            if (s != "auto") o.layout = twcore::parse_layout(s, "layout");
          } else if (k == "line") {
            o.line = v.cast<std::string>();
          } else if (k == "mask_bits") {
            o.mask_bits = v.cast<std::vector<int>>();
          } else if (k == "incl") {
            o.incl_deg = v.cast<double>();
          } else if (k == "sky_pa") {
            o.sky_pa_deg = v.cast<double>();
          } else if (k == "pa_disk") {
            o.pa_disk_deg = v.cast<double>();
          } else if (k == "centre_sky") {
            const auto c = v.cast<std::pair<double, double>>();
            o.centre_sky = twcore::SkyCoord{c.first, c.second};
          } else if (k == "centre_pix") {
            const auto c = v.cast<std::pair<double, double>>();
            o.centre_pix = twcore::PixelPoint{c.first, c.second};
          } else if (k == "spaxel_arcsec") {
            o.spaxel_arcsec = v.cast<double>();
          } else if (k == "distance_mpc") {
            o.distance_mpc = v.cast<double>();
          } else if (k == "vsys_kms") {
            o.vsys_kms = v.cast<double>();
          } else if (k == "vsys_tolerance_kms") {
            o.vsys_tolerance_kms = v.cast<double>();
          } else if (k == "flux_ext") {
            f.flux_ext = v.cast<std::string>();
          } else if (k == "velocity_ext") {
            f.velocity_ext = v.cast<std::string>();
          } else if (k == "dispersion_ext") {
            f.dispersion_ext = v.cast<std::string>();
          } else if (k == "flux_err_ext") {
            f.flux_err_ext = v.cast<std::string>();
          } else if (k == "velocity_err_ext") {
            f.velocity_err_ext = v.cast<std::string>();
          } else if (k == "mask_ext") {
            f.mask_ext = v.cast<std::string>();
          } else if (k == "binid_ext") {
            f.binid_ext = v.cast<std::string>();
          } else if (k == "cube_ext") {
            f.cube_ext = v.cast<std::string>();
          } else if (k == "flux_plane") {
            f.flux_plane = v.cast<int>();
          } else if (k == "velocity_plane") {
            f.velocity_plane = v.cast<int>();
          } else if (k == "binid_plane") {
            f.binid_plane = v.cast<int>();
          } else if (k == "mask_plane") {
            f.mask_plane = v.cast<int>();
          } else if (k == "errors_are_ivar") {
            f.errors_are_ivar = v.cast<bool>();
          } else {
            throw twcore::ConfigError("twmock.read_maps: unknown keyword '" + k + "'" +
                                      pipelines::did_you_mean(k, names));
          }
        }
        // Extension names given without layout: the layout is `user`, as with
        // the command's --flux-ext and the other extension flags.
        for (const char* ext :
             {"flux_ext", "velocity_ext", "dispersion_ext", "flux_err_ext", "velocity_err_ext", "mask_ext",
              "binid_ext", "cube_ext", "flux_plane", "velocity_plane", "errors_are_ivar"}) {
          if (!kw.contains(ext) || kw[ext].is_none()) continue;
          if (o.layout && *o.layout != twcore::MapLayout::user)
            throw twcore::ConfigError(std::string("twmock.read_maps: ") + ext +
                                      " names a map of layout 'user'; layout '" +
                                      twcore::to_string(*o.layout) + "' knows its own extensions");
          o.layout = twcore::MapLayout::user;
        }
        Maps out;
        out.source = path;
        {
          py::gil_scoped_release release;
          out.survey = twcore::read_survey_maps(path, o);
        }
        *out.maps = std::move(out.survey->maps);
        out.survey->maps = twcore::MapSet{};
        return out;
      },
      py::arg("path"));
}

}  // namespace twmock_python
