#include "solvers/frf.hpp"

#include "solvers/harmonic_balance.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/stepped_sine.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>

namespace taxi::solvers {

using cd = std::complex<double>;

std::vector<cd> drive_vector(const Aircraft& aircraft, const FrfSettings& s) {
  std::vector<cd> xi(static_cast<size_t>(aircraft.num_gears()), cd(0.0, 0.0));
  std::vector<std::string> gears = s.driven_gears;
  std::vector<double> phases = s.phase_deg;
  if (gears.empty())
    for (const auto& g : aircraft.gears()) gears.push_back(g.point);
  if (phases.empty()) phases.assign(gears.size(), 0.0);
  if (phases.size() != gears.size())
    throw std::invalid_argument("shaker phases: " + std::to_string(phases.size()) + " given for " +
                                std::to_string(gears.size()) + " driven gears");
  std::set<std::string> seen;
  for (size_t k = 0; k < gears.size(); ++k) {
    const int g = aircraft.gear_index(gears[k]);
    if (g < 0) throw std::invalid_argument("driven gear '" + gears[k] + "' is not a gear of the case");
    if (!seen.insert(gears[k]).second) throw std::invalid_argument("driven gear '" + gears[k] + "' is listed twice");
    if (!std::isfinite(phases[k])) throw std::invalid_argument("shaker phase is not finite");
    xi[static_cast<size_t>(g)] = std::polar(1.0, phases[k] * std::numbers::pi / 180.0);
  }
  return xi;
}

namespace {

Eigen::VectorXcd to_eigen(const std::vector<cd>& v) {
  return Eigen::Map<const Eigen::VectorXcd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

FrfResult make_result(const FrfSettings& s, const OutputMap& out) {
  FrfResult r;
  r.settings = s;
  r.settings.channels = out.names;
  r.channel_units = out.units;
  r.response.assign(out.names.size(), std::vector<cd>(s.freq_hz.size()));
  return r;
}

}  // namespace

std::vector<std::string> channels_or_default(const Aircraft& a, const FrfSettings& s) {
  return s.channels.empty() ? default_channels(a) : s.channels;
}

FrfResult frf_direct(const Aircraft& aircraft, const LinearSystem& sys, const FrfSettings& s) {
  const OutputMap out = build_output_map(aircraft, sys, channels_or_default(aircraft, s));
  const Eigen::VectorXcd xi = to_eigen(drive_vector(aircraft, s));
  FrfResult r = make_result(s, out);
  const Eigen::VectorXcd force_k = sys.input_stiffness * xi, force_d = sys.input_damping * xi;
  const Eigen::VectorXcd direct_k = out.ek * xi, direct_d = out.ed * xi;
  // Complex copies once, not per frequency.
  const Eigen::MatrixXcd k_c = sys.stiffness.cast<cd>(), m_c = sys.mass.cast<cd>(), d_c = sys.damping.cast<cd>();
  const Eigen::MatrixXcd cx = out.cx.cast<cd>(), cv = out.cv.cast<cd>(), ca = out.ca.cast<cd>();
  Eigen::MatrixXcd dyn(k_c.rows(), k_c.cols());
  for (size_t k = 0; k < s.freq_hz.size(); ++k) {
    const double w = 2.0 * std::numbers::pi * s.freq_hz[k];
    const cd iw(0.0, w);
    // (K − ω² M + iω D) X = (B_k + iω B_d) ξ̂
    dyn = k_c - (w * w) * m_c + iw * d_c;
    const Eigen::VectorXcd x = dyn.partialPivLu().solve(force_k + iw * force_d);
    const Eigen::VectorXcd y = cx * x + iw * (cv * x) - (w * w) * (ca * x) + direct_k + iw * direct_d;
    for (Eigen::Index c = 0; c < y.size(); ++c) r.response[static_cast<size_t>(c)][k] = y(c);
  }
  return r;
}

struct PoleResidueModel::Impl {
  Eigen::VectorXcd poles;     // λ_k
  Eigen::MatrixXcd residues;  // R [channels x 2·dof]
  Eigen::VectorXcd constant;  // E [channels]
  Eigen::VectorXcd linear;    // F [channels], multiplies iω
  std::vector<cd> pole_list;
};

PoleResidueModel::PoleResidueModel(const Aircraft& aircraft, const LinearSystem& sys, const FrfSettings& s)
    : impl_(std::make_unique<Impl>()) {
  const OutputMap out = build_output_map(aircraft, sys, channels_or_default(aircraft, s));
  const Eigen::VectorXcd xi = to_eigen(drive_vector(aircraft, s));
  const Eigen::Index n = sys.dof();
  const auto mass_lu = sys.mass.partialPivLu();
  const Eigen::MatrixXd minv_k = mass_lu.solve(sys.stiffness);
  const Eigen::MatrixXd minv_d = mass_lu.solve(sys.damping);
  const Eigen::MatrixXd minv_bk = mass_lu.solve(sys.input_stiffness);
  const Eigen::MatrixXd minv_bd = mass_lu.solve(sys.input_damping);
  // ż = A z + B₀ ξ + B₁ ξ̇ with z = [x; ẋ]
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -minv_k;
  a.bottomRightCorner(n, n) = -minv_d;
  Eigen::MatrixXd b0 = Eigen::MatrixXd::Zero(2 * n, sys.input_stiffness.cols());
  Eigen::MatrixXd b1 = b0;
  b0.bottomRows(n) = minv_bk;
  b1.bottomRows(n) = minv_bd;
  // y = C z + D₀ ξ + D₁ ξ̇, the acceleration rows folded in through ẍ = −M⁻¹K x − M⁻¹D ẋ + …
  Eigen::MatrixXd c(out.cx.rows(), 2 * n);
  c.leftCols(n) = out.cx - out.ca * minv_k;
  c.rightCols(n) = out.cv - out.ca * minv_d;
  const Eigen::MatrixXd d0 = out.ek + out.ca * minv_bk;
  const Eigen::MatrixXd d1 = out.ed + out.ca * minv_bd;

  Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  if (es.info() != Eigen::Success) throw std::runtime_error("pole-residue FRF: eigendecomposition failed");
  const Eigen::MatrixXcd v = es.eigenvectors();
  const Eigen::VectorXcd& lambda = es.eigenvalues();
  const auto v_lu = v.partialPivLu();
  // w_k (B₀ + λ_k B₁) ξ̂: rows of V⁻¹ applied to the two input vectors.
  const Eigen::VectorXcd w_b0 = v_lu.solve(b0.cast<cd>() * xi);
  const Eigen::VectorXcd w_b1 = v_lu.solve(b1.cast<cd>() * xi);
  const Eigen::MatrixXcd cv = c.cast<cd>() * v;
  // C(sI − A)⁻¹(B₀ + sB₁) = Σ_k C v_k w_k (B₀ + λ_k B₁)/(s − λ_k) + C B₁, since s/(s−λ) = 1 + λ/(s−λ)
  impl_->residues = cv * (w_b0 + lambda.cwiseProduct(w_b1)).asDiagonal();
  impl_->constant = (c * b1 + d0).cast<cd>() * xi;
  impl_->linear = d1.cast<cd>() * xi;
  impl_->poles = lambda;
  impl_->pole_list.assign(lambda.data(), lambda.data() + lambda.size());
  names_ = out.names;
  units_ = out.units;
}

PoleResidueModel::~PoleResidueModel() = default;
PoleResidueModel::PoleResidueModel(PoleResidueModel&&) noexcept = default;
PoleResidueModel& PoleResidueModel::operator=(PoleResidueModel&&) noexcept = default;
const std::vector<cd>& PoleResidueModel::poles() const { return impl_->pole_list; }

std::vector<std::vector<cd>> PoleResidueModel::evaluate(const std::vector<double>& freq_hz) const {
  const auto nf = static_cast<Eigen::Index>(freq_hz.size());
  const Eigen::Index np = impl_->poles.size(), nc = impl_->residues.rows();
  std::vector<std::vector<cd>> out(static_cast<size_t>(nc), std::vector<cd>(freq_hz.size()));
  // G(k, j) = 1 / (iω_j − λ_k); H = R G + E + iω F as one complex matrix product per block of
  // frequencies (blocks keep G and H in cache instead of allocating the whole grid).
  constexpr Eigen::Index kBlock = 256;
  Eigen::MatrixXcd g(np, kBlock), h(nc, kBlock);
  for (Eigen::Index j0 = 0; j0 < nf; j0 += kBlock) {
    const Eigen::Index nb = std::min(kBlock, nf - j0);
    for (Eigen::Index j = 0; j < nb; ++j) {
      const cd iw(0.0, 2.0 * std::numbers::pi * freq_hz[static_cast<size_t>(j0 + j)]);
      g.col(j) = (iw - impl_->poles.array()).inverse().matrix();
    }
    h.leftCols(nb).noalias() = impl_->residues * g.leftCols(nb);
    for (Eigen::Index j = 0; j < nb; ++j) {
      const cd iw(0.0, 2.0 * std::numbers::pi * freq_hz[static_cast<size_t>(j0 + j)]);
      for (Eigen::Index c = 0; c < nc; ++c)
        out[static_cast<size_t>(c)][static_cast<size_t>(j0 + j)] = h(c, j) + impl_->constant(c) + iw * impl_->linear(c);
    }
  }
  return out;
}

FrfResult frf_pole_residue(const Aircraft& aircraft, const LinearSystem& sys, const FrfSettings& s) {
  const PoleResidueModel model(aircraft, sys, s);
  FrfResult r;
  r.settings = s;
  r.settings.channels = model.channel_names();
  r.channel_units = model.channel_units();
  r.response = model.evaluate(s.freq_hz);
  return r;
}

std::vector<double> frequency_grid(double fmin_hz, double fmax_hz, double df_hz) {
  if (!(std::isfinite(fmin_hz) && std::isfinite(fmax_hz) && std::isfinite(df_hz)))
    throw std::invalid_argument("frequency grid: bounds and step must be finite");
  if (!(fmin_hz >= 0.0)) throw std::invalid_argument("frequency grid: fmin must be >= 0 Hz");
  if (!(fmax_hz >= fmin_hz)) throw std::invalid_argument("frequency grid: fmax must be >= fmin");
  if (!(df_hz > 0.0)) throw std::invalid_argument("frequency grid: df must be > 0 Hz");
  const double count = std::floor((fmax_hz - fmin_hz) / df_hz + 1e-9) + 1.0;
  if (count > 1e8) throw std::invalid_argument("frequency grid: more than 1e8 frequencies");
  std::vector<double> f(static_cast<size_t>(count));
  for (size_t k = 0; k < f.size(); ++k) f[k] = fmin_hz + static_cast<double>(k) * df_hz;
  return f;
}

std::string resolve_method(const Aircraft& aircraft, const FrfSettings& s) {
  if (s.method == "auto")
    return has_nonlinear_gear(aircraft, s.configuration) ? "multi-harmonic-balance" : "pole-residue";
  return s.method;
}

bool linear_response_lifts_off(const Aircraft& aircraft, const StaticState& st, const LinearSystem& sys,
                               const FrfSettings& s) {
  if (s.configuration == Configuration::gvt) return false;
  FrfSettings check = s;
  check.channels.clear();
  for (const auto& g : aircraft.gears()) check.channels.push_back(g.point + ".tyre_force");
  const auto r = PoleResidueModel(aircraft, sys, check).evaluate(s.freq_hz);
  for (size_t g = 0; g < r.size(); ++g)
    for (const cd& h : r[g])
      if (aircraft.gears()[g].tyre.lifts_off() && s.amplitude_m * std::abs(h) >= st.gears[g].tyre_force_N) return true;
  return false;
}

// The lines of a multi-harmonic-balance FRF measured in time (LinesInTime, stepped_sine.hpp): those
// whose balance did not converge and, with strut friction (unlocked), those whose check in time
// disagrees with the balance, each by the stepped sine from the balance's state there, written
// over the balance's line; /lines gains measured_in_time (1 there), time_period_multiple (the
// stepped sine's q, 0 not steady, −1 a line of the balance) and, when lines were checked,
// time_check (the check's |ln ratio|, −1 not checked).
void measure_lines_in_time(const Aircraft& aircraft, const StaticState& st, const FrfSettings& s,
                           const MultiHarmonicReport& rep, const std::vector<PeriodicState>& states, FrfResult& r,
                           LinesInTime& in_time) {
  const std::size_t nf = s.freq_hz.size();
  in_time.lines.clear();
  in_time.report = {};
  in_time.check.assign(nf, -1.0);
  in_time.failed_checks = 0;
  in_time.kept_balance.clear();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<bool> to_time(nf, false);
  for (std::size_t k = 0; k < rep.lines.size() && k < nf; ++k)
    to_time[k] = !rep.lines[k].converged && s.freq_hz[k] > 0.0;
  const bool check = in_time.check_periods > 0 && moving_strut_friction(aircraft, s.configuration);
  if (check) {
    std::vector<std::size_t> checked;
    for (std::size_t k = 0; k < rep.lines.size() && k < nf; ++k)
      if (rep.lines[k].converged && s.freq_hz[k] > 0.0) checked.push_back(k);
    const std::vector<double> off =
        check_lines_in_time(aircraft, st, s, r, states, checked, in_time.check_periods, in_time.stepped);
    for (std::size_t j = 0; j < checked.size(); ++j) {
      in_time.check[checked[j]] = off[j];  // +inf: no state to start from
      if (!(off[j] <= in_time.check_tolerance)) {
        to_time[checked[j]] = true;
        ++in_time.failed_checks;
      }
    }
  }
  std::vector<double> in_time_flag(nf, 0.0), multiple(nf, -1.0);
  FrfSettings sub = s;
  sub.freq_hz.clear();
  std::vector<PeriodicState> starts;
  for (std::size_t k = 0; k < nf; ++k)
    if (to_time[k]) {
      in_time.lines.push_back(k);
      sub.freq_hz.push_back(s.freq_hz[k]);
      starts.push_back(k < states.size() ? states[k] : PeriodicState{});
    }
  if (!in_time.lines.empty()) {
    sub.channels = r.settings.channels;  // the balance's resolved names, in its order
    const FrfResult t = frf_stepped_sine_from(aircraft, st, sub, starts, in_time.stepped, &in_time.report);
    if (t.settings.channels != r.settings.channels)
      throw std::logic_error("lines measured in time: the stepped sine's channels differ from the balance's");
    // A converged line whose stepped sine did not settle, with single periods straying from the
    // average by more than 1 % (kSubharmonicVariation), keeps the balance's periodic solution:
    // such an average is no better answer than a converged orbit. The shipped YF-16 at 5 mm,
    // 1 Hz: the balance agrees with a stepped sine from rest to 2e-4, the run from its state
    // strays by 300 % a period after 200 periods and is 12 % off; at 2 mm, 1.25 Hz: the balance
    // 0.9 % off, the run 790 %. Runs that are not steady only at the 1e-4 level (stick/slip
    // scatter, 2 mm at 5.25, 9 and 9.5 Hz: 1.3-2.4e-4) are kept: their average is within
    // 2e-4 of the references where the balance is 5-6 % off.
    std::vector<std::size_t> kept_lines;
    SteppedSineReport kept_report = in_time.report;
    kept_report.frequencies.clear();
    kept_report.unconverged_frequencies = 0;
    for (std::size_t j = 0; j < in_time.lines.size(); ++j) {
      const std::size_t k = in_time.lines[j];
      const SteppedSineFrequency& fq = in_time.report.frequencies[j];
      if (rep.lines[k].converged && !fq.converged && fq.period_variation > kSubharmonicVariation) {
        in_time.kept_balance.push_back(k);
        --in_time.failed_checks;
        continue;
      }
      for (std::size_t c = 0; c < r.response.size(); ++c) r.response[c][k] = t.response[c][j];
      in_time_flag[k] = 1.0;
      multiple[k] = fq.period_multiple;
      kept_lines.push_back(k);
      kept_report.frequencies.push_back(fq);
      if (!fq.converged) ++kept_report.unconverged_frequencies;
    }
    in_time.lines = std::move(kept_lines);
    in_time.report = std::move(kept_report);
  }
  in_time.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.lines.push_back({"measured_in_time", "1", std::move(in_time_flag)});
  r.lines.push_back({"time_period_multiple", "1", std::move(multiple)});
  if (check) r.lines.push_back({"time_check", "1", in_time.check});
}

namespace {

FrfResult compute_frf_by_method(const Aircraft& aircraft, const FrfSettings& s, HarmonicBalanceReport* hb_report,
                                MultiHarmonicReport* mhb_report, const MultiHarmonicOptions* mhb_options,
                                LinesInTime* in_time) {
  const StaticState st = solve_static_equilibrium(aircraft);
  std::string method = resolve_method(aircraft, s);
  // A linear gear is still unilateral: where the linear tyre-force amplitude would exceed the
  // static load, the tyre lifts off and only a balance (or the time domain) sees it.
  if (s.method == "auto" && method == "pole-residue" &&
      linear_response_lifts_off(aircraft, st,
                                assemble_linear_system(aircraft, linearize_gears(aircraft, st), s.configuration), s))
    method = "multi-harmonic-balance";
  if (method == "multi-harmonic-balance") {
    MultiHarmonicReport own;
    MultiHarmonicReport& rep = mhb_report ? *mhb_report : own;
    std::vector<PeriodicState> states;
    MultiHarmonicOptions options = mhb_options ? *mhb_options : MultiHarmonicOptions{};
    if (in_time && in_time->finish_friction_lines)
      options = options_finished_in_time(aircraft, s.configuration, options);
    FrfResult r = frf_multi_harmonic_balance(aircraft, st, s, options, &rep, in_time ? &states : nullptr);
    r.settings.method = method;
    if (in_time) measure_lines_in_time(aircraft, st, s, rep, states, r, *in_time);
    return r;
  }
  if (method == "harmonic-balance") {
    FrfResult r = frf_harmonic_balance(aircraft, st, s, {}, hb_report);
    r.settings.method = method;
    return r;
  }
  // Stepped sine: the nonlinear gears in time, first harmonic at steady state (default options).
  if (method == "stepped-sine") return frf_stepped_sine(aircraft, st, s);
  const LinearSystem sys = assemble_linear_system(aircraft, linearize_gears(aircraft, st), s.configuration);
  FrfResult r;
  if (method == "direct") {
    r = frf_direct(aircraft, sys, s);
  } else if (method == "pole-residue") {
    r = frf_pole_residue(aircraft, sys, s);
  } else {
    throw std::invalid_argument("FRF method '" + s.method +
                                "': expected auto, direct, pole-residue, multi-harmonic-balance, harmonic-balance or "
                                "stepped-sine");
  }
  r.settings.method = method;
  return r;
}

// A NaN or infinite line is an answer no one can use and must not reach a file with exit 0 (a
// tyre damping of 1e200 N s/m made every line NaN): the first such line and channel are named.
void require_finite(const FrfResult& r) {
  for (std::size_t c = 0; c < r.response.size(); ++c)
    for (std::size_t k = 0; k < r.response[c].size(); ++k)
      if (!std::isfinite(r.response[c][k].real()) || !std::isfinite(r.response[c][k].imag())) {
        const std::string channel = c < r.settings.channels.size() ? r.settings.channels[c] : std::to_string(c);
        const double f = k < r.settings.freq_hz.size() ? r.settings.freq_hz[k] : std::nan("");
        throw std::runtime_error("FRF (" + r.settings.method + "): the response of " + channel + " at " +
                                 std::to_string(f) +
                                 " Hz is not a finite number; the system is numerically singular there (check the "
                                 "case's gear parameters for values far outside any physical gear)");
      }
}

}  // namespace

FrfResult compute_frf(const Aircraft& aircraft, const FrfSettings& s, HarmonicBalanceReport* hb_report,
                      MultiHarmonicReport* mhb_report, const MultiHarmonicOptions* mhb_options, LinesInTime* in_time) {
  FrfResult r = compute_frf_by_method(aircraft, s, hb_report, mhb_report, mhb_options, in_time);
  require_finite(r);
  return r;
}

}  // namespace taxi::solvers
