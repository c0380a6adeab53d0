#include "gear/gas_spring.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "gear/describing_function.hpp"
#include "gear/validate.hpp"

namespace taxi::gear {

PolytropicGasSpring::PolytropicGasSpring(double area, GasChamber stage1, double n_c, double n_e, double stroke_max,
                                         bool has_stage2, GasChamber stage2)
    : area_(area), s1_(stage1), s2_(stage2), two_stage_(has_stage2), n_c_(n_c), n_e_(n_e) {
  detail::require_positive(area_, "gas.piston_area_m2");
  detail::require_positive(s1_.p0_Pa, "gas.p0_pa");
  detail::require_positive(s1_.v0_m3, "gas.v0_m3");
  detail::require_positive(n_c_, "gas.polytropic_n");
  detail::require_positive(n_e_, "gas.polytropic_n_extension");
  detail::require_positive(stroke_max, "strut.stroke_max_m");
  if (two_stage_) {
    detail::require_positive(s2_.p0_Pa, "gas.stage2.p0_pa");
    detail::require_positive(s2_.v0_m3, "gas.stage2.v0_m3");
    detail::require(s2_.p0_Pa > s1_.p0_Pa, "gas.stage2.p0_pa",
                    "must exceed the first stage's p0_pa (the second chamber joins later)");
    detail::require(s1_.v0_m3 + s2_.v0_m3 > area_ * stroke_max, "gas.stage2.v0_m3",
                    "gas volume of both stages must exceed piston_area_m2 * stroke_max_m");
  } else {
    detail::require(s1_.v0_m3 > area_ * stroke_max, "gas.v0_m3",
                    "must exceed piston_area_m2 * stroke_max_m = " + std::to_string(area_ * stroke_max) +
                        " m3 (the gas volume would vanish before full stroke)");
  }
}

PolytropicGasSpring PolytropicGasSpring::daniels(double area, double p_si, double x_si, double gamma, double x_max,
                                                 double stroke_max) {
  detail::require_positive(p_si, "gas.p_si_pa");
  detail::require_positive(x_si, "gas.x_si_m");
  detail::require_positive(x_max, "gas.x_max_m");
  detail::require_positive(gamma, "gas.gamma");
  // Gas column proportional to the remaining stroke: V = A (X_max − s), so V0 = A X_max and the
  // charge state (X_si, P_si) fixes p0 = P_si (X_si / X_max)^γ.
  return PolytropicGasSpring(area, {p_si * std::pow(x_si / x_max, gamma), area * x_max}, gamma, gamma, stroke_max);
}

double PolytropicGasSpring::stage2_stroke_m(double n) const {
  if (!two_stage_) return std::numeric_limits<double>::infinity();
  // p01 (V01/(V01 − A s))^n = p02
  return (s1_.v0_m3 - s1_.v0_m3 * std::pow(s1_.p0_Pa / s2_.p0_Pa, 1.0 / n)) / area_;
}

double PolytropicGasSpring::volume_with_n(double s, double n) const {
  if (two_stage_ && s > stage2_stroke_m(n)) return s1_.v0_m3 + s2_.v0_m3 - area_ * s;
  return s1_.v0_m3 - area_ * s;
}

double PolytropicGasSpring::pressure_with_n(double s, double n) const {
  const double volume = volume_with_n(s, n);
  if (volume <= 0.0) return std::numeric_limits<double>::infinity();
  if (two_stage_ && s > stage2_stroke_m(n)) {
    const double mass_like =
        std::pow(s1_.p0_Pa, 1.0 / n) * s1_.v0_m3 + std::pow(s2_.p0_Pa, 1.0 / n) * s2_.v0_m3;  // Σ p_i^{1/n} V_i
    return std::pow(mass_like / volume, n);
  }
  return s1_.p0_Pa * std::pow(s1_.v0_m3 / volume, n);
}

double PolytropicGasSpring::pressure_Pa(double s, double v) const { return pressure_with_n(s, v >= 0.0 ? n_c_ : n_e_); }
double PolytropicGasSpring::force_N(double s, double v) const { return area_ * pressure_Pa(s, v); }

Tangent PolytropicGasSpring::tangent(double s, double v) const {
  const double n = v >= 0.0 ? n_c_ : n_e_;
  return {n * pressure_with_n(s, n) * area_ * area_ / volume_with_n(s, n), 0.0};
}

Tangent PolytropicGasSpring::describing_function(double s0, double amplitude, double omega) const {
  if (n_c_ != n_e_) return StrutElement::describing_function(s0, amplitude, omega);
  return {first_harmonic_elastic([this](double s) { return area_ * pressure_with_n(s, n_c_); }, s0, amplitude), 0.0};
}

double PolytropicGasSpring::equivalent_damping_N_s_per_m(double, double) const { return 0.0; }

double PolytropicGasSpring::elastic_force_N(double s) const { return area_ * pressure_with_n(s, n_c_); }
double PolytropicGasSpring::potential_energy_J(double s) const {
  // Work of compression −∫ p dV along p V^n = C from volume v_from to v_to.
  const auto work = [](double c, double n, double v_from, double v_to) {
    if (std::abs(n - 1.0) < 1e-12) return c * std::log(v_from / v_to);
    return c * (std::pow(v_to, 1.0 - n) - std::pow(v_from, 1.0 - n)) / (n - 1.0);
  };
  const double n = n_c_;
  const double c1 = s1_.p0_Pa * std::pow(s1_.v0_m3, n);
  const double s2 = stage2_stroke_m(n);
  if (!two_stage_ || s <= s2) return work(c1, n, s1_.v0_m3, s1_.v0_m3 - area_ * s);
  const double mass_like = std::pow(s1_.p0_Pa, 1.0 / n) * s1_.v0_m3 + std::pow(s2_.p0_Pa, 1.0 / n) * s2_.v0_m3;
  const double total = s1_.v0_m3 + s2_.v0_m3;
  return work(c1, n, s1_.v0_m3, s1_.v0_m3 - area_ * s2) +
         work(std::pow(mass_like, n), n, total - area_ * s2, total - area_ * s);
}
std::string PolytropicGasSpring::describe() const {
  std::ostringstream o;
  o << "polytropic gas spring A=" << area_ << " m2, p0=" << s1_.p0_Pa << " Pa, V0=" << s1_.v0_m3 << " m3, n=" << n_c_;
  if (n_e_ != n_c_) o << " (extension " << n_e_ << ")";
  if (two_stage_) o << ", stage 2 p0=" << s2_.p0_Pa << " Pa, V0=" << s2_.v0_m3 << " m3";
  return o.str();
}

}  // namespace taxi::gear
