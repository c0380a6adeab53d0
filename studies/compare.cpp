#include "studies/compare.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "solvers/frf.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/stepped_sine.hpp"

namespace taxi::studies {

std::vector<CoupledMode> coupled_modes(const solvers::Aircraft& aircraft, const solvers::StaticState& st,
                                       solvers::Configuration c, double fmax_hz) {
  const solvers::LinearSystem sys =
      solvers::assemble_linear_system(aircraft, solvers::linearize_gears(aircraft, st), c);
  const Eigen::Index n = sys.dof();
  const int nq = aircraft.num_modes(), m = aircraft.num_gears();
  // First-order form z = [x; ẋ], A = [0, I; −M⁻¹K, −M⁻¹D]; the x part of an eigenvector is the
  // mode shape.
  const auto lu = sys.mass.partialPivLu();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -lu.solve(sys.stiffness);
  a.bottomRightCorner(n, n) = -lu.solve(sys.damping);
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, true);
  if (es.info() != Eigen::Success) throw std::runtime_error("coupled modes: eigenvalue solver failed");
  const Eigen::MatrixXcd mc = sys.mass.cast<std::complex<double>>();
  const Eigen::MatrixXcd phi_l = aircraft.gear_shapes().cast<std::complex<double>>();
  std::vector<CoupledMode> out;
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    const std::complex<double> lambda = es.eigenvalues()(k);
    if (lambda.imag() <= 0.0) continue;  // one of each conjugate pair; overdamped roots skipped
    CoupledMode mode;
    mode.freq_hz = std::abs(lambda) / (2.0 * std::numbers::pi);
    if (mode.freq_hz > fmax_hz) continue;
    mode.damping_ratio = -lambda.real() / std::abs(lambda);
    const Eigen::VectorXcd x = es.eigenvectors().col(k).head(n);
    mode.airframe_shape = x.head(nq);
    if (c == solvers::Configuration::unlocked) {
      // T_u / T = Σ m_u |Φ_g q + Δq_g|² / xᴴ M_c x (the common ω² cancels).
      const Eigen::VectorXcd wheel = phi_l * x.head(nq) + x.tail(m);
      double t_u = 0.0;
      for (int g = 0; g < m; ++g)
        t_u += aircraft.gears()[static_cast<size_t>(g)].unsprung_mass_kg * std::norm(wheel(g));
      const double t = (x.adjoint() * mc * x)(0).real();
      mode.unsprung_energy_fraction = t > 0.0 ? t_u / t : 0.0;
    }
    out.push_back(std::move(mode));
  }
  std::sort(out.begin(), out.end(), [](const CoupledMode& p, const CoupledMode& q) { return p.freq_hz < q.freq_hz; });
  return out;
}

double modal_assurance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  const double aa = a.squaredNorm(), bb = b.squaredNorm();
  if (!(aa > 0.0) || !(bb > 0.0)) return 0.0;
  return std::norm(a.dot(b)) / (aa * bb);
}

ModalComparison compare_modes(std::vector<CoupledMode> locked, std::vector<CoupledMode> unlocked,
                              const ModeMatchSettings& s) {
  ModalComparison out;
  out.locked = std::move(locked);
  out.unlocked = std::move(unlocked);
  const size_t nl = out.locked.size(), nu = out.unlocked.size();
  struct Candidate {
    size_t l, u;
    double mac, log_ratio;
  };
  std::vector<Candidate> cand;
  for (size_t u = 0; u < nu; ++u) {
    if (out.unlocked[u].unsprung_energy_fraction > s.gear_energy_fraction) continue;
    for (size_t l = 0; l < nl; ++l) {
      const double mac = modal_assurance(out.locked[l].airframe_shape, out.unlocked[u].airframe_shape);
      if (mac >= s.min_mac)
        cand.push_back({l, u, mac, std::abs(std::log(out.unlocked[u].freq_hz / out.locked[l].freq_hz))});
    }
  }
  // Best MAC first; MACs within the tie band go by the nearer frequency (a single-mode airframe
  // gives every pair MAC 1).
  std::sort(cand.begin(), cand.end(), [&](const Candidate& p, const Candidate& q) {
    if (std::abs(p.mac - q.mac) > s.mac_tie) return p.mac > q.mac;
    return p.log_ratio < q.log_ratio;
  });
  std::vector<int> partner_of_locked(nl, -1), partner_of_unlocked(nu, -1);
  std::vector<double> mac_of_locked(nl, 0.0);
  for (const auto& c : cand) {
    if (partner_of_locked[c.l] >= 0 || partner_of_unlocked[c.u] >= 0) continue;
    partner_of_locked[c.l] = static_cast<int>(c.u);
    partner_of_unlocked[c.u] = static_cast<int>(c.l);
    mac_of_locked[c.l] = c.mac;
  }
  for (size_t l = 0; l < nl; ++l) {
    ModePair p;
    p.locked = static_cast<int>(l);
    p.unlocked = partner_of_locked[l];
    if (p.unlocked < 0) {
      p.classification = "suppressed";
    } else {
      p.mac = mac_of_locked[l];
      const CoupledMode& a = out.locked[l];
      const CoupledMode& b = out.unlocked[static_cast<size_t>(p.unlocked)];
      std::vector<std::string> tags;
      const double dz = b.damping_ratio - a.damping_ratio;
      if (dz > s.damping_floor && b.damping_ratio > s.damping_factor * a.damping_ratio) tags.emplace_back("damped");
      if (-dz > s.damping_floor && a.damping_ratio > s.damping_factor * b.damping_ratio)
        tags.emplace_back("less damped");
      const double shift = b.freq_hz / a.freq_hz - 1.0;
      if (shift < -s.shift) tags.emplace_back("shifted down");
      if (shift > s.shift) tags.emplace_back("shifted up");
      if (tags.empty()) tags.emplace_back("unchanged");
      for (size_t t = 0; t < tags.size(); ++t) p.classification += (t ? ", " : "") + tags[t];
    }
    out.pairs.push_back(p);
  }
  for (size_t u = 0; u < nu; ++u)
    if (partner_of_unlocked[u] < 0) {
      ModePair p;
      p.unlocked = static_cast<int>(u);
      p.classification = "added by the gear";
      out.pairs.push_back(p);
    }
  return out;
}

std::vector<PeakRow> frf_peaks(const solvers::FrfResult& locked, const solvers::FrfResult& unlocked) {
  if (locked.settings.channels != unlocked.settings.channels)
    throw std::invalid_argument("frf_peaks: the two FRFs have different channels");
  if (locked.settings.freq_hz != unlocked.settings.freq_hz)
    throw std::invalid_argument("frf_peaks: the two FRFs have different frequency grids");
  std::vector<PeakRow> out;
  const auto& f = locked.settings.freq_hz;
  for (size_t c = 0; c < locked.settings.channels.size(); ++c) {
    PeakRow row;
    row.channel = locked.settings.channels[c];
    row.unit = locked.channel_units[c];
    for (size_t k = 0; k < f.size(); ++k) {
      const double a = std::abs(locked.response[c][k]), b = std::abs(unlocked.response[c][k]);
      if (a > row.locked_peak) row.locked_peak = a, row.locked_at = f[k];
      if (b > row.unlocked_peak) row.unlocked_peak = b, row.unlocked_at = f[k];
    }
    if (row.locked_peak > 0.0) row.ratio = row.unlocked_peak / row.locked_peak;
    out.push_back(row);
  }
  return out;
}

FrfComparison compare_frf(const solvers::Aircraft& aircraft, const solvers::FrfSettings& settings, double fmax_hz,
                          const ModeMatchSettings& match) {
  if (settings.freq_hz.empty()) throw std::invalid_argument("compare: the frequency grid is empty");
  solvers::FrfSettings s = settings;
  if (s.channels.empty()) s.channels = solvers::channels_or_default(aircraft, s);
  FrfComparison out;
  // As `taxi frf`: lines the multi-harmonic balance does not converge on are measured in time.
  solvers::LinesInTime in_time;
  s.configuration = solvers::Configuration::locked;
  out.locked = solvers::compute_frf(aircraft, s, nullptr, nullptr, nullptr, &in_time);
  out.locked_in_time = in_time.lines;
  s.configuration = solvers::Configuration::unlocked;
  out.unlocked = solvers::compute_frf(aircraft, s, nullptr, nullptr, nullptr, &in_time);
  out.unlocked_in_time = in_time.lines;
  out.peaks = frf_peaks(out.locked, out.unlocked);
  for (size_t c = 0; c < out.locked.response.size(); ++c) {
    std::vector<std::complex<double>> d(out.locked.response[c].size());
    for (size_t k = 0; k < d.size(); ++k) d[k] = out.unlocked.response[c][k] - out.locked.response[c][k];
    out.difference.push_back(std::move(d));
  }
  const double top = fmax_hz > 0.0 ? fmax_hz : 1.25 * s.freq_hz.back();
  const solvers::StaticState st = solvers::solve_static_equilibrium(aircraft);
  out.modes = compare_modes(coupled_modes(aircraft, st, solvers::Configuration::locked, top),
                            coupled_modes(aircraft, st, solvers::Configuration::unlocked, top), match);
  return out;
}

std::vector<PeakRow> time_peaks(const solvers::TimeResult& locked, const solvers::TimeResult& unlocked) {
  if (locked.channels != unlocked.channels)
    throw std::invalid_argument("time_peaks: the two runs have different channels");
  if (locked.t_s != unlocked.t_s) throw std::invalid_argument("time_peaks: the two runs have different output times");
  std::vector<PeakRow> out;
  for (size_t c = 0; c < locked.channels.size(); ++c) {
    PeakRow row;
    row.channel = locked.channels[c];
    row.unit = locked.units[c];
    for (size_t k = 0; k < locked.t_s.size(); ++k) {
      const double a = std::abs(locked.values[c][k]), b = std::abs(unlocked.values[c][k]);
      if (a > row.locked_peak) row.locked_peak = a, row.locked_at = locked.t_s[k];
      if (b > row.unlocked_peak) row.unlocked_peak = b, row.unlocked_at = unlocked.t_s[k];
    }
    if (row.locked_peak > 0.0) row.ratio = row.unlocked_peak / row.locked_peak;
    out.push_back(row);
  }
  return out;
}

TimeComparison compare_time(const solvers::Aircraft& aircraft, const solvers::GroundInput& ground,
                            const solvers::TimeSettings& settings, double fmax_hz, const ModeMatchSettings& match) {
  TimeComparison out;
  out.settings = settings;
  if (out.settings.channels.empty()) out.settings.channels = solvers::default_channels(aircraft);
  out.settings.configuration = solvers::Configuration::unlocked;
  const solvers::StaticState st = solvers::solve_static_equilibrium(aircraft);
  solvers::TimeSettings locked_settings = out.settings;
  locked_settings.configuration = solvers::Configuration::locked;
  // The progress callback is the caller's and not thread-safe: only the unlocked run reports.
  locked_settings.progress = nullptr;
  std::exception_ptr locked_error;
  std::thread locked_run([&] {
    try {
      out.locked = solvers::simulate(aircraft, st, ground, locked_settings);
    } catch (...) {
      locked_error = std::current_exception();
    }
  });
  std::exception_ptr unlocked_error;
  try {
    out.unlocked = solvers::simulate(aircraft, st, ground, out.settings);
  } catch (...) {
    unlocked_error = std::current_exception();
  }
  locked_run.join();
  if (locked_error) std::rethrow_exception(locked_error);
  if (unlocked_error) std::rethrow_exception(unlocked_error);
  out.peaks = time_peaks(out.locked, out.unlocked);
  for (size_t c = 0; c < out.locked.values.size(); ++c) {
    std::vector<double> d(out.locked.values[c].size());
    for (size_t k = 0; k < d.size(); ++k) d[k] = out.unlocked.values[c][k] - out.locked.values[c][k];
    out.difference.push_back(std::move(d));
  }
  out.modes = compare_modes(coupled_modes(aircraft, st, solvers::Configuration::locked, fmax_hz),
                            coupled_modes(aircraft, st, solvers::Configuration::unlocked, fmax_hz), match);
  return out;
}

}  // namespace taxi::studies
