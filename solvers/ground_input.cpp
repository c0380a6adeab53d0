#include "solvers/ground_input.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace taxi::solvers {
namespace {

std::vector<runway::GearStation> stations(const Aircraft& a, const std::vector<double>& contact) {
  if (!contact.empty() && contact.size() != static_cast<size_t>(a.num_gears()))
    throw std::invalid_argument("runway ground: " + std::to_string(contact.size()) + " contact lengths for " +
                                std::to_string(a.num_gears()) + " gears");
  std::vector<runway::GearStation> s;
  s.reserve(static_cast<size_t>(a.num_gears()));
  for (int g = 0; g < a.num_gears(); ++g)
    s.push_back({a.modal().point(a.gear_points()[static_cast<size_t>(g)]).x_m,
                 contact.empty() ? 0.0 : contact[static_cast<size_t>(g)]});
  return s;
}

double lead_x(const Aircraft& a) {
  if (a.num_gears() == 0) throw std::invalid_argument("runway ground: the case has no gear");
  double x = std::numeric_limits<double>::infinity();
  for (int g = 0; g < a.num_gears(); ++g) x = std::min(x, a.modal().point(a.gear_points()[static_cast<size_t>(g)]).x_m);
  return x;
}

void sort_unique(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

std::vector<double> gear_contact_lengths_m(const Aircraft& aircraft) {
  std::vector<double> lengths;
  for (const auto& g : aircraft.gears()) lengths.push_back(g.footprint_length_m);
  return lengths;
}

RunwayGround::RunwayGround(const Aircraft& aircraft, const runway::Profile& profile, runway::Motion motion,
                           const std::vector<double>& contact_length_m)
    : encounter_(profile, motion, lead_x(aircraft), stations(aircraft, contact_length_m)),
      lead_x_m_(lead_x(aircraft)) {}

void RunwayGround::at(double t_s, double* elevation_m, double* rate_m_per_s) const {
  for (size_t g = 0; g < encounter_.gear_count(); ++g) {
    elevation_m[g] = encounter_.elevation_m(g, t_s);
    rate_m_per_s[g] = encounter_.rate_m_per_s(g, t_s);
  }
}

std::vector<double> RunwayGround::breakpoints_s() const {
  std::vector<double> t;
  const auto& m = encounter_.motion();
  if (m.acceleration_m_per_s2 != 0.0) t.push_back(m.duration_s);
  for (size_t g = 0; g < encounter_.gear_count(); ++g)
    for (double x : encounter_.profile(g).kinks_m()) {
      const double tk = encounter_.time_at_m(g, x);
      if (std::isfinite(tk) && tk > 0.0) t.push_back(tk);
    }
  sort_unique(t);
  return t;
}

ShakerSignal ShakerSignal::swept_sine(const runway::SweptSine& sweep) {
  sweep.validate();
  return {[sweep](double t) { return sweep.elevation_m(t); },
          [sweep](double t) { return sweep.rate_m_per_s(t); },
          {0.0, sweep.duration_s}};
}

ShakerSignal ShakerSignal::history(const runway::ShakerHistory& history) {
  // Linear interpolation: the rate jumps at every sample, so each one is a breakpoint.
  const std::vector<double>& bp = history.times_s();
  return {[history](double t) { return history.elevation_m(t); },
          [history](double t) { return history.rate_m_per_s(t); }, bp};
}

ShakerSignal ShakerSignal::harmonic(double amplitude_m, double frequency_hz, double phase_rad) {
  if (!(std::isfinite(amplitude_m) && std::isfinite(frequency_hz) && frequency_hz > 0.0 && std::isfinite(phase_rad)))
    throw std::invalid_argument("shaker signal: harmonic needs finite amplitude and phase and a positive frequency");
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  return {[=](double t) { return t < 0.0 ? 0.0 : amplitude_m * std::sin(w * t + phase_rad); },
          [=](double t) { return t < 0.0 ? 0.0 : amplitude_m * w * std::cos(w * t + phase_rad); },
          {0.0}};
}

ShakerSignal ShakerSignal::scaled(double factor) const {
  auto z = elevation_m;
  auto r = rate_m_per_s;
  return {[z, factor](double t) { return factor * z(t); }, [r, factor](double t) { return factor * r(t); },
          breakpoints_s};
}

ShakerGround::ShakerGround(std::vector<ShakerSignal> signals) : signals_(std::move(signals)) {
  for (auto& s : signals_)
    if (static_cast<bool>(s.elevation_m) != static_cast<bool>(s.rate_m_per_s))
      throw std::invalid_argument("shaker ground: a signal needs both its elevation and its rate");
}

ShakerGround ShakerGround::same_signal(const Aircraft& aircraft, const std::vector<std::string>& driven_gears,
                                       const ShakerSignal& signal) {
  std::vector<ShakerSignal> s(static_cast<size_t>(aircraft.num_gears()));
  if (driven_gears.empty()) {
    std::fill(s.begin(), s.end(), signal);
  } else {
    for (const auto& name : driven_gears) {
      const int g = aircraft.gear_index(name);
      if (g < 0) throw std::invalid_argument("shaker ground: '" + name + "' is not a gear point of the case");
      s[static_cast<size_t>(g)] = signal;
    }
  }
  return ShakerGround(std::move(s));
}

void ShakerGround::at(double t_s, double* elevation_m, double* rate_m_per_s) const {
  for (size_t g = 0; g < signals_.size(); ++g) {
    const auto& s = signals_[g];
    elevation_m[g] = s.elevation_m ? s.elevation_m(t_s) : 0.0;
    rate_m_per_s[g] = s.rate_m_per_s ? s.rate_m_per_s(t_s) : 0.0;
  }
}

std::vector<double> ShakerGround::breakpoints_s() const {
  std::vector<double> t;
  for (const auto& s : signals_)
    if (s.elevation_m)
      for (double b : s.breakpoints_s)
        if (b > 0.0) t.push_back(b);
  sort_unique(t);
  return t;
}

}  // namespace taxi::solvers
