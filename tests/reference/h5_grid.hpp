#pragma once
// Writes a 2D reference solution as HDF5 (C API): cell-centred x (N_x), y (N_y) and fields of
// shape (N_y, N_x), with the run's provenance as root attributes. Written to PATH.tmp and renamed,
// so a reader never sees a half-written file.
#include <hdf5.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "reference/fv_grid_2d.hpp"

namespace vpmhd::reference2d {

struct H5Attrs {
  std::string scene, limiter;
  double gamma = 0, B0 = 0, cfl = 0, p_floor = 0, eta = 0;
  int resolution = 0;
};

namespace h5_detail {

inline void ok(herr_t r, const std::string& path, const std::string& what) {
  if (r < 0) throw std::runtime_error(path + ": HDF5: cannot " + what);
}

inline void dataset(hid_t f, const char* name, int rank, const hsize_t* dims, const double* v,
                    const std::string& path) {
  const hid_t sp = H5Screate_simple(rank, dims, nullptr);
  const hid_t d = H5Dcreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t w = d < 0 ? -1 : H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
  if (d >= 0) H5Dclose(d);
  H5Sclose(sp);
  ok(w, path, std::string("write dataset ") + name);
}

inline void attr(hid_t f, const char* name, hid_t ftype, hid_t mtype, const void* v, const std::string& path) {
  const hid_t sp = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t w = a < 0 ? -1 : H5Awrite(a, mtype, v);
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  ok(w, path, std::string("write attribute ") + name);
}

inline void attr(hid_t f, const char* name, double v, const std::string& p) {
  attr(f, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, p);
}
inline void attr(hid_t f, const char* name, long long v, const std::string& p) {
  attr(f, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &v, p);
}
inline void attr(hid_t f, const char* name, const std::string& v, const std::string& p) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, v.size() + 1);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  attr(f, name, t, t, v.c_str(), p);
  H5Tclose(t);
}

}  // namespace h5_detail

inline void write_h5(const std::string& path, const Grid2D& g, const H5Attrs& a) {
  using namespace h5_detail;
  const std::string tmp = path + ".tmp";
  const hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(tmp + ": HDF5: cannot create the file");
  try {
    std::vector<double> x(g.nx), y(g.ny), v(static_cast<std::size_t>(g.nx) * g.ny);
    for (int i = 0; i < g.nx; ++i) x[i] = g.xc(i);
    for (int j = 0; j < g.ny; ++j) y[j] = g.yc(j);
    const hsize_t nx = g.nx, ny = g.ny, dims[2] = {ny, nx};
    dataset(f, "x", 1, &nx, x.data(), tmp);
    dataset(f, "y", 1, &ny, y.data(), tmp);
    const std::pair<const char*, double Prim::*> fields[] = {
        {"rho", &Prim::rho}, {"P", &Prim::P},   {"vx", &Prim::vx}, {"vy", &Prim::vy},
        {"vz", &Prim::vz},   {"Bx", &Prim::Bx}, {"By", &Prim::By}, {"Bz", &Prim::Bz}};
    for (const auto& [name, m] : fields) {
      for (std::size_t c = 0; c < v.size(); ++c) v[c] = to_prim(g.U[c], g.gamma).*m;
      dataset(f, name, 2, dims, v.data(), tmp);
    }
    const double divb = max_div_b(g), bmax = max_abs_b(g);
    attr(f, "time", g.t, tmp);
    attr(f, "scene", a.scene, tmp);
    attr(f, "gamma", a.gamma, tmp);
    attr(f, "resolution", static_cast<long long>(a.resolution), tmp);
    attr(f, "nx", static_cast<long long>(g.nx), tmp);
    attr(f, "ny", static_cast<long long>(g.ny), tmp);
    attr(f, "Lx", g.nx * g.dx, tmp);
    attr(f, "Ly", g.ny * g.dy, tmp);
    attr(f, "steps", static_cast<long long>(g.steps), tmp);
    attr(f, "hll_fallbacks", static_cast<long long>(g.hll_fallbacks), tmp);
    attr(f, "max_divB", divb, tmp);  // max |div B| over cells, GS05 eq. (7)
    attr(f, "max_divB_relative", bmax > 0 ? divb * std::min(g.dx, g.dy) / bmax : 0.0, tmp);
    attr(f, "B0", a.B0, tmp);
    attr(f, "cfl", a.cfl, tmp);
    attr(f, "p_floor", a.p_floor, tmp);
    attr(f, "eta", a.eta, tmp);
    attr(f, "floor_resets", static_cast<long long>(g.floor_resets), tmp);
    attr(f, "first_order_cells", static_cast<long long>(g.first_order_cells), tmp);
    attr(f, "limiter", a.limiter, tmp);
    attr(f, "method", std::string("VL2 + PLM (primitive) + HLLD + CT-contact"), tmp);
  } catch (...) {
    H5Fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  if (H5Fclose(f) < 0 || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot finish writing (close or rename of " + tmp + ")");
}

}  // namespace vpmhd::reference2d
