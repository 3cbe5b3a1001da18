#include "twcore/bar_region.hpp"

#include <cmath>

#include "twcore/conventions.hpp"
#include "twcore/units.hpp"

namespace twcore {

double projected_bar_extent_kpc(double bar_half_length_kpc, double phi_bar_deg, double incl_deg,
                                double ellipticity) {
  const double phi = units::deg_to_rad(phi_bar_deg);
  const double a = bar_half_length_kpc, b = bar_half_length_kpc * (1.0 - ellipticity);
  return std::hypot(a * std::sin(phi), b * std::cos(phi)) * std::cos(units::deg_to_rad(incl_deg));
}

std::optional<double> measure_phi_bar_deg(const MapSet& maps, double r_max_kpc, double incl_deg) {
  if (!(incl_deg < 89.9)) return std::nullopt;
  const auto& g = maps.geometry;
  const double spk = g.spaxel_kpc();
  const double angle = major_axis_angle_rad(g.pa_disk_deg);
  const double cos_i = std::cos(units::deg_to_rad(incl_deg));
  double c2 = 0.0, s2 = 0.0, total = 0.0;
  for (int iy = 0; iy < maps.ny(); ++iy) {
    for (int ix = 0; ix < maps.nx(); ++ix) {
      if (!maps.valid(ix, iy)) continue;
      const SkyPoint p = grid_to_disk_axes((ix - g.centre_x_pix) * spk, (iy - g.centre_y_pix) * spk, angle);
      const double x = p.x, y = p.y / cos_i;
      const double r2 = x * x + y * y;
      if (r2 > r_max_kpc * r_max_kpc || r2 == 0.0) continue;
      const double f = maps.flux(ix, iy);
      // cos 2theta = (x^2 - y^2) / r^2, sin 2theta = 2 x y / r^2.
      c2 += f * (x * x - y * y) / r2;
      s2 += f * 2.0 * x * y / r2;
      total += f;
    }
  }
  if (!(total > 0.0) || (c2 == 0.0 && s2 == 0.0)) return std::nullopt;
  double phi = 0.5 * units::rad_to_deg(std::atan2(s2, c2));
  if (phi < 0.0) phi += 180.0;
  return phi;
}

bool EllipseRegion::contains(double x_kpc, double y_kpc) const {
  const double a = units::deg_to_rad(angle_deg);
  const double u = std::cos(a) * x_kpc + std::sin(a) * y_kpc;
  const double v = -std::sin(a) * x_kpc + std::cos(a) * y_kpc;
  const double b = semi_major_kpc * (1.0 - ellipticity);
  if (!(semi_major_kpc > 0.0) || !(b > 0.0)) return false;
  return (u / semi_major_kpc) * (u / semi_major_kpc) + (v / b) * (v / b) <= 1.0;
}

std::optional<double> omega_weighted(const Slit& slit, const MapSet& maps, const EllipseRegion& region,
                                     double omega_in, double omega_out) {
  double f_in = 0.0, f_out = 0.0;
  const double* f = maps.flux.data();
  for (const SlitCell& cell : slit.cells) {
    const double wf = cell.weight * f[cell.index];
    (region.contains(cell.x_kpc, cell.y_kpc) ? f_in : f_out) += wf;
  }
  if (!(f_in + f_out != 0.0)) return std::nullopt;
  return (f_in * omega_in + f_out * omega_out) / (f_in + f_out);
}

std::optional<double> omega_mixture(double b_1, double omega_1, double b_2, double omega_2) {
  const double b = b_1 + b_2;
  if (!(std::fabs(b) > 1.0e-300)) return std::nullopt;
  return (omega_1 * b_1 + omega_2 * b_2) / b;
}

}  // namespace twcore
