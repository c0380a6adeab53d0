#pragma once
// What the tyres stand on, as a function of time: a runway profile met by each gear at its own
// position (taxi runs), or shaker heads under the driven tyres (AGILE-like tests). Both are
// GroundInputs of the time integrator; they hold no mutable state and can be shared by threads.
#include <functional>
#include <vector>

#include "runway/encounter.hpp"
#include "runway/shaker_input.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/time_response.hpp"

namespace taxi::solvers {

// Runway taxi: the lead gear is the most forward gear point (smallest x, normally the nose
// gear); it is at runway distance motion.position_m(t); a gear d aft of it meets every feature
// d / v later. Breakpoints: the times any gear crosses a kink of what it sees (its footprint
// included) and the end of an accelerating motion.
class RunwayGround final : public GroundInput {
 public:
  // contact_length_m: per gear, tyre footprint length (empty: point contact everywhere).
  RunwayGround(const Aircraft& aircraft, const runway::Profile& profile, runway::Motion motion,
               const std::vector<double>& contact_length_m = {});
  void at(double t_s, double* elevation_m, double* rate_m_per_s) const override;
  [[nodiscard]] std::vector<double> breakpoints_s() const override;
  [[nodiscard]] const runway::Encounter& encounter() const { return encounter_; }
  // Aircraft x of the lead gear (the Encounter's reference).
  [[nodiscard]] double lead_gear_x_m() const { return lead_x_m_; }

 private:
  runway::Encounter encounter_;
  double lead_x_m_ = 0.0;
};

// Per gear, in gear order, the tyre footprint length of the case ([gear.tyre] footprint_length_m,
// gear::Gear::footprint_length_m; 0 = point contact): the contact_length_m a runway run passes
// to RunwayGround, so that a case's footprint is used without the caller restating it.
std::vector<double> gear_contact_lengths_m(const Aircraft& aircraft);

// One shaker's displacement z(t) (m, up) and rate, with the times where it is not smooth.
struct ShakerSignal {
  std::function<double(double)> elevation_m;
  std::function<double(double)> rate_m_per_s;
  std::vector<double> breakpoints_s;

  static ShakerSignal swept_sine(const runway::SweptSine& sweep);     // breakpoints 0, T
  static ShakerSignal history(const runway::ShakerHistory& history);  // every sample time
  // z = A sin(2π f t + φ) for t ≥ 0 (zero before).
  static ShakerSignal harmonic(double amplitude_m, double frequency_hz, double phase_rad);
  // The same signal scaled by a factor (−1 for a shaker driven in anti-phase).
  [[nodiscard]] ShakerSignal scaled(double factor) const;
};

// Shaker heads under the driven tyres; the others stand on fixed ground (z = 0).
class ShakerGround final : public GroundInput {
 public:
  // signals: one per gear in gear order; an empty elevation function means "not driven".
  explicit ShakerGround(std::vector<ShakerSignal> signals);
  // Every gear in driven_gears (point names; empty: all gears) gets the same signal.
  static ShakerGround same_signal(const Aircraft& aircraft, const std::vector<std::string>& driven_gears,
                                  const ShakerSignal& signal);
  void at(double t_s, double* elevation_m, double* rate_m_per_s) const override;
  [[nodiscard]] std::vector<double> breakpoints_s() const override;

 private:
  std::vector<ShakerSignal> signals_;
};

}  // namespace taxi::solvers
