#pragma once
// The bar on the sky, for choosing inner slits (paper Sect. 4.2) and for the
// weighted pattern speed of paper Eq. 8.
#include <optional>

#include "twcore/maps.hpp"
#include "twcore/slits.hpp"

namespace twcore {

// Largest |offset| of an inner slit: the extent perpendicular to the major
// axis of a bar of half-length a_bar at phi_bar (disk plane) seen at
// inclination i (conventions.hpp: sky Y = y cos i). The bar is an ellipse
// of semi-axes a_bar and b = a_bar (1 - ellipticity), whose extent in y is
// sqrt(a^2 sin^2 phi + b^2 cos^2 phi); ellipticity 1 is the thin bar,
// a_bar |sin phi_bar| cos i.
double projected_bar_extent_kpc(double bar_half_length_kpc, double phi_bar_deg, double incl_deg,
                                double ellipticity = 1.0);

// Bar angle in the disk plane (degrees, [0, 180)) measured from the maps: the
// phase of the m = 2 Fourier moment of the flux, deprojected with incl_deg
// (x = X, y = Y / cos i), inside disk radius r_max_kpc. Undefined (nullopt)
// at i >= 89.9 deg or with no flux inside.
std::optional<double> measure_phi_bar_deg(const MapSet& maps, double r_max_kpc, double incl_deg);

// An ellipse on the sky in slit coordinates (X along the assumed major axis),
// centred on the galaxy: semi-major axis a, ellipticity 1 - b/a, its major axis
// at angle_deg counterclockwise from the assumed disk major axis.
struct EllipseRegion {
  double semi_major_kpc = 8.0;
  double ellipticity = 0.47;
  double angle_deg = 0.0;
  bool contains(double x_kpc, double y_kpc) const;
};

// Paper Eq. 8: (F_in Omega_in + F_out Omega_out) / (F_in + F_out), with F_in and
// F_out the slit's flux inside and outside `region` (paper: the bar region and
// beyond it). An approximation: for the sum of two continuity-obeying
// populations the exact TW value weights by the slits' integrals of X Sigma_k
// (omega_mixture), not by flux.
std::optional<double> omega_weighted(const Slit& slit, const MapSet& maps, const EllipseRegion& region,
                                     double omega_in, double omega_out);

// The exact TW value on a slit crossing two populations with pattern speeds
// omega_1, omega_2 and slit integrals B_k = sum w X Sigma_k (about the same
// centre): (omega_1 B_1 + omega_2 B_2) / (B_1 + B_2). nullopt if B_1 + B_2 = 0.
std::optional<double> omega_mixture(double b_1, double omega_1, double b_2, double omega_2);

}  // namespace twcore
