#pragma once
#include "gear/strut_element.hpp"

namespace taxi::gear {

// Milwitzky-Cook orifice: F = ρ A_h³ ṡ|ṡ| / (2 C_d² A_o²), A_o the compression area for ṡ > 0,
// the extension area for ṡ < 0 (constant areas and discharge coefficient).
class OrificeDamper final : public StrutElement {
 public:
  OrificeDamper(double oil_density_kg_m3, double hydraulic_area_m2, double discharge_coefficient,
                double area_compression_m2, double area_extension_m2);
  [[nodiscard]] double force_N(double s, double v) const override;
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  // ṡ = V cos θ: c_eq = (4/(3π)) (k_c + k_e) V with V = ωX; no stiffness.
  [[nodiscard]] Tangent describing_function(double s0, double x, double omega) const override;
  [[nodiscard]] double equivalent_damping_N_s_per_m(double s, double V) const override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] double coefficient_compression() const { return k_compression_; }
  [[nodiscard]] double coefficient_extension() const { return k_extension_; }

 private:
  double k_compression_, k_extension_;  // N s²/m²
};

}  // namespace taxi::gear
