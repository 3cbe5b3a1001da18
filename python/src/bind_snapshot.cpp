// twmock.Snapshot: read_snapshot, make_galaxy, from_arrays, and the disk
// frame (centring, prograde spin, bar along +x) as methods. The particle
// arrays are numpy views of the set (no copy); arrays given by Python are
// converted once into the set's float columns, as a file reader does.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <optional>
#include <type_traits>

#include "array_args.hpp"
#include "mock/particle_order.hpp"
#include "mock/response_model.hpp"
#include "mock/snapshot_io.hpp"
#include "mock/snapshot_prepare.hpp"
#include "mock/snapshot_tools.hpp"
#include "module.hpp"
#include "snapshot.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"

namespace twmock_python {

namespace {

// The disk frame with one half of mock::to_disk_frame switched off, as
// snapshot.centre: false or snapshot.align_bar: false make it.
void to_frame(mock::ParticleSet& p, bool recentre, bool align_bar) {
  mock::DiskFrameOptions o;
  o.recentre = recentre;
  o.align_bar = align_bar;
  mock::to_disk_frame(p, o);
}

// Column k of an (n, 3) array, or a 1-D array of n values, into `out`;
// strided reads, so views need no intermediate copy. A finite value beyond
// float32's range (stored as inf) is refused here, where it is still known.
template <class T>
void copy_column(const py::array& a, int column, std::vector<float>& out, std::size_t n,
                 const std::string& name) {
  const auto* base = static_cast<const char*>(a.data());
  const py::ssize_t s0 = a.strides(0);
  const py::ssize_t s1 = a.ndim() == 2 ? a.strides(1) : 0;
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const T v = *reinterpret_cast<const T*>(base + static_cast<py::ssize_t>(i) * s0 + column * s1);
    out[i] = static_cast<float>(v);
    if (std::isfinite(v) && !std::isfinite(out[i]))
      throw twcore::ConfigError("Snapshot.from_arrays: " + name + ": value " + twcore::format_number(v) +
                                " (particle " + std::to_string(i) +
                                ") is beyond float32's range (particles are stored as float32)");
  }
}

// Native float32 and float64 are read in place; any other real dtype
// (integers, float16, long double, a swapped byte order) through numpy's
// cast to float64 (array_args.hpp).
void fill_column(const py::array& a, int column, std::vector<float>& out, std::size_t n,
                 const std::string& name) {
  const char kind = a.dtype().kind();
  const bool native = a.dtype().attr("isnative").cast<bool>();
  if (native && kind == 'f' && a.itemsize() == 4) return copy_column<float>(a, column, out, n, name);
  if (native && kind == 'f' && a.itemsize() == 8) return copy_column<double>(a, column, out, n, name);
  copy_column<double>(as_float64(a, "Snapshot.from_arrays: " + name), column, out, n, name);
}

// Every value finite and the masses >= 0, as the file readers require (one
// line naming the array, the value and the particle).
void check_particles(const mock::ParticleSet& p) {
  const char* names[] = {"pos[:, 0]", "pos[:, 1]", "pos[:, 2]", "vel[:, 0]",
                         "vel[:, 1]", "vel[:, 2]", "mass"};
  const std::vector<float>* cols[] = {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.mass};
  for (int k = 0; k < 7; ++k) {
    const std::vector<float>& v = *cols[k];
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i]))
        throw twcore::ConfigError(std::string("Snapshot.from_arrays: ") + names[k] + ": non-finite value " +
                                  std::to_string(v[i]) + " (particle " + std::to_string(i) + ")");
      if (k == 6 && v[i] < 0.0f)
        throw twcore::ConfigError("Snapshot.from_arrays: mass: negative mass " + std::to_string(v[i]) +
                                  " (particle " + std::to_string(i) + ")");
    }
  }
}

// A Gadget type 0-5, or a ValueError naming the particle (-1: one for all).
template <class T>
std::uint8_t gadget_type(T v, py::ssize_t particle) {
  bool negative = false;
  if constexpr (std::is_signed_v<T>) negative = v < 0;
  if (negative || v > 5)
    throw twcore::ConfigError(
        "Snapshot.from_arrays: type = " + std::to_string(v) +
        (particle >= 0 ? " (particle " + std::to_string(particle) + ")" : std::string()) +
        ": expected a Gadget type 0 to 5");
  return static_cast<std::uint8_t>(v);
}

// The arrays are read here, with the GIL held: no other Python thread can
// resize, free or write them while they are copied into the set's columns,
// and nothing of them is kept (observe() reads the copy).
Snapshot from_arrays(const py::object& pos_obj, const py::object& vel_obj, const py::object& mass_obj,
                     const py::object& type_obj) {
  const std::string ctx = "Snapshot.from_arrays: ";
  const py::array pos = checked_array(pos_obj, ctx + "pos", Values::real);
  const py::array vel = checked_array(vel_obj, ctx + "vel", Values::real);
  for (const auto& [a, name] : {std::pair{pos, "pos"}, std::pair{vel, "vel"}}) {
    if (a.ndim() != 2 || a.shape(1) != 3)
      throw twcore::ConfigError(ctx + name + " has shape " + shape_text(a) + ": expected (N, 3) (kpc, km/s)");
  }
  const auto n = static_cast<std::size_t>(pos.shape(0));
  if (static_cast<std::size_t>(vel.shape(0)) != n)
    throw twcore::ConfigError(ctx + "vel has " + std::to_string(vel.shape(0)) + " rows but pos has " +
                              std::to_string(n));
  if (n == 0) throw twcore::ConfigError(ctx + "no particles (pos has 0 rows)");
  // Seven float columns and a type byte per particle.
  check_fits_in_memory(static_cast<double>(n) * (7.0 * sizeof(float) + 1.0), ctx + "pos",
                       std::to_string(n) + " particles");
  const py::array m = checked_array(mass_obj, ctx + "mass", Values::real);
  if (m.ndim() > 1 || (m.ndim() == 1 && static_cast<std::size_t>(m.shape(0)) != n))
    throw twcore::ConfigError(ctx + "mass has shape " + shape_text(m) + ": expected (" + std::to_string(n) +
                              ",) or one number (Msun)");
  std::optional<py::array> type;  // (a default py::array is an empty float64 array, not "none")
  if (!type_obj.is_none()) {
    type = checked_array(type_obj, ctx + "type", Values::integers);
    const py::array& t = *type;
    if (t.ndim() > 1 || (t.ndim() == 1 && static_cast<std::size_t>(t.shape(0)) != n))
      throw twcore::ConfigError(ctx + "type has shape " + shape_text(t) + ": expected (" + std::to_string(n) +
                                ",) or one Gadget type 0 to 5");
  }
  Snapshot s;
  s.source = "arrays";
  mock::ParticleSet& p = *s.particles;
  std::vector<float>* pc[] = {&p.x, &p.y, &p.z};
  std::vector<float>* vc[] = {&p.vx, &p.vy, &p.vz};
  for (int k = 0; k < 3; ++k) {
    const std::string col = "[:, " + std::to_string(k) + "]";
    fill_column(pos, k, *pc[k], n, "pos" + col);
    fill_column(vel, k, *vc[k], n, "vel" + col);
  }
  if (m.ndim() == 0) {
    const py::array_t<double> d = as_float64(m, ctx + "mass");
    std::vector<float> one;
    copy_column<double>(py::array_t<double>(d).reshape({1}), 0, one, 1, "mass");  // float32 range checked
    p.mass.assign(n, one[0]);
  } else {
    fill_column(m, 0, p.mass, n, "mass");
  }
  if (!type) {
    p.type.assign(n, 4);  // stars
  } else {
    const py::array& t = *type;
    // Integers only (checked_array), read as int64, or as uint64 when they
    // are (a cast would wrap those above 2^63): each value is exact.
    auto fill = [&](auto zero) {
      using T = decltype(zero);
      const auto ti = py::array_t<T, py::array::forcecast>::ensure(t);
      if (t.ndim() == 0) {
        p.type.assign(n, gadget_type(*ti.data(), -1));
      } else {
        const auto r = ti.template unchecked<1>();
        p.type.resize(n);
        for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(n); ++i) p.type[i] = gadget_type(r(i), i);
      }
    };
    if (t.dtype().kind() == 'u')
      fill(0ULL);
    else
      fill(0LL);
  }
  check_particles(p);
  s.truth = pipelines::memoized_truth(pipelines::RunConfig{}, s.particles);
  return s;
}

// A read-only numpy view of one column of the snapshot's particle set; the
// view owns a reference to that set, so it stays valid whatever happens to
// the Snapshot (a frame change works on a copy: see change_frame()).
template <class T>
py::array particle_view(const Snapshot& s, const std::vector<T>& column) {
  auto* owner = new std::shared_ptr<const mock::ParticleSet>(s.particles);
  py::capsule keep(owner, [](void* p) { delete static_cast<std::shared_ptr<const mock::ParticleSet>*>(p); });
  py::array a = py::array_t<T>({static_cast<py::ssize_t>(column.size())},
                               {static_cast<py::ssize_t>(sizeof(T))}, column.data(), keep);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// A frame change "in place" as Python sees it: made on a copy of the
// particles with the GIL released, swapped in when done. What shares the old
// set (Maps made by observe(), which keep the particles for the error bars'
// resamplings; column views; an observe() running in another thread) keeps
// reading it unchanged, so nothing is ever moved under a reader.
template <class F>
void change_frame(Snapshot& s, F&& change) {
  auto copy = std::make_shared<mock::ParticleSet>(*s.particles);
  {
    py::gil_scoped_release release;
    change(*copy);
  }
  s.particles = std::move(copy);
}

py::dict vec3(const mock::Vec3& v) {
  py::dict d;
  d["x"] = v.x;
  d["y"] = v.y;
  d["z"] = v.z;
  return d;
}

}  // namespace

void bind_snapshot(py::module_& m) {
  py::class_<Snapshot> snap(m, "Snapshot", "A particle set in kpc, km/s, Msun (float columns).");
  auto column = [](auto member) {
    return [member](const Snapshot& s) { return particle_view(s, (*s.particles).*member); };
  };
  snap.def_property_readonly("x", column(&mock::ParticleSet::x), "kpc (a read-only view, no copy)")
      .def_property_readonly("y", column(&mock::ParticleSet::y), "kpc")
      .def_property_readonly("z", column(&mock::ParticleSet::z), "kpc")
      .def_property_readonly("vx", column(&mock::ParticleSet::vx), "km/s")
      .def_property_readonly("vy", column(&mock::ParticleSet::vy), "km/s")
      .def_property_readonly("vz", column(&mock::ParticleSet::vz), "km/s")
      .def_property_readonly("mass", column(&mock::ParticleSet::mass), "Msun")
      .def_property_readonly("type", column(&mock::ParticleSet::type), "Gadget particle type")
      // The optional columns the reader found (mock::ParticleSet): None when absent.
      .def_property_readonly(
          "ages",
          [](const Snapshot& s) -> py::object {
            return s.particles->has_ages() ? py::object(particle_view(s, s.particles->age)) : py::none();
          },
          "Gyr since formation at the snapshot's time (read-only view), None when the file has none")
      .def_property_readonly(
          "metallicities",
          [](const Snapshot& s) -> py::object {
            return s.particles->has_metallicities() ? py::object(particle_view(s, s.particles->metallicity))
                                                    : py::none();
          },
          "metal mass fraction Z (read-only view), None when the file has none")
      .def("__len__", [](const Snapshot& s) { return s.particles->size(); })
      .def_readwrite("omega_true", &Snapshot::omega_true, "true pattern speed [km/s/kpc], None when unknown")
      .def_readonly("source", &Snapshot::source)
      .def_readonly("notes", &Snapshot::notes)
      .def_static(
          "_from_arrays",
          [](const py::object& pos, const py::object& vel, const py::object& mass, const py::object& type) {
            return from_arrays(pos, vel, mass, type);
          },
          py::arg("pos"), py::arg("vel"), py::arg("mass"), py::arg("type") = py::none())
      .def(
          "to_disk_frame",
          [](Snapshot& s) {
            mock::DiskFrameReport r;
            change_frame(s, [&r](mock::ParticleSet& p) { r = mock::to_disk_frame(p); });
            py::dict d;
            d["centre_kpc"] = vec3(r.centre);
            d["velocity_kms"] = vec3(r.velocity);
            d["flipped"] = r.flipped;
            d["bar_radius_kpc"] = r.bar_radius_kpc;
            d["rotation_deg"] = r.rotation_rad * 180.0 / M_PI;
            return d;
          },
          "Centre (shrinking spheres), make prograde and align the bar with +x, in place.")
      .def(
          "centre",
          [](Snapshot& s) { change_frame(s, [](mock::ParticleSet& p) { to_frame(p, true, false); }); },
          "Centre on the particles and make the disk prograde, in place (snapshot.centre without align_bar).")
      .def(
          "align_bar",
          [](Snapshot& s) { change_frame(s, [](mock::ParticleSet& p) { to_frame(p, false, true); }); },
          "Rotate about z so that the bar lies along +x, in place (snapshot.align_bar without centre).")
      .def(
          "write_hdf5",
          [](const Snapshot& s, const std::filesystem::path& path) {
            py::gil_scoped_release release;
            mock::write_snapshot_hdf5(*s.particles, path);
          },
          py::arg("path"), "Write a Gadget-style HDF5 snapshot (what twmock make-galaxy writes).");

  m.def(
      "_read_snapshot",
      [](const std::vector<std::string>& sets, int threads) {
        const pipelines::RunConfig c = resolve_config(sets, "twmock.read_snapshot");
        Snapshot s;
        s.source = c.snapshot.path;
        s.omega_true = c.snapshot.omega_true;
        s.sets = sets;
        s.truth = pipelines::memoized_truth(c, s.particles);
        {
          py::gil_scoped_release release;
          ThreadsGuard guard(threads);
          mock::PreparedSnapshot prepared =
              mock::prepare_snapshot(c.snapshot.path, c.snapshot.read, c.snapshot.frame);  // the campaign's
          if (!prepared.info.selection_note.empty()) s.notes.push_back(prepared.info.selection_note);
          *s.particles = std::move(prepared.particles);
        }
        return s;
      },
      py::arg("sets"), py::arg("threads") = 0);
  m.def(
      "_make_galaxy",
      [](const std::vector<std::string>& sets, int threads) {
        const pipelines::RunConfig c = resolve_config(sets, "twmock.make_galaxy");  // model.validate("model")
        Snapshot s;
        s.source = "model";
        s.omega_true = c.model.omega_bar_kms_kpc;
        s.sets = sets;
        s.truth = pipelines::memoized_truth(c, s.particles);
        py::gil_scoped_release release;
        ThreadsGuard guard(threads);
        *s.particles = mock::sample_builtin_galaxy(c.model);  // already in the disk frame
        mock::sort_for_locality(*s.particles);
        return s;
      },
      py::arg("sets"), py::arg("threads") = 0);
}

}  // namespace twmock_python
