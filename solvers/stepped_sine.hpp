#pragma once
// Stepped-sine frequency response of the aircraft on its nonlinear gears, measured in time as a
// shaker test would: at every frequency f the driven shakers play
//   ξ_g(t) = A w(t) |ξ̂_g| cos(ωt + arg ξ̂_g),   ω = 2πf,  ξ̂ = drive_vector(settings),
//   w(t) = ½ (1 − cos(π t / T_r)) for t < T_r, 1 after (a raised-cosine ramp-in over
//   ramp_periods, so the start excites the free modes far less than a sudden sine),
// the nonlinear equations (solvers::simulate) are integrated until the response is periodic,
// and the first harmonic of every channel over whole periods is
//   Y_c = (2/N) Σ_k y_c(t_k) e^{−iωt_k},   t_k = k / (f P), N = P × (number of periods),
// (the rectangle rule on equally spaced samples of a periodic signal: exact for every harmonic
// below P/2, and harmonics n ≡ ±1 mod P alias onto the first). H_c = Y_c / A is the true
// amplitude-dependent unlocked (or locked) FRF, per metre of shaker amplitude, as the
// harmonic-balance FRF approximates it with describing functions: same FrfResult layout.
//
// Steady state: Y_c^(j), the first harmonic over period j after the ramp, is computed for every
// period; the response is steady at period j when, for two successive periods,
//   max_c |Y_c^(j) − Y_c^(j−1)| / scale_c ≤ tolerance,
//   scale_c = max(|Y_c^(j)|, 1e-3 · max over the channels of c's unit of |Y^(j)|,
//                 relative_tolerance · max_t |y_c(t)| over period j)
// (the floors keep a channel that hardly responds from never converging on round-off: the
// second where every channel of a unit is still, as the strokes of struts stuck through the
// cycle, whose constant offset leaves a first harmonic of ~1e-16 of it, which the integrator
// does not resolve below its relative tolerance; without it the change there was round-off
// over round-off, and the YF-16 with strut friction at 14 % of the static strut force at 1 mm
// showed period variations of 0.5-28 at 3.7-20 Hz instead of the 5e-4-0.16 of its ringing
// modes, which also decided which lines kept the balance: bench/RESULTS.md). A
// transient decaying at rate σ leaves an error ≈ change / (1 − e^{−σT}) in Y, so the tolerance
// is not the error bound for a lightly damped mode (see the tests).
// Subharmonic response: with strut friction that sticks over part of the cycle the steady state
// can repeat only every q periods of the drive (measured on the YF-16 at 1 mm with friction at
// 3 % of the static strut force: q = 7 at 2.3 Hz, where one period's first harmonic strays by
// 24 % from the average; the tests in test_stepped_sine.cpp). Y^(j) then never settles period
// to period, but Y^(j) = Y^(j−q): the test is made for every q = 1 .. max_period_multiple on
//   max_c |Y_c^(j) − Y_c^(j−q)| / scale_c ≤ tolerance,
// once a line has run max_periods without passing at q = 1. The smallest q that holds over the
// averaging window is the line's period multiple, and the first harmonic is taken over the last
// whole number of q-periods of at least average_periods (over a whole period qT of the response
// the drive frequency's component is exact). Ramped from rest, the run never stops early on
// q > 1: a decaying transient of a lightly damped mode near a multiple of f / q repeats every q
// periods long before it has decayed (the YF-16 without friction at 2.3 Hz, 1 mm, from rest
// passed at q = 4 while it was still settling, when q > 1 could end the run), so q > 1 is looked
// for only after max_periods, where the q = 1 test has seen the same transient decay;
// period_variation (against kSubharmonicVariation) tells such a remnant from a subharmonic
// response. From the balance's state the transient is only the balance's error, and a line also
// ends once at least min_periods are simulated and every period of twice q's averaging window
// passes the q-test: a transient c μ^j left under that test (|c (μ^q − 1)| ≤ tolerance) enters
// the q-period average by |c (1 − μ^q)| / (q |1 − μ|), at most tolerance / (2q sin(π/q)) ≤
// tolerance / 4 where μ^q ≈ 1 with μ ≠ 1, and where μ ≈ 1 the q = 1 test would have held first.
// (The YF-16 with its strut friction at 2 mm: most lines repeat every 2-10 periods with a
// variation of 1e-4 and ran to max_periods; from the balance they now end after 30-120 periods,
// within 7e-5 of the full runs: bench/RESULTS.md.) A line that passes at no q is not steady
// (quasi-periodic, chaotic, or not settled within max_periods).
// Each frequency is one simulation, from the multi-harmonic balance's periodic state at that
// frequency (start = "balance", the default) or ramped from the static state (no warm start from
// the previous frequency either way: frequencies run in parallel), ended (TimeSettings::stop_when) as soon as at least
// min_periods are simulated and every period of the averaging window (the last
// average_periods) passes the test against the one before it (or, from the balance, the q-test
// above), or at max_periods (not converged). With strut friction (unlocked) the balance that
// gives the starts solves line by line, without pseudo-arclength traces or the pre-sliding
// homotopy: those are what the balance spends in the stick/slip band, and the time domain
// settles the line either way (the YF-16 at 2 mm: the starts cost 1.5 s instead of 7 s, and the
// FRF is 2.1e-4 RMS from the reference instead of 2.0e-4).
// Frequencies are independent and run on `threads` threads (one integrator each).
#include <complex>
#include <cstddef>
#include <string>
#include <vector>

#include "solvers/frf_result.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::solvers {

struct SteppedSineOptions {
  int samples_per_period = 64;       // P, output samples per period (≥ 8)
  int ramp_periods = 3;              // T_r = ramp_periods / f (≥ 0)
  int min_periods = 12;              // periods simulated after the ramp at the first attempt
  int max_periods = 200;             // cap on periods after the ramp
  int average_periods = 4;           // the harmonic is taken over the last average_periods periods
  double tolerance = 1e-4;           // steady-state test above
  int max_period_multiple = 12;      // q of a subharmonic response tried up to this (1: periodic only)
  int threads = 0;                   // 0: std::thread::hardware_concurrency()
  double relative_tolerance = 1e-8;  // integrator (TimeSettings)
  double absolute_tolerance = 1e-10;
  std::string friction = "karnopp";  // TimeSettings::friction
  // "balance": every line starts from the periodic state of the multi-harmonic balance at its
  // frequency, with the drive at full amplitude from t = 0 (no ramp): only the balance's error
  // has to settle. "static": from the static state at rest with the ramp above.
  std::string start = "balance";
  void validate() const;  // throws std::invalid_argument naming the option
};

// First harmonic of samples y_k = y(t0 + k dt), k = 0..n−1, n a whole number of periods of ω:
// Y = (2/n) Σ y_k e^{−iω t_k}, mean = (1/n) Σ y_k, and the distortion
//   D = rms(y − mean − Re(Y e^{iωt})) / (|Y| / √2),
// the RMS of everything outside the mean and the first harmonic relative to the RMS of the
// first harmonic (0 for a pure sine; the square root of the energy fraction outside it).
struct Harmonic {
  std::complex<double> first{0.0, 0.0};
  double mean = 0.0;
  double distortion = 0.0;  // +inf when Y = 0 and the signal is not constant
};
Harmonic first_harmonic(const double* y, int n, double t0_s, double dt_s, double omega_rad_per_s);

struct SteppedSineFrequency {
  double freq_hz = 0.0;
  bool converged = false;
  int periods_to_steady = -1;  // periods after the ramp until the test first held (−1: never; q > 1: all)
  int periods_simulated = 0;   // after the ramp
  int attempts = 0;            // simulations run (always 1: one run, stopped once steady)
  // q: the response repeats every q periods (1 periodic; 0 not steady). converged is q > 0.
  int period_multiple = 0;
  // How far from T-periodic: max over channels and the periods j of the window of
  // |Y_c^(j) − Y_c| / scale_c (Y_c the window's harmonic; ~tolerance when periodic).
  double period_variation = 0.0;
  double relative_change = 0.0;    // the steady-state measure at the last period
  std::vector<double> distortion;  // per channel, over the averaging window
  std::vector<double> mean;        // per channel, mean offset from the static state (channel unit)
  long steps = 0;                  // integrator steps, all attempts
  double seconds = 0.0;            // wall time, all attempts
};

// Above this period_variation a q-periodic line (q > 1) is counted as subharmonic: a single
// period's first harmonic strays from the line's by more than 1 %, the level of the FRF
// accuracy tests, so a T-periodic approximation (a harmonic balance) cannot represent it. Below
// it the line is T-periodic to that accuracy (the YF-16 with its strut friction at 2 mm:
// q = 2-10 at 0.006-0.017 %, the stick/slip switching's own scatter).
inline constexpr double kSubharmonicVariation = 1e-2;

struct SteppedSineReport {
  std::vector<SteppedSineFrequency> frequencies;  // in settings.freq_hz order
  int unconverged_frequencies = 0;
  // Steady with a period multiple q > 1 and a period_variation above kSubharmonicVariation.
  int subharmonic_frequencies = 0;
  double worst_distortion = 0.0;  // over frequencies and channels
  int max_periods_used = 0;
};

// settings.amplitude_m is the shaker amplitude A; the result is per metre of it, method
// "stepped-sine". Throws std::invalid_argument for the gvt configuration (no shaker input), a
// non-positive amplitude or frequency, bad options.
FrfResult frf_stepped_sine(const Aircraft& aircraft, const StaticState& st, const FrfSettings& settings,
                           const SteppedSineOptions& options = {}, SteppedSineReport* report = nullptr);

struct PeriodicState;  // multi_harmonic_balance.hpp (kept out of this header: Eigen)

// The same, every line started from the given periodic state (one per settings.freq_hz, drive
// at full amplitude from t = 0) in place of options.start: a line whose state has no harmonics
// or is not finite (a balance's diverged iterate) is ramped from the static state. For lines a
// balance has already been run on (compute_frf's lines measured in time, frf.hpp).
FrfResult frf_stepped_sine_from(const Aircraft& aircraft, const StaticState& st, const FrfSettings& settings,
                                const std::vector<PeriodicState>& starts, const SteppedSineOptions& options = {},
                                SteppedSineReport* report = nullptr);

// compute_frf's lines measured in time (frf.hpp): the lines of a multi-harmonic-balance FRF where
// the balance is not the response a rig would measure, measured by the stepped sine from the
// balance's state there.
//  - The lines it did not converge on. A balance that fails there (strut friction sticking over
//    part of the cycle, bench/RESULTS.md) has written its last iterate, which is no periodic
//    solution.
//  - With strut friction (unlocked), the converged lines the time domain disagrees with
//    (check_lines_in_time below): the friction element's stick/slip converges only as 1/H in the
//    balance, which leaves the shipped YF-16's lines 2-4 % off at 2 mm (up to 38 % at 1 mm) and
//    0.2-2.8 % at 10 mm. Started from the balance's periodic state, the time domain moves off it
//    within a few periods by about the balance's error (bench/RESULTS.md: where that error
//    against the committed references is above 0.5 %, the third period's first harmonic differs
//    from the balance's by 0.55-1.3 times it, median 1.0, on the YF-16 at 2, 5 and 10 mm).
// The stepped sine of the lines a multi-harmonic-balance FRF measures in time (LinesInTime):
// SteppedSineOptions with the integrator tolerances of `taxi run` (relative 1e-6, absolute 1e-9)
// instead of the reference's 1e-8 / 1e-10. Those lines replace a balance 0.2-11 % off; measured
// on the shipped YF-16 with its strut friction, unlocked, 1-15 Hz at 1, 2, 5 and 10 mm (the
// committed references' lines, 12 channels), they differ from the same lines at 1e-8 / 1e-10 by
// 1.7e-5 / 1.2e-5 / 7e-6 / 5e-6 RMS and at most 1.0e-4 (the steady-state tolerance itself), and
// `taxi frf` takes 19-25 % less time, since with friction 8-12 stick/slip events a period each
// restart the integrator (bench/RESULTS.md). `--method stepped-sine`, the reference, keeps 1e-8.
SteppedSineOptions lines_in_time_options();

struct LinesInTime {
  // in (start unused: each line from the balance's state there). A caller with its own
  // steady-state options sets tolerance and max_periods here and keeps these integrator
  // tolerances.
  SteppedSineOptions stepped = lines_in_time_options();
  // in: with strut friction (unlocked) the balance solves line by line, without traces or
  // homotopy (options_finished_in_time, multi_harmonic_balance.hpp); false: with the options given.
  bool finish_friction_lines = true;
  // in: with strut friction (unlocked), each converged line is run check_periods periods in time
  // from its periodic state (0: no check), and measured in time when the first harmonic of the
  // last of them differs from the balance's by more than check_tolerance in |ln ratio| on any
  // channel (channels below 1e-3 of their largest over the lines are not compared).
  int check_periods = 3;
  double check_tolerance = 5e-3;
  std::vector<std::size_t> lines;  // out: indices into settings.freq_hz measured in time, ascending
  std::vector<double> check;       // out: per line of settings.freq_hz, the check's |ln ratio|; −1 not checked
  int failed_checks = 0;           // out: lines of `lines` measured in time for their check
  // out: lines whose check failed but whose stepped sine did not settle within max_periods, a
  // single period straying from the average by more than kSubharmonicVariation: the balance's
  // converged solution is written there (not in `lines`).
  std::vector<std::size_t> kept_balance;
  SteppedSineReport report;  // out: the stepped sine at those lines, in that order
  double seconds = 0.0;      // out: wall time of the checks and the stepped sine
};

// What compute_frf does with in_time after its multi-harmonic balance (frf.hpp), for a caller
// that runs the balance itself (the diagnosis' replay, with its warm starts): the lines of
// `balance` that `report` says did not converge and, with strut friction (unlocked) and
// in_time.check_periods > 0, the converged lines check_lines_in_time finds off, each measured by
// the stepped sine from states[k] (the balance's periodic state or last iterate there) and written
// over the balance's line; in_time's outputs filled, balance.lines given measured_in_time,
// time_period_multiple and (with a check) time_check. states: one per settings.freq_hz.
struct MultiHarmonicReport;  // multi_harmonic_balance.hpp
void measure_lines_in_time(const Aircraft& aircraft, const StaticState& st, const FrfSettings& settings,
                           const MultiHarmonicReport& report, const std::vector<PeriodicState>& states,
                           FrfResult& balance, LinesInTime& in_time);

// The check of LinesInTime: for each line k of `lines`, from states[k] (the balance's periodic
// state there), `periods` periods of the drive at full amplitude in time, and
//   max_c |ln(Y_c / (A H_c))|
// over the channels c of `balance` whose |H_c| at k is at least 1e-3 of its largest over the
// lines, Y_c the first harmonic of the last period (the samples and integrator of `options`),
// H_c the balance's; +inf where the state has no harmonics or is not finite. One entry per
// entry of `lines`; lines run on options.threads threads.
std::vector<double> check_lines_in_time(const Aircraft& aircraft, const StaticState& st, const FrfSettings& settings,
                                        const FrfResult& balance, const std::vector<PeriodicState>& states,
                                        const std::vector<std::size_t>& lines, int periods,
                                        const SteppedSineOptions& options = {});

}  // namespace taxi::solvers
