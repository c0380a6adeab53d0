#include "gear/daniels_orifice.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "gear/validate.hpp"

namespace taxi::gear {
namespace {
constexpr double kQuarterPi = std::numbers::pi / 4.0;
double correlation(double a, double beta) { return a * beta * beta - 0.4813 * beta + 0.8448; }
}  // namespace

DanielsOrifice::DanielsOrifice(DanielsOrificeGeometry g, DischargeModel d) : g_(std::move(g)), d_(d) {
  using detail::require;
  using detail::require_positive;
  require_positive(g_.oil_density_kg_m3, "orifice.oil_density_kg_m3");
  require_positive(g_.lower_chamber_diameter_m, "orifice.lower_chamber_diameter_m");
  require_positive(g_.piston_shaft_diameter_m, "orifice.piston_shaft_diameter_m");
  require(g_.piston_shaft_diameter_m < g_.lower_chamber_diameter_m, "orifice.piston_shaft_diameter_m",
          "must be smaller than lower_chamber_diameter_m");
  require_positive(g_.orifice_plate_diameter_m, "orifice.orifice_plate_diameter_m");
  require(g_.pin_stroke_m.size() == g_.pin_diameter_m.size() && !g_.pin_stroke_m.empty(), "orifice.pin",
          "needs as many diameters as strokes, at least one");
  for (size_t i = 0; i < g_.pin_stroke_m.size(); ++i) {
    require(std::isfinite(g_.pin_stroke_m[i]), "orifice.pin.stroke_m", "must be finite");
    if (i > 0)
      require(g_.pin_stroke_m[i] > g_.pin_stroke_m[i - 1], "orifice.pin.stroke_m",
              "must be strictly increasing (table is not monotonic at entry " + std::to_string(i + 1) + ")");
    require(std::isfinite(g_.pin_diameter_m[i]) && g_.pin_diameter_m[i] >= 0.0 &&
                g_.pin_diameter_m[i] < g_.orifice_plate_diameter_m,
            "orifice.pin.diameter_m", "must be >= 0 and smaller than orifice_plate_diameter_m");
  }
  require(g_.snubber_holes > 0, "orifice.snubber_holes", "must be a positive count");
  require_positive(g_.snubber_diameter_compression_m, "orifice.snubber_diameter_compression_m");
  require_positive(g_.snubber_diameter_extension_m, "orifice.snubber_diameter_extension_m");
  require_positive(g_.annulus_diameter_factor, "orifice.annulus_diameter_factor");
  for (double m : {d_.multiplier_main_compression, d_.multiplier_main_extension, d_.multiplier_snubber_compression,
                   d_.multiplier_snubber_extension})
    require_positive(m, "orifice.discharge.multiplier");
  if (d_.constant)
    require(d_.constant_value > 0.0 && d_.constant_value <= 1.0, "orifice.discharge_coefficient", "must be in (0, 1]");
}

double DanielsOrifice::pin_diameter_m(double s) const {
  const auto& x = g_.pin_stroke_m;
  const auto& dpin = g_.pin_diameter_m;
  if (s <= x.front()) return dpin.front();
  if (s >= x.back()) return dpin.back();
  const auto it = std::upper_bound(x.begin(), x.end(), s);
  const size_t i = static_cast<size_t>(it - x.begin()) - 1;
  return dpin[i] + (dpin[i + 1] - dpin[i]) * (s - x[i]) / (x[i + 1] - x[i]);
}

double DanielsOrifice::main_orifice_area_m2(double s) const {
  const double dp = pin_diameter_m(s);
  return kQuarterPi * (g_.orifice_plate_diameter_m * g_.orifice_plate_diameter_m - dp * dp);
}

DanielsOrifice::Coefficients DanielsOrifice::coefficients(double s) const {
  const double rho = g_.oil_density_kg_m3;
  const double d_l = g_.lower_chamber_diameter_m;
  const double a_l = kQuarterPi * d_l * d_l;                                                        // AL
  const double a_ann = a_l - kQuarterPi * g_.piston_shaft_diameter_m * g_.piston_shaft_diameter_m;  // annulus A_R
  const double a_pis = a_l - a_ann;                                                                 // shaft area
  const double a_o = main_orifice_area_m2(s);
  const double n = g_.snubber_holes;
  // Flow constant E = A C_d sqrt(2 / (ρ (1 − β⁴))) (eq. 2.9 lumped, p. 18).
  const auto flow = [rho](double area, double cd, double beta) {
    return area * cd * std::sqrt(2.0 / (rho * (1.0 - std::pow(beta, 4))));
  };
  const double d_o = g_.annulus_diameter_factor * std::sqrt(a_o / kQuarterPi);
  const double beta_o = d_o / d_l;
  const double cd_main = d_.constant ? d_.constant_value : correlation(d_.main_beta2_coefficient, beta_o);
  const double e1 = flow(a_o, d_.multiplier_main_compression * cd_main, beta_o);
  const double e3 = flow(a_o, d_.multiplier_main_extension * cd_main, beta_o);
  const double d_sc = g_.snubber_diameter_compression_m, d_se = g_.snubber_diameter_extension_m;
  const double a_sc = n * kQuarterPi * d_sc * d_sc, a_se = n * kQuarterPi * d_se * d_se;
  const double beta_c = d_sc / d_l;
  const double d_r = std::sqrt(a_ann / (n * kQuarterPi));  // annulus shared among the holes
  const double beta_e = d_se / d_r;
  const double cd_sc = d_.constant ? d_.constant_value : correlation(0.8, beta_c);
  const double cd_se = d_.constant ? d_.constant_value : correlation(0.8, beta_e);
  const double e2 = flow(a_sc, d_.multiplier_snubber_compression * cd_sc, beta_c);
  const double e4 = flow(a_se, d_.multiplier_snubber_extension * cd_se, beta_e);
  // Daniels' code COEFF (notes §2.4), with AS = annulus, AR = total snubber area, ALS = shaft.
  const double m1 = std::pow(a_pis / e1, 2), m2 = std::pow(a_ann / e2, 2);
  const double m3 = std::pow(a_pis / e3, 2), m4 = std::pow(a_ann / e4, 2);
  Coefficients c{};
  c.c1 = (m1 - m2) * a_ann - m1 * (a_l - a_o);
  c.c2 = (m2 - m1) * (a_ann - a_sc) + m1 * (a_l - a_sc);
  c.c3 = m3 * (a_l - a_o) + (m4 - m3) * a_ann;
  c.c4 = (m3 - m4) * (a_ann - a_se) - m3 * (a_l - a_se);
  return c;
}

double DanielsOrifice::force_N(double s, double v) const {
  const Coefficients c = coefficients(s);
  return -(v >= 0.0 ? c.c1 : c.c3) * v * v;
}

Tangent DanielsOrifice::tangent(double s, double v) const {
  const Coefficients c = coefficients(s);
  const double k = -(v >= 0.0 ? c.c1 : c.c3);
  // ∂F/∂s through the pin (finite difference over a small stroke step; the pin table is
  // piecewise linear) and ∂F/∂ṡ = 2 k ṡ.
  const double h = 1e-6;
  const double dk = (-(v >= 0.0 ? coefficients(s + h).c1 : coefficients(s + h).c3) -
                     -(v >= 0.0 ? coefficients(s - h).c1 : coefficients(s - h).c3)) /
                    (2.0 * h);
  return {dk * v * v, 2.0 * k * v};
}

std::string DanielsOrifice::describe() const {
  std::ostringstream o;
  o << "Daniels orifice: plate " << g_.orifice_plate_diameter_m << " m, pin table of " << g_.pin_stroke_m.size()
    << " points, " << g_.snubber_holes << " snubber holes";
  return o.str();
}

}  // namespace taxi::gear
