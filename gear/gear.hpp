#pragma once
// One landing gear: unsprung mass, strut, tyre and the lever geometry between them.
// Wheel travel u (vertical, compression) and strut stroke s relate by u = r s
// (r = strut_to_wheel_ratio); a strut force F_s puts F_w = F_s / r on wheel and airframe.
#include <string>

#include "gear/strut_law.hpp"
#include "gear/tyre_law.hpp"

namespace taxi::gear {

struct Gear {
  std::string point;  // the modal-model point where the gear meets the airframe
  double unsprung_mass_kg = 0.0;
  double strut_to_wheel_ratio = 1.0;  // r = u / s
  StrutLaw strut;
  TyreLaw tyre;
  // Stroke-rate amplitude (m/s) at which a velocity-squared orifice is replaced by its
  // equivalent linear damper in linear analyses (frequency response); see linearize().
  double reference_stroke_rate_m_per_s = 0.05;
};

// Linear gear about an operating point, referred to the wheel (vertical) coordinates.
struct LinearGear {
  double strut_stiffness_N_per_m = 0.0;   // at the wheel: k_s / r²
  double strut_damping_N_s_per_m = 0.0;   // at the wheel: c_s / r²
  double tyre_stiffness_N_per_m = 0.0;
  double tyre_damping_N_s_per_m = 0.0;
};

// Tangent strut spring and tyre at the static stroke / deflection; strut damping is the tangent
// damping plus the orifice's equivalent damping at reference_stroke_rate_m_per_s (its tangent is
// zero at rest, which would leave the strut undamped).
LinearGear linearize(const Gear& gear, double static_stroke_m, double static_tyre_deflection_m);

}  // namespace taxi::gear
