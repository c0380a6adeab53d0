#pragma once
// Periodic steady state of the aircraft on its nonlinear gears under harmonic shaker motion, by
// multi-harmonic balance (Krack & Gross 2019), and the amplitude-dependent FRF it gives.
//
// Equations (perturbations δx = x − x_static of x = [q; u], solvers/time_system.hpp):
//   M δẍ + D̃ δẋ + K̃ δx = Σ_g w_g (F_t,g − F_t0,g) − e_g (F_w,g + F_f,g / r_g − F_w0,g),
// with the tangent gear of the static state moved to the left (K_c, D_c of linear_system.hpp),
// so that what is left on the right, ρ(c, ċ, ξ, ξ̇), vanishes to first order and depends only on
// the gear coordinates c = Pᵀ δx, P = [w_1 .. w_m, e_1 .. e_m] (locked: the w_g alone):
//   a_g = w_gᵀ δx (the airframe-plus-wheel displacement at the tyre; d = d0 + ξ − a),
//   b_g = δu_g (the wheel travel; unlocked only),
//   ρ_a = F_t − F_t0 + k_t a + c_t ȧ,   ρ_b = −(F_w + F_f/r − F_w0) + k_w b + c_w ḃ.
// Every coordinate is a truncated Fourier series with its mean and H harmonics (fourier_samples.hpp),
// and per harmonic k the linear part condenses exactly onto the gear coordinates,
//   C_k = G_k(ω) ρ̂_k,   G_k = Pᵀ S_k⁻¹ P,   S_k = K_c − (kω)² M + ikω D_c,
// so the unknowns are the p (2H + 1) reals of the gear coordinates (p = m locked, 2m unlocked)
// and the residual R = C − G ρ̂(C, ω). ρ̂ comes by alternating frequency-time (AFT): the series
// sampled over a period, the gear laws evaluated per sample, the forces transformed back
// (FFTW). Newton's Jacobian ∂R/∂C = I − G ∂ρ̂/∂C is assembled from the laws' tangents per
// sample, ∂ρ̂/∂C = Q diag(∂ρ/∂c) B + Q diag(∂ρ/∂ċ) Ḃ (B, Ḃ the samples of the basis and of its
// rate, Q the analysis), never by finite differences; ∂R/∂ω likewise.
//
// The mean (0th harmonic) is an unknown: where a tyre leaves the ground over part of the cycle
// or a strut jacks, the mean of the motion moves away from the static state.
//
// Strut friction (Karnopp's stick/slip in time) is regularized as a two-level Jenkins element:
// while stuck, a pre-sliding spring k_p between the strut and its anchor, F_f = F_a + k_p (s − s_a),
// until |F_f| exceeds the break-away level; then sliding at the sliding level (or its tanh band)
// in the direction of motion until the stroke rate reverses, where it sticks again with the
// anchor at the reversal. The force follows by marching over the samples of the period (twice,
// so the state at the start is the periodic one). k_p = 1000 × the stiffness the stuck strut
// works against (tyre referred to the strut axis plus the strut's own): the stuck strut then
// moves by 1e-3 of what it would without friction, and the harmonics kept see the pre-sliding
// mode (≥ 30 × the gear's own frequency) quasi-statically. Converged in H like everything else.
// Newton on that stiff spring fails on some lines where the struts stick over most of the
// cycle; such a line is solved again from the same start with k_p / 10, then k_p / √10, then k_p,
// each from the last solution (a homotopy in the pre-sliding stiffness,
// MultiHarmonicOptions::presliding_homotopy; bench/RESULTS.md has what it gains).
//
// H per line: after Newton converges, the top quarter of the harmonics (at least the last)
// must carry less than harmonic_tolerance of every gear coordinate's oscillating RMS; else H
// grows (×1.5) up to max_harmonics, and the line is solved again from the padded solution.
//
// Continuation: the branch is followed in frequency by pseudo-arclength predictor-corrector
// steps in (C / A, ω / Δω_line) (A the shaker amplitude, Δω_line the line spacing), so folds are
// passed, not jumped over; every line the branch crosses is solved at its own frequency from
// the bracketing branch points. A line crossed more than once (between two folds) has several
// periodic solutions; the one reported is the first stable one in the order of the branch from
// low frequency, which is what a stepped sine swept upwards measures.
//
// Stability: Floquet multipliers μ of each reported solution, from the monodromy matrix of the
// variational equations about it (the same tangents, trapezoidal rule over the N samples of the
// period, the friction anchors as states reset where a strut sticks). Stable when every
// |μ| ≤ 1 + stability_tolerance. The multiplier that leaves the unit circle names the loss:
// +1 a fold (the response jumps), −1 period doubling, a complex pair a Neimark–Sacker
// bifurcation (no stable periodic response: quasi-periodic or chaotic motion). (Hill's method,
// the eigenvalues of the Hill matrix of size 2 dof (2H + 1), gives the same multipliers as
// exp(λT) but costs 50–100 ms per line on the YF-16; the monodromy matrix of size 2 dof costs
// about 1 ms.)
#include <Eigen/Core>

#include <complex>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "solvers/frf_result.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::solvers {

struct MultiHarmonicOptions {
  int initial_harmonics = 5;          // H at the first line
  int max_harmonics = 48;             // H never grows beyond this
  double harmonic_tolerance = 3e-3;   // top harmonics' share of every gear coordinate's RMS
  double residual_tolerance = 1e-10;  // ‖R‖∞ relative to the shaker amplitude
  int max_newton_iterations = 25;
  int min_samples = 64;                         // AFT samples per period (a power of two ≥ 4 (2H + 1))
  int friction_samples = 512;                   // … when a strut has friction (stick/slip transitions)
  double presliding_stiffness_factor = 1000.0;  // k_p / the stiffness the stuck strut works against
  bool presliding_homotopy = true;              // a line Newton fails on: again from k_p / 10 up to k_p
  bool continuation = true;                     // pseudo-arclength between lines (else line by line)
  bool stability = true;                        // Floquet multipliers of every reported line
  double stability_tolerance = 1e-6;
  // Called after each line is solved the first time (lines done, lines in all); may be empty.
  std::function<void(std::size_t done, std::size_t lines)> progress;
  void validate() const;  // throws std::invalid_argument naming the option
};

enum class LineStability { stable, fold, period_doubling, neimark_sacker, unknown };
const char* to_string(LineStability s);
// The code stored per line in result files: 0 stable, 1 fold, 2 period doubling,
// 3 Neimark–Sacker, −1 not computed.
int stability_code(LineStability s);

struct MultiHarmonicLine {
  double freq_hz = 0.0;
  bool converged = false;
  int harmonics = 0;                // H used
  double residual = 0.0;            // ‖R‖∞ / A at the solution
  double top_harmonic_share = 0.0;  // of the worst gear coordinate
  LineStability stability = LineStability::unknown;
  double max_floquet_multiplier = 0.0;  // max |μ|
  int periodic_solutions = 0;           // times the branch crosses this line (1 without folds)
  int newton_iterations = 0;            // of the line's own solve (corrector steps of a trace not included)
  bool traced = false;                  // reached by pseudo-arclength steps (a fold or a jump nearby)
  std::vector<int> contact_lost;        // gears whose tyre leaves the ground over part of the cycle
  std::vector<int> sticking;            // gears whose strut sticks over part of the cycle
};

struct MultiHarmonicReport {
  std::vector<MultiHarmonicLine> lines;  // one per settings.freq_hz
  int unconverged_lines = 0;
  int unstable_lines = 0;  // reported solution not stable
  int multiple_solution_lines = 0;
  int unstable_crossings = 0;  // solutions found unstable at any crossing of a line (a fold's middle branch)
  int max_harmonics_used = 0;
  int continuation_steps = 0;
  long newton_iterations = 0;
  int homotopies = 0;  // line solves that went through the pre-sliding homotopy
};

// The periodic solution at one frequency: the Fourier coefficients of every coordinate of δx.
struct PeriodicState {
  double omega_rad_per_s = 0.0;
  int harmonics = 0;
  // [dof x (H + 1)] complex: column 0 the mean (real), column k the harmonic C_k, δx(t) =
  // Re Σ_k C_k e^{ikωt}.
  Eigen::MatrixXcd coefficients;
  // δx and δẋ at ωt = θ.
  [[nodiscard]] Eigen::VectorXd displacement(double theta) const;
  [[nodiscard]] Eigen::VectorXd velocity(double theta) const;
};

// One line's solution in the balance's own unknowns: the Fourier coefficients of the gear
// coordinates c (p (2H + 1) reals, harmonic-major: c0, Re C_1, Im C_1, ... per coordinate), to
// start the same line of another run from. A fit replays the same test at nearby parameters
// hundreds of times; started from the last solution, a line needs a few Newton steps and no
// continuation.
struct LineStart {
  int harmonics = 0;  // 0: no start for this line
  Eigen::VectorXd coefficients;
  bool converged = false;  // the run that left it converged there
  bool stable = false;     // ... and found it stable (or did not compute stability)
};

// Warm starts of a run (in) and the solutions reached (out), one entry per settings.freq_hz.
// With starts of every line (each of the balance's size for its H), every line is solved by
// Newton from its start alone (H grown as usual), no tangent, no pseudo-arclength trace; when a
// line does not converge there, or its solution is not stable (a fold passed between the runs:
// the branch the start was on ended), the whole run falls back on the cold continuation from
// the first line, as without starts, and `warm_used` says so. (A line whose start did not
// converge, or was not stable, in the run that left it is held to no more than that.) solved receives every line's
// solution (H shrunk where the top harmonics carry far less than the tolerance) for the next run.
struct MultiHarmonicWarmStart {
  std::vector<LineStart> starts;  // in: empty, or one per line
  std::vector<LineStart> solved;  // out: one per line
  bool warm_used = false;         // out: the lines were solved from the starts
};

// settings.amplitude_m is the shaker amplitude; the result is per metre of it, method
// "multi-harmonic-balance". With states, the periodic state of every line (for a stepped sine
// started from it). With warm, starts in and solutions out (MultiHarmonicWarmStart). Throws
// std::invalid_argument for the gvt configuration, a bad amplitude, frequency, option or a
// start of the wrong size.
FrfResult frf_multi_harmonic_balance(const Aircraft& aircraft, const StaticState& st, const FrfSettings& settings,
                                     const MultiHarmonicOptions& options = {}, MultiHarmonicReport* report = nullptr,
                                     std::vector<PeriodicState>* states = nullptr,
                                     MultiHarmonicWarmStart* warm = nullptr);

// The options of a balance whose unconverged lines the time domain finishes (the stepped sine's
// starts; compute_frf's lines measured in time, frf.hpp): with strut friction in the unlocked
// configuration, o solved line by line, without pseudo-arclength traces or the pre-sliding
// homotopy (continuation and presliding_homotopy off); o as given otherwise. Those two are what
// the balance spends in the stick/slip band, where Newton fails on the roughness of the friction
// element more than on folds, and a line they would rescue is measured in time either way, to
// the time domain's accuracy rather than the balance's 2-3 % (bench/RESULTS.md: the shipped
// YF-16 unlocked at 2, 5 and 10 mm, 57 lines, in 5.5, 2.7 and 1.7 s instead of 15.1, 9.1 and
// 2.1 s, at the same error against the committed references). Folds of the tyres' lift-off
// are still found where they are (the locked configuration, and no friction).
MultiHarmonicOptions options_finished_in_time(const Aircraft& aircraft, Configuration configuration,
                                              MultiHarmonicOptions o);
// Whether a strut has friction and can move (the unlocked configuration): where the balance's
// friction element is approximate.
bool moving_strut_friction(const Aircraft& aircraft, Configuration configuration);

namespace detail {
// The analytic Jacobian against central differences at the periodic solution of one line
// (solved first with H harmonics, then moved off it by a relative perturbation): the largest
// |J − J_fd| relative to the largest |J|, for ∂R/∂C and for ∂R/∂ω. For the tests.
struct JacobianCheck {
  double state = 0.0, frequency = 0.0;
};
JacobianCheck check_multi_harmonic_jacobian(const Aircraft& aircraft, const StaticState& st,
                                            const FrfSettings& settings, double freq_hz, int harmonics,
                                            double perturbation);
}  // namespace detail

}  // namespace taxi::solvers
