#pragma once
// ISO 2631-1:1997 Annex A frequency weightings of whole-body vibration (parameters as ISO 8041
// tabulates them), as the cascade of the standard's four analog sections:
//   band-limiting high-pass  H_h(s) = s² / (s² + ω1 s/Q1 + ω1²),             Q1 = 1/√2
//   band-limiting low-pass   H_l(s) = ω2² / (s² + ω2 s/Q2 + ω2²),            Q2 = 1/√2
//   a-v transition           H_t(s) = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)
//   upward step              H_s(s) = (ω5/ω6)² (1 + s/(Q5 ω5) + s²/ω5²) / (1 + s/(Q6 ω6) + s²/ω6²)
//   W(s) = K H_h H_l H_t H_s,   ω_i = 2π f_i,   f5 = f6 = ∞: H_s = 1.
// Discretized at the sample rate fs by the bilinear transform with prewarping, one section at a
// time (each section's own frequency maps exactly: f1, f2, f4 and √(f5 f6)):
//   s = C (z − 1)/(z + 1),  C = ω_p / tan(ω_p / (2 fs)).
// The digital magnitude stays within 2 % (0.17 dB) of the analog one up to valid_up_to_hz(fs) =
// min(0.075 fs, 80 Hz) (tests/test_ride.cpp measures it for fs = 250 Hz .. 4 kHz); above, the
// frequency warping of the 100 Hz low-pass grows (3 % at 0.1 fs, 14 % at 0.15 fs).
#include <complex>
#include <string>
#include <vector>

namespace taxi::ride {

enum class Weighting { Wk, Wd, Wb };

// "Wk", "Wd", "Wb"; weighting_from_string throws std::invalid_argument listing the valid names.
std::string to_string(Weighting w);
Weighting weighting_from_string(const std::string& name);

struct WeightingParameters {
  double f1_hz, f2_hz, f3_hz, f4_hz, q4, f5_hz, q5, f6_hz, q6, gain;  // f5 = f6 = inf: no upward step
};
// ISO 8041 Table (ISO 2631-1 Table A.2; Wb: ISO 2631-4 Table A.1, K = 1.024).
WeightingParameters weighting_parameters(Weighting w);

// The analog weighting W(j 2π f).
std::complex<double> analog_weighting(Weighting w, double f_hz);

// Upper frequency of the discretization's 2 % accuracy at sample rate fs (header comment).
double valid_up_to_hz(double sample_rate_hz);

// The discrete filter: a cascade of biquads y[n] = b0 x[n] + b1 x[n−1] + b2 x[n−2] − a1 y[n−1] − a2 y[n−2].
// Why WeightingFilter(w, sample_rate_hz) would refuse the rate ("" when it would not), without
// throwing: a sweep of cheap cases at a low output rate asks once per case.
std::string weighting_rate_problem(Weighting w, double sample_rate_hz);

class WeightingFilter {
 public:
  // Throws std::invalid_argument for a sample rate that is not finite and > 2 f2 (the low-pass
  // corner must lie below the Nyquist frequency for the prewarping to exist).
  WeightingFilter(Weighting w, double sample_rate_hz);
  // H(e^{j 2π f / fs}) of the digital cascade.
  [[nodiscard]] std::complex<double> response(double f_hz) const;
  // The weighted signal of samples x (uniform at the sample rate), from rest.
  [[nodiscard]] std::vector<double> apply(const std::vector<double>& x) const;
  [[nodiscard]] double sample_rate_hz() const { return fs_; }

 private:
  struct Biquad {
    double b0, b1, b2, a1, a2;
  };
  double fs_;
  double gain_;
  std::vector<Biquad> sections_;
};

}  // namespace taxi::ride
