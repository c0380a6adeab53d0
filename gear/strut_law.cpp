#include "gear/strut_law.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace taxi::gear {
namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
}  // namespace

double StrutElement::equivalent_damping_N_s_per_m(double stroke_m,
                                                  double /*rate_amplitude_m_per_s*/) const {
  return tangent(stroke_m, 0.0).damping_N_s_per_m;
}

LinearSpringDamper::LinearSpringDamper(double preload_N, double stiffness_N_per_m,
                                       double damping_N_s_per_m)
    : preload_N_(preload_N), k_(stiffness_N_per_m), c_(damping_N_s_per_m) {
  require(std::isfinite(preload_N), "linear strut: preload_n must be finite");
  require(std::isfinite(k_) && k_ >= 0.0, "linear strut: stiffness_n_per_m must be >= 0");
  require(std::isfinite(c_) && c_ >= 0.0, "linear strut: damping_n_s_per_m must be >= 0");
}
double LinearSpringDamper::force_N(double s, double v) const { return preload_N_ + k_ * s + c_ * v; }
Tangent LinearSpringDamper::tangent(double, double) const { return {k_, c_}; }
std::string LinearSpringDamper::describe() const {
  std::ostringstream o;
  o << "linear spring-damper F0=" << preload_N_ << " N, k=" << k_ << " N/m, c=" << c_ << " N s/m";
  return o.str();
}

PolytropicGasSpring::PolytropicGasSpring(double piston_area_m2, double p0_Pa, double v0_m3,
                                         double polytropic_n, double stroke_max_m)
    : area_(piston_area_m2), p0_(p0_Pa), v0_(v0_m3), n_(polytropic_n) {
  require(positive(area_), "gas spring: piston_area_m2 must be positive");
  require(positive(p0_), "gas spring: p0_pa must be positive");
  require(positive(v0_), "gas spring: v0_m3 must be positive");
  require(positive(n_), "gas spring: polytropic_n must be positive");
  require(positive(stroke_max_m), "gas spring: stroke_max_m must be positive");
  require(v0_ > area_ * stroke_max_m,
          "gas spring: v0_m3 must exceed piston_area_m2 * stroke_max_m (gas volume at full "
          "stroke would be <= 0)");
}
// F = A p0 (V0 / (V0 − A s))^n
double PolytropicGasSpring::force_N(double s, double) const {
  const double volume = v0_ - area_ * s;
  if (volume <= 0.0) return std::numeric_limits<double>::infinity();
  return area_ * p0_ * std::pow(v0_ / volume, n_);
}
// dF/ds = n p A² / V
Tangent PolytropicGasSpring::tangent(double s, double) const {
  const double volume = v0_ - area_ * s;
  const double p = p0_ * std::pow(v0_ / volume, n_);
  return {n_ * p * area_ * area_ / volume, 0.0};
}
std::string PolytropicGasSpring::describe() const {
  std::ostringstream o;
  o << "polytropic gas spring A=" << area_ << " m2, p0=" << p0_ << " Pa, V0=" << v0_
    << " m3, n=" << n_;
  return o.str();
}

OrificeDamper::OrificeDamper(double rho, double area_h, double cd, double area_c, double area_e) {
  require(positive(rho), "orifice: oil_density_kg_m3 must be positive");
  require(positive(area_h), "orifice: hydraulic_area_m2 must be positive");
  require(positive(cd) && cd <= 1.0, "orifice: discharge_coefficient must be in (0, 1]");
  require(positive(area_c), "orifice: orifice_area_compression_m2 must be positive");
  require(positive(area_e), "orifice: orifice_area_extension_m2 must be positive");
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
// ṡ = V sin θ: the first Fourier sine coefficient of F is
// (1/π)∫ F sin θ dθ = (1/π)(k_c + k_e) V² ∫_0^π sin³θ dθ = (4/(3π)) (k_c + k_e) V², so c_eq = that / V.
double OrificeDamper::equivalent_damping_N_s_per_m(double, double V) const {
  return 4.0 / (3.0 * std::numbers::pi) * (k_compression_ + k_extension_) * std::abs(V);
}
std::string OrificeDamper::describe() const {
  std::ostringstream o;
  o << "orifice k_c=" << k_compression_ << " N s2/m2, k_e=" << k_extension_ << " N s2/m2";
  return o.str();
}

StrutLaw::StrutLaw(std::vector<std::shared_ptr<const StrutElement>> elements, double stroke_max_m)
    : elements_(std::move(elements)), stroke_max_m_(stroke_max_m) {
  require(!elements_.empty(), "strut: at least one element (gas, orifice, linear) is needed");
  require(positive(stroke_max_m), "strut: stroke_max_m must be positive");
}
double StrutLaw::force_N(double s, double v) const {
  double f = 0.0;
  for (const auto& e : elements_) f += e->force_N(s, v);
  return f;
}
Tangent StrutLaw::tangent(double s, double v) const {
  Tangent t;
  for (const auto& e : elements_) {
    const Tangent te = e->tangent(s, v);
    t.stiffness_N_per_m += te.stiffness_N_per_m;
    t.damping_N_s_per_m += te.damping_N_s_per_m;
  }
  return t;
}
double StrutLaw::equivalent_damping_N_s_per_m(double s, double rate_amp) const {
  double c = 0.0;
  for (const auto& e : elements_) c += e->equivalent_damping_N_s_per_m(s, rate_amp);
  return c;
}

}  // namespace taxi::gear
