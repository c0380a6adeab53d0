#include "gear/orifice.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "gear/validate.hpp"

namespace taxi::gear {

OrificeDamper::OrificeDamper(double rho, double area_h, double cd, double area_c, double area_e) {
  detail::require_positive(rho, "orifice.oil_density_kg_m3");
  detail::require_positive(area_h, "orifice.hydraulic_area_m2");
  detail::require(std::isfinite(cd) && cd > 0.0 && cd <= 1.0, "orifice.discharge_coefficient",
                  "must be in (0, 1], got " + std::to_string(cd));
  detail::require_positive(area_c, "orifice.orifice_area_compression_m2");
  detail::require_positive(area_e, "orifice.orifice_area_extension_m2");
  // k = ρ A_h³ / (2 C_d² A_o²), so F = k ṡ|ṡ|.
  k_compression_ = rho * area_h * area_h * area_h / (2.0 * cd * cd * area_c * area_c);
  k_extension_ = rho * area_h * area_h * area_h / (2.0 * cd * cd * area_e * area_e);
}
double OrificeDamper::force_N(double, double v) const {
  return (v >= 0.0 ? k_compression_ : k_extension_) * v * std::abs(v);
}
Tangent OrificeDamper::tangent(double, double v) const {
  return {0.0, 2.0 * (v >= 0.0 ? k_compression_ : k_extension_) * std::abs(v)};
}
// ṡ = V cos θ: (1/π)∫F cos θ dθ = (1/π)(k_c + k_e) V² ∫_{−π/2}^{π/2} cos³θ dθ = (4/(3π))(k_c + k_e)V².
double OrificeDamper::equivalent_damping_N_s_per_m(double, double V) const {
  return 4.0 / (3.0 * std::numbers::pi) * (k_compression_ + k_extension_) * std::abs(V);
}
Tangent OrificeDamper::describing_function(double s0, double x, double omega) const {
  return {0.0, equivalent_damping_N_s_per_m(s0, omega * x)};
}
std::string OrificeDamper::describe() const {
  std::ostringstream o;
  o << "orifice k_c=" << k_compression_ << " N s2/m2, k_e=" << k_extension_ << " N s2/m2";
  return o.str();
}

}  // namespace taxi::gear
