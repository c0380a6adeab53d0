#pragma once
// Ground (shaker-head) displacement under a tyre as a function of time: a generated swept sine
// (Daniels' A-6 tuning sweep: 1.0 in, 0.75-3.75 Hz in 40 s) or a measured time history.
// Elevation z up, m; rate m/s. Outside its time range an input holds its end value at rest.
#include <vector>

namespace taxi::runway {

// Linear sweep z(t) = A sin φ(t), φ(t) = 2π (f0 t + (f1 − f0) t² / (2T)), instantaneous
// frequency f0 + (f1 − f0) t / T; zero before t = 0, held at z(T) after T.
struct SweptSine {
  double amplitude_m = 0.0;
  double f_start_hz = 0.0, f_end_hz = 0.0, duration_s = 0.0;
  void validate() const;  // throws std::invalid_argument naming the field
  [[nodiscard]] double elevation_m(double t_s) const;
  [[nodiscard]] double rate_m_per_s(double t_s) const;
  [[nodiscard]] double frequency_hz(double t_s) const;
};

// A recorded shaker displacement, linearly interpolated (rate: the slope of the segment).
class ShakerHistory {
 public:
  ShakerHistory(std::vector<double> t_s, std::vector<double> z_m);  // validates
  [[nodiscard]] double elevation_m(double t_s) const;
  [[nodiscard]] double rate_m_per_s(double t_s) const;
  [[nodiscard]] double start_s() const { return t_.front(); }
  [[nodiscard]] double end_s() const { return t_.back(); }
  [[nodiscard]] const std::vector<double>& times_s() const { return t_; }

 private:
  std::vector<double> t_, z_;
};

}  // namespace taxi::runway
