#include "runway/profile.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace taxi::runway {

namespace detail {

struct ProfileNode {
  virtual ~ProfileNode() = default;
  [[nodiscard]] virtual double elevation(double x) const = 0;
  [[nodiscard]] virtual double slope(double x) const = 0;
  [[nodiscard]] virtual double integral(double a, double b) const = 0;  // ∫_a^b z dx
  // Appends the x where z or one of its first two derivatives jumps.
  virtual void kinks(std::vector<double>& out) const = 0;
};

}  // namespace detail

namespace {

using detail::ProfileNode;
constexpr double two_pi = 2.0 * std::numbers::pi;

[[noreturn]] void reject(const std::string& where, const std::string& what) {
  throw std::invalid_argument("runway profile: " + where + ": " + what);
}
void require_finite(const std::string& where, const char* name, double v) {
  if (!std::isfinite(v)) reject(where, std::string(name) + " must be finite, got " + std::to_string(v));
}
void require_positive(const std::string& where, const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0)) reject(where, std::string(name) + " must be positive, got " + std::to_string(v));
}
void require_non_negative(const std::string& where, const char* name, double v) {
  if (!(std::isfinite(v) && v >= 0.0))
    reject(where, std::string(name) + " must be finite and >= 0, got " + std::to_string(v));
}

// Piecewise linear with jumps allowed at the knots: z = z_left for x < knot[0]; on region i,
// [knot[i], knot[i+1]) (the last one unbounded), z = z0[i] + s[i] (x − knot[i]).
class PiecewiseLinear final : public ProfileNode {
 public:
  explicit PiecewiseLinear(double z_left = 0.0) : z_left_(z_left) {}
  // Appends a region; a knot equal to the previous one replaces that region (zero-length pieces).
  void add(double knot, double z0, double s) {
    if (!knot_.empty() && knot == knot_.back()) {
      z0_.back() = z0;
      s_.back() = s;
      return;
    }
    knot_.push_back(knot);
    z0_.push_back(z0);
    s_.push_back(s);
  }
  [[nodiscard]] double elevation(double x) const override {
    const auto r = region(x);
    return r < 0 ? z_left_ : z0_[r] + s_[r] * (x - knot_[r]);
  }
  [[nodiscard]] double slope(double x) const override {
    const auto r = region(x);
    return r < 0 ? 0.0 : s_[r];
  }
  [[nodiscard]] double integral(double a, double b) const override {
    if (a > b) return -integral(b, a);
    double total = 0.0;
    auto r = region(a);
    const auto n = static_cast<std::ptrdiff_t>(knot_.size());
    while (a < b) {
      const double next = r + 1 < n ? knot_[r + 1] : b;
      const double end = std::min(b, next);
      const double mid = 0.5 * (a + end);  // exact for a linear piece
      total += (end - a) * (r < 0 ? z_left_ : z0_[r] + s_[r] * (mid - knot_[r]));
      a = end;
      ++r;
    }
    return total;
  }
  void kinks(std::vector<double>& out) const override { out.insert(out.end(), knot_.begin(), knot_.end()); }

 private:
  [[nodiscard]] std::ptrdiff_t region(double x) const {
    return std::upper_bound(knot_.begin(), knot_.end(), x) - knot_.begin() - 1;
  }
  double z_left_;
  std::vector<double> knot_, z0_, s_;
};

class OneMinusCosine final : public ProfileNode {
 public:
  OneMinusCosine(double x0, double lambda, double h, int count)
      : x0_(x0), lambda_(lambda), h_(h), end_(x0 + lambda * count) {}
  [[nodiscard]] double elevation(double x) const override {
    if (x < x0_ || x >= end_) return 0.0;
    return 0.5 * h_ * (1.0 - std::cos(two_pi * (x - x0_) / lambda_));
  }
  [[nodiscard]] double slope(double x) const override {
    if (x < x0_ || x >= end_) return 0.0;
    return 0.5 * h_ * two_pi / lambda_ * std::sin(two_pi * (x - x0_) / lambda_);
  }
  [[nodiscard]] double integral(double a, double b) const override {
    if (a > b) return -integral(b, a);
    const double lo = std::clamp(a, x0_, end_), hi = std::clamp(b, x0_, end_);
    const auto antiderivative = [&](double x) {
      return 0.5 * h_ * ((x - x0_) - lambda_ / two_pi * std::sin(two_pi * (x - x0_) / lambda_));
    };
    return antiderivative(hi) - antiderivative(lo);
  }
  // The curvature jumps where the train starts and ends.
  void kinks(std::vector<double>& out) const override {
    out.push_back(x0_);
    out.push_back(end_);
  }

 private:
  double x0_, lambda_, h_, end_;
};

class CosineSum final : public ProfileNode {
 public:
  CosineSum(std::vector<double> a, std::vector<double> omega, std::vector<double> phase)
      : a_(std::move(a)), omega_(std::move(omega)), phase_(std::move(phase)) {}
  [[nodiscard]] double elevation(double x) const override {
    double z = 0.0;
    for (size_t k = 0; k < a_.size(); ++k) z += a_[k] * std::cos(omega_[k] * x + phase_[k]);
    return z;
  }
  [[nodiscard]] double slope(double x) const override {
    double s = 0.0;
    for (size_t k = 0; k < a_.size(); ++k) s -= a_[k] * omega_[k] * std::sin(omega_[k] * x + phase_[k]);
    return s;
  }
  [[nodiscard]] double integral(double a, double b) const override {
    double total = 0.0;
    for (size_t k = 0; k < a_.size(); ++k)
      total += a_[k] / omega_[k] * (std::sin(omega_[k] * b + phase_[k]) - std::sin(omega_[k] * a + phase_[k]));
    return total;
  }
  void kinks(std::vector<double>& /*out*/) const override {}  // smooth everywhere

 private:
  std::vector<double> a_, omega_, phase_;
};

class Sum final : public ProfileNode {
 public:
  Sum(std::shared_ptr<const ProfileNode> a, std::shared_ptr<const ProfileNode> b)
      : a_(std::move(a)), b_(std::move(b)) {}
  [[nodiscard]] double elevation(double x) const override { return a_->elevation(x) + b_->elevation(x); }
  [[nodiscard]] double slope(double x) const override { return a_->slope(x) + b_->slope(x); }
  [[nodiscard]] double integral(double a, double b) const override { return a_->integral(a, b) + b_->integral(a, b); }
  void kinks(std::vector<double>& out) const override {
    a_->kinks(out);
    b_->kinks(out);
  }

 private:
  std::shared_ptr<const ProfileNode> a_, b_;
};

class Shift final : public ProfileNode {
 public:
  Shift(std::shared_ptr<const ProfileNode> p, double d) : p_(std::move(p)), d_(d) {}
  [[nodiscard]] double elevation(double x) const override { return p_->elevation(x - d_); }
  [[nodiscard]] double slope(double x) const override { return p_->slope(x - d_); }
  [[nodiscard]] double integral(double a, double b) const override { return p_->integral(a - d_, b - d_); }
  void kinks(std::vector<double>& out) const override {
    const auto first = out.size();
    p_->kinks(out);
    for (auto i = first; i < out.size(); ++i) out[i] += d_;
  }

 private:
  std::shared_ptr<const ProfileNode> p_;
  double d_;
};

// 8-point Gauss–Legendre on [−1, 1] (nodes ±x_i, weights w_i).
constexpr std::array<double, 4> gl_x{0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> gl_w{0.3626837833783620, 0.3137066638372224, 0.2223810344533745, 0.1012285362903763};

class Footprint final : public ProfileNode {
 public:
  Footprint(std::shared_ptr<const ProfileNode> p, double length) : p_(std::move(p)), L_(length) {}
  [[nodiscard]] double elevation(double x) const override { return p_->integral(x - 0.5 * L_, x + 0.5 * L_) / L_; }
  [[nodiscard]] double slope(double x) const override {
    return (p_->elevation(x + 0.5 * L_) - p_->elevation(x - 0.5 * L_)) / L_;
  }
  // The averaged profile is continuous; composite 8-point Gauss–Legendre on panels no longer
  // than L/16 (only reached by a footprint of a footprint).
  [[nodiscard]] double integral(double a, double b) const override {
    if (a == b) return 0.0;
    const double width = std::abs(b - a);
    const auto panels = static_cast<long>(std::ceil(16.0 * width / L_));
    const double h = (b - a) / static_cast<double>(panels);
    double total = 0.0;
    for (long i = 0; i < panels; ++i) {
      const double c = a + (static_cast<double>(i) + 0.5) * h;
      for (size_t j = 0; j < gl_x.size(); ++j)
        total += gl_w[j] * (elevation(c - 0.5 * h * gl_x[j]) + elevation(c + 0.5 * h * gl_x[j]));
    }
    return 0.5 * h * total;
  }
  // The average over [x − L/2, x + L/2] changes slope where either end crosses a kink.
  void kinks(std::vector<double>& out) const override {
    std::vector<double> inner;
    p_->kinks(inner);
    for (double k : inner) {
      out.push_back(k - 0.5 * L_);
      out.push_back(k + 0.5 * L_);
    }
  }

 private:
  std::shared_ptr<const ProfileNode> p_;
  double L_;
};

}  // namespace

Profile::Profile() : node_(std::make_shared<PiecewiseLinear>()) {}

std::vector<double> Profile::kinks_m() const {
  std::vector<double> k;
  node_->kinks(k);
  std::sort(k.begin(), k.end());
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}
Profile::Profile(std::shared_ptr<const detail::ProfileNode> node) : node_(std::move(node)) {
  if (!node_) throw std::invalid_argument("runway profile: null element");
}
double Profile::elevation_m(double x) const { return node_->elevation(x); }
double Profile::slope(double x) const { return node_->slope(x); }
double Profile::integral_m2(double a, double b) const { return node_->integral(a, b); }

Profile agard_bump(double start_m, double ramp_length_m, double height_m) {
  const std::string where = "agard_bump";
  require_finite(where, "start_m", start_m);
  require_positive(where, "ramp_length_m", ramp_length_m);
  require_finite(where, "height_m", height_m);
  auto p = std::make_shared<PiecewiseLinear>();
  p->add(start_m, 0.0, height_m / ramp_length_m);
  p->add(start_m + ramp_length_m, height_m, 0.0);
  return Profile(p);
}

Profile repair_mats(double start_m, double ramp_m, double flat_m, double height_m, double spacing_m, int count) {
  const std::string where = "repair_mats";
  require_finite(where, "start_m", start_m);
  require_positive(where, "ramp_m", ramp_m);
  require_non_negative(where, "flat_m", flat_m);
  require_finite(where, "height_m", height_m);
  if (count < 1) reject(where, "count must be >= 1, got " + std::to_string(count));
  const double length = 2.0 * ramp_m + flat_m;
  if (count > 1 && !(std::isfinite(spacing_m) && spacing_m >= length))
    reject(where, "spacing_m (start to start) must be >= the mat length 2 ramp_m + flat_m = " + std::to_string(length) +
                      ", got " + std::to_string(spacing_m));
  const double s = height_m / ramp_m;
  auto p = std::make_shared<PiecewiseLinear>();
  for (int k = 0; k < count; ++k) {
    const double x0 = start_m + (count > 1 ? spacing_m * k : 0.0);
    p->add(x0, 0.0, s);
    p->add(x0 + ramp_m, height_m, 0.0);
    p->add(x0 + ramp_m + flat_m, height_m, -s);
    p->add(x0 + length, 0.0, 0.0);
  }
  return Profile(p);
}

Profile repair_mat(double start_m, double ramp_m, double flat_m, double height_m) {
  return repair_mats(start_m, ramp_m, flat_m, height_m, 0.0, 1);
}

Profile one_minus_cosine(double start_m, double wavelength_m, double height_m, int count) {
  const std::string where = "one_minus_cosine";
  require_finite(where, "start_m", start_m);
  require_positive(where, "wavelength_m", wavelength_m);
  require_finite(where, "height_m", height_m);
  if (count < 1) reject(where, "count must be >= 1, got " + std::to_string(count));
  return Profile(std::make_shared<OneMinusCosine>(start_m, wavelength_m, height_m, count));
}

Profile step(double at_m, double height_m) {
  require_finite("step", "at_m", at_m);
  require_finite("step", "height_m", height_m);
  auto p = std::make_shared<PiecewiseLinear>();
  p->add(at_m, height_m, 0.0);
  return Profile(p);
}

Profile ramp(double start_m, double slope) {
  require_finite("ramp", "start_m", start_m);
  require_finite("ramp", "slope", slope);
  auto p = std::make_shared<PiecewiseLinear>();
  p->add(start_m, 0.0, slope);
  return Profile(p);
}

Profile measured(std::vector<double> x_m, std::vector<double> z_m) {
  const std::string where = "measured";
  if (x_m.size() != z_m.size())
    reject(where,
           "x_m and z_m differ in length (" + std::to_string(x_m.size()) + " and " + std::to_string(z_m.size()) + ")");
  if (x_m.size() < 2) reject(where, "x_m needs at least 2 points, got " + std::to_string(x_m.size()));
  for (size_t i = 0; i < x_m.size(); ++i) {
    const std::string at = " at point " + std::to_string(i);
    if (!std::isfinite(x_m[i])) reject(where, "x_m is not finite" + at);
    if (!std::isfinite(z_m[i])) reject(where, "z_m is not finite" + at);
    if (i > 0 && !(x_m[i] > x_m[i - 1])) reject(where, "x_m must be strictly increasing" + at);
  }
  auto p = std::make_shared<PiecewiseLinear>(z_m.front());
  for (size_t i = 0; i + 1 < x_m.size(); ++i) p->add(x_m[i], z_m[i], (z_m[i + 1] - z_m[i]) / (x_m[i + 1] - x_m[i]));
  p->add(x_m.back(), z_m.back(), 0.0);
  return Profile(p);
}

void RoughnessSpec::validate() const {
  const std::string where = "random_roughness";
  require_positive(where, "phi0_m3_per_rad", phi0_m3_per_rad);
  require_positive(where, "omega0_rad_per_m", omega0_rad_per_m);
  require_finite(where, "waviness", waviness);
  require_positive(where, "omega_min_rad_per_m", omega_min_rad_per_m);
  if (!(std::isfinite(omega_max_rad_per_m) && omega_max_rad_per_m > omega_min_rad_per_m))
    reject(where,
           "omega_max_rad_per_m must be finite and > omega_min_rad_per_m, got " + std::to_string(omega_max_rad_per_m));
  if (components < 1) reject(where, "components must be >= 1, got " + std::to_string(components));
}

double RoughnessSpec::psd_m3_per_rad(double omega) const {
  if (omega < omega_min_rad_per_m || omega > omega_max_rad_per_m) return 0.0;
  return phi0_m3_per_rad * std::pow(omega / omega0_rad_per_m, -waviness);
}

double RoughnessSpec::variance_m2() const {
  // ∫ Φ0 (Ω/Ω0)^(−w) dΩ = Φ0 Ω0 ∫ u^(−w) du over u = Ω/Ω0.
  const double u1 = omega_min_rad_per_m / omega0_rad_per_m, u2 = omega_max_rad_per_m / omega0_rad_per_m;
  const double p = 1.0 - waviness;
  const double integral = std::abs(p) < 1e-12 ? std::log(u2 / u1) : (std::pow(u2, p) - std::pow(u1, p)) / p;
  return phi0_m3_per_rad * omega0_rad_per_m * integral;
}

Profile random_roughness(const RoughnessSpec& spec) {
  spec.validate();
  const auto n = static_cast<size_t>(spec.components);
  const double d_omega = (spec.omega_max_rad_per_m - spec.omega_min_rad_per_m) / static_cast<double>(n);
  std::mt19937_64 gen(spec.seed);
  std::vector<double> a(n), omega(n), phase(n);
  for (size_t k = 0; k < n; ++k) {
    omega[k] = spec.omega_min_rad_per_m + (static_cast<double>(k) + 0.5) * d_omega;
    a[k] = std::sqrt(2.0 * spec.psd_m3_per_rad(omega[k]) * d_omega);
    phase[k] = two_pi * static_cast<double>(gen() >> 11) * 0x1.0p-53;
  }
  return Profile(std::make_shared<CosineSum>(std::move(a), std::move(omega), std::move(phase)));
}

Profile sum(const Profile& a, const Profile& b) { return Profile(std::make_shared<Sum>(a.node(), b.node())); }

Profile shifted(const Profile& p, double offset_m) {
  require_finite("shifted", "offset_m", offset_m);
  return Profile(std::make_shared<Shift>(p.node(), offset_m));
}

Profile sequence(const Profile& a, const Profile& b, double offset_m) {
  require_finite("sequence", "offset_m", offset_m);
  return sum(a, shifted(b, offset_m));
}

Profile footprint(const Profile& p, double contact_length_m) {
  require_non_negative("footprint", "contact_length_m", contact_length_m);
  if (contact_length_m == 0.0) return p;
  return Profile(std::make_shared<Footprint>(p.node(), contact_length_m));
}

}  // namespace taxi::runway
