#include "ride/iso2631_weighting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace taxi::ride {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// One analog section (c0 + c1 s + c2 s²)/(d0 + d1 s + d2 s²) and the frequency it is prewarped at.
struct AnalogSection {
  double c0, c1, c2, d0, d1, d2, prewarp_hz;
};

// The four sections of the header comment for weighting w (the upward step only when f5 is finite).
std::vector<AnalogSection> analog_sections(Weighting w) {
  const WeightingParameters p = weighting_parameters(w);
  const double w1 = kTwoPi * p.f1_hz, w2 = kTwoPi * p.f2_hz, w3 = kTwoPi * p.f3_hz, w4 = kTwoPi * p.f4_hz;
  const double q = std::numbers::sqrt2;  // 1/Q1 = 1/Q2 = √2 (Butterworth)
  std::vector<AnalogSection> s;
  // High-pass s²/(s² + √2 ω1 s + ω1²), divided through by ω1².
  s.push_back({0.0, 0.0, 1.0 / (w1 * w1), 1.0, q / w1, 1.0 / (w1 * w1), p.f1_hz});
  // Low-pass 1/(1 + √2 s/ω2 + s²/ω2²).
  s.push_back({1.0, 0.0, 0.0, 1.0, q / w2, 1.0 / (w2 * w2), p.f2_hz});
  // a-v transition (1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²); ω3 = ∞ (Wf, not offered) would drop s/ω3.
  s.push_back({1.0, std::isinf(w3) ? 0.0 : 1.0 / w3, 0.0, 1.0, 1.0 / (p.q4 * w4), 1.0 / (w4 * w4), p.f4_hz});
  if (std::isfinite(p.f5_hz)) {
    const double w5 = kTwoPi * p.f5_hz, w6 = kTwoPi * p.f6_hz, k = (w5 / w6) * (w5 / w6);
    s.push_back(
        {k, k / (p.q5 * w5), k / (w5 * w5), 1.0, 1.0 / (p.q6 * w6), 1.0 / (w6 * w6), std::sqrt(p.f5_hz * p.f6_hz)});
  }
  return s;
}

}  // namespace

std::string to_string(Weighting w) {
  switch (w) {
    case Weighting::Wk:
      return "Wk";
    case Weighting::Wd:
      return "Wd";
    case Weighting::Wb:
      return "Wb";
  }
  return "?";
}

Weighting weighting_from_string(const std::string& name) {
  if (name == "Wk") return Weighting::Wk;
  if (name == "Wd") return Weighting::Wd;
  if (name == "Wb") return Weighting::Wb;
  throw std::invalid_argument("unknown ISO 2631 weighting '" + name + "' (valid: Wk, Wd, Wb)");
}

WeightingParameters weighting_parameters(Weighting w) {
  switch (w) {
    case Weighting::Wk:  // vertical, seated/standing/recumbent (ISO 2631-1 Table 1)
      return {0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0};
    case Weighting::Wd:  // horizontal
      return {0.4, 100.0, 2.0, 2.0, 0.63, kInf, 1.0, kInf, 1.0, 1.0};
    case Weighting::Wb:  // vertical, rail vehicles (ISO 2631-4)
      return {0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024};
  }
  throw std::invalid_argument("unknown weighting");
}

std::complex<double> analog_weighting(Weighting w, double f_hz) {
  const std::complex<double> s(0.0, kTwoPi * f_hz);
  std::complex<double> h = weighting_parameters(w).gain;
  for (const AnalogSection& a : analog_sections(w))
    h *= (a.c0 + s * (a.c1 + s * a.c2)) / (a.d0 + s * (a.d1 + s * a.d2));
  return h;
}

double valid_up_to_hz(double sample_rate_hz) { return std::min(0.075 * sample_rate_hz, 80.0); }

std::string weighting_rate_problem(Weighting w, double sample_rate_hz) {
  const WeightingParameters p = weighting_parameters(w);
  if (std::isfinite(sample_rate_hz) && sample_rate_hz > 2.0 * p.f2_hz) return {};
  return "ISO 2631 " + to_string(w) + " weighting: the sample rate must be above " + std::to_string(2.0 * p.f2_hz) +
         " Hz (twice the 100 Hz band limit), got " + std::to_string(sample_rate_hz) + " Hz";
}

WeightingFilter::WeightingFilter(Weighting w, double sample_rate_hz) : fs_(sample_rate_hz) {
  const WeightingParameters p = weighting_parameters(w);
  if (const std::string why = weighting_rate_problem(w, fs_); !why.empty()) throw std::invalid_argument(why);
  gain_ = p.gain;
  for (const AnalogSection& a : analog_sections(w)) {
    // s = C (z − 1)/(z + 1); times (z + 1)²: c0 (z+1)² + c1 C (z² − 1) + c2 C² (z − 1)².
    const double wp = kTwoPi * a.prewarp_hz;
    const double c = wp / std::tan(wp / (2.0 * fs_)), c2 = c * c;
    const double n0 = a.c0 + a.c1 * c + a.c2 * c2, n1 = 2.0 * (a.c0 - a.c2 * c2), n2 = a.c0 - a.c1 * c + a.c2 * c2;
    const double m0 = a.d0 + a.d1 * c + a.d2 * c2, m1 = 2.0 * (a.d0 - a.d2 * c2), m2 = a.d0 - a.d1 * c + a.d2 * c2;
    sections_.push_back({n0 / m0, n1 / m0, n2 / m0, m1 / m0, m2 / m0});
  }
}

std::complex<double> WeightingFilter::response(double f_hz) const {
  const std::complex<double> zi = std::polar(1.0, -kTwoPi * f_hz / fs_);  // z⁻¹
  std::complex<double> h = gain_;
  for (const Biquad& b : sections_) h *= (b.b0 + zi * (b.b1 + zi * b.b2)) / (1.0 + zi * (b.a1 + zi * b.a2));
  return h;
}

std::vector<double> WeightingFilter::apply(const std::vector<double>& x) const {
  std::vector<double> y(x);
  for (double& v : y) v *= gain_;
  for (const Biquad& b : sections_) {
    // Direct form II transposed, state from rest.
    double s1 = 0.0, s2 = 0.0;
    for (double& v : y) {
      const double in = v, out = b.b0 * in + s1;
      s1 = b.b1 * in - b.a1 * out + s2;
      s2 = b.b2 * in - b.a2 * out;
      v = out;
    }
  }
  return y;
}

}  // namespace taxi::ride
