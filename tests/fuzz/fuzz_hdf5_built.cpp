// libFuzzer target: HDF5 snapshots built from the fuzz bytes with libhdf5
// (every header attribute and dataset of docs/SNAPSHOTS.md present or not,
// of any type, count, rank, shape, storage and value), then read. This
// reaches the reader's own logic, which raw bytes rarely get past libhdf5's
// parser to. Expected rejections are twcore::Error; anything else is a finding.
#include <hdf5.h>

#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "mock/snapshot_io.hpp"
#include "twcore/error.hpp"

namespace {

// Native types an attribute or dataset may have.
hid_t pick_type(fuzz::Bytes& b) {
  switch (b.below(7)) {
    case 0:
      return H5T_NATIVE_UINT;
    case 1:
      return H5T_NATIVE_INT;
    case 2:
      return H5T_NATIVE_ULLONG;
    case 3:
      return H5T_NATIVE_FLOAT;
    case 4:
      return H5T_NATIVE_UCHAR;
    case 5:
      return H5T_NATIVE_LLONG;
    default:
      return H5T_NATIVE_DOUBLE;
  }
}

// Values as doubles; HDF5 converts them to the chosen type (clamping).
std::vector<double> values(fuzz::Bytes& b, std::size_t n) {
  std::vector<double> v(n);
  for (auto& x : v) x = b.flag() ? static_cast<double>(b.below(400)) : b.number();
  return v;
}

void attribute(hid_t obj, const char* name, fuzz::Bytes& b) {
  if (!b.flag()) return;
  const hid_t type = pick_type(b);
  const hsize_t n = b.flag() ? 6 : b.below(9);
  const hid_t space = n == 1 && b.flag() ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    const std::vector<double> v = values(b, n ? n : 1);
    H5Awrite(a, H5T_NATIVE_DOUBLE, v.data());
    H5Aclose(a);
  }
  H5Sclose(space);
}

void dataset(hid_t group, const char* name, int cols, fuzz::Bytes& b) {
  if (!b.flag() && !b.flag()) return;  // present 3 times in 4
  const int rank = b.below(8) == 0 ? static_cast<int>(b.below(5)) : (cols == 1 ? 1 : 2);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  hsize_t total = 1;
  for (int k = 0; k < rank; ++k) {
    dims[k] = k == 1 && b.flag() ? static_cast<hsize_t>(cols) : b.below(40);
    total *= dims[k];
  }
  // Sometimes a claim far beyond what is stored (chunked, nothing written).
  const bool huge = rank > 0 && b.below(8) == 0;
  if (huge) dims[0] = hsize_t{1} << b.below(40);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (huge || b.flag()) {
    std::vector<hsize_t> chunk(dims.size(), 1);
    for (std::size_t k = 0; k < chunk.size(); ++k) chunk[k] = dims[k] ? std::min<hsize_t>(dims[k], 16) : 1;
    if (rank > 0) H5Pset_chunk(dcpl, rank, chunk.data());
    if (rank > 0 && b.flag()) H5Pset_deflate(dcpl, 1);
  }
  const hid_t space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims.data(), nullptr);
  const hid_t d = H5Dcreate2(group, name, pick_type(b), space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (d >= 0) {
    if (!huge && total <= 4096 && b.flag()) {
      const std::vector<double> v = values(b, total ? total : 1);
      H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    }
    for (const char* a : {"to_cgs", "h_scaling", "a_scaling"}) attribute(d, a, b);
    H5Dclose(d);
  }
  H5Sclose(space);
  H5Pclose(dcpl);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  fuzz::Bytes b(data, size);
  const auto path = fuzz::input_file(nullptr, 0, b.flag() ? "snap.0.hdf5" : "snap.hdf5");
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) return 0;
  const bool in_parameters = b.below(4) == 0;
  if (b.below(8) != 0) {
    const hid_t h = H5Gcreate2(f, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (const char* a : {"NumPart_ThisFile", "NumPart_Total", "NumPart_Total_HighWord", "MassTable",
                          "NumFilesPerSnapshot", "Time", "Redshift", "HubbleParam", "Scale-factor",
                          "UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s"})
      attribute(h, a, b);
    H5Gclose(h);
  }
  if (in_parameters) {
    const hid_t p = H5Gcreate2(f, "Parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (const char* a : {"HubbleParam", "UnitLength_in_cm", "UnitMass_in_g"}) attribute(p, a, b);
    H5Gclose(p);
  }
  if (b.below(8) == 0) {
    const hid_t u = H5Gcreate2(f, "Units", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (const char* a : {"Unit length in cgs (U_L)", "Unit mass in cgs (U_M)", "Unit time in cgs (U_t)"})
      attribute(u, a, b);
    H5Gclose(u);
  }
  for (int t = 0; t < 6; ++t) {
    if (b.below(3) != 0 && t != 2) continue;
    const std::string name = "PartType" + std::to_string(t);
    const hid_t g = H5Gcreate2(f, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    dataset(g, "Coordinates", 3, b);
    dataset(g, "Velocities", 3, b);
    dataset(g, "Masses", 1, b);
    H5Gclose(g);
  }
  H5Fclose(f);

  mock::SnapshotReadOptions o;
  o.chunk_particles = 1 + b.below(64);
  o.divide_by_h = b.flag();
  o.comoving_to_physical = b.flag();
  if (b.flag()) o.types = {static_cast<int>(b.below(6))};
  try {
    (void)mock::read_snapshot(path, o);
  } catch (const twcore::Error&) {
  }
  return 0;
}
