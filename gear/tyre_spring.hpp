#pragma once
// Static force-deflection laws of a tyre, P(d) for deflection d > 0 (m, compression).
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace taxi::gear {

class TyreSpring {
 public:
  virtual ~TyreSpring() = default;
  [[nodiscard]] virtual double force_N(double d) const = 0;
  [[nodiscard]] virtual double slope_N_per_m(double d) const = 0;
  [[nodiscard]] virtual std::string describe() const = 0;
  // ∫₀^d P(d') dd' (J) in closed form, or NaN when the law has none (the time integrator then
  // integrates the spring power P ḋ as a quadrature).
  [[nodiscard]] virtual double potential_energy_J(double /*d*/) const {
    return std::numeric_limits<double>::quiet_NaN();
  }
};

// P(d) = Σ_k a_k d^k (k from 0: a constant term is the force at first contact, as in Daniels'
// fit), used up to max_fit_deflection_m and extrapolated linearly beyond with the slope there
// (Daniels' cubic softens beyond its fitted range, which is unphysical).
class PolynomialTyreSpring final : public TyreSpring {
 public:
  PolynomialTyreSpring(std::vector<double> coefficients_from_d0,
                       double max_fit_deflection_m = std::numeric_limits<double>::infinity());
  [[nodiscard]] double force_N(double d) const override;
  [[nodiscard]] double slope_N_per_m(double d) const override;
  [[nodiscard]] std::string describe() const override;
  // Σ a_k d^{k+1}/(k+1) up to max_fit_deflection_m, then the linear extrapolation's integral.
  [[nodiscard]] double potential_energy_J(double d) const override;
  [[nodiscard]] const std::vector<double>& coefficients() const { return a_; }
  [[nodiscard]] double max_fit_deflection_m() const { return d_max_; }

 private:
  [[nodiscard]] double poly(double d) const;
  [[nodiscard]] double dpoly(double d) const;
  std::vector<double> a_;
  double d_max_;
};

// Batill's segmented tyre: F = a_i d + b_i on [from_i, from_{i+1}), first segment from 0.
struct TyreSegment {
  double from_m = 0.0, slope_N_per_m = 0.0, intercept_N = 0.0;
};
class PiecewiseLinearTyreSpring final : public TyreSpring {
 public:
  explicit PiecewiseLinearTyreSpring(std::vector<TyreSegment> segments);
  [[nodiscard]] double force_N(double d) const override;
  [[nodiscard]] double slope_N_per_m(double d) const override;
  [[nodiscard]] std::string describe() const override;

 private:
  [[nodiscard]] const TyreSegment& segment(double d) const;
  std::vector<TyreSegment> s_;
};

// F = a d^b (Batill's "exponential" tyre), b ≥ 1 so the slope stays finite at contact.
class PowerLawTyreSpring final : public TyreSpring {
 public:
  PowerLawTyreSpring(double coefficient, double exponent);
  [[nodiscard]] double force_N(double d) const override;
  [[nodiscard]] double slope_N_per_m(double d) const override;
  [[nodiscard]] std::string describe() const override;
  // a d^{b+1} / (b + 1)
  [[nodiscard]] double potential_energy_J(double d) const override;

 private:
  double a_, b_;
};

// A tyre law with a hardening term about a reference deflection d0 (the static one),
//   P(d) = P_base(d) + h (d − d0)²   (d > 0, h ≥ 0),
// which leaves the force and the tangent at d0 as they are (the static state and the
// small-amplitude dynamics about it unchanged) and adds the curvature 2h there. The term is the
// quadratic of the polynomial tyres (c₂ d² with c₁ moved to keep the tangent) written about d0,
// two-sided like it, so the same data give the same h whatever the base law; at first contact it
// leaves the force h d0² (a polynomial's constant term does the same). The case key is
// tyre.hardening (cases/README.md).
class HardenedTyreSpring final : public TyreSpring {
 public:
  HardenedTyreSpring(std::shared_ptr<const TyreSpring> base, double reference_deflection_m,
                     double coefficient_N_per_m2);
  [[nodiscard]] double force_N(double d) const override;
  [[nodiscard]] double slope_N_per_m(double d) const override;
  [[nodiscard]] std::string describe() const override;
  // The base law's energy (NaN when it has none) + h ((d − d0)³ + d0³) / 3.
  [[nodiscard]] double potential_energy_J(double d) const override;
  [[nodiscard]] const TyreSpring& base() const { return *base_; }
  [[nodiscard]] double reference_deflection_m() const { return d0_; }
  [[nodiscard]] double coefficient_N_per_m2() const { return h_; }

 private:
  std::shared_ptr<const TyreSpring> base_;
  double d0_, h_;
};

// Parses "5.0e5*d + 3.0e6*d^2" (the gear.json notation; a bare number is the constant term)
// into coefficients from d^0. Throws std::invalid_argument naming the offending term.
std::vector<double> parse_tyre_polynomial(const std::string& text);

}  // namespace taxi::gear
