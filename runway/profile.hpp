#pragma once
// Runway elevation profiles z(x) (m, up) along the runway distance x (m, in the direction of
// travel), with their exact slope dz/dx. A Profile is an immutable value (a shared tree of
// elements); copies are cheap and safe to share across threads.
//
// Slope: exact derivative; at a kink (or a step) the right-hand value, lim_{ε↓0} z'(x + ε). A
// step's Dirac impulse is not part of the slope: see it through a tyre footprint instead.
// Elements (equations in runway/README.md):
//   agard_bump        ramp up over ramp_length to a plateau held for ever (Olsen)
//   repair_mat        ramp up l1, flat l2, ramp down l1 (total 2 l1 + l2) (Olsen, Batill's patch)
//   repair_mats       count mats, mat k starting at start + k·spacing (start-to-start pitch,
//                     ≥ 2 ramp + flat; ignored when count = 1)
//   one_minus_cosine  z = h/2 (1 − cos 2π(x − x0)/λ) over count wavelengths, h peak-to-valley
//   step, ramp        z = h·H(x − a);  z = θ (x − x0) for x ≥ x0 (Olsen's infinite ramp)
//   measured          linear interpolation of (x_m, z_m), held at the end values outside
//   random_roughness  sum of cosines sampling a power-law displacement PSD (RoughnessSpec)
// Composition: sum(a, b) = a + b; shifted(p, d)(x) = p(x − d); sequence(a, b, d) = a + shifted(b, d).
// Footprint: footprint(p, L)(x) = (1/L) ∫_{x−L/2}^{x+L/2} p, slope (p(x+L/2) − p(x−L/2)) / L.
// Factories throw std::invalid_argument naming the offending argument.
#include <cstdint>
#include <memory>
#include <vector>

namespace taxi::runway {

namespace detail {
struct ProfileNode;  // defined in profile.cpp
}

class Profile {
 public:
  Profile();  // flat runway, z = 0
  explicit Profile(std::shared_ptr<const detail::ProfileNode> node);

  [[nodiscard]] double elevation_m(double x_m) const;
  [[nodiscard]] double slope(double x_m) const;  // dz/dx, right-hand value at kinks
  // ∫_a^b z dx (m²), exact for every element except a footprint, whose integral (needed only
  // by a footprint of a footprint) is composite 8-point Gauss–Legendre on panels ≤ L/16
  // (error ~1e-8 of a step's height).
  [[nodiscard]] double integral_m2(double a_m, double b_m) const;
  // Runway distances where z, its slope or its curvature jumps (ramp corners, steps, ends of a
  // (1−cos) train, both edges of a footprint over each), increasing, without repeats. A time
  // integrator stops there so that no step straddles one.
  [[nodiscard]] std::vector<double> kinks_m() const;

  [[nodiscard]] const std::shared_ptr<const detail::ProfileNode>& node() const { return node_; }

 private:
  std::shared_ptr<const detail::ProfileNode> node_;
};

[[nodiscard]] Profile agard_bump(double start_m, double ramp_length_m, double height_m);
[[nodiscard]] Profile repair_mat(double start_m, double ramp_m, double flat_m, double height_m);
[[nodiscard]] Profile repair_mats(double start_m, double ramp_m, double flat_m, double height_m, double spacing_m,
                                  int count);
[[nodiscard]] Profile one_minus_cosine(double start_m, double wavelength_m, double height_m, int count = 1);
[[nodiscard]] Profile step(double at_m, double height_m);
[[nodiscard]] Profile ramp(double start_m, double slope);
[[nodiscard]] Profile measured(std::vector<double> x_m, std::vector<double> z_m);

// One-sided displacement PSD Φ(Ω) = Φ0 (Ω/Ω0)^(−w), m³/rad (m² per rad/m), for Ω_min ≤ Ω ≤ Ω_max
// (zero outside), realised as z(x) = Σ_k a_k cos(Ω_k x + φ_k), k = 0..N−1, with
// ΔΩ = (Ω_max − Ω_min)/N, Ω_k = Ω_min + (k + ½) ΔΩ, a_k = √(2 Φ(Ω_k) ΔΩ) and φ_k uniform in
// [0, 2π) from std::mt19937_64(seed) (φ_k = 2π · (draw >> 11) · 2⁻⁵³, so the same on every
// platform). Mean-square elevation Σ a_k²/2 = Σ Φ(Ω_k) ΔΩ ≈ ∫Φ dΩ = variance_m2().
struct RoughnessSpec {
  double phi0_m3_per_rad = 0.0;      // Φ0 = Φ(Ω0), > 0
  double omega0_rad_per_m = 1.0;     // Ω0, > 0
  double waviness = 2.0;             // w, finite
  double omega_min_rad_per_m = 0.0;  // Ω_min, > 0
  double omega_max_rad_per_m = 0.0;  // Ω_max, > Ω_min
  int components = 256;              // N ≥ 1
  std::uint64_t seed = 0;
  void validate() const;                                              // throws std::invalid_argument naming the field
  [[nodiscard]] double variance_m2() const;                           // ∫_{Ω_min}^{Ω_max} Φ dΩ, closed form
  [[nodiscard]] double psd_m3_per_rad(double omega_rad_per_m) const;  // Φ(Ω), 0 outside the band
};
[[nodiscard]] Profile random_roughness(const RoughnessSpec& spec);

[[nodiscard]] Profile sum(const Profile& a, const Profile& b);
[[nodiscard]] Profile shifted(const Profile& p, double offset_m);
[[nodiscard]] Profile sequence(const Profile& a, const Profile& b, double offset_m);
// contact_length_m ≥ 0; 0 returns p itself (point contact).
[[nodiscard]] Profile footprint(const Profile& p, double contact_length_m);

}  // namespace taxi::runway
