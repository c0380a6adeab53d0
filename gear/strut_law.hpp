#pragma once
// Force laws of a shock strut along its axis. Stroke s is compression from full extension (m),
// rate ṡ its time derivative; the force is positive in compression (pushes wheel and airframe
// apart). A strut is the sum of its elements (gas spring, orifice, linear spring/damper, ...),
// so new laws plug in without touching the airframe or the solvers.
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace taxi::gear {

// Tangent of a force law at an operating point: ∂F/∂s and ∂F/∂ṡ.
struct Tangent {
  double stiffness_N_per_m = 0.0;
  double damping_N_s_per_m = 0.0;
};

class StrutElement {
 public:
  virtual ~StrutElement() = default;
  [[nodiscard]] virtual double force_N(double stroke_m, double rate_m_per_s) const = 0;
  [[nodiscard]] virtual Tangent tangent(double stroke_m, double rate_m_per_s) const = 0;
  // Equivalent linear damping for a harmonic stroke-rate amplitude (first-harmonic balance of
  // the dissipative part); equals the tangent damping for a linear element.
  [[nodiscard]] virtual double equivalent_damping_N_s_per_m(double stroke_m,
                                                            double rate_amplitude_m_per_s) const;
  [[nodiscard]] virtual std::string describe() const = 0;
};

// F = F_0 + k s + c ṡ: a linear spring with preload and a viscous damper.
class LinearSpringDamper final : public StrutElement {
 public:
  LinearSpringDamper(double preload_N, double stiffness_N_per_m, double damping_N_s_per_m);
  [[nodiscard]] double force_N(double s, double v) const override;
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  [[nodiscard]] std::string describe() const override;

 private:
  double preload_N_, k_, c_;
};

// Polytropic gas spring on the piston (gas) area A: F = A p0 (V0 / (V0 − A s))^n.
class PolytropicGasSpring final : public StrutElement {
 public:
  PolytropicGasSpring(double piston_area_m2, double p0_Pa, double v0_m3, double polytropic_n,
                      double stroke_max_m);
  [[nodiscard]] double force_N(double s, double v) const override;
  // dF/ds = n p A² / (V0 − A s)
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  [[nodiscard]] std::string describe() const override;

 private:
  double area_, p0_, v0_, n_;
};

// Milwitzky-Cook orifice: F = ρ A_h³ ṡ|ṡ| / (2 C_d² A_o²), A_o the compression area for ṡ > 0,
// the extension area for ṡ < 0.
class OrificeDamper final : public StrutElement {
 public:
  OrificeDamper(double oil_density_kg_m3, double hydraulic_area_m2, double discharge_coefficient,
                double area_compression_m2, double area_extension_m2);
  [[nodiscard]] double force_N(double s, double v) const override;
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  // First harmonic of F for ṡ = V sin ωt: c_eq = (4/(3π)) (k_c + k_e) V, k = ρA_h³/(2C_d²A_o²).
  [[nodiscard]] double equivalent_damping_N_s_per_m(double s, double V) const override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] double coefficient_compression() const { return k_compression_; }
  [[nodiscard]] double coefficient_extension() const { return k_extension_; }

 private:
  double k_compression_, k_extension_;  // N s²/m²
};

class StrutLaw {
 public:
  StrutLaw() = default;
  explicit StrutLaw(std::vector<std::shared_ptr<const StrutElement>> elements,
                    double stroke_max_m);
  [[nodiscard]] double force_N(double stroke_m, double rate_m_per_s) const;
  [[nodiscard]] Tangent tangent(double stroke_m, double rate_m_per_s) const;
  [[nodiscard]] double equivalent_damping_N_s_per_m(double stroke_m, double rate_amp) const;
  [[nodiscard]] double stroke_max_m() const { return stroke_max_m_; }
  [[nodiscard]] const std::vector<std::shared_ptr<const StrutElement>>& elements() const {
    return elements_;
  }

 private:
  std::vector<std::shared_ptr<const StrutElement>> elements_;
  double stroke_max_m_ = 0.0;
};

}  // namespace taxi::gear
