#include "solvers/time_system.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "gear/stops.hpp"
#include "solvers/linear_system.hpp"

namespace taxi::solvers {
namespace {

// Friction level's normal-load part μ ma |F_t| / max(s + stp, stp) and its derivatives.
struct Level {
  double value, d_stroke, d_tyre_force;
};
Level friction_level(const gear::StrutFriction& fr, double s, double tyre_force) {
  const auto t = fr.level_tangent(s, tyre_force);
  return {fr.sliding_level_N(s, tyre_force), t.d_stroke, t.d_tyre_force};
}

double smoothing_band(const gear::StrutFriction& fr) {
  const auto& p = fr.parameters();
  return p.smoothing_velocity_m_per_s > 0.0 ? p.smoothing_velocity_m_per_s : p.stick_velocity_m_per_s;
}

bool closed_form(double v) { return !std::isnan(v); }

}  // namespace

TimeSystem::TimeSystem(const Aircraft& aircraft, const StaticState& st, const GroundInput& ground,
                       Configuration configuration, bool karnopp)
    : aircraft_(&aircraft),
      st_(&st),
      ground_(&ground),
      unlocked_(configuration == Configuration::unlocked),
      n_(aircraft.num_modes()),
      m_(aircraft.num_gears()),
      dof_(n_ + (unlocked_ ? m_ : 0)) {
  // A static state made by hand must carry its weight (solve_static_equilibrium sets it).
  if (st.gravity_force.size() != n_ || static_cast<int>(st.gears.size()) != m_)
    throw std::invalid_argument("time system: the static state has " + std::to_string(st.gravity_force.size()) +
                                " generalized weights and " + std::to_string(st.gears.size()) +
                                " gears for a model of " + std::to_string(n_) + " modes and " + std::to_string(m_) +
                                " gears (build it with solve_static_equilibrium)");
  // The constant mass matrix of the configuration (the linear assembly holds it).
  mass_ = assemble_linear_system(aircraft, linearize_gears(aircraft, st), configuration).mass;
  gravity_force_ = st.gravity_force;
  const auto mg = static_cast<size_t>(m_);
  mode_.assign(mg, FrictionMode::none);
  sign_.assign(mg, 0);
  band_.assign(mg, 0.0);
  has_stops_.assign(mg, 0);
  stop_max_.assign(mg, 0.0);
  for (size_t g = 0; g < mg; ++g) {
    const auto& gear = aircraft.gears()[g];
    if (unlocked_ && gear.strut.friction()) {
      band_[g] = gear.strut.friction()->parameters().smoothing_velocity_m_per_s;
      // Start stuck at the static state: its friction force is zero there (equilibrium).
      mode_[g] = karnopp ? FrictionMode::stuck : FrictionMode::smooth;
    }
    for (const auto& e : gear.strut.elements())
      if (const auto* stops = dynamic_cast<const gear::StrutStops*>(e.get())) {
        has_stops_[g] = unlocked_ ? 1 : 0;
        stop_max_[g] = stops->stroke_max_m();
      }
  }
  xi_.assign(mg, 0.0);
  xi_dot_.assign(mg, 0.0);
  const Eigen::VectorXd zm = Eigen::VectorXd::Zero(m_);
  z_ = z_dot_ = deflection_ = deflection_rate_ = tyre_force_ = stroke_ = stroke_rate_ = strut_force_ = zm;
  friction_ = wheel_force_ = level_ = zm;
  ratio_ = Eigen::VectorXd::Ones(m_);
  f_ = acc_ = column_ = Eigen::VectorXd::Zero(dof_);
  jac_x_ = jac_v_ = minv_stiffness_ = minv_damping_ = Eigen::MatrixXd::Zero(dof_, dof_);
  // w_g = [Φ_gᵀ; e_g]: where gear g's tyre force acts, and what its deflection reads.
  shape_w_ = Eigen::MatrixXd::Zero(dof_, m_);
  shape_w_.topRows(n_) = aircraft.gear_shapes().transpose();
  if (unlocked_) shape_w_.bottomRows(m_).setIdentity();
  minv_w_ = shape_w_;
  memo_y_.assign(static_cast<size_t>(size()), 0.0);
  update_mass_inverse();
}

void TimeSystem::initial_state(double* y) const {
  std::fill(y, y + size(), 0.0);
  for (int i = 0; i < n_; ++i) y[i] = st_->q(i);
  if (unlocked_)
    for (int g = 0; g < m_; ++g) y[n_ + g] = st_->gears[static_cast<size_t>(g)].wheel_travel_m;
}

void TimeSystem::set_stuck(int g) {
  mode_[static_cast<size_t>(g)] = FrictionMode::stuck;
  sign_[static_cast<size_t>(g)] = 0;
  update_mass_inverse();
}

void TimeSystem::set_sliding(int g, int sign) {
  mode_[static_cast<size_t>(g)] = FrictionMode::sliding;
  sign_[static_cast<size_t>(g)] = sign >= 0 ? 1 : -1;
  update_mass_inverse();
}

// M⁻¹ of the mode: rows and columns of stuck wheel travels zero, M_FF⁻¹ in the free block.
void TimeSystem::update_mass_inverse() {
  memo_valid_ = false;  // the accelerations of a state depend on the mode
  std::vector<Eigen::Index> free;
  for (int i = 0; i < dof_; ++i)
    if (i < n_ || mode_[static_cast<size_t>(i - n_)] != FrictionMode::stuck) free.push_back(i);
  const auto nf = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd mff(nf, nf);
  for (Eigen::Index i = 0; i < nf; ++i)
    for (Eigen::Index j = 0; j < nf; ++j) mff(i, j) = mass_(free[static_cast<size_t>(i)], free[static_cast<size_t>(j)]);
  const Eigen::MatrixXd inv = mff.ldlt().solve(Eigen::MatrixXd::Identity(nf, nf));
  mass_inverse_ = Eigen::MatrixXd::Zero(dof_, dof_);
  for (Eigen::Index i = 0; i < nf; ++i)
    for (Eigen::Index j = 0; j < nf; ++j)
      mass_inverse_(free[static_cast<size_t>(i)], free[static_cast<size_t>(j)]) = inv(i, j);
  // The constant parts of the Jacobian in this mode (acceleration_jacobian).
  const Aircraft& a = *aircraft_;
  minv_stiffness_.setZero(dof_, dof_);
  minv_stiffness_.leftCols(n_).noalias() = -(mass_inverse_.leftCols(n_) * a.modal().stiffness());
  minv_damping_.setZero(dof_, dof_);
  minv_damping_.leftCols(n_).noalias() = -(mass_inverse_.leftCols(n_) * a.modal().modal_damping().asDiagonal());
  minv_w_.noalias() = mass_inverse_ * shape_w_;
}

double TimeSystem::travel(const double* y, int g) const {
  return unlocked_ ? y[n_ + g] : st_->gears[static_cast<size_t>(g)].wheel_travel_m;
}
double TimeSystem::travel_rate(const double* y, int g) const { return unlocked_ ? y[dof_ + n_ + g] : 0.0; }

double TimeSystem::breakaway_N(int g) const {
  const auto& fr = aircraft_->gears()[static_cast<size_t>(g)].strut.friction();
  return fr ? fr->breakaway_N(stroke_(g), tyre_force_(g)) : 0.0;
}

// d = ξ − Φ_g q − u + e (tyre deflection; e the static closure, static_equilibrium.hpp) and the strut stroke s(u), ṡ =
// u̇ / r(u).
void TimeSystem::kinematics(double t, const double* y) {
  const Aircraft& a = *aircraft_;
  ground_->at(t, xi_.data(), xi_dot_.data());
  Eigen::Map<const Eigen::VectorXd> q(y, n_), qd(y + dof_, n_);
  z_.noalias() = a.gear_shapes() * q;
  z_dot_.noalias() = a.gear_shapes() * qd;
  for (int g = 0; g < m_; ++g) {
    const auto gs = static_cast<size_t>(g);
    const auto& gear = a.gears()[gs];
    const double u = travel(y, g), ud = travel_rate(y, g);
    deflection_(g) = xi_[gs] - z_(g) - u + st_->gears[gs].closure_m;
    deflection_rate_(g) = xi_dot_[gs] - z_dot_(g) - ud;
    if (!unlocked_) {
      stroke_(g) = st_->gears[gs].stroke_m;
      continue;
    }
    const double r = gear.geometry.ratio(u);
    ratio_(g) = r;
    stroke_(g) = gear.geometry.stroke_m(u);
    stroke_rate_(g) = ud / r;
  }
}

// f_q = −K q − D q̇ + Q_g + Φ_Lᵀ F_t,  f_u = F_t − F_s/r − F_f/r − m_u g,  ẍ = M⁻¹ f;
// stuck: F_f/r = f_u(without friction) − M_u· ẍ.
void TimeSystem::evaluate(double t, const double* y) {
  // CVODE asks for the roots and the energy rates at the same accepted (t, y): evaluate once.
  if (memo_holds(t, y)) return;
  ++evaluations_;
  const Aircraft& a = *aircraft_;
  kinematics(t, y);
  Eigen::Map<const Eigen::VectorXd> q(y, n_), qd(y + dof_, n_);
  for (int g = 0; g < m_; ++g) {
    const auto gs = static_cast<size_t>(g);
    const auto& gear = a.gears()[gs];
    tyre_force_(g) = gear.tyre.force_N(deflection_(g), deflection_rate_(g));
    if (!unlocked_) continue;
    const double r = ratio_(g);
    strut_force_(g) = gear.strut.force_N(stroke_(g), stroke_rate_(g));
    double fr = 0.0;
    const auto& law = gear.strut.friction();
    switch (mode_[gs]) {
      case FrictionMode::none:
      case FrictionMode::stuck:  // found below, from the accelerations
        break;
      case FrictionMode::smooth:
        fr = law->sliding_level_N(stroke_(g), tyre_force_(g)) * std::tanh(stroke_rate_(g) / smoothing_band(*law));
        break;
      case FrictionMode::sliding:
        fr = law->sliding_level_N(stroke_(g), tyre_force_(g)) *
             (band_[gs] > 0.0 ? std::tanh(stroke_rate_(g) / band_[gs]) : static_cast<double>(sign_[gs]));
        break;
    }
    friction_(g) = fr;
    wheel_force_(g) = (strut_force_(g) + fr) / r;
  }
  // (Products accumulated in place: a negated product would be evaluated into a temporary.)
  f_.head(n_) = gravity_force_ - a.modal().modal_damping().cwiseProduct(qd);
  f_.head(n_).noalias() -= a.modal().stiffness() * q;
  f_.head(n_).noalias() += a.gear_shapes().transpose() * tyre_force_;
  if (unlocked_)
    for (int g = 0; g < m_; ++g)
      f_(n_ + g) =
          tyre_force_(g) - wheel_force_(g) - a.gears()[static_cast<size_t>(g)].unsprung_mass_kg * a.gravity_m_per_s2();
  acc_.noalias() = mass_inverse_ * f_;
  if (unlocked_)
    for (int g = 0; g < m_; ++g)
      if (mode_[static_cast<size_t>(g)] == FrictionMode::stuck) {
        const double fw = f_(n_ + g) - mass_.row(n_ + g).dot(acc_);
        friction_(g) = fw * ratio_(g);
        wheel_force_(g) += fw;
      }
  memo_t_ = t;
  std::copy(y, y + size(), memo_y_.begin());
  memo_valid_ = true;
}

void TimeSystem::rhs(double t, const double* y, double* ydot) {
  evaluate(t, y);
  std::copy(y + dof_, y + 2 * static_cast<std::ptrdiff_t>(dof_), ydot);
  std::copy(acc_.data(), acc_.data() + dof_, ydot + dof_);
  if (unlocked_)
    for (int g = 0; g < m_; ++g)
      if (mode_[static_cast<size_t>(g)] == FrictionMode::stuck) ydot[n_ + g] = 0.0;
}

// ∂ẍ/∂x = M⁻¹ ∂f/∂x and ∂ẍ/∂ẋ = M⁻¹ ∂f/∂ẋ from the modal matrices and the gear-law tangents.
// Each gear enters f through w_g = [Φ_gᵀ; e_g] (its tyre force acts on the modes and on its
// wheel, and its deflection is d = ξ − w_gᵀ x) and through its own wheel row e_g (strut and
// friction), so with K̃, D̃ the modal matrices padded with zero wheel rows:
//   ∂f/∂x = −K̃ + Σ_g k_t (ν e_g − w_g) w_gᵀ − κ_x e_g e_gᵀ,
//   ∂f/∂ẋ = −D̃ + Σ_g c_t (ν e_g − w_g) w_gᵀ − κ_v e_g e_gᵀ,
// (k_t, c_t the tyre tangent, κ the strut-plus-friction tangent at the wheel, ν the friction's
// dependence on the tyre force), and M⁻¹ of them is M⁻¹(−K̃) (kept per friction mode) plus two
// rank-one terms per gear in M⁻¹w_g and M⁻¹e_g: no dof³ product per Jacobian.
void TimeSystem::acceleration_jacobian(double t, const double* y, double* a_x, double* a_v) {
  evaluate(t, y);
  const Aircraft& a = *aircraft_;
  Eigen::Map<Eigen::MatrixXd> ax(a_x, dof_, dof_), av(a_v, dof_, dof_);
  ax = minv_stiffness_;
  av = minv_damping_;
  for (int g = 0; g < m_; ++g) {
    const auto gs = static_cast<size_t>(g);
    const auto& gear = a.gears()[gs];
    const gear::Tangent tt = gear.tyre.tangent(deflection_(g), deflection_rate_(g));
    const auto w = shape_w_.col(g);
    if (!unlocked_) {
      column_ = -tt.stiffness_N_per_m * minv_w_.col(g);
      ax.noalias() += column_ * w.transpose();
      column_ = -tt.damping_N_s_per_m * minv_w_.col(g);
      av.noalias() += column_ * w.transpose();
      continue;
    }
    // Strut at the wheel, F_w = F_s(s(u), u̇/r(u)) / r(u):
    //   ∂F_w/∂u = (k_s − c_s ṡ r') / r² − F_s r' / r²,  ∂F_w/∂u̇ = c_s / r².
    const double u = travel(y, g), r = ratio_(g), rp = gear.geometry.ratio_slope_per_m(u);
    const double sd = stroke_rate_(g);
    const gear::Tangent ts = gear.strut.tangent(stroke_(g), sd);
    double kappa_x = (ts.stiffness_N_per_m - ts.damping_N_s_per_m * sd * rp) / (r * r) - strut_force_(g) * rp / (r * r);
    double kappa_v = ts.damping_N_s_per_m / (r * r);
    double nu = 0.0;
    // Friction at the wheel F_f/r with F_f = L(s, F_t) φ(ṡ), φ = σ or tanh(ṡ/v_s); stuck: its
    // row is not integrated (ü = 0, M⁻¹e_g = 0), so nothing.
    const FrictionMode mode = mode_[gs];
    if (mode == FrictionMode::sliding || mode == FrictionMode::smooth) {
      const auto& law = *gear.strut.friction();
      const Level lv = friction_level(law, stroke_(g), tyre_force_(g));
      double phi = sign_[gs], dphi = 0.0;
      if (mode == FrictionMode::smooth || band_[gs] > 0.0) {
        const double band = mode == FrictionMode::smooth ? smoothing_band(law) : band_[gs], th = std::tanh(sd / band);
        phi = th;
        dphi = (1.0 - th * th) / band;
      }
      // ∂F_f/∂u = L_s φ / r − L φ' ṡ r' / r,  ∂F_f/∂u̇ = L φ' / r,  ∂F_f/∂F_t = L_t φ
      const double dff_du = lv.d_stroke * phi / r - lv.value * dphi * sd * rp / r;
      kappa_x += dff_du / r - friction_(g) * rp / (r * r);
      kappa_v += lv.value * dphi / (r * r);
      nu = lv.d_tyre_force * phi / r;
    }
    const auto me = mass_inverse_.col(n_ + g);
    const auto mw = minv_w_.col(g);
    column_ = tt.stiffness_N_per_m * (nu * me - mw);
    ax.noalias() += column_ * w.transpose();
    column_ = tt.damping_N_s_per_m * (nu * me - mw);
    av.noalias() += column_ * w.transpose();
    ax.col(n_ + g) -= kappa_x * me;
    av.col(n_ + g) -= kappa_v * me;
  }
}

void TimeSystem::jacobian(double t, const double* y, double* jac) {
  acceleration_jacobian(t, y, jac_x_.data(), jac_v_.data());
  const auto nn = static_cast<Eigen::Index>(size());
  Eigen::Map<Eigen::MatrixXd> j(jac, nn, nn);
  j.setZero();
  j.topRightCorner(dof_, dof_).setIdentity();
  if (unlocked_)
    for (int g = 0; g < m_; ++g)
      if (mode_[static_cast<size_t>(g)] == FrictionMode::stuck) j(n_ + g, dof_ + n_ + g) = 0.0;
  j.bottomLeftCorner(dof_, dof_) = jac_x_;
  j.bottomRightCorner(dof_, dof_) = jac_v_;
}

void TimeSystem::roots(double t, const double* y, double* out) {
  // Contact, stops and sliding gears need only the kinematics; a stuck gear's holding force
  // needs the accelerations. (Called at every accepted step: the full evaluation would cost as
  // much as a right-hand side.)
  if (!memo_holds(t, y)) {
    if (std::find(mode_.begin(), mode_.end(), FrictionMode::stuck) != mode_.end()) {
      evaluate(t, y);
    } else {
      kinematics(t, y);
      memo_valid_ = false;  // the force accessors no longer hold this state's forces
    }
  }
  for (int g = 0; g < m_; ++g) {
    const auto gs = static_cast<size_t>(g);
    double* r = out + static_cast<std::ptrdiff_t>(kRootsPerGear) * g;
    r[0] = aircraft_->gears()[gs].tyre.lifts_off() ? deflection_(g) : 1.0;  // bilateral: no contact event
    r[1] = has_stops_[gs] ? stroke_(g) : 1.0;
    r[2] = has_stops_[gs] ? stroke_(g) - stop_max_[gs] : 1.0;
    r[3] = r[4] = 1.0;
    if (mode_[gs] == FrictionMode::stuck) {
      const double fb = breakaway_N(g);
      r[3] = friction_(g) - fb;
      r[4] = friction_(g) + fb;
    } else if (mode_[gs] == FrictionMode::sliding) {
      r[3] = stroke_rate_(g);
    }
  }
}

// Rates of the energy quadratures. With ẋᵀ M_c ẍ = ẋᵀ f and ż + u̇ = ξ̇ − ḋ:
//   dT/dt = Σ F_t ξ̇ − q̇ᵀ D q̇ − d(½qᵀKq − Q_gᵀq + Σ m_u g u)/dt − Σ F_t ḋ − Σ (F_s + F_f) ṡ,
// and F_t ḋ = P(d) ḋ + (F_t − P) ḋ (d > 0), F_s ṡ = Σ_i F_e,i ṡ + (F_i − F_e,i) ṡ, so
//   dissipation = q̇ᵀ D q̇ + Σ (F_t − P) ḋ + Σ (F_s − Σ F_e,i) ṡ + Σ F_f ṡ   (F_f ṡ = 0 stuck),
// and the elastic powers P ḋ, F_e,i ṡ are the rates of the potentials (by quadrature where a
// law has no closed form).
void TimeSystem::energy_rates(double t, const double* y, double* rates) {
  evaluate(t, y);
  const Aircraft& a = *aircraft_;
  Eigen::Map<const Eigen::VectorXd> qd(y + dof_, n_);
  double ground = 0.0, dissipation = 0.0, elastic_quadrature = 0.0;
  for (int i = 0; i < n_; ++i) dissipation += a.modal().modal_damping()(i) * qd(i) * qd(i);
  for (int g = 0; g < m_; ++g) {
    const auto gs = static_cast<size_t>(g);
    const auto& gear = a.gears()[gs];
    ground += tyre_force_(g) * xi_dot_[gs];
    const double d = deflection_(g), dd = deflection_rate_(g);
    if (d > 0.0) {
      const double p = gear.tyre.spring().force_N(d);
      dissipation += (tyre_force_(g) - p) * dd;
      if (!closed_form(gear.tyre.spring().potential_energy_J(0.0))) elastic_quadrature += p * dd;
    } else if (!gear.tyre.lifts_off()) {
      // Bilateral tyre below contact: P(0) + P'(0) d, its potential in closed form below.
      dissipation += (tyre_force_(g) - gear.tyre.elastic_force_N(d)) * dd;
    }
    if (!unlocked_) continue;
    const double s = stroke_(g), sd = stroke_rate_(g);
    double elastic = 0.0;
    for (const auto& e : gear.strut.elements()) {
      const double fe = e->elastic_force_N(s);
      elastic += fe;
      if (!closed_form(e->potential_energy_J(0.0))) elastic_quadrature += fe * sd;
    }
    dissipation += (strut_force_(g) - elastic) * sd + friction_(g) * sd;
  }
  rates[0] = ground;
  rates[1] = dissipation;
  rates[2] = elastic_quadrature;
}

double TimeSystem::kinetic_energy_J(const double* y) const {
  Eigen::Map<const Eigen::VectorXd> xd(y + dof_, dof_);
  return 0.5 * xd.dot(mass_.lazyProduct(xd));  // (lazy: no temporary per output sample)
}

double TimeSystem::potential_energy_J(const double* y) const {
  const Aircraft& a = *aircraft_;
  Eigen::Map<const Eigen::VectorXd> q(y, n_);
  double v = 0.5 * q.dot(a.modal().stiffness().lazyProduct(q)) - gravity_force_.dot(q);
  for (int g = 0; g < m_; ++g) {
    const auto& gear = a.gears()[static_cast<size_t>(g)];
    const double d = deflection_(g);
    if (d > 0.0) {
      const double vt = gear.tyre.spring().potential_energy_J(d);
      if (closed_form(vt)) v += vt;
    } else if (!gear.tyre.lifts_off()) {
      // ∫_0^d (P(0) + P'(0) x) dx = P(0) d + ½ P'(0) d²; the law is linear below contact, so
      // P'(0) is the force difference over one metre.
      const double p0 = gear.tyre.elastic_force_N(0.0), k0 = p0 - gear.tyre.elastic_force_N(-1.0);
      v += p0 * d + 0.5 * k0 * d * d;
    }
    if (!unlocked_) continue;
    v += gear.unsprung_mass_kg * a.gravity_m_per_s2() * y[n_ + g];
    for (const auto& e : gear.strut.elements()) {
      const double ve = e->potential_energy_J(stroke_(g));
      if (closed_form(ve)) v += ve;
    }
  }
  return v;
}

}  // namespace taxi::solvers
