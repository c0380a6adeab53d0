#pragma once
// Locked against unlocked struts (the AGILE question, notes seed_003 §1.7): the same shaker FRF in
// both configurations, their difference, the peaks per channel, and the coupled modes of both
// linearized systems matched to each other, so the engineer sees which modes the gear adds, which
// it damps, and how far it moves them.
#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

#include "solvers/aircraft.hpp"
#include "solvers/frf_result.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/time_response.hpp"

namespace taxi::studies {

// One underdamped mode of a coupled (locked or unlocked) linear system.
struct CoupledMode {
  double freq_hz = 0.0;        // undamped |λ|/2π
  double damping_ratio = 0.0;  // −Re λ/|λ|
  // Kinetic energy of the unsprung masses over the whole mode's, Σ m_u |Φ_g q + Δq_g|² / xᴴ M_c x
  // (0 when locked): near 1 for wheel-hop and strut modes.
  double unsprung_energy_fraction = 0.0;
  Eigen::VectorXcd airframe_shape;  // the q part of the mode (GVT modal coordinates)
};

// The coupled modes up to fmax_hz of the configuration, ascending frequency.
std::vector<CoupledMode> coupled_modes(const solvers::Aircraft& aircraft, const solvers::StaticState& st,
                                       solvers::Configuration c, double fmax_hz);

// MAC of two complex shapes: |aᴴb|² / (aᴴa · bᴴb).
double modal_assurance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b);

struct ModeMatchSettings {
  double gear_energy_fraction = 0.5;  // unlocked modes above it are gear modes
  double min_mac = 0.5;               // weaker airframe correlation: no partner
  double mac_tie = 0.02;              // MACs closer than this: the nearer frequency wins
  double shift = 0.02;                // |f_u/f_l − 1| above it: "shifted"
  double damping_factor = 1.25;       // ζ_u > factor·ζ_l (and by damping_floor): "damped"
  double damping_floor = 0.005;       // least change in ζ that counts
};

struct ModePair {
  int locked = -1, unlocked = -1;  // indices into ModalComparison::locked / unlocked; −1: none
  double mac = std::numeric_limits<double>::quiet_NaN();
  // "added by the gear" (gear mode, or an airframe mode with no locked partner), "suppressed"
  // (locked mode with no oscillatory unlocked partner: overdamped by the strut or moved above
  // fmax), else a comma-separated list of "damped" / "less damped" / "shifted down" / "shifted up",
  // or "unchanged".
  std::string classification;
};

struct ModalComparison {
  std::vector<CoupledMode> locked, unlocked;
  std::vector<ModePair> pairs;  // matched pairs in locked order, then unmatched unlocked modes
};

// Greedy matching on the airframe-part MAC (ties within mac_tie broken by the nearer frequency);
// unlocked gear modes are never matched.
ModalComparison compare_modes(std::vector<CoupledMode> locked, std::vector<CoupledMode> unlocked,
                              const ModeMatchSettings& s = {});

// Per channel: the largest |value| and where it occurs (frequency for an FRF, time for a time
// history) in each configuration, and unlocked over locked (NaN when the locked peak is zero,
// e.g. a locked strut's stroke).
struct PeakRow {
  std::string channel, unit;
  double locked_peak = 0.0, locked_at = 0.0, unlocked_peak = 0.0, unlocked_at = 0.0;
  double ratio = std::numeric_limits<double>::quiet_NaN();
};

struct FrfComparison {
  solvers::FrfResult locked, unlocked;  // same frequencies, channels, drive
  // unlocked − locked, [channel][frequency]
  std::vector<std::vector<std::complex<double>>> difference;
  std::vector<PeakRow> peaks;
  ModalComparison modes;
  // Lines (indices into the grid) the multi-harmonic balance did not converge on and the
  // stepped sine measured in time, per configuration (compute_frf's in_time).
  std::vector<std::size_t> locked_in_time, unlocked_in_time;
};

// The FRF of the settings (its configuration is ignored) in both configurations: compute_frf
// for each, so method "auto" may use harmonic balance, with the lines that balance does not
// converge on measured in time, as `taxi frf` does. Modes up to fmax_hz (default: the top of
// the frequency grid, with a 25 % margin).
FrfComparison compare_frf(const solvers::Aircraft& aircraft, const solvers::FrfSettings& settings, double fmax_hz = 0.0,
                          const ModeMatchSettings& match = {});

// Peaks of two FRFs over the same grid and channels; throws std::invalid_argument naming the
// mismatch otherwise.
std::vector<PeakRow> frf_peaks(const solvers::FrfResult& locked, const solvers::FrfResult& unlocked);

// The same ground input (a taxi run over a profile, or shakers) in time, locked and unlocked.
struct TimeComparison {
  solvers::TimeSettings settings;               // as run (configuration: unlocked; locked differs only there)
  solvers::TimeResult locked, unlocked;         // same output times and channels
  std::vector<std::vector<double>> difference;  // unlocked − locked, [channel][sample]
  std::vector<PeakRow> peaks;                   // largest |value| and its time (s)
  ModalComparison modes;
};

// simulate() in both configurations (the two runs on two threads: the aircraft, static state and
// ground are shared read-only, each run has its own integrator). Channels: the settings', else
// default_channels(). Modes up to fmax_hz.
TimeComparison compare_time(const solvers::Aircraft& aircraft, const solvers::GroundInput& ground,
                            const solvers::TimeSettings& settings, double fmax_hz, const ModeMatchSettings& match = {});

// Peaks of two time histories on the same output times and channels; throws
// std::invalid_argument naming the mismatch otherwise.
std::vector<PeakRow> time_peaks(const solvers::TimeResult& locked, const solvers::TimeResult& unlocked);

}  // namespace taxi::studies
