#include "solvers/harmonic_balance.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "solvers/frf.hpp"
#include "solvers/linear_system.hpp"

namespace taxi::solvers {

using cd = std::complex<double>;

bool has_nonlinear_gear(const Aircraft& aircraft, Configuration configuration) {
  if (configuration == Configuration::gvt) return false;
  // Locked, only the tyres move; unlocked, the whole gear.
  for (const auto& g : aircraft.gears())
    if (configuration == Configuration::locked ? !g.tyre.is_linear_spring() : !g.is_linear()) return true;
  return false;
}

namespace {

struct Amplitudes {
  std::vector<double> stroke, tyre;
};

// Complex response X of the linear system at ω to the drive A ξ̂.
Eigen::VectorXcd solve_at(const LinearSystem& sys, double w, const Eigen::VectorXcd& drive) {
  const cd iw(0.0, w);
  const Eigen::MatrixXcd dyn = sys.stiffness.cast<cd>() - (w * w) * sys.mass.cast<cd>() + iw * sys.damping.cast<cd>();
  return dyn.partialPivLu().solve(sys.input_stiffness.cast<cd>() * drive + iw * (sys.input_damping.cast<cd>() * drive));
}

// First-harmonic stroke and tyre-deflection amplitudes of every gear from the response.
Amplitudes amplitudes_of(const Aircraft& a, const LinearSystem& sys, const Eigen::VectorXcd& x,
                         const Eigen::VectorXcd& drive) {
  const int n = a.num_modes(), m = a.num_gears();
  const bool unlocked = sys.configuration == Configuration::unlocked;
  Amplitudes amp{std::vector<double>(static_cast<size_t>(m)), std::vector<double>(static_cast<size_t>(m))};
  const Eigen::VectorXcd structure = a.gear_shapes().cast<cd>() * x.head(n);
  for (int g = 0; g < m; ++g) {
    const cd travel = unlocked ? x(n + g) : cd(0.0, 0.0);
    amp.stroke[static_cast<size_t>(g)] = std::abs(travel) / sys.gears[static_cast<size_t>(g)].ratio;
    amp.tyre[static_cast<size_t>(g)] = std::abs(drive(g) - structure(g) - travel);
  }
  return amp;
}

// The fixed point z = G(z) in the log-amplitudes z (amplitudes span decades between a stuck and
// a sliding strut), solved by Anderson acceleration (Walker & Ni, SIAM J. Numer. Anal. 49, 2011)
// of the relaxed iteration z ← z + β (G(z) − z): with the last p differences ΔZ, ΔF of the
// iterates and of their residuals f = G(z) − z,
//   γ = argmin ‖f_k − ΔF γ‖₂,   z_{k+1} = z_k + β f_k − (ΔZ + β ΔF) γ.
// On the YF-16's lines the relaxed iteration alone takes 19-30 iterations to 1e-8 (it contracts
// by ~0.4 an iteration); mixed, 6.5-9.6. Safeguards, because the describing functions of stick/slip
// and lift-off make G only piecewise smooth: the history is dropped (and the plain relaxed step
// taken) whenever the residual grows instead of falling, and a step is capped at a factor e^2 of
// any amplitude.
class AndersonLog {
 public:
  AndersonLog(int n, int depth) : depth_(depth), dz_(n, 0), df_(n, 0) {}

  Eigen::VectorXd next(const Eigen::VectorXd& z, const Eigen::VectorXd& g, double beta) {
    const Eigen::VectorXd f = g - z;
    const double norm = f.lpNorm<Eigen::Infinity>();
    if (have_last_) {
      if (norm > last_norm_) {
        dz_.resize(z.size(), 0);
        df_.resize(z.size(), 0);
      } else {
        push(dz_, z - last_z_);
        push(df_, f - last_f_);
      }
    }
    last_z_ = z;
    last_f_ = f;
    last_norm_ = norm;
    have_last_ = true;
    Eigen::VectorXd step = beta * f;
    if (df_.cols() > 0) {
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(df_);
      if (qr.rank() == df_.cols()) {
        const Eigen::VectorXd gamma = qr.solve(f);
        step -= (dz_ + beta * df_) * gamma;
        ++accelerated_;
      } else {  // dependent differences: start the history again from here
        dz_.resize(z.size(), 0);
        df_.resize(z.size(), 0);
      }
    }
    constexpr double kMaxLogStep = 2.0;
    const double largest = step.lpNorm<Eigen::Infinity>();
    if (largest > kMaxLogStep) step *= kMaxLogStep / largest;
    return z + step;
  }

  [[nodiscard]] int accelerated_steps() const { return accelerated_; }

 private:
  void push(Eigen::MatrixXd& history, const Eigen::VectorXd& column) const {
    if (depth_ <= 0) return;
    const Eigen::Index keep = std::min<Eigen::Index>(history.cols(), depth_ - 1);
    Eigen::MatrixXd h(history.rows(), keep + 1);
    h.leftCols(keep) = history.rightCols(keep);
    h.col(keep) = column;
    history = std::move(h);
  }

  int depth_;
  Eigen::MatrixXd dz_, df_;
  Eigen::VectorXd last_z_, last_f_;
  double last_norm_ = 0.0;
  bool have_last_ = false;
  int accelerated_ = 0;
};

std::vector<gear::LinearGear> describing_gears(const Aircraft& a, const StaticState& st, const Amplitudes& amp,
                                               double w) {
  std::vector<gear::LinearGear> out;
  for (int g = 0; g < a.num_gears(); ++g) {
    const auto& gs = st.gears[static_cast<size_t>(g)];
    out.push_back(gear::describing_gear(a.gears()[static_cast<size_t>(g)], gs.wheel_travel_m, gs.tyre_deflection_m,
                                        gs.tyre_force_N, amp.stroke[static_cast<size_t>(g)],
                                        amp.tyre[static_cast<size_t>(g)], w));
  }
  return out;
}

}  // namespace

FrfResult frf_harmonic_balance(const Aircraft& aircraft, const StaticState& st, const FrfSettings& s,
                               const HarmonicBalanceOptions& opt, HarmonicBalanceReport* report) {
  if (!(s.amplitude_m > 0.0) || !std::isfinite(s.amplitude_m))
    throw std::invalid_argument("harmonic balance: the shaker amplitude must be a positive length");
  if (!(opt.relaxation > 0.0 && opt.relaxation <= 1.0))
    throw std::invalid_argument("harmonic balance: relaxation must be in (0, 1]");
  if (opt.anderson_depth < 0)
    throw std::invalid_argument("harmonic balance: anderson_depth must be >= 0 (0: the relaxed iteration alone)");
  const int m = aircraft.num_gears();
  const std::vector<cd> xi_unit = drive_vector(aircraft, s);
  Eigen::VectorXcd drive(m);
  for (int g = 0; g < m; ++g) drive(g) = s.amplitude_m * xi_unit[static_cast<size_t>(g)];
  const std::vector<std::string> channels = channels_or_default(aircraft, s);

  // Amplitudes start from the linearized gear at the first frequency, then continue.
  const std::vector<gear::LinearGear> linear = linearize_gears(aircraft, st);
  HarmonicBalanceReport rep;
  FrfResult result;
  result.settings = s;
  Amplitudes amp;
  bool have_amp = false;
  // A floor keeps Coulomb friction's c = 4F/(πωX) finite when a strut stays stuck: at 1 nm the
  // stuck strut's damper (~1e11 N s/m) is rigid to ~1e-5 against tyre and structure, while the
  // dynamic matrix stays well conditioned (~1e7).
  const double floor_m = std::max(1e-9, 1e-6 * s.amplitude_m);
  for (size_t k = 0; k < s.freq_hz.size(); ++k) {
    const double w = 2.0 * std::numbers::pi * s.freq_hz[k];
    if (!have_amp) {
      const LinearSystem sys = assemble_linear_system(aircraft, linear, s.configuration);
      amp = amplitudes_of(aircraft, sys, solve_at(sys, w, drive), drive);
      have_amp = true;
    }
    LinearSystem sys;
    Eigen::VectorXcd x;
    double change = 0.0;
    int it = 0;
    HarmonicBalanceFrequency fq;
    AndersonLog anderson(2 * m, opt.anderson_depth);
    // z = (log stroke amplitude, log tyre amplitude) of gear 0, 1, ...
    Eigen::VectorXd z(2 * m), mapped(2 * m);
    const auto stroke_at = [](size_t g) { return static_cast<Eigen::Index>(2 * g); };
    const auto tyre_at = [](size_t g) { return static_cast<Eigen::Index>(2 * g + 1); };
    for (size_t g = 0; g < amp.stroke.size(); ++g) {
      z(stroke_at(g)) = std::log(std::max(amp.stroke[g], floor_m));
      z(tyre_at(g)) = std::log(std::max(amp.tyre[g], floor_m));
    }
    for (; it < opt.max_iterations; ++it) {
      for (size_t g = 0; g < amp.stroke.size(); ++g) {
        amp.stroke[g] = std::exp(z(stroke_at(g)));
        amp.tyre[g] = std::exp(z(tyre_at(g)));
      }
      sys = assemble_linear_system(aircraft, describing_gears(aircraft, st, amp, w), s.configuration);
      x = solve_at(sys, w, drive);
      const Amplitudes next = amplitudes_of(aircraft, sys, x, drive);
      for (size_t g = 0; g < amp.stroke.size(); ++g) {
        mapped(stroke_at(g)) = std::log(std::max(next.stroke[g], floor_m));
        mapped(tyre_at(g)) = std::log(std::max(next.tyre[g], floor_m));
      }
      // |target − current| / target of every amplitude, as the relaxed iteration always measured it.
      change = (1.0 - (z - mapped).array().exp()).abs().maxCoeff();
      if (change <= opt.relative_tolerance) break;
      // The mixing may extrapolate below the floor that keeps a stuck strut's friction finite.
      z = anderson.next(z, mapped, opt.relaxation).cwiseMax(std::log(floor_m));
    }
    fq.converged = change <= opt.relative_tolerance;
    fq.relative_change = change;
    fq.iterations = std::min(it + 1, opt.max_iterations);
    fq.accelerated_steps = anderson.accelerated_steps();
    for (int g = 0; g < m; ++g)
      if (aircraft.gears()[static_cast<size_t>(g)].tyre.lifts_off() &&
          amp.tyre[static_cast<size_t>(g)] > st.gears[static_cast<size_t>(g)].tyre_deflection_m)
        fq.contact_lost.push_back(g);
    rep.max_iterations_used = std::max(rep.max_iterations_used, it + 1);
    rep.worst_relative_change = std::max(rep.worst_relative_change, change);
    if (!fq.converged) ++rep.unconverged_frequencies;
    if (!fq.contact_lost.empty()) ++rep.contact_lost_frequencies;
    rep.frequencies.push_back(std::move(fq));
    // Outputs with the converged describing-function gear: its first harmonic of every force.
    const OutputMap out = build_output_map(aircraft, sys, channels);
    if (k == 0) {
      result.settings.channels = out.names;
      result.channel_units = out.units;
      result.response.assign(out.names.size(), std::vector<cd>(s.freq_hz.size()));
    }
    const cd iw(0.0, w);
    const Eigen::VectorXcd y = out.cx.cast<cd>() * x + iw * (out.cv.cast<cd>() * x) -
                               (w * w) * (out.ca.cast<cd>() * x) + out.ek.cast<cd>() * drive +
                               iw * (out.ed.cast<cd>() * drive);
    for (Eigen::Index c = 0; c < y.size(); ++c) result.response[static_cast<size_t>(c)][k] = y(c) / s.amplitude_m;
  }
  if (report) *report = rep;
  return result;
}

}  // namespace taxi::solvers
