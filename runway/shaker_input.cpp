#include "runway/shaker_input.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace taxi::runway {

void SweptSine::validate() const {
  const auto positive = [](double x, const char* key) {
    if (!(std::isfinite(x) && x > 0.0))
      throw std::invalid_argument(std::string("swept sine: ") + key + " must be positive, got " + std::to_string(x));
  };
  positive(amplitude_m, "amplitude_m");
  positive(f_start_hz, "f_start_hz");
  positive(f_end_hz, "f_end_hz");
  positive(duration_s, "duration_s");
}

double SweptSine::frequency_hz(double t) const {
  const double tc = std::clamp(t, 0.0, duration_s);
  return f_start_hz + (f_end_hz - f_start_hz) * tc / duration_s;
}

double SweptSine::elevation_m(double t) const {
  if (t <= 0.0) return 0.0;
  const double tc = std::min(t, duration_s);
  const double phase =
      2.0 * std::numbers::pi * (f_start_hz * tc + (f_end_hz - f_start_hz) * tc * tc / (2.0 * duration_s));
  return amplitude_m * std::sin(phase);
}

double SweptSine::rate_m_per_s(double t) const {
  if (t <= 0.0 || t >= duration_s) return 0.0;
  const double phase = 2.0 * std::numbers::pi * (f_start_hz * t + (f_end_hz - f_start_hz) * t * t / (2.0 * duration_s));
  return amplitude_m * std::cos(phase) * 2.0 * std::numbers::pi * frequency_hz(t);
}

ShakerHistory::ShakerHistory(std::vector<double> t, std::vector<double> z) : t_(std::move(t)), z_(std::move(z)) {
  if (t_.size() != z_.size() || t_.size() < 2)
    throw std::invalid_argument("shaker history: needs at least two samples of t_s and z_m");
  for (size_t i = 0; i < t_.size(); ++i) {
    if (!std::isfinite(t_[i]) || !std::isfinite(z_[i]))
      throw std::invalid_argument("shaker history: sample " + std::to_string(i + 1) + " is not finite");
    if (i > 0 && !(t_[i] > t_[i - 1]))
      throw std::invalid_argument("shaker history: t_s must increase (sample " + std::to_string(i + 1) + ")");
  }
}

double ShakerHistory::elevation_m(double t) const {
  if (t <= t_.front()) return z_.front();
  if (t >= t_.back()) return z_.back();
  const size_t i = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  return z_[i] + (z_[i + 1] - z_[i]) * (t - t_[i]) / (t_[i + 1] - t_[i]);
}

double ShakerHistory::rate_m_per_s(double t) const {
  if (t <= t_.front() || t >= t_.back()) return 0.0;
  const size_t i = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  return (z_[i + 1] - z_[i]) / (t_[i + 1] - t_[i]);
}

}  // namespace taxi::runway
