#include "solvers/stepped_sine.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "solvers/frf.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/time_response.hpp"

namespace taxi::solvers {

using cd = std::complex<double>;

void SteppedSineOptions::validate() const {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("stepped sine: " + what); };
  if (samples_per_period < 8)
    fail("samples_per_period must be at least 8 (got " + std::to_string(samples_per_period) + ")");
  if (ramp_periods < 0) fail("ramp_periods must be >= 0");
  if (average_periods < 1) fail("average_periods must be >= 1");
  if (min_periods < average_periods + 2)
    fail("min_periods must be at least average_periods + 2 (two successive periods are compared)");
  if (max_periods < min_periods) fail("max_periods must be >= min_periods");
  if (max_period_multiple < 1 || max_period_multiple > 64) fail("max_period_multiple must be in 1 .. 64");
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) fail("tolerance must be a positive number");
  if (threads < 0) fail("threads must be >= 0 (0: one per core)");
  if (start != "balance" && start != "static") fail("start must be \"balance\" or \"static\" (got \"" + start + "\")");
  if (!(relative_tolerance > 0.0) || !(absolute_tolerance > 0.0)) fail("integrator tolerances must be positive");
}

Harmonic first_harmonic(const double* y, int n, double t0_s, double dt_s, double w) {
  Harmonic h;
  if (n <= 0) return h;
  cd sum(0.0, 0.0);
  double mean = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = t0_s + k * dt_s;
    sum += y[k] * cd(std::cos(w * t), -std::sin(w * t));
    mean += y[k];
  }
  h.first = sum * (2.0 / n);
  h.mean = mean / n;
  // Residual outside the mean and the first harmonic: y − mean − Re(Y e^{iωt}).
  double residual2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = t0_s + k * dt_s;
    const double r = y[k] - h.mean - (h.first * cd(std::cos(w * t), std::sin(w * t))).real();
    residual2 += r * r;
  }
  const double rms_residual = std::sqrt(residual2 / n), rms_first = std::abs(h.first) / std::numbers::sqrt2;
  h.distortion =
      rms_first > 0.0 ? rms_residual / rms_first : (rms_residual > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
  return h;
}

namespace {

// z = A w(t) cos(ωt + φ) with the raised-cosine ramp w of the header, and its exact rate
// ż = A (w' cos(ωt + φ) − ω w sin(ωt + φ)), w' = (π / 2T_r) sin(π t / T_r) on the ramp.
ShakerSignal ramped_cosine(double amplitude_m, double w, double phase_rad, double ramp_s) {
  const auto envelope = [ramp_s](double t, double* rate) {
    if (t <= 0.0) {
      *rate = 0.0;
      return 0.0;
    }
    if (t >= ramp_s) {
      *rate = 0.0;
      return 1.0;
    }
    const double a = std::numbers::pi / ramp_s;
    *rate = 0.5 * a * std::sin(a * t);
    return 0.5 * (1.0 - std::cos(a * t));
  };
  ShakerSignal s;
  s.elevation_m = [=](double t) {
    double r = 0.0;
    return amplitude_m * envelope(t, &r) * std::cos(w * t + phase_rad);
  };
  s.rate_m_per_s = [=](double t) {
    double r = 0.0;
    const double e = envelope(t, &r);
    return amplitude_m * (r * std::cos(w * t + phase_rad) - w * e * std::sin(w * t + phase_rad));
  };
  // The envelope's curvature jumps at the end of the ramp: a breakpoint keeps steps off it.
  if (ramp_s > 0.0) s.breakpoints_s = {ramp_s};
  return s;
}

// fn(k) for k = 0 .. n − 1 on up to `threads` threads (0: one per core), each k once; the first
// exception stops the handing out and is rethrown.
void for_each_line(std::size_t n, int threads, const std::function<void(std::size_t)>& fn) {
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto worker = [&] {
    for (size_t k = next++; k < n; k = next++) {
      try {
        fn(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;  // stop handing out work
      }
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const size_t n_threads = std::min<size_t>(n, threads > 0 ? static_cast<size_t>(threads) : hw);
  if (n_threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (size_t t = 0; t < n_threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

// The shakers' signals at full amplitude (no ramp) or ramped in over ramp_s.
ShakerGround shaker_drive(const std::vector<cd>& xi, double amplitude_m, double w, double ramp_s) {
  std::vector<ShakerSignal> signals(xi.size());
  for (size_t g = 0; g < xi.size(); ++g)
    if (std::abs(xi[g]) > 0.0) signals[g] = ramped_cosine(amplitude_m * std::abs(xi[g]), w, std::arg(xi[g]), ramp_s);
  return ShakerGround(std::move(signals));
}

struct Job {
  const Aircraft* aircraft;
  const StaticState* st;
  const FrfSettings* settings;
  const SteppedSineOptions* opt;
  std::vector<cd> xi;  // unit drive per gear
  std::vector<std::string> channels;
  std::vector<int> unit_group;  // channel → index of its unit
  int groups = 0;
  // Per line, the state to start from (start = "balance"): [x; ẋ] absolute at t = 0; empty:
  // ramped from the static state.
  std::vector<std::vector<double>> start;
};

struct Outcome {
  std::vector<cd> response;  // per channel, per metre of shaker amplitude
  SteppedSineFrequency info;
};

// One frequency: one simulation, ended by TimeSettings::stop_when once the averaging window is
// steady (or at max_periods), then the harmonic of the last average_periods periods.
Outcome run_frequency(const Job& job, std::size_t line, double f) {
  const auto t_start = std::chrono::steady_clock::now();
  const SteppedSineOptions& o = *job.opt;
  const double w = 2.0 * std::numbers::pi * f, period = 1.0 / f, amp = job.settings->amplitude_m;
  const bool warm = line < job.start.size() && !job.start[line].empty();
  // From the balance's periodic state the drive starts at full amplitude, in phase with it.
  const int P = o.samples_per_period, R = warm ? 0 : o.ramp_periods;
  const size_t nc = job.channels.size();
  const double dt = 1.0 / (f * P);
  const size_t first = static_cast<size_t>(R) * static_cast<size_t>(P);

  const ShakerGround ground = shaker_drive(job.xi, amp, w, R * period);

  // Y_c^(j), the first harmonic over period j after the ramp, as each period completes, and
  // change[j], the steady-state measure between periods j−1 and j (header).
  // level[j][c]: max |y_c(t)| over period j, the channel's own size (a stuck strut's constant
  // stroke offset).
  std::vector<std::vector<cd>> y;
  std::vector<std::vector<double>> level;
  std::vector<double> change;
  int steady_at = -1;
  // The scale of each channel's harmonic (header): |Y_c|, floored at 1e-3 of the largest of its
  // unit and at the integrator's relative tolerance times the channel's level.
  const auto scales_of = [&](const std::vector<cd>& v, const std::vector<double>& lvl) {
    std::vector<double> group_peak(static_cast<size_t>(job.groups), 0.0), scale(nc);
    for (size_t c = 0; c < nc; ++c) {
      double& peak = group_peak[static_cast<size_t>(job.unit_group[c])];
      peak = std::max(peak, std::abs(v[c]));
    }
    for (size_t c = 0; c < nc; ++c)
      scale[c] = std::max({std::abs(v[c]), 1e-3 * group_peak[static_cast<size_t>(job.unit_group[c])],
                           o.relative_tolerance * lvl[c], std::numeric_limits<double>::min()});
    return scale;
  };
  // max_c |Y_c^(j) − Y_c^(j−q)| / scale_c
  const auto change_over = [&](size_t j, size_t q) {
    const std::vector<double> scale = scales_of(y[j], level[j]);
    double worst = 0.0;
    for (size_t c = 0; c < nc; ++c) worst = std::max(worst, std::abs(y[j][c] - y[j - q][c]) / scale[c]);
    return worst;
  };
  const auto period_done = [&](const TimeResult& r) {
    const size_t j = y.size();
    const size_t k0 = first + j * static_cast<size_t>(P);
    y.emplace_back(nc);
    level.emplace_back(nc, 0.0);
    for (size_t c = 0; c < nc; ++c) {
      const double* v = r.values[c].data() + k0;
      y[j][c] = first_harmonic(v, P, r.t_s[k0], dt, w).first;
      for (int i = 0; i < P; ++i) level[j][c] = std::max(level[j][c], std::abs(v[i]));
    }
    change.push_back(j >= 1 ? change_over(j, 1) : std::numeric_limits<double>::infinity());
    if (steady_at < 0 && j >= 2 && change[j] <= o.tolerance && change[j - 1] <= o.tolerance)
      steady_at = static_cast<int>(j) + 1;
  };
  // Done when at least min_periods are simulated and every period of the averaging window is
  // within the tolerance of the one before it (ramped from rest, never on q > 1: header).
  const auto window_steady = [&] {
    const size_t p = y.size(), a = static_cast<size_t>(o.average_periods);
    if (p < static_cast<size_t>(o.min_periods) || p < a + 1) return false;
    for (size_t i = p - a; i < p; ++i)
      if (!(change[i] <= o.tolerance)) return false;
    return true;
  };
  // The averaging window of a period multiple q: the last whole number of q-periods, at least
  // average_periods long.
  const auto window_of = [&](int q) { return q * ((o.average_periods + q - 1) / q); };
  // After a run that did not pass at q = 1: the smallest q ≤ max_period_multiple for which every
  // period of q's window is within the tolerance of the one q before it (0: none).
  const auto period_multiple = [&] {
    const size_t p = y.size();
    for (int q = 2; q <= o.max_period_multiple; ++q) {
      const auto a = static_cast<size_t>(window_of(q)), uq = static_cast<size_t>(q);
      if (p < a + uq) continue;
      bool ok = true;
      for (size_t i = p - a; i < p && ok; ++i) ok = change_over(i, uq) <= o.tolerance;
      if (ok) return q;
    }
    return 0;
  };

  // From the balance's state, a line may also end on q > 1: every period of twice q's window
  // within the tolerance of the one q before it (header: why only from the balance).
  const auto subharmonic_steady = [&] {
    const size_t p = y.size();
    if (!warm || p < static_cast<size_t>(o.min_periods)) return false;
    for (int q = 2; q <= o.max_period_multiple; ++q) {
      const auto a = 2 * static_cast<size_t>(window_of(q)), uq = static_cast<size_t>(q);
      if (p < a + uq) continue;
      bool ok = true;
      for (size_t i = p - a; i < p && ok; ++i) ok = change_over(i, uq) <= o.tolerance;
      if (ok) return true;
    }
    return false;
  };

  TimeSettings ts;
  ts.configuration = job.settings->configuration;
  ts.output_rate_hz = f * P;
  ts.relative_tolerance = o.relative_tolerance;
  ts.absolute_tolerance = o.absolute_tolerance;
  ts.channels = job.channels;
  ts.friction = o.friction;
  if (warm) ts.initial_state = job.start[line];
  ts.energy = false;
  ts.t_end_s = (R + o.max_periods) * period;
  ts.stop_when = [&](const TimeResult& r) {
    if (r.t_s.size() < first + (y.size() + 1) * static_cast<size_t>(P)) return false;
    period_done(r);
    return window_steady() || subharmonic_steady();
  };
  const TimeResult r = simulate(*job.aircraft, *job.st, ground, ts);
  // The last sample (t_end) may complete a period the callback has not seen.
  while (r.t_s.size() >= first + (y.size() + 1) * static_cast<size_t>(P) &&
         y.size() < static_cast<size_t>(o.max_periods))
    period_done(r);
  const int periods = static_cast<int>(y.size());
  if (periods < o.average_periods + 1)
    throw std::runtime_error("stepped sine: the integrator returned fewer samples than asked at " + std::to_string(f) +
                             " Hz");

  Outcome out;
  out.info.freq_hz = f;
  out.info.attempts = 1;
  out.info.steps = r.steps;
  const int q = window_steady() ? 1 : period_multiple();
  out.info.converged = q > 0;
  out.info.period_multiple = q;
  out.info.periods_to_steady = q > 1 ? periods : steady_at;  // a q > 1 is found at the end
  out.info.periods_simulated = periods;
  out.info.relative_change = q > 1 ? change_over(y.size() - 1, static_cast<size_t>(q)) : change.back();
  // Over the window of the period multiple found (not steady: the plain averaging window).
  const int window = q > 0 ? window_of(q) : o.average_periods;
  const size_t k0 = first + static_cast<size_t>(periods - window) * static_cast<size_t>(P);
  const int n = window * P;
  out.response.resize(nc);
  out.info.distortion.resize(nc);
  out.info.mean.resize(nc);
  for (size_t c = 0; c < nc; ++c) {
    const Harmonic h = first_harmonic(r.values[c].data() + k0, n, r.t_s[k0], dt, w);
    out.response[c] = h.first / amp;
    out.info.distortion[c] = h.distortion;
    out.info.mean[c] = h.mean;
  }
  // How far each period of the window strays from the window's harmonic.
  std::vector<cd> harmonic(nc);
  for (size_t c = 0; c < nc; ++c) harmonic[c] = out.response[c] * amp;
  std::vector<double> window_level(nc, 0.0);
  for (int j = periods - window; j < periods; ++j)
    for (size_t c = 0; c < nc; ++c) window_level[c] = std::max(window_level[c], level[static_cast<size_t>(j)][c]);
  const std::vector<double> scale = scales_of(harmonic, window_level);
  for (size_t c = 0; c < nc; ++c)
    for (int j = periods - window; j < periods; ++j)
      out.info.period_variation =
          std::max(out.info.period_variation, std::abs(y[static_cast<size_t>(j)][c] - harmonic[c]) / scale[c]);
  out.info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

// [x; ẋ] absolute at t = 0 of a periodic state of the balance; empty where there is none (no
// harmonics) or where it is not finite (a diverged iterate): that line is ramped from rest.
std::vector<double> start_of(const Aircraft& aircraft, const StaticState& st, const PeriodicState& ps) {
  if (ps.harmonics <= 0 || ps.coefficients.size() == 0 || !ps.coefficients.allFinite()) return {};
  const int n = aircraft.num_modes();
  const Eigen::VectorXd x = ps.displacement(0.0), v = ps.velocity(0.0);
  std::vector<double> y(static_cast<std::size_t>(2 * x.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double x0 = i < n ? st.q(i) : st.gears[static_cast<std::size_t>(i - n)].wheel_travel_m;
    y[static_cast<std::size_t>(i)] = x0 + x(i);
    y[static_cast<std::size_t>(x.size() + i)] = v(i);
  }
  return y;
}

FrfResult run_stepped_sine(const Aircraft& aircraft, const StaticState& st, const FrfSettings& s,
                           const SteppedSineOptions& opt, const std::vector<PeriodicState>* starts,
                           SteppedSineReport* report) {
  opt.validate();
  if (s.configuration == Configuration::gvt)
    throw std::invalid_argument(
        "stepped sine: the gvt configuration has no shaker input under the tyres; use locked or unlocked");
  if (!(s.amplitude_m > 0.0) || !std::isfinite(s.amplitude_m))
    throw std::invalid_argument("stepped sine: the shaker amplitude must be a positive length in m");
  for (double f : s.freq_hz)
    if (!(f > 0.0) || !std::isfinite(f))
      throw std::invalid_argument("stepped sine: every frequency must be positive (got " + std::to_string(f) + " Hz)");

  Job job{&aircraft, &st, &s, &opt, drive_vector(aircraft, s), channels_or_default(aircraft, s), {}, 0, {}};
  if (starts != nullptr) {
    if (starts->size() != s.freq_hz.size())
      throw std::invalid_argument("stepped sine: " + std::to_string(starts->size()) + " start states for " +
                                  std::to_string(s.freq_hz.size()) + " lines");
    for (const PeriodicState& ps : *starts) job.start.push_back(start_of(aircraft, st, ps));
  } else if (opt.start == "balance") {
    // Each line from the periodic state of the multi-harmonic balance (the same drive and
    // amplitude): what is left to settle is the balance's error, not the transient of a ramp
    // from rest, so lightly damped modes need far fewer periods. The lines stay independent.
    // With strut friction, line by line (header: the traces cost, the time domain settles).
    MultiHarmonicOptions mo;
    mo.stability = false;
    mo = options_finished_in_time(aircraft, s.configuration, mo);
    std::vector<PeriodicState> states;
    frf_multi_harmonic_balance(aircraft, st, s, mo, nullptr, &states);
    for (const PeriodicState& ps : states) job.start.push_back(start_of(aircraft, st, ps));
  }
  // The FRF's own channel names and units (per metre of shaker), as every other method.
  const LinearSystem sys = assemble_linear_system(aircraft, linearize_gears(aircraft, st), s.configuration);
  const OutputMap map = build_output_map(aircraft, sys, job.channels);
  job.channels = map.names;
  std::map<std::string, int> units;
  for (const auto& u : map.units) {
    const auto it = units.emplace(u, static_cast<int>(units.size())).first;
    job.unit_group.push_back(it->second);
  }
  job.groups = static_cast<int>(units.size());

  const size_t nf = s.freq_hz.size();
  std::vector<Outcome> outcomes(nf);
  for_each_line(nf, opt.threads, [&](size_t k) { outcomes[k] = run_frequency(job, k, s.freq_hz[k]); });

  FrfResult result;
  result.settings = s;
  result.settings.channels = map.names;
  result.settings.method = "stepped-sine";
  result.channel_units = map.units;
  result.response.assign(map.names.size(), std::vector<cd>(nf));
  SteppedSineReport rep;
  for (size_t k = 0; k < nf; ++k) {
    for (size_t c = 0; c < map.names.size(); ++c) result.response[c][k] = outcomes[k].response[c];
    const auto& info = outcomes[k].info;
    if (!info.converged) ++rep.unconverged_frequencies;
    if (info.period_multiple > 1 && info.period_variation > kSubharmonicVariation) ++rep.subharmonic_frequencies;
    rep.max_periods_used = std::max(rep.max_periods_used, info.periods_simulated);
    for (double d : info.distortion) rep.worst_distortion = std::max(rep.worst_distortion, d);
    rep.frequencies.push_back(info);
  }
  if (report) *report = std::move(rep);
  return result;
}

}  // namespace

FrfResult frf_stepped_sine(const Aircraft& aircraft, const StaticState& st, const FrfSettings& s,
                           const SteppedSineOptions& opt, SteppedSineReport* report) {
  return run_stepped_sine(aircraft, st, s, opt, nullptr, report);
}

std::vector<double> check_lines_in_time(const Aircraft& aircraft, const StaticState& st, const FrfSettings& s,
                                        const FrfResult& balance, const std::vector<PeriodicState>& states,
                                        const std::vector<std::size_t>& lines, int periods,
                                        const SteppedSineOptions& opt) {
  opt.validate();
  if (periods < 1)
    throw std::invalid_argument("check in time: at least one period (got " + std::to_string(periods) + ")");
  const std::vector<cd> xi = drive_vector(aircraft, s);
  const size_t nc = balance.response.size();
  std::vector<double> largest(nc, 0.0);
  for (size_t c = 0; c < nc; ++c)
    for (const cd& h : balance.response[c]) largest[c] = std::max(largest[c], std::abs(h));
  const int P = opt.samples_per_period;
  const double amp = s.amplitude_m;
  std::vector<double> out(lines.size(), std::numeric_limits<double>::infinity());
  for_each_line(lines.size(), opt.threads, [&](size_t j) {
    const size_t k = lines[j];
    if (k >= states.size() || k >= s.freq_hz.size()) throw std::invalid_argument("check in time: no state for a line");
    const std::vector<double> start = start_of(aircraft, st, states[k]);
    if (start.empty()) return;  // +inf: measured in time
    const double f = s.freq_hz[k], w = 2.0 * std::numbers::pi * f, dt = 1.0 / (f * P);
    TimeSettings ts;
    ts.configuration = s.configuration;
    ts.output_rate_hz = f * P;
    ts.relative_tolerance = opt.relative_tolerance;
    ts.absolute_tolerance = opt.absolute_tolerance;
    ts.channels = balance.settings.channels;
    ts.friction = opt.friction;
    ts.energy = false;
    ts.gear_states = false;
    ts.initial_state = start;
    ts.t_end_s = periods / f;
    const TimeResult r = simulate(aircraft, st, shaker_drive(xi, amp, w, 0.0), ts);
    const size_t k0 = static_cast<size_t>(periods - 1) * static_cast<size_t>(P);
    if (r.t_s.size() < k0 + static_cast<size_t>(P))
      throw std::runtime_error("check in time: the integrator returned fewer samples than asked at " +
                               std::to_string(f) + " Hz");
    double worst = 0.0;
    for (size_t c = 0; c < nc; ++c) {
      const cd h = balance.response[c][k];
      if (!(std::abs(h) >= 1e-3 * largest[c]) || std::abs(h) == 0.0) continue;
      const cd y = first_harmonic(r.values[c].data() + k0, P, r.t_s[k0], dt, w).first / amp;
      worst = std::max(worst, std::abs(std::log(y / h)));
    }
    out[j] = std::isfinite(worst) ? worst : std::numeric_limits<double>::infinity();
  });
  return out;
}

SteppedSineOptions lines_in_time_options() {
  SteppedSineOptions o;
  o.relative_tolerance = 1e-6;
  o.absolute_tolerance = 1e-9;
  return o;
}

FrfResult frf_stepped_sine_from(const Aircraft& aircraft, const StaticState& st, const FrfSettings& s,
                                const std::vector<PeriodicState>& starts, const SteppedSineOptions& opt,
                                SteppedSineReport* report) {
  return run_stepped_sine(aircraft, st, s, opt, &starts, report);
}

}  // namespace taxi::solvers
