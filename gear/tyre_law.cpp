#include "gear/tyre_law.hpp"

#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace taxi::gear {

TyreLaw::TyreLaw(std::vector<double> coefficients, double damping_N_s_per_m)
    : coefficients_(std::move(coefficients)), damping_(damping_N_s_per_m) {
  if (coefficients_.empty()) throw std::invalid_argument("tyre: force law has no terms");
  for (double c : coefficients_)
    if (!std::isfinite(c)) throw std::invalid_argument("tyre: coefficient is not finite");
  if (!(coefficients_[0] > 0.0))
    throw std::invalid_argument("tyre: the linear coefficient (stiffness at zero deflection) "
                                "must be positive");
  if (!std::isfinite(damping_) || damping_ < 0.0)
    throw std::invalid_argument("tyre: damping_n_s_per_m must be >= 0");
}

double TyreLaw::spring_N(double d) const {
  // Horner on P(d) = d (k1 + d (k2 + d (k3 + ...)))
  double acc = 0.0;
  for (auto it = coefficients_.rbegin(); it != coefficients_.rend(); ++it) acc = acc * d + *it;
  return acc * d;
}
double TyreLaw::spring_slope_N_per_m(double d) const {
  double acc = 0.0;
  for (size_t k = coefficients_.size(); k-- > 0;)
    acc = acc * d + static_cast<double>(k + 1) * coefficients_[k];
  return acc;
}

double TyreLaw::force_N(double d, double v) const {
  if (d <= 0.0) return 0.0;  // lifted off: no tension in spring or damper
  return std::max(0.0, spring_N(d) + damping_ * v);
}

Tangent TyreLaw::tangent(double d, double v) const {
  if (d <= 0.0 || spring_N(d) + damping_ * v <= 0.0) return {0.0, 0.0};
  return {spring_slope_N_per_m(d), damping_};
}

double TyreLaw::static_deflection_m(double force) const {
  if (!(force >= 0.0)) throw std::invalid_argument("tyre: static force must be >= 0");
  // Newton from the linear estimate; P is increasing on the working range for physical tyres.
  double d = force / coefficients_[0];
  for (int it = 0; it < 100; ++it) {
    const double slope = spring_slope_N_per_m(d);
    if (!(slope > 0.0)) break;
    const double step = (spring_N(d) - force) / slope;
    d -= step;
    if (std::abs(step) <= 1e-15 * std::max(1.0, std::abs(d))) return d;
  }
  throw std::invalid_argument("tyre: no deflection carries the static load " +
                              std::to_string(force) + " N");
}

std::string TyreLaw::describe() const {
  std::ostringstream o;
  o << "tyre F =";
  for (size_t k = 0; k < coefficients_.size(); ++k)
    o << (k ? " + " : " ") << coefficients_[k] << "*d^" << k + 1;
  o << ", c=" << damping_ << " N s/m, no tension";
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
      if ((ch == '+' || ch == '-') && end > pos &&
          !(compact[end - 1] == 'e' || compact[end - 1] == 'E'))
        break;
      ++end;
    }
    const std::string term = compact.substr(pos, end - pos);
    const std::string shown = compact.substr(start, end - start);
    size_t used = 0;
    double coefficient = 0.0;
    try {
      coefficient = std::stod(term, &used);
    } catch (const std::exception&) {
      throw std::invalid_argument("tyre polynomial: term '" + shown +
                                  "' does not start with a number");
    }
    std::string rest = term.substr(used);
    int power = 0;
    if (rest == "*d") {
      power = 1;
    } else if (rest.rfind("*d^", 0) == 0) {
      try {
        size_t used_p = 0;
        power = std::stoi(rest.substr(3), &used_p);
        if (used_p != rest.size() - 3) power = 0;
      } catch (const std::exception&) {
        power = 0;
      }
    }
    if (power < 1 || power > 9)
      throw std::invalid_argument("tyre polynomial: term '" + shown +
                                  "' is not of the form c*d or c*d^k with 1 <= k <= 9 (no "
                                  "constant term: the force is zero at zero deflection)");
    if (coeffs.size() < static_cast<size_t>(power)) coeffs.resize(static_cast<size_t>(power), 0.0);
    coeffs[static_cast<size_t>(power - 1)] += sign * coefficient;
    pos = end;
  }
  return coeffs;
}

}  // namespace taxi::gear
