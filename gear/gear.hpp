#pragma once
// One landing gear: unsprung mass, strut, tyre and the lever geometry between them.
#include <string>

#include "gear/geometry.hpp"
#include "gear/strut_law.hpp"
#include "gear/tyre_law.hpp"

namespace taxi::gear {

struct Gear {
  std::string point;  // the modal-model point where the gear meets the airframe
  double unsprung_mass_kg = 0.0;
  GearGeometry geometry{1.0};
  StrutLaw strut;
  TyreLaw tyre;
  // Stroke-rate amplitude (m/s) at which rate-dependent laws (orifice, friction) are replaced by
  // their equivalent linear dampers in linear analyses that have no amplitude; see linearize().
  double reference_stroke_rate_m_per_s = 0.05;
  // Tyre footprint length along the runway (m); 0 = point contact. The gear laws do not use it:
  // runway inputs average the profile over it (solvers::gear_contact_lengths_m, RunwayGround).
  double footprint_length_m = 0.0;

  // Strut force referred to the wheel, F_w = F_s(s(u), u̇/r) / r, for wheel travel u.
  [[nodiscard]] double wheel_force_N(double travel_m, double travel_rate_m_per_s) const;
  // d F_w / d u at rest: k_s / r² − F_s r' / r².
  [[nodiscard]] double wheel_stiffness_N_per_m(double travel_m) const;
  // True when strut and tyre spring are linear (lift-off aside) and the geometry constant.
  [[nodiscard]] bool is_linear() const;
};

// A linear gear about an operating point: strut (wheel-referred and strut-axis) and tyre.
struct LinearGear {
  double strut_stiffness_N_per_m = 0.0;  // at the wheel
  double strut_damping_N_s_per_m = 0.0;  // at the wheel
  double tyre_stiffness_N_per_m = 0.0;
  double tyre_damping_N_s_per_m = 0.0;
  double ratio = 1.0;                         // r at the operating point (stroke = travel / r)
  double strut_axis_stiffness_N_per_m = 0.0;  // ∂F_s/∂s, for the strut-force channel
  double strut_axis_damping_N_s_per_m = 0.0;  // ∂F_s/∂ṡ
};

// Linearization about the static state (travel u0, tyre deflection d0, tyre force F_t0):
// tangent stiffness of strut and tyre; strut damping = every law's equivalent damping at the
// stroke-rate amplitude reference_stroke_rate_m_per_s (a viscous law's c; an orifice's tangent
// is zero at rest, which would leave the strut undamped, and friction's is unbounded).
LinearGear linearize(const Gear& gear, double travel_m, double tyre_deflection_m, double tyre_force_N);

// Describing-function gear for harmonic motion at ω with strut-stroke amplitude X_s and tyre-
// deflection amplitude X_d about the static state (first harmonic; the mean held at static).
// Amplitudes below 1e-12 m fall back to the tangent law.
LinearGear describing_gear(const Gear& gear, double travel_m, double tyre_deflection_m, double tyre_force_N,
                           double stroke_amplitude_m, double tyre_amplitude_m, double omega_rad_per_s);

}  // namespace taxi::gear
