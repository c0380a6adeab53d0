#pragma once
// Replay of measured tests: simulate one test of a `taxi-measured` file with a case, exactly as
// it was measured (configuration, driven gears, shaker phases and amplitude, frequency lines;
// runway profile, speed and start, the case's tyre footprints; shaker histories; the measured channels at the measured
// sample times), and return the simulated channels in the measured layout.
//
// Built for repeated calls (a parameter fit replays hundreds of times): a Replayer holds one
// Aircraft and its static equilibrium, solved once; linear FRFs reuse one pole-residue model per
// (configuration, drive, channel list), built on first use; a Selection replays a subset of the
// lines or samples only. A Replayer is immutable apart from that cache (mutex-protected), so one
// can be shared by threads. A changed case is a new Replayer.
#include <complex>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cases/case.hpp"
#include "io/measured_data.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::solvers {
class PoleResidueModel;
}

namespace taxi::validation {

// A subset of a test's frequency lines (frf) or samples (time): increasing indices into
// freq_hz / t_s. Default: every line or sample.
struct Selection {
  bool everything = true;
  std::vector<std::size_t> indices;  // used when !everything; increasing, no repeats

  static Selection all() { return {}; }
  static Selection of(std::vector<std::size_t> indices) { return {false, std::move(indices)}; }
  // Every index i with lo <= abscissa[i] <= hi.
  static Selection range(const std::vector<double>& abscissa, double lo, double hi);
  // The indices as a list (0..n-1 when everything); throws std::invalid_argument when an index is
  // out of range or the list is not increasing.
  [[nodiscard]] std::vector<std::size_t> resolve(std::size_t n) const;
};

// v[idx[0]], v[idx[1]], ...: the entries of a resolved selection.
template <class T>
std::vector<T> picked(const std::vector<T>& v, const std::vector<std::size_t>& idx) {
  std::vector<T> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(v[i]);
  return out;
}

// The lines or samples of a test (abscissa and channels) on a selection; other fields copied.
io::MeasuredTest select(const io::MeasuredTest& test, const Selection& selection);

// Periodic solutions of the multi-harmonic balance per test and line, kept across replays so
// that the next replay of the same line starts from the last solution (a fit replays the same
// tests at nearby parameters many times: solvers::MultiHarmonicWarmStart). Belongs to the
// workspace of one fit (validation/fit_candidate.cpp), shared by the Replayers it builds, never
// a global. Thread-safe (a mutex); a replay with `store = false` (the options' warm_store) only
// reads it, so that replays running in threads (a Jacobian's columns) see what the serial
// replay before them stored, whatever their order: the results do not depend on the thread count.
class HarmonicStateCache {
 public:
  // The starts of a test's lines idx, or empty when a line has none. key names the test.
  [[nodiscard]] std::vector<solvers::LineStart> starts(const std::string& key,
                                                       const std::vector<std::size_t>& idx) const;
  void store(const std::string& key, const std::vector<std::size_t>& idx,
             const std::vector<solvers::LineStart>& solved);
  [[nodiscard]] std::size_t lines() const;  // lines held, over every test
  // A new cache holding this one's solutions: a fit's workspace seeded with the baseline's
  // (DiagnosisContext::seeded_harmonic_states).
  [[nodiscard]] std::shared_ptr<HarmonicStateCache> copy() const;
  // From now on store() keeps nothing. The baseline's cache once its replays are done: the
  // candidates replay the baseline again from their threads, and what a fit is seeded with must
  // not depend on their order.
  void freeze();

 private:
  mutable std::mutex mutex_;
  bool frozen_ = false;
  std::map<std::string, std::map<std::size_t, solvers::LineStart>> lines_;
};

struct ReplayOptions {
  // FRF tests: "auto" (multi-harmonic balance for nonlinear gears or where a linear tyre would
  // lift off, as `taxi frf`; else pole-residue), "direct", "pole-residue",
  // "multi-harmonic-balance", "harmonic-balance" (first harmonic only), "stepped-sine" (the
  // nonlinear equations integrated to steady state per line, solvers/stepped_sine.hpp; one
  // thread per replay).
  std::string frf_method = "auto";
  // Time tests (and stepped-sine): integrator tolerances and friction mode (TimeSettings).
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-10;
  std::string friction = "karnopp";
  // Output rate for non-uniform sample times: oversampling / (smallest sample interval), then
  // 4-point Lagrange interpolation to the measured times (see replay_time). ≥ 2.
  int oversampling = 8;
  // Runway tests: the tyre footprint of each gear is the case's ([gear.tyre]
  // footprint_length_m, 0 = point contact), as in `taxi run`; a length here replaces the case's
  // for that gear point (0 forces point contact).
  std::map<std::string, double> contact_length_m;
  // Multi-harmonic replays: warm starts from (and, with warm_store, solutions into) this cache;
  // none: every replay starts cold.
  std::shared_ptr<HarmonicStateCache> harmonic_states;
  bool warm_store = true;
  // Multi-harmonic replays: the lines the balance does not converge on are measured in time by
  // the stepped sine from its last iterate (solvers::measure_lines_in_time, as `taxi frf`'s
  // default --unconverged time; no --time-check). false: the last iterate is compared.
  bool unconverged_in_time = true;
};

struct ReplayResult {
  std::string test_id, kind;  // kind "frf" | "time"
  // What was run: the FRF method actually used ("pole-residue", "harmonic-balance", ...), or for
  // time tests how the outputs reached the measured times ("exact sample times, rate R Hz" or
  // "4-point Lagrange interpolation from R Hz").
  std::string method;
  std::vector<std::size_t> indices;                    // the selected lines/samples of the measured test
  std::vector<double> abscissa;                        // freq_hz or t_s at those indices
  std::vector<std::string> channel_names;              // the measured test's channels, in its order
  std::vector<std::vector<std::complex<double>>> frf;  // [channel][selected line]   (frf)
  std::vector<std::vector<double>> time;               // [channel][selected sample] (time)
  std::vector<std::string> notes;                      // e.g. lead-gear offset applied, lift-off switch
};

// The simulated values of a replay as a MeasuredTest with the measured test's metadata (for
// writing with io::write_measured, e.g. the replay file of the diagnosis).
io::MeasuredTest as_measured_test(const io::MeasuredTest& measured, const ReplayResult& replay);

class Replayer {
 public:
  explicit Replayer(const cases::Case& c, ReplayOptions options = {});
  explicit Replayer(std::shared_ptr<const solvers::Aircraft> aircraft, ReplayOptions options = {});
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  [[nodiscard]] const solvers::Aircraft& aircraft() const { return *aircraft_; }
  [[nodiscard]] const std::shared_ptr<const solvers::Aircraft>& aircraft_ptr() const { return aircraft_; }
  [[nodiscard]] const solvers::StaticState& static_state() const { return static_; }
  [[nodiscard]] const ReplayOptions& options() const { return options_; }

  // Throws std::invalid_argument / std::runtime_error naming the test and what is wrong (a gear
  // or channel the case lacks, a time test starting before t = 0, ...).
  [[nodiscard]] ReplayResult replay(const io::MeasuredTest& test, const Selection& selection = Selection::all()) const;

 private:
  ReplayResult replay_frf(const io::MeasuredTest& test, const std::vector<std::size_t>& idx) const;
  ReplayResult replay_time(const io::MeasuredTest& test, const std::vector<std::size_t>& idx) const;
  std::shared_ptr<const solvers::PoleResidueModel> linear_model(const io::MeasuredTest& test,
                                                                const std::string& configuration) const;

  std::shared_ptr<const solvers::Aircraft> aircraft_;
  ReplayOptions options_;
  solvers::StaticState static_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::shared_ptr<const solvers::PoleResidueModel>> linear_models_;
  mutable std::map<std::string, bool> lifts_off_;  // per linear model key and amplitude
};

// The runway distance of the reference gear at t = 0 for RunwayGround: the spec puts the NOSE
// gear at nose_gear_start_m, RunwayGround puts its lead gear (most forward point) at
// motion.x0_m. They differ when the nose gear is not the most forward gear:
//   x0_lead = nose_gear_start_m + (x_nose − x_lead)   (x aft, so the lead gear is ahead).
// The nose gear is the gear whose point name contains "nose" (case-insensitive) when there is
// exactly one, else the lead gear. note (optional) says which.
double lead_gear_start_m(const solvers::Aircraft& aircraft, double nose_gear_start_m, std::string* note = nullptr);

}  // namespace taxi::validation
