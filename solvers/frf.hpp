#pragma once
// Frequency response to shaker (base) excitation under a subset of the tyres, as in the AGILE
// tests: ξ_g = a_g e^{iφ_g} per unit shaker amplitude. Two independent paths:
//  - direct: solve (K_c − ω² M_c + iω D_c) X = (B_k + iω B_d) ξ̂ at every frequency;
//  - pole-residue: eigendecomposition A = V Λ V⁻¹ of the first-order system ż = A z + B₀ξ + B₁ξ̇
//    once, then H(iω) = Σ_k R_k / (iω − λ_k) + E + iω F (handles non-proportional damping).
#include <memory>

#include "solvers/frf_result.hpp"
#include "solvers/linear_system.hpp"

namespace taxi::solvers {

// The settings' channels, or default_channels() when none are given.
std::vector<std::string> channels_or_default(const Aircraft& aircraft, const FrfSettings& s);

// Complex drive vector per gear from the settings (unit amplitude, phases in degrees).
// Throws std::invalid_argument for an unknown or duplicated gear or a phase count mismatch.
std::vector<std::complex<double>> drive_vector(const Aircraft& aircraft, const FrfSettings& s);

FrfResult frf_direct(const Aircraft& aircraft, const LinearSystem& sys, const FrfSettings& s);
FrfResult frf_pole_residue(const Aircraft& aircraft, const LinearSystem& sys, const FrfSettings& s);

// The pole-residue model itself, for repeated evaluation on other grids.
class PoleResidueModel {
 public:
  PoleResidueModel(const Aircraft& aircraft, const LinearSystem& sys, const FrfSettings& s);
  ~PoleResidueModel();
  PoleResidueModel(PoleResidueModel&&) noexcept;
  PoleResidueModel& operator=(PoleResidueModel&&) noexcept;
  // response[c][k] for the given frequencies.
  [[nodiscard]] std::vector<std::vector<std::complex<double>>> evaluate(const std::vector<double>& freq_hz) const;
  [[nodiscard]] const std::vector<std::complex<double>>& poles() const;
  [[nodiscard]] const std::vector<std::string>& channel_names() const { return names_; }
  [[nodiscard]] const std::vector<std::string>& channel_units() const { return units_; }

 private:
  std::vector<std::string> names_, units_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The frequency grid fmin, fmin + df, ..., ≤ fmax (+ round-off). Throws on bad bounds.
std::vector<double> frequency_grid(double fmin_hz, double fmax_hz, double df_hz);

// "auto" → multi-harmonic balance when the configuration's gears are nonlinear, else
// pole-residue (compute_frf also switches to the balance when a linear tyre would lift off at
// the shaker amplitude). "harmonic-balance" is the first-harmonic describing-function balance.
std::string resolve_method(const Aircraft& aircraft, const FrfSettings& s);

// True when the linear FRF's tyre-force amplitude reaches the static tyre load at some frequency.
bool linear_response_lifts_off(const Aircraft& aircraft, const StaticState& st, const LinearSystem& sys,
                               const FrfSettings& s);

// Static state, gear linearization or harmonic balance, FRF by the method of the settings:
// the whole job. The result's settings.method is the method actually used. "stepped-sine"
// (never chosen by "auto") integrates the nonlinear gears in time at every frequency with the
// default SteppedSineOptions (solvers/stepped_sine.hpp).
// With hb_report, a first-harmonic balance's per-frequency convergence and contact loss go
// there; with mhb_report, a multi-harmonic balance's per-line H, residual and stability (each
// left empty by the other methods).
// With mhb_options, the multi-harmonic balance runs with them (e.g. a progress callback).
// With in_time (stepped_sine.hpp), the lines the multi-harmonic balance does not converge on are
// measured in time instead: the stepped sine at those lines, each started from the balance's
// last iterate there, written over the iterate; /lines then also holds measured_in_time (1 at
// those lines) and time_period_multiple (the stepped sine's q there, −1 elsewhere). /lines/
// converged stays the balance's own verdict. Without it the last iterate is written.
struct HarmonicBalanceReport;
struct MultiHarmonicReport;
struct MultiHarmonicOptions;
struct LinesInTime;
FrfResult compute_frf(const Aircraft& aircraft, const FrfSettings& s, HarmonicBalanceReport* hb_report = nullptr,
                      MultiHarmonicReport* mhb_report = nullptr, const MultiHarmonicOptions* mhb_options = nullptr,
                      LinesInTime* in_time = nullptr);

}  // namespace taxi::solvers
