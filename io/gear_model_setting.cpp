#include "io/gear_model_setting.hpp"

namespace taxi::io {

std::string frf_gear_model(const std::string& method) {
  if (method == "harmonic-balance")
    return "describing functions at the shaker amplitude (first harmonic, mean held at the static state)";
  if (method == "multi-harmonic-balance")
    return "periodic steady state by multi-harmonic balance (mean and H harmonics per line, AFT, strut friction as "
           "a two-level Jenkins element); per-line H, residual and stability in /lines";
  if (method == "stepped-sine")
    return "nonlinear gears integrated in time (CVODE), first harmonic over whole periods at steady state";
  return "linearized about the static state: tangent stiffness, rate laws as equivalent dampers at the reference "
         "stroke rate";
}

std::string time_gear_model() {
  return "nonlinear gear laws in time (not linearized), CVODE BDF from the static state";
}

}  // namespace taxi::io
