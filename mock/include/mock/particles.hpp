#pragma once
// An in-memory particle set, structure of arrays. Storage is float (as
// snapshots are); every sum over particles is accumulated in double.
// Units: kpc, km/s, Msun, Gyr (readers convert on the way in).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mock {

struct ParticleSet {
  std::vector<float> x, y, z;      // kpc
  std::vector<float> vx, vy, vz;   // km/s
  std::vector<float> mass;         // Msun
  std::vector<std::uint8_t> type;  // Gadget particle type (0 gas, 1 DM, 2 disk, 3 bulge, 4 stars, 5 BH)
  // Optional stellar-population columns, each either empty (not known: no
  // cost) or of size() entries. The readers fill one only when every
  // selected particle has it (SnapshotInfo::age_source, metallicity_source
  // say from what, columns_note why not). Every operation here that
  // resizes, reorders or drops entries carries them.
  std::vector<float> age;          // Gyr: time since formation at the snapshot's time
  std::vector<float> metallicity;  // mass fraction of metals, Z (not in solar units)

  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }
  bool has_ages() const { return !age.empty(); }
  bool has_metallicities() const { return !metallicity.empty(); }

  // f(column) for every float column held: the seven always there, then the
  // optional ones that are not empty.
  template <class F>
  void for_each_float_column(F&& f) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &mass}) f(*v);
    if (has_ages()) f(age);
    if (has_metallicities()) f(metallicity);
  }

  void reserve(std::size_t n) {
    for_each_float_column([n](std::vector<float>& v) { v.reserve(n); });
    type.reserve(n);
  }
  // The optional columns held are resized too; resize(0) empties them.
  void resize(std::size_t n) {
    for_each_float_column([n](std::vector<float>& v) { v.resize(n); });
    type.resize(n);
  }
  // Without the optional columns: only for a set that holds none.
  void push_back(float px, float py, float pz, float pvx, float pvy, float pvz, float m, std::uint8_t t) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    vx.push_back(pvx);
    vy.push_back(pvy);
    vz.push_back(pvz);
    mass.push_back(m);
    type.push_back(t);
  }
  // Entry i of `from` appended with every column `from` holds (this set
  // holding the same optional columns, or none and being empty).
  void append_entry(const ParticleSet& from, std::size_t i) {
    push_back(from.x[i], from.y[i], from.z[i], from.vx[i], from.vy[i], from.vz[i], from.mass[i],
              from.type[i]);
    if (from.has_ages()) age.push_back(from.age[i]);
    if (from.has_metallicities()) metallicity.push_back(from.metallicity[i]);
  }
  // Entry `from` copied onto entry `to` (compacting a set in place).
  void copy_entry(std::size_t to, std::size_t from) {
    for_each_float_column([to, from](std::vector<float>& v) { v[to] = v[from]; });
    type[to] = type[from];
  }
};

}  // namespace mock
