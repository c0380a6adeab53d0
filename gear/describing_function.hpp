#pragma once
// First-harmonic (describing-function) coefficients of a force law under harmonic motion,
// computed by the periodic trapezoidal rule, which converges spectrally for smooth laws and as
// h² across kinks (lift-off, stops); 512 points keep kinks to ~1e-5 relative.
#include <functional>

#include "gear/strut_element.hpp"

namespace taxi::gear {

// For x = x0 + X sin θ, ẋ = ωX cos θ:
//   k_eq = (1/πX) ∫₀^{2π} F sin θ dθ,   c_eq = (1/πωX) ∫₀^{2π} F cos θ dθ.
// X must be > 0 and ω > 0 (c_eq is 0 when ω = 0).
Tangent first_harmonic(const std::function<double(double x, double v)>& force, double x0, double amplitude,
                       double omega, int points = 512);

// The same k_eq for a law of position alone, F(x): F(x0 + X sin θ) takes the same value at θ and
// π − θ, where the midpoints also pair up (N a multiple of 4), so half the points carry the sum.
// c_eq is 0 by the same symmetry (cos θ changes sign).
double first_harmonic_elastic(const std::function<double(double x)>& force, double x0, double amplitude,
                              int points = 512);

// Equivalent damping of a rate law at fixed position: c = (1/πV) ∫ F(x0, V cos θ) cos θ dθ.
double first_harmonic_damping(const std::function<double(double x, double v)>& force, double x0, double rate_amplitude,
                              int points = 512);

}  // namespace taxi::gear
