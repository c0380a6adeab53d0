#include "gear/tyre_spring.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "gear/validate.hpp"

namespace taxi::gear {

PolynomialTyreSpring::PolynomialTyreSpring(std::vector<double> a, double d_max) : a_(std::move(a)), d_max_(d_max) {
  detail::require(a_.size() >= 2, "tyre.force_n_of_deflection_m", "needs at least a linear term");
  for (double c : a_) detail::require(std::isfinite(c), "tyre.force_n_of_deflection_m", "coefficients must be finite");
  detail::require(a_[0] >= 0.0, "tyre.force_n_of_deflection_m", "the constant term (force at contact) must be >= 0");
  detail::require(d_max_ > 0.0, "tyre.max_fit_deflection_m", "must be positive");
  detail::require(dpoly(0.0) > 0.0, "tyre.force_n_of_deflection_m",
                  "the stiffness at zero deflection (linear coefficient) must be positive");
}
double PolynomialTyreSpring::poly(double d) const {
  double acc = 0.0;
  for (auto it = a_.rbegin(); it != a_.rend(); ++it) acc = acc * d + *it;
  return acc;
}
double PolynomialTyreSpring::dpoly(double d) const {
  double acc = 0.0;
  for (size_t k = a_.size(); k-- > 1;) acc = acc * d + static_cast<double>(k) * a_[k];
  return acc;
}
double PolynomialTyreSpring::force_N(double d) const {
  if (d <= d_max_) return poly(d);
  return poly(d_max_) + dpoly(d_max_) * (d - d_max_);
}
double PolynomialTyreSpring::potential_energy_J(double d) const {
  const double x = std::min(d, d_max_);
  double acc = 0.0;
  for (size_t k = a_.size(); k-- > 0;) acc = acc * x + a_[k] / static_cast<double>(k + 1);
  acc *= x;
  if (d <= d_max_) return acc;
  const double e = d - d_max_;
  return acc + poly(d_max_) * e + 0.5 * dpoly(d_max_) * e * e;
}
double PolynomialTyreSpring::slope_N_per_m(double d) const { return dpoly(std::min(d, d_max_)); }
std::string PolynomialTyreSpring::describe() const {
  std::ostringstream o;
  o << "polynomial tyre";
  for (size_t k = 0; k < a_.size(); ++k) o << (k ? " + " : " ") << a_[k] << "*d^" << k;
  if (std::isfinite(d_max_)) o << ", linear beyond " << d_max_ << " m";
  return o.str();
}

PiecewiseLinearTyreSpring::PiecewiseLinearTyreSpring(std::vector<TyreSegment> segments) : s_(std::move(segments)) {
  detail::require(!s_.empty(), "tyre.segments", "needs at least one segment");
  detail::require(s_.front().from_m == 0.0, "tyre.segments", "the first segment must start at from_m = 0");
  for (size_t i = 0; i < s_.size(); ++i) {
    detail::require(std::isfinite(s_[i].slope_N_per_m) && s_[i].slope_N_per_m > 0.0,
                    "tyre.segments[" + std::to_string(i + 1) + "].slope_n_per_m", "must be positive");
    detail::require(std::isfinite(s_[i].intercept_N), "tyre.segments[" + std::to_string(i + 1) + "].intercept_n",
                    "must be finite");
    if (i > 0)
      detail::require(s_[i].from_m > s_[i - 1].from_m, "tyre.segments[" + std::to_string(i + 1) + "].from_m",
                      "must be strictly increasing (segments are not monotonic)");
  }
}
const TyreSegment& PiecewiseLinearTyreSpring::segment(double d) const {
  size_t i = 0;
  while (i + 1 < s_.size() && d >= s_[i + 1].from_m) ++i;
  return s_[i];
}
double PiecewiseLinearTyreSpring::force_N(double d) const {
  const auto& g = segment(d);
  return g.slope_N_per_m * d + g.intercept_N;
}
double PiecewiseLinearTyreSpring::slope_N_per_m(double d) const { return segment(d).slope_N_per_m; }
std::string PiecewiseLinearTyreSpring::describe() const {
  return "piecewise-linear tyre, " + std::to_string(s_.size()) + " segments";
}

PowerLawTyreSpring::PowerLawTyreSpring(double a, double b) : a_(a), b_(b) {
  detail::require_positive(a_, "tyre.power_law.coefficient");
  detail::require(std::isfinite(b_) && b_ >= 1.0, "tyre.power_law.exponent", "must be >= 1");
}
double PowerLawTyreSpring::potential_energy_J(double d) const {
  return d > 0.0 ? a_ * std::pow(d, b_ + 1.0) / (b_ + 1.0) : 0.0;
}
double PowerLawTyreSpring::force_N(double d) const { return d > 0.0 ? a_ * std::pow(d, b_) : 0.0; }
double PowerLawTyreSpring::slope_N_per_m(double d) const {
  return d > 0.0 ? a_ * b_ * std::pow(d, b_ - 1.0) : (b_ == 1.0 ? a_ : 0.0);
}
std::string PowerLawTyreSpring::describe() const {
  std::ostringstream o;
  o << "power-law tyre " << a_ << "*d^" << b_;
  return o.str();
}

HardenedTyreSpring::HardenedTyreSpring(std::shared_ptr<const TyreSpring> base, double d0, double h)
    : base_(std::move(base)), d0_(d0), h_(h) {
  detail::require(base_ != nullptr, "tyre.hardening", "needs a base tyre law");
  detail::require(std::isfinite(d0_) && d0_ > 0.0, "tyre.hardening.deflection_m", "must be positive");
  detail::require(std::isfinite(h_) && h_ >= 0.0, "tyre.hardening.coefficient_n_per_m2", "must be >= 0");
}
double HardenedTyreSpring::force_N(double d) const {
  const double e = d - d0_;
  return base_->force_N(d) + h_ * e * e;
}
double HardenedTyreSpring::slope_N_per_m(double d) const { return base_->slope_N_per_m(d) + 2.0 * h_ * (d - d0_); }
double HardenedTyreSpring::potential_energy_J(double d) const {
  const double e = d - d0_;
  return base_->potential_energy_J(d) + h_ * (e * e * e + d0_ * d0_ * d0_) / 3.0;
}
std::string HardenedTyreSpring::describe() const {
  std::ostringstream o;
  o << base_->describe() << " + " << h_ << "*(d - " << d0_ << ")^2";
  return o.str();
}

std::vector<double> parse_tyre_polynomial(const std::string& text) {
  // Terms of the form  [sign] coefficient [* d [^ power]]  joined by + or -.
  std::vector<double> coeffs;
  std::string compact;
  for (char ch : text)
    if (!std::isspace(static_cast<unsigned char>(ch))) compact += ch;
  if (compact.empty()) throw std::invalid_argument("tyre polynomial is empty");
  size_t pos = 0;
  while (pos < compact.size()) {
    const size_t start = pos;
    double sign = 1.0;
    if (compact[pos] == '+' || compact[pos] == '-') {
      sign = compact[pos] == '-' ? -1.0 : 1.0;
      ++pos;
    }
    // A term ends at the next + or - that is not part of an exponent (e.g. 1e-5).
    size_t end = pos;
    while (end < compact.size()) {
      const char ch = compact[end];
      if ((ch == '+' || ch == '-') && end > pos && !(compact[end - 1] == 'e' || compact[end - 1] == 'E')) break;
      ++end;
    }
    const std::string term = compact.substr(pos, end - pos);
    const std::string shown = compact.substr(start, end - start);
    size_t used = 0;
    double coefficient = 0.0;
    try {
      coefficient = std::stod(term, &used);
    } catch (const std::exception&) {
      throw std::invalid_argument("tyre polynomial: term '" + shown + "' does not start with a number");
    }
    const std::string rest = term.substr(used);
    int power = -1;
    if (rest.empty()) {
      power = 0;
    } else if (rest == "*d") {
      power = 1;
    } else if (rest.rfind("*d^", 0) == 0) {
      try {
        size_t used_p = 0;
        power = std::stoi(rest.substr(3), &used_p);
        if (used_p != rest.size() - 3) power = -1;
      } catch (const std::exception&) {
        power = -1;
      }
    }
    if (power < 0 || power > 9)
      throw std::invalid_argument("tyre polynomial: term '" + shown +
                                  "' is not of the form c, c*d or c*d^k with 0 <= k <= 9");
    if (coeffs.size() < static_cast<size_t>(power) + 1) coeffs.resize(static_cast<size_t>(power) + 1, 0.0);
    coeffs[static_cast<size_t>(power)] += sign * coefficient;
    pos = end;
  }
  if (coeffs.size() < 2) coeffs.resize(2, 0.0);
  return coeffs;
}

}  // namespace taxi::gear
