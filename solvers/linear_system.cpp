#include "solvers/linear_system.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace taxi::solvers {

std::vector<gear::LinearGear> linearize_gears(const Aircraft& aircraft, const StaticState& st) {
  std::vector<gear::LinearGear> out;
  for (int i = 0; i < aircraft.num_gears(); ++i) {
    const auto& gs = st.gears[static_cast<size_t>(i)];
    out.push_back(gear::linearize(aircraft.gears()[static_cast<size_t>(i)], gs.wheel_travel_m, gs.tyre_deflection_m,
                                  gs.tyre_force_N));
  }
  return out;
}

namespace {

// The linear algebra forms sums of squares of the coefficients (norms, balancing, pivot
// choice): above sqrt(DBL_MAX) ≈ 1.3e154 they overflow and every mode and FRF line turns NaN.
// Such a coefficient (a tyre damping of 1e200 N s/m, an orifice area of 1e-100 m²) is a slip in
// the case, named here instead; 1e150 leaves room for sums over thousands of terms.
void require_representable(const Aircraft& aircraft, const std::vector<gear::LinearGear>& gears) {
  constexpr double kLimit = 1e150;
  for (std::size_t i = 0; i < gears.size(); ++i) {
    const gear::LinearGear& g = gears[i];
    const std::pair<const char*, double> terms[] = {{"strut stiffness [N/m] at the wheel", g.strut_stiffness_N_per_m},
                                                    {"strut damping [N s/m] at the wheel", g.strut_damping_N_s_per_m},
                                                    {"tyre stiffness [N/m]", g.tyre_stiffness_N_per_m},
                                                    {"tyre damping [N s/m]", g.tyre_damping_N_s_per_m},
                                                    {"lever ratio", g.ratio}};
    for (const auto& [what, v] : terms)
      if (!(std::abs(v) < kLimit))
        throw std::invalid_argument("gear '" + aircraft.gears()[i].point + "': its " + what +
                                    " linearized about the static state is " + std::to_string(v) +
                                    ", beyond what the linear algebra can represent (|value| < 1e150); check the "
                                    "case's parameters of this gear");
  }
}

}  // namespace

LinearSystem assemble_linear_system(const Aircraft& aircraft, const std::vector<gear::LinearGear>& gears,
                                    Configuration configuration) {
  const auto& modal = aircraft.modal();
  const int n = modal.num_modes(), m = aircraft.num_gears();
  if (static_cast<int>(gears.size()) != m)
    throw std::invalid_argument("assemble_linear_system: one linear law per gear is needed");
  require_representable(aircraft, gears);
  const Eigen::MatrixXd& phi = aircraft.gear_shapes();  // Φ_L [m x n]
  Eigen::VectorXd c_t(m), d_t(m), c_l(m), d_l(m), m_l(m);
  for (int i = 0; i < m; ++i) {
    const auto& lg = gears[static_cast<size_t>(i)];
    c_t(i) = lg.tyre_stiffness_N_per_m;
    d_t(i) = lg.tyre_damping_N_s_per_m;
    c_l(i) = lg.strut_stiffness_N_per_m;
    d_l(i) = lg.strut_damping_N_s_per_m;
    m_l(i) = aircraft.gears()[static_cast<size_t>(i)].unsprung_mass_kg;
  }
  if (configuration == Configuration::gvt) {
    // The suspension replaces tyre (series spring ≈ c_S since c_S ≪ c_T), undamped.
    for (int i = 0; i < m; ++i) c_t(i) = modal.suspension_at_points()(aircraft.gear_points()[static_cast<size_t>(i)]);
    d_t.setZero();
  }

  LinearSystem sys;
  sys.configuration = configuration;
  sys.gears = gears;
  const Eigen::MatrixXd phi_t_ct = phi.transpose() * c_t.asDiagonal();  // Φ_Lᵀ c_T [n x m]
  const Eigen::MatrixXd phi_t_dt = phi.transpose() * d_t.asDiagonal();
  const Eigen::MatrixXd k_air = modal.stiffness() + phi_t_ct * phi;
  const Eigen::MatrixXd d_air = Eigen::MatrixXd(modal.modal_damping().asDiagonal()) + phi_t_dt * phi;
  if (configuration != Configuration::unlocked) {
    sys.mass = modal.generalized_mass().asDiagonal();
    sys.damping = d_air;
    sys.stiffness = k_air;
    sys.input_stiffness = phi_t_ct;
    sys.input_damping = phi_t_dt;
    return sys;
  }
  const int dof = n + m;
  sys.mass.setZero(dof, dof);
  sys.damping.setZero(dof, dof);
  sys.stiffness.setZero(dof, dof);
  sys.mass.topLeftCorner(n, n) = modal.generalized_mass().asDiagonal();
  sys.mass.topRightCorner(n, m) = phi.transpose() * m_l.asDiagonal();
  sys.mass.bottomLeftCorner(m, n) = m_l.asDiagonal() * phi;
  sys.mass.bottomRightCorner(m, m) = m_l.asDiagonal();
  sys.damping.topLeftCorner(n, n) = d_air;
  sys.damping.topRightCorner(n, m) = phi_t_dt;
  sys.damping.bottomLeftCorner(m, n) = phi_t_dt.transpose();
  sys.damping.bottomRightCorner(m, m) = (d_l + d_t).asDiagonal();
  sys.stiffness.topLeftCorner(n, n) = k_air;
  sys.stiffness.topRightCorner(n, m) = phi_t_ct;
  sys.stiffness.bottomLeftCorner(m, n) = phi_t_ct.transpose();
  sys.stiffness.bottomRightCorner(m, m) = (c_l + c_t).asDiagonal();
  sys.input_stiffness.setZero(dof, m);
  sys.input_damping.setZero(dof, m);
  sys.input_stiffness.topRows(n) = phi_t_ct;
  sys.input_stiffness.bottomRows(m) = c_t.asDiagonal();
  sys.input_damping.topRows(n) = phi_t_dt;
  sys.input_damping.bottomRows(m) = d_t.asDiagonal();
  return sys;
}

std::vector<std::string> default_channels(const Aircraft& aircraft) {
  std::vector<std::string> out;
  for (const auto& p : aircraft.modal().points()) out.push_back(p.name + ".acc_z");
  for (const auto& g : aircraft.gears())
    for (const char* q : {"axle_acc_z", "strut_stroke", "strut_force", "tyre_force"}) out.push_back(g.point + "." + q);
  return out;
}

OutputMap build_output_map(const Aircraft& aircraft, const LinearSystem& sys,
                           const std::vector<std::string>& channels) {
  const auto& modal = aircraft.modal();
  const int n = modal.num_modes(), m = aircraft.num_gears();
  const Eigen::Index dof = sys.dof();
  const bool unlocked = sys.configuration == Configuration::unlocked;
  OutputMap out;
  const auto nc = static_cast<Eigen::Index>(channels.size());
  out.cx.setZero(nc, dof);
  out.cv.setZero(nc, dof);
  out.ca.setZero(nc, dof);
  out.ek.setZero(nc, m);
  out.ed.setZero(nc, m);
  for (Eigen::Index c = 0; c < nc; ++c) {
    const std::string& name = channels[static_cast<size_t>(c)];
    const auto dot = name.find('.');
    if (dot == std::string::npos) throw std::invalid_argument("channel '" + name + "': expected <point>.<quantity>");
    const std::string point = name.substr(0, dot), quantity = name.substr(dot + 1);
    const int p = modal.point_index(point);
    if (p < 0) throw std::invalid_argument("channel '" + name + "': unknown point '" + point + "'");
    const Eigen::RowVectorXd phi_p = modal.shape_at(p);
    out.names.push_back(name);
    if (quantity == "acc_z" || quantity == "disp_z") {
      (quantity == "acc_z" ? out.ca : out.cx).row(c).head(n) = phi_p;
      out.units.push_back(quantity == "acc_z" ? "(m/s^2)/m" : "m/m");
      continue;
    }
    const int g = aircraft.gear_index(point);
    if (quantity != "axle_acc_z" && quantity != "strut_stroke" && quantity != "tyre_force" && quantity != "strut_force")
      throw std::invalid_argument("channel '" + name + "': unknown quantity '" + quantity +
                                  "' (expected acc_z, disp_z, axle_acc_z, strut_stroke, "
                                  "tyre_force or strut_force)");
    if (g < 0)
      throw std::invalid_argument("channel '" + name + "': point '" + point + "' carries no gear, so it has no " +
                                  quantity);
    const auto& gear_def = aircraft.gears()[static_cast<size_t>(g)];
    const auto& lg = sys.gears[static_cast<size_t>(g)];
    const double r = lg.ratio;
    double c_t = lg.tyre_stiffness_N_per_m, d_t = lg.tyre_damping_N_s_per_m;
    if (sys.configuration == Configuration::gvt) {
      c_t = modal.suspension_at_points()(p);
      d_t = 0.0;
    }
    // Wheel displacement z_u = Φ_G q (+ Δq_G unlocked).
    Eigen::RowVectorXd wheel = Eigen::RowVectorXd::Zero(dof);
    wheel.head(n) = phi_p;
    if (unlocked) wheel(n + g) = 1.0;
    if (quantity == "axle_acc_z") {
      out.ca.row(c) = wheel;
      out.units.push_back("(m/s^2)/m");
    } else if (quantity == "strut_stroke") {
      // s − s_static = Δq / r; zero when locked.
      if (unlocked) out.cx(c, n + g) = 1.0 / r;
      out.units.push_back("m/m");
    } else if (quantity == "tyre_force") {
      // F_t − F_t0 = c_T (ξ − z_u) + d_T (ξ̇ − ż_u)
      out.cx.row(c) = -c_t * wheel;
      out.cv.row(c) = -d_t * wheel;
      out.ek(c, g) = c_t;
      out.ed(c, g) = d_t;
      out.units.push_back("N/m");
    } else {  // strut_force
      if (unlocked) {
        // ΔF_s = k_s Δs + c_s Δṡ along the strut, Δs = Δq / r
        out.cx(c, n + g) = lg.strut_axis_stiffness_N_per_m / r;
        out.cv(c, n + g) = lg.strut_axis_damping_N_s_per_m / r;
      } else {
        // Locked strut carries the tyre force less the wheel's inertia: F_w = F_t − m_u z̈_u.
        out.cx.row(c) = -r * c_t * wheel;
        out.cv.row(c) = -r * d_t * wheel;
        out.ca.row(c) = -r * gear_def.unsprung_mass_kg * wheel;
        out.ek(c, g) = r * c_t;
        out.ed(c, g) = r * d_t;
      }
      out.units.push_back("N/m");
    }
  }
  return out;
}

std::vector<SystemMode> system_modes(const LinearSystem& sys) {
  const Eigen::Index n = sys.dof();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  const auto lu = sys.mass.partialPivLu();
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -lu.solve(sys.stiffness);
  a.bottomRightCorner(n, n) = -lu.solve(sys.damping);
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  std::vector<SystemMode> modes;
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    const std::complex<double> lambda = es.eigenvalues()(k);
    if (lambda.imag() <= 0.0) continue;  // one of each conjugate pair; overdamped roots skipped
    if (!std::isfinite(lambda.real()) || !std::isfinite(lambda.imag()))
      throw std::runtime_error(
          "the eigenvalues of the linear system are not finite numbers (its matrices are numerically singular); check "
          "the case's modal and gear parameters for values far outside any physical aircraft");
    SystemMode sm;
    sm.freq_hz = std::abs(lambda) / (2.0 * std::numbers::pi);
    sm.damping_ratio = -lambda.real() / std::abs(lambda);
    modes.push_back(sm);
  }
  std::sort(modes.begin(), modes.end(), [](const SystemMode& x, const SystemMode& y) { return x.freq_hz < y.freq_hz; });
  return modes;
}

}  // namespace taxi::solvers
