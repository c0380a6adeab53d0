#include "runway/shaker_input.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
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
  const double phase = 2.0 * std::numbers::pi * (f_start_hz * tc + (f_end_hz - f_start_hz) * tc * tc / (2.0 * duration_s));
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

ShakerHistory ShakerHistory::from_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the shaker time history");
  std::string line;
  int line_no = 0, col_t = -1, col_z = -1;
  std::vector<std::string> header;
  std::vector<double> t, z;
  const auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    return cells;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      for (size_t c = 0; c < cells.size(); ++c) {
        if (cells[c] == "t_s") col_t = static_cast<int>(c);
        if (cells[c] == "z_m") col_z = static_cast<int>(c);
      }
      if (col_t < 0 || col_z < 0)
        throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": header must name the columns t_s and z_m");
      continue;
    }
    if (cells.size() != header.size())
      throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(header.size()) +
                                  " cells, got " + std::to_string(cells.size()));
    for (int c : {col_t, col_z}) {
      const std::string& cell = cells[static_cast<size_t>(c)];
      size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != cell.size() || cell.empty() || !std::isfinite(v))
        throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": column " + header[static_cast<size_t>(c)] +
                                    ": expected a finite number, got '" + cell + "'");
      (c == col_t ? t : z).push_back(v);
    }
    if (t.size() > 1 && !(t.back() > t[t.size() - 2]))
      throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": column t_s: times must increase (" +
                                  std::to_string(t.back()) + " after " + std::to_string(t[t.size() - 2]) + ")");
  }
  if (t.size() < 2) throw std::invalid_argument(path + ": needs at least two samples");
  return ShakerHistory(std::move(t), std::move(z));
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
