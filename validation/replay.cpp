#include "validation/replay.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "runway/encounter.hpp"
#include "runway/profile.hpp"
#include "runway/shaker_input.hpp"
#include "solvers/frf.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/stepped_sine.hpp"
#include "solvers/time_response.hpp"

namespace taxi::validation {

using cd = std::complex<double>;
using io::MeasuredTest;

Selection Selection::range(const std::vector<double>& abscissa, double lo, double hi) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < abscissa.size(); ++i)
    if (abscissa[i] >= lo && abscissa[i] <= hi) idx.push_back(i);
  return of(std::move(idx));
}

std::vector<std::size_t> Selection::resolve(std::size_t n) const {
  if (everything) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  for (std::size_t j = 0; j < indices.size(); ++j) {
    if (indices[j] >= n)
      throw std::invalid_argument("selection: index " + std::to_string(indices[j]) + " beyond the " +
                                  std::to_string(n) + " lines/samples of the test");
    if (j > 0 && indices[j] <= indices[j - 1])
      throw std::invalid_argument("selection: indices must be increasing without repeats");
  }
  return indices;
}

MeasuredTest select(const MeasuredTest& test, const Selection& selection) {
  if (selection.everything) return test;
  MeasuredTest out = test;
  const bool frf = test.kind == "frf";
  const std::vector<double>& x = frf ? test.freq_hz : test.t_s;
  const std::vector<std::size_t> idx = selection.resolve(x.size());
  if (frf) {
    out.freq_hz = picked(x, idx);
    for (auto& ch : out.frf_channels) ch = picked(ch, idx);
  } else {
    out.t_s = picked(x, idx);
    for (auto& ch : out.time_channels) ch = picked(ch, idx);
    for (auto& [point, z] : out.shaker_inputs) z = picked(z, idx);
  }
  return out;
}

MeasuredTest as_measured_test(const MeasuredTest& measured, const ReplayResult& replay) {
  MeasuredTest out = select(measured, Selection::of(replay.indices));
  if (out.channel_names != replay.channel_names)
    throw std::invalid_argument("replay of test '" + measured.id + "': channels differ from the measured test");
  if (measured.kind == "frf") {
    out.frf_channels = replay.frf;
  } else {
    out.time_channels = replay.time;
  }
  out.description = "simulated (" + replay.method + ") replay of: " + measured.description;
  return out;
}

double lead_gear_start_m(const solvers::Aircraft& aircraft, double nose_gear_start_m, std::string* note) {
  if (aircraft.num_gears() == 0) throw std::invalid_argument("runway replay: the case has no gear");
  int lead = 0, nose = -1, nose_count = 0;
  for (int g = 0; g < aircraft.num_gears(); ++g) {
    const auto& p = aircraft.modal().point(aircraft.gear_points()[static_cast<std::size_t>(g)]);
    const auto& q = aircraft.modal().point(aircraft.gear_points()[static_cast<std::size_t>(lead)]);
    if (p.x_m < q.x_m) lead = g;
    std::string name = aircraft.gears()[static_cast<std::size_t>(g)].point;
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (name.find("nose") != std::string::npos) {
      nose = g;
      ++nose_count;
    }
  }
  if (nose_count != 1) {
    if (note)
      *note = "no single gear point named '*nose*': the most forward gear '" +
              aircraft.gears()[static_cast<std::size_t>(lead)].point + "' is taken as the nose gear";
    return nose_gear_start_m;
  }
  const double x_nose = aircraft.modal().point(aircraft.gear_points()[static_cast<std::size_t>(nose)]).x_m;
  const double x_lead = aircraft.modal().point(aircraft.gear_points()[static_cast<std::size_t>(lead)]).x_m;
  if (note) {
    if (nose == lead || x_nose == x_lead) {
      *note = "";
    } else {
      std::ostringstream s;
      s << "nose gear '" << aircraft.gears()[static_cast<std::size_t>(nose)].point << "' is " << (x_nose - x_lead)
        << " m aft of the most forward gear '" << aircraft.gears()[static_cast<std::size_t>(lead)].point
        << "': runway start shifted accordingly";
      *note = s.str();
    }
  }
  // x_lead(t) = x_nose(t) + (x_nose − x_lead): the lead gear is that far ahead on the runway.
  return nose_gear_start_m + (x_nose - x_lead);
}

std::vector<solvers::LineStart> HarmonicStateCache::starts(const std::string& key,
                                                           const std::vector<std::size_t>& idx) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = lines_.find(key);
  if (it == lines_.end()) return {};
  std::vector<solvers::LineStart> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) {
    const auto line = it->second.find(i);
    if (line == it->second.end()) return {};
    out.push_back(line->second);
  }
  return out;
}

void HarmonicStateCache::store(const std::string& key, const std::vector<std::size_t>& idx,
                               const std::vector<solvers::LineStart>& solved) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (frozen_) return;
  auto& test = lines_[key];
  for (std::size_t j = 0; j < idx.size() && j < solved.size(); ++j)
    if (solved[j].harmonics > 0) test[idx[j]] = solved[j];
}

std::shared_ptr<HarmonicStateCache> HarmonicStateCache::copy() const {
  auto out = std::make_shared<HarmonicStateCache>();
  std::lock_guard<std::mutex> lock(mutex_);
  out->lines_ = lines_;
  return out;
}

void HarmonicStateCache::freeze() {
  std::lock_guard<std::mutex> lock(mutex_);
  frozen_ = true;
}

std::size_t HarmonicStateCache::lines() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const auto& [key, test] : lines_) n += test.size();
  return n;
}

Replayer::Replayer(const cases::Case& c, ReplayOptions options)
    : Replayer(std::make_shared<const solvers::Aircraft>(c), std::move(options)) {}

Replayer::Replayer(std::shared_ptr<const solvers::Aircraft> aircraft, ReplayOptions options)
    : aircraft_(std::move(aircraft)), options_(std::move(options)) {
  if (!aircraft_) throw std::invalid_argument("replay: no aircraft");
  if (options_.oversampling < 2) throw std::invalid_argument("replay: oversampling must be >= 2");
  static const std::vector<std::string> methods = {
      "auto", "direct", "pole-residue", "multi-harmonic-balance", "harmonic-balance", "stepped-sine"};
  if (std::find(methods.begin(), methods.end(), options_.frf_method) == methods.end())
    throw std::invalid_argument(
        "replay: FRF method '" + options_.frf_method +
        "': expected auto, direct, pole-residue, multi-harmonic-balance, harmonic-balance or stepped-sine");
  for (const auto& [point, length] : options_.contact_length_m) {
    if (aircraft_->gear_index(point) < 0)
      throw std::invalid_argument("replay: contact length for '" + point + "', which is not a gear of the case");
    if (!(std::isfinite(length) && length >= 0.0))
      throw std::invalid_argument("replay: contact length of '" + point + "' must be finite and >= 0 m");
  }
  // Solved once: every replay of every test starts from it.
  static_ = solvers::solve_static_equilibrium(*aircraft_);
}

Replayer::~Replayer() = default;

ReplayResult Replayer::replay(const MeasuredTest& test, const Selection& selection) const {
  try {
    if (test.kind == "frf") return replay_frf(test, selection.resolve(test.freq_hz.size()));
    if (test.kind == "time") return replay_time(test, selection.resolve(test.t_s.size()));
    throw std::invalid_argument("kind '" + test.kind + "': expected frf or time");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("replay of test '" + test.id + "': " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("replay of test '" + test.id + "': " + e.what());
  }
}

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

std::string model_key(const MeasuredTest& t) {
  std::ostringstream k;
  k.precision(17);
  k << t.configuration << '|' << join(t.driven_gears) << '|';
  for (double p : t.shaker_phase_deg) k << p << ',';
  k << '|' << join(t.channel_names);
  return k.str();
}

solvers::FrfSettings settings_of(const MeasuredTest& t, std::vector<double> freq_hz) {
  solvers::FrfSettings s;
  s.configuration = solvers::configuration_from_string(t.configuration);
  s.driven_gears = t.driven_gears;
  s.phase_deg = t.shaker_phase_deg;
  s.amplitude_m = t.shaker_amplitude_m;
  s.freq_hz = std::move(freq_hz);
  s.channels = t.channel_names;
  return s;
}

// The result's channels in the order the measured test lists them.
std::vector<std::vector<cd>> in_measured_order(const MeasuredTest& t, const std::vector<std::string>& names,
                                               std::vector<std::vector<cd>> response) {
  if (names == t.channel_names) return response;
  std::vector<std::vector<cd>> out;
  for (const auto& want : t.channel_names) {
    const auto it = std::find(names.begin(), names.end(), want);
    if (it == names.end()) throw std::runtime_error("the solver did not return channel '" + want + "'");
    out.push_back(std::move(response[static_cast<std::size_t>(it - names.begin())]));
  }
  return out;
}

}  // namespace

std::shared_ptr<const solvers::PoleResidueModel> Replayer::linear_model(const MeasuredTest& test,
                                                                        const std::string& configuration) const {
  const std::string key = model_key(test);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = linear_models_.find(key);
    if (it != linear_models_.end()) return it->second;
  }
  // Built outside the lock (an eigendecomposition); a race builds it twice, harmlessly.
  const solvers::FrfSettings s = settings_of(test, {});
  const solvers::LinearSystem sys = solvers::assemble_linear_system(
      *aircraft_, solvers::linearize_gears(*aircraft_, static_), solvers::configuration_from_string(configuration));
  auto model = std::make_shared<const solvers::PoleResidueModel>(*aircraft_, sys, s);
  std::lock_guard<std::mutex> lock(mutex_);
  return linear_models_.emplace(key, std::move(model)).first->second;
}

ReplayResult Replayer::replay_frf(const MeasuredTest& test, const std::vector<std::size_t>& idx) const {
  ReplayResult r;
  r.test_id = test.id;
  r.kind = test.kind;
  r.indices = idx;
  r.channel_names = test.channel_names;
  for (std::size_t i : idx) r.abscissa.push_back(test.freq_hz.at(i));
  solvers::FrfSettings s = settings_of(test, r.abscissa);
  (void)solvers::drive_vector(*aircraft_, s);  // unknown gear, phase count: a clear message now

  std::string method = options_.frf_method;
  if (method == "auto") {
    // Nonlinear gears: still the first-harmonic balance (issue 16, item 3, open). The
    // multi-harmonic balance is what `taxi frf` and `taxi compare` use, and with
    // --method multi-harmonic-balance a fit's replays start each line from the last solution
    // (options.harmonic_states); but with strut friction at small amplitude its lines cost
    // 0.1-0.3 s and often do not converge, so the 6-test nonlinear diagnosis took more than
    // 45 min against minutes (bench/RESULTS.md), and the hidden-effect tests would not fit CI.
    method = solvers::has_nonlinear_gear(*aircraft_, s.configuration) ? "harmonic-balance" : "pole-residue";
    if (method == "pole-residue") {
      // As compute_frf: a linear tyre still lifts off where the linear tyre-force amplitude would
      // exceed its static load; decided on the test's full line list, so that the method does not
      // depend on the selection.
      std::ostringstream key;
      key.precision(17);
      key << model_key(test) << '|' << test.shaker_amplitude_m << '|' << test.freq_hz.front() << '|'
          << test.freq_hz.back() << '|' << test.freq_hz.size();
      bool lifts = false;
      bool known = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto it = lifts_off_.find(key.str());
        if (it != lifts_off_.end()) {
          lifts = it->second;
          known = true;
        }
      }
      if (!known) {
        const solvers::LinearSystem sys =
            solvers::assemble_linear_system(*aircraft_, solvers::linearize_gears(*aircraft_, static_), s.configuration);
        lifts = solvers::linear_response_lifts_off(*aircraft_, static_, sys, settings_of(test, test.freq_hz));
        std::lock_guard<std::mutex> lock(mutex_);
        lifts_off_[key.str()] = lifts;
      }
      if (lifts) {
        method = "harmonic-balance";
        r.notes.push_back("linear gear, but a tyre would lift off at this amplitude: harmonic balance");
      }
    }
  }
  r.method = method;
  if (idx.empty()) {
    r.frf.assign(test.channel_names.size(), {});
    return r;
  }
  if (method == "pole-residue") {
    const auto model = linear_model(test, test.configuration);
    r.frf = in_measured_order(test, model->channel_names(), model->evaluate(r.abscissa));
  } else if (method == "direct") {
    const solvers::LinearSystem sys =
        solvers::assemble_linear_system(*aircraft_, solvers::linearize_gears(*aircraft_, static_), s.configuration);
    solvers::FrfResult fr = solvers::frf_direct(*aircraft_, sys, s);
    r.frf = in_measured_order(test, fr.settings.channels, std::move(fr.response));
  } else if (method == "multi-harmonic-balance") {
    solvers::MultiHarmonicReport report;
    // Warm starts: the test's lines by the measured test's own line indices (a selection's
    // lines keep their starts whatever else is selected), under a key that names the test and
    // everything the balance's unknowns depend on.
    solvers::MultiHarmonicWarmStart warm;
    std::string key;
    if (options_.harmonic_states) {
      std::ostringstream k;
      k.precision(17);
      k << test.id << '|' << model_key(test) << '|' << test.shaker_amplitude_m;
      key = k.str();
      warm.starts = options_.harmonic_states->starts(key, idx);
    }
    std::vector<solvers::PeriodicState> states;
    solvers::FrfResult fr = solvers::frf_multi_harmonic_balance(*aircraft_, static_, s, {}, &report,
                                                                options_.unconverged_in_time ? &states : nullptr,
                                                                options_.harmonic_states ? &warm : nullptr);
    if (options_.harmonic_states && options_.warm_store) options_.harmonic_states->store(key, idx, warm.solved);
    if (report.unconverged_lines > 0 && options_.unconverged_in_time) {
      // As `taxi frf --unconverged time --time-check 0`: the last iterate is no periodic
      // solution, so those lines are measured in time from it (one thread: a fit parallelizes
      // over tests and candidates). No check of the converged lines: it would send nearly every
      // friction line to the time domain, at a cost a fit's hundreds of replays cannot carry.
      solvers::LinesInTime in_time;
      in_time.check_periods = 0;
      in_time.stepped.threads = 1;
      in_time.stepped.friction = options_.friction;
      solvers::measure_lines_in_time(*aircraft_, static_, s, report, states, fr, in_time);
      r.notes.push_back("multi-harmonic balance: " + std::to_string(report.unconverged_lines) + " of " +
                        std::to_string(s.freq_hz.size()) +
                        " lines not converged, measured in time (stepped sine from the last iterate; " +
                        std::to_string(in_time.report.unconverged_frequencies) + " of them not steady)");
    } else if (report.unconverged_lines > 0) {
      r.notes.push_back("multi-harmonic balance: " + std::to_string(report.unconverged_lines) + " of " +
                        std::to_string(s.freq_hz.size()) + " lines not converged (their last iterate is compared)");
    }
    if (report.unstable_lines > 0)
      r.notes.push_back("multi-harmonic balance: no stable periodic solution at " +
                        std::to_string(report.unstable_lines) + " of " + std::to_string(s.freq_hz.size()) + " lines");
    r.frf = in_measured_order(test, fr.settings.channels, std::move(fr.response));
  } else if (method == "harmonic-balance") {
    solvers::HarmonicBalanceReport report;
    solvers::FrfResult fr = solvers::frf_harmonic_balance(*aircraft_, static_, s, {}, &report);
    if (report.unconverged_frequencies > 0)
      r.notes.push_back("harmonic balance: " + std::to_string(report.unconverged_frequencies) + " of " +
                        std::to_string(s.freq_hz.size()) + " lines not converged (their last iterate is compared)");
    if (report.contact_lost_frequencies > 0)
      r.notes.push_back("harmonic balance: a tyre leaves the ground over part of the cycle at " +
                        std::to_string(report.contact_lost_frequencies) + " of " + std::to_string(s.freq_hz.size()) +
                        " lines (first harmonic approximate there)");
    r.frf = in_measured_order(test, fr.settings.channels, std::move(fr.response));
  } else {  // stepped-sine: the nonlinear equations in time, to steady state per line
    solvers::SteppedSineOptions so;
    so.relative_tolerance = options_.relative_tolerance;
    so.absolute_tolerance = options_.absolute_tolerance;
    so.friction = options_.friction;
    so.threads = 1;  // a fit parallelizes over tests or candidates, not inside one replay
    solvers::SteppedSineReport report;
    solvers::FrfResult fr = solvers::frf_stepped_sine(*aircraft_, static_, s, so, &report);
    if (report.unconverged_frequencies > 0)
      r.notes.push_back("stepped sine: " + std::to_string(report.unconverged_frequencies) +
                        " lines not steady after the maximum number of periods");
    if (report.subharmonic_frequencies > 0)
      r.notes.push_back("stepped sine: " + std::to_string(report.subharmonic_frequencies) +
                        " lines subharmonic (steady only over several periods of the drive; first harmonic over "
                        "whole multiples of that period)");
    r.frf = in_measured_order(test, fr.settings.channels, std::move(fr.response));
  }
  return r;
}

namespace {

// 4-point Lagrange interpolation of y on the uniform grid t_k = k·dt at time t.
//   p(t) = Σ_j y_j Π_{m≠j} (t − t_m)/(t_j − t_m) over the 4 grid points around t
// (error ~ h⁴ y⁗ / 24·(9/16): far below the solver tolerance at 8× oversampling of the
// measured rate, which itself resolves the signal).
double lagrange4(const std::vector<double>& y, double dt, double t) {
  const auto n = static_cast<long>(y.size());
  const double u = t / dt;
  auto k = static_cast<long>(std::floor(u));
  long first = std::clamp(k - 1, 0L, std::max(0L, n - 4));
  const long count = std::min(4L, n);
  double p = 0.0;
  for (long j = first; j < first + count; ++j) {
    double l = 1.0;
    for (long m = first; m < first + count; ++m)
      if (m != j) l *= (u - static_cast<double>(m)) / static_cast<double>(j - m);
    p += y[static_cast<std::size_t>(j)] * l;
  }
  return p;
}

}  // namespace

ReplayResult Replayer::replay_time(const MeasuredTest& test, const std::vector<std::size_t>& idx) const {
  ReplayResult r;
  r.test_id = test.id;
  r.kind = test.kind;
  r.indices = idx;
  r.channel_names = test.channel_names;
  for (std::size_t i : idx) r.abscissa.push_back(test.t_s.at(i));
  r.time.assign(test.channel_names.size(), {});
  if (idx.empty()) return r;
  const std::vector<double>& t_all = test.t_s;
  if (t_all.front() < 0.0) {
    std::ostringstream m;
    m << "t_s starts at " << t_all.front()
      << " s; a replay starts from the static state at t = 0 s, so samples before 0 cannot be simulated";
    throw std::invalid_argument(m.str());
  }
  const solvers::Configuration config = solvers::configuration_from_string(test.configuration);

  // Output timing. Uniform measured samples on the grid k·dt: simulate at 1/dt and take the
  // samples as they are (CVODE stops exactly at every output time). Otherwise: a uniform grid
  // oversampling× finer than the smallest measured interval, interpolated (lagrange4).
  const std::size_t n = t_all.size();
  double dt = n > 1 ? (t_all.back() - t_all.front()) / static_cast<double>(n - 1) : 0.0;
  bool uniform = n > 1 && dt > 0.0;
  for (std::size_t k = 0; uniform && k < n; ++k)
    uniform = std::abs(t_all[k] - (t_all.front() + static_cast<double>(k) * dt)) <= 1e-6 * dt;
  if (uniform) {
    const double u0 = t_all.front() / dt;
    uniform = std::abs(u0 - std::round(u0)) <= 1e-6;
  }
  const double t_last = r.abscissa.back();
  double rate_hz = 0.0;
  if (uniform) {
    rate_hz = 1.0 / dt;
  } else {
    double min_dt = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < n; ++k) min_dt = std::min(min_dt, t_all[k] - t_all[k - 1]);
    if (!std::isfinite(min_dt)) min_dt = std::max(t_last, 1e-3);  // a single sample
    rate_hz = options_.oversampling / min_dt;
    // Cap the output length (memory): 4e6 samples per channel.
    if (t_last * rate_hz > 4e6) rate_hz = 4e6 / t_last;
  }
  solvers::TimeSettings ts;
  ts.configuration = config;
  ts.output_rate_hz = rate_hz;
  // Two grid intervals past the last sample so the interpolation stencil is inside the output.
  ts.t_end_s = uniform ? t_last : t_last + 2.0 / rate_hz;
  if (!(ts.t_end_s > 0.0)) ts.t_end_s = 2.0 / rate_hz;  // a lone sample at t = 0
  ts.relative_tolerance = options_.relative_tolerance;
  ts.absolute_tolerance = options_.absolute_tolerance;
  ts.friction = options_.friction;
  ts.channels = test.channel_names;

  solvers::TimeResult res;
  if (test.input == "runway") {
    std::string note;
    const double x0 = lead_gear_start_m(*aircraft_, test.nose_gear_start_m, &note);
    if (!note.empty()) r.notes.push_back(note);
    // Footprints as `taxi run` uses them: the case's ([gear.tyre] footprint_length_m, 0 = point
    // contact), each replaced by the options' length where they name the gear.
    std::vector<double> contact = solvers::gear_contact_lengths_m(*aircraft_);
    for (const auto& [point, length] : options_.contact_length_m)
      contact[static_cast<std::size_t>(aircraft_->gear_index(point))] = length;
    const solvers::RunwayGround ground(*aircraft_, runway::measured(test.profile_x_m, test.profile_z_m),
                                       runway::Motion::constant_speed(x0, test.speed_mps, ts.t_end_s), contact);
    res = solvers::simulate(*aircraft_, static_, ground, ts);
  } else if (test.input == "shaker") {
    std::vector<solvers::ShakerSignal> signals(static_cast<std::size_t>(aircraft_->num_gears()));
    for (const auto& [point, z] : test.shaker_inputs) {
      const int g = aircraft_->gear_index(point);
      if (g < 0) throw std::invalid_argument("shaker input '" + point + "' is not a gear of the case");
      if (z.front() != 0.0)
        r.notes.push_back("shaker input under '" + point +
                          "' does not start at 0 m: the ground steps there at t = 0 (the replay starts static)");
      signals[static_cast<std::size_t>(g)] = solvers::ShakerSignal::history(runway::ShakerHistory(t_all, z));
    }
    res = solvers::simulate(*aircraft_, static_, solvers::ShakerGround(std::move(signals)), ts);
  } else {
    throw std::invalid_argument("input '" + test.input + "': expected runway or shaker");
  }

  std::ostringstream how;
  if (uniform) {
    how << "exact sample times, output at " << rate_hz << " Hz";
  } else {
    how << "4-point Lagrange interpolation from a " << rate_hz << " Hz output";
  }
  r.method = how.str();
  const double grid_dt = 1.0 / rate_hz;
  for (std::size_t c = 0; c < test.channel_names.size(); ++c) {
    const auto it = std::find(res.channels.begin(), res.channels.end(), test.channel_names[c]);
    if (it == res.channels.end())
      throw std::runtime_error("the solver did not return channel '" + test.channel_names[c] + "'");
    const std::vector<double>& y = res.values[static_cast<std::size_t>(it - res.channels.begin())];
    for (double t : r.abscissa) {
      if (uniform) {
        const auto k = static_cast<std::size_t>(std::llround(t / grid_dt));
        if (k >= y.size()) throw std::runtime_error("simulated output ends before the measured samples");
        r.time[c].push_back(y[k]);
      } else {
        r.time[c].push_back(lagrange4(y, grid_dt, t));
      }
    }
  }
  return r;
}

}  // namespace taxi::validation
