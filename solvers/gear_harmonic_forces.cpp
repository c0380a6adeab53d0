#include "solvers/gear_harmonic_forces.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solvers/linear_system.hpp"

namespace taxi::solvers {
namespace {

// One period of the two-level Jenkins element of multi_harmonic_balance.hpp, marched over the
// samples: stuck, F_f = F_a + k_p (s − s_a) until |F_f| > break-away; sliding, F_f = the sliding
// law, until the stroke rate turns against the sliding direction, where it sticks with the
// anchor at the turn. Marched until the state at the end of a period is the one at its start
// (stick or slip once a period resets it: two passes), at most four passes.
//
// Both transitions fall between samples, and both are placed there, so that the forces move
// continuously with the coefficients (Newton then converges instead of cycling between two
// neighbouring samples) and their derivatives are exact:
//  - the turn: ṡ linear between samples i−1 and i, ψ = ṡ_{i−1} / (ṡ_{i−1} − ṡ_i), and the
//    anchor s_a = s_{i−1} + ½ ṡ_{i−1} ψ Δt (anchored at a sample instead, k_p times the stroke
//    between the turn and the sample, ~ s̈ Δt² / 2, would jump in and out);
//  - the break-away: the holding force crosses the limit at the fraction φ of the interval
//    before sample i, and each sample holds the average force over its cell [n − ½, n + ½].
// Every force's dependence on other samples than its own (the anchor's samples, the crossing's
// neighbours) is listed as an extra derivative.
struct FrictionExtra {
  int n, j;   // ∂F_f(n) / ∂(s or ṡ)(j)
  bool rate;  // ∂/∂ṡ_j instead of ∂/∂s_j
  double gain;
};

struct FrictionPeriod {
  std::vector<double> force, d_stroke, d_rate, d_tyre_force;
  std::vector<int> anchor;  // stuck with a moving anchor: the sample before the turn; −1 otherwise
  std::vector<char> stuck;
  std::vector<char> transition;  // d_stroke is a break-away crossing's sensitivity, not a stiffness
  std::vector<FrictionExtra> extra;
};

void march_friction(const gear::StrutFriction& law, double k_p, double s0, const double* s, const double* sd,
                    const double* ft, int n, double dt, FrictionPeriod& out) {
  const auto& p = law.parameters();
  const double band = p.smoothing_velocity_m_per_s;
  out.force.assign(static_cast<size_t>(n), 0.0);
  out.d_stroke = out.d_rate = out.d_tyre_force = out.force;
  out.anchor.assign(static_cast<size_t>(n), -1);
  out.stuck.assign(static_cast<size_t>(n), 0);
  bool stuck = true;
  int sign = 0;
  out.transition.assign(static_cast<size_t>(n), 0);
  // The anchor: stroke and force, and what its stroke depends on (the static anchor: nothing).
  int turn_before = -1, turn_at = -1;
  double anchor_s = s0, anchor_f = 0.0, ds_dv0 = 0.0, ds_dv1 = 0.0;
  double turn_psi = 1.0, dpsi_dv0 = 0.0, dpsi_dv1 = 0.0, turn_force = 0.0;
  const auto push_anchor = [&](int k, double scale) {
    // scale × ∂s_a/∂(s_{i−1}, ṡ_{i−1}, ṡ_i) for a force that depends on s_a with that factor.
    if (turn_before < 0) return;
    out.extra.push_back({k, turn_before, false, scale});
    out.extra.push_back({k, turn_before, true, scale * ds_dv0});
    out.extra.push_back({k, turn_at, true, scale * ds_dv1});
  };
  // A sample where the strut has just broken away: sliding, its force (set by the caller) with
  // no dependence on the tyre force and no anchor.
  const auto broke_away = [&out](size_t k) {
    out.d_tyre_force[k] = 0.0;
    out.anchor[k] = -1;
    out.stuck[k] = 0;
  };
  for (int pass = 0; pass < 4; ++pass) {
    const bool start_stuck = stuck;
    const int start_sign = sign, start_turn = turn_before;
    const double start_s = anchor_s, start_f = anchor_f;
    out.extra.clear();
    std::fill(out.transition.begin(), out.transition.end(), 0);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      const int ip = (i + n - 1) % n;
      const auto kp = static_cast<size_t>(ip);
      const double level = law.sliding_level_N(s[i], ft[i]);
      const auto lt = law.level_tangent(s[i], ft[i]);
      if (!stuck && sign * sd[i] <= 0.0) {
        // The stroke rate has turned between samples i−1 and i: stuck from the turn.
        stuck = true;
        const double v0 = sd[ip], v1 = sd[i], dv = v0 - v1;
        const double psi = dv != 0.0 ? std::clamp(v0 / dv, 0.0, 1.0) : 1.0;
        anchor_s = s[ip] + 0.5 * v0 * psi * dt;
        const bool inside = dv != 0.0 && psi > 0.0 && psi < 1.0;
        // ∂ψ/∂v0 = −v1/dv², ∂ψ/∂v1 = v0/dv²
        ds_dv0 = 0.5 * dt * (psi + (inside ? v0 * (-v1) / (dv * dv) : 0.0));
        ds_dv1 = 0.5 * dt * (inside ? v0 * v0 / (dv * dv) : 0.0);
        turn_before = ip;
        turn_at = i;
        turn_psi = psi;
        dpsi_dv0 = inside ? -v1 / (dv * dv) : 0.0;
        dpsi_dv1 = inside ? v0 / (dv * dv) : 0.0;
        turn_force = out.force[kp];  // the sliding force before the turn
        anchor_f = band > 0.0 ? level * std::tanh(sd[i] / band) : sign * level;
      }
      if (stuck) {
        const double f = anchor_f + k_p * (s[i] - anchor_s);
        const double limit = law.breakaway_N(s[i], ft[i]);
        if (std::abs(f) <= limit) {
          out.force[k] = f;
          out.d_stroke[k] = k_p;
          out.d_rate[k] = out.d_tyre_force[k] = 0.0;
          out.anchor[k] = turn_before;
          out.stuck[k] = 1;
          push_anchor(i, -k_p);
          continue;
        }
        // Break-away between samples i−1 and i.
        stuck = false;
        sign = f > 0.0 ? 1 : -1;
        const double slide = band > 0.0 ? level * std::tanh(sd[i] / band) : sign * level;
        if (turn_at == i) {
          // Turned and broke away within the same interval (the holding force at the turn is
          // beyond break-away: Den Hartog's non-stop motion): the force changes from the old
          // sliding force to the new one at the turn, ψ into the interval before sample i, and
          // each sample holds its cell's average.
          const double jump = turn_force - slide;  // ∂(cell average)/∂ψ
          if (turn_psi >= 0.5) {
            out.force[k] = (turn_psi - 0.5) * turn_force + (1.5 - turn_psi) * slide;
            out.d_rate[k] = jump * dpsi_dv1;
            out.extra.push_back({i, ip, true, jump * dpsi_dv0});
          } else {
            out.force[kp] = (turn_psi + 0.5) * turn_force + (0.5 - turn_psi) * slide;
            out.d_rate[kp] += jump * dpsi_dv0;
            out.extra.push_back({ip, i, true, jump * dpsi_dv1});
            out.force[k] = slide;
            out.d_rate[k] = 0.0;
          }
          out.d_stroke[k] = 0.0;
          broke_away(k);
          continue;
        }
        const bool prev_held = out.stuck[kp] != 0 && i > 0;
        const double f_prev = prev_held ? out.force[kp] : f;
        const double delta = s[i] - s[ip];
        const bool crossing = prev_held && f != f_prev && delta != 0.0;
        const double phi = crossing ? std::clamp((sign * limit - f_prev) / (f - f_prev), 0.0, 1.0) : 1.0;
        // φ = (σL − f_{i−1}) / (f_i − f_{i−1}) with f = F_a + k_p (s − s_a):
        //   ∂φ/∂s_i = −φ/Δ, ∂φ/∂s_{i−1} = (φ − 1)/Δ, ∂φ/∂s_a = 1/Δ   (Δ = s_i − s_{i−1}).
        if (phi >= 0.5) {
          // Crossing in this sample's cell: held for φ − ½ of it (at the limit), sliding after.
          out.force[k] = (phi - 0.5) * sign * limit + (1.5 - phi) * slide;
          const double c = crossing ? sign * limit - slide : 0.0;  // ∂F_i/∂φ
          out.d_stroke[k] = crossing ? -c * phi / delta : 0.0;
          out.transition[k] = 1;
          if (crossing) {
            out.extra.push_back({i, ip, false, c * (phi - 1.0) / delta});
            push_anchor(i, c / delta);
          }
        } else {
          // Crossing in the previous sample's cell: it slides over its last ½ − φ.
          const double c = f_prev - slide;  // ∂F_{i−1}/∂φ
          out.force[kp] = (phi + 0.5) * f_prev + (0.5 - phi) * slide;
          out.d_stroke[kp] = (phi + 0.5) * k_p + c * (phi - 1.0) / delta;
          out.transition[kp] = 1;
          // Its extras as a held sample (−k_p on the anchor) become (φ + ½)(−k_p) + c/Δ.
          while (!out.extra.empty() && out.extra.back().n == ip) out.extra.pop_back();
          out.extra.push_back({ip, i, false, -c * phi / delta});
          push_anchor(ip, -(phi + 0.5) * k_p + c / delta);
          out.force[k] = slide;
          out.d_stroke[k] = 0.0;
        }
        out.d_rate[k] = 0.0;
        broke_away(k);
        continue;
      }
      // Sliding in the direction `sign`.
      double phi = sign, dphi = 0.0;
      if (band > 0.0) {
        phi = std::tanh(sd[i] / band);
        dphi = (1.0 - phi * phi) / band;
      }
      out.force[k] = level * phi;
      out.d_stroke[k] = lt.d_stroke * phi;
      out.d_rate[k] = level * dphi;
      out.d_tyre_force[k] = lt.d_tyre_force * phi;
      out.anchor[k] = -1;
      out.stuck[k] = 0;
    }
    if (stuck == start_stuck && sign == start_sign && turn_before == start_turn && anchor_s == start_s &&
        anchor_f == start_f)
      break;
  }
}

}  // namespace

GearHarmonicForces::GearHarmonicForces(const Aircraft& aircraft, const StaticState& st, const LinearSystem& sys,
                                       bool unlocked, double presliding_factor)
    : aircraft_(&aircraft), unlocked_(unlocked) {
  for (int g = 0; g < aircraft.num_gears(); ++g) {
    const auto gs = static_cast<size_t>(g);
    const auto& gear = aircraft.gears()[gs];
    const auto& s = st.gears[gs];
    const auto& lin = sys.gears[gs];
    HarmonicGear h;
    h.travel0_m = s.wheel_travel_m;
    h.deflection0_m = s.tyre_deflection_m;
    // From the laws themselves, so that ρ is exactly zero at the static state.
    h.tyre_force0_N = gear.tyre.force_N(s.tyre_deflection_m, 0.0);
    h.wheel_force0_N = gear.wheel_force_N(s.wheel_travel_m, 0.0);
    h.tyre_k = lin.tyre_stiffness_N_per_m;
    h.tyre_c = lin.tyre_damping_N_s_per_m;
    h.wheel_k = unlocked ? lin.strut_stiffness_N_per_m : 0.0;
    h.wheel_c = unlocked ? lin.strut_damping_N_s_per_m : 0.0;
    h.friction = unlocked && gear.strut.friction().has_value();
    if (h.friction) {
      // The stiffness a stuck strut works against, along its axis: the tyre through the lever
      // (u = r s) plus the strut's own elements.
      const double r = gear.geometry.ratio(s.wheel_travel_m);
      const double against = std::abs(lin.tyre_stiffness_N_per_m) * r * r + std::abs(lin.strut_axis_stiffness_N_per_m);
      h.presliding_N_per_m = presliding_factor * against;
    }
    gears_.push_back(h);
    presliding_base_.push_back(h.presliding_N_per_m);
  }
}

void GearHarmonicForces::set_presliding_scale(double scale) {
  scale_ = scale;
  for (std::size_t g = 0; g < gears_.size(); ++g) gears_[g].presliding_N_per_m = scale * presliding_base_[g];
}

void GearHarmonicForces::evaluate(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ad, const Eigen::MatrixXd& b,
                                  const Eigen::MatrixXd& bd, const Eigen::MatrixXd& xi, const Eigen::MatrixXd& xid,
                                  double w, GearSamples& o) const {
  const Aircraft& air = *aircraft_;
  const int m = air.num_gears();
  const auto n = a.cols();
  for (Eigen::MatrixXd* mat :
       {&o.rho_a, &o.rho_b, &o.aa_x, &o.aa_v, &o.bb_x, &o.bb_v, &o.ba_x, &o.ba_v, &o.a_w, &o.b_w, &o.anchor_gain,
        &o.transition_bb_x, &o.tyre_force, &o.deflection, &o.stroke, &o.strut_axis_force})
    mat->setZero(m, n);
  o.anchor.setConstant(m, n, -1);
  o.transition.setZero(m, n);
  o.extra.resize(static_cast<size_t>(m));
  o.stuck.setZero(m, n);
  std::vector<double> s, sd, ft;
  FrictionPeriod fp;
  for (int g = 0; g < m; ++g) {
    const auto gs = static_cast<size_t>(g);
    const auto& gear = air.gears()[gs];
    const HarmonicGear& h = gears_[gs];
    // Tyre: d = d0 + ξ − a, ḋ = ξ̇ − ȧ;  ρ_a = F_t − F_t0 + k_t a + c_t ȧ.
    for (Eigen::Index i = 0; i < n; ++i) {
      const double d = h.deflection0_m + xi(g, i) - a(g, i), dd = xid(g, i) - ad(g, i);
      const double f = gear.tyre.force_N(d, dd);
      const gear::Tangent t = gear.tyre.tangent(d, dd);
      o.deflection(g, i) = d;
      o.tyre_force(g, i) = f;
      o.rho_a(g, i) = f - h.tyre_force0_N + h.tyre_k * a(g, i) + h.tyre_c * ad(g, i);
      o.aa_x(g, i) = -t.stiffness_N_per_m + h.tyre_k;
      o.aa_v(g, i) = -t.damping_N_s_per_m + h.tyre_c;
      // Rates scale with ω at fixed coefficients: ∂ḋ/∂ω = ḋ/ω, ∂ȧ/∂ω = ȧ/ω.
      o.a_w(g, i) = (t.damping_N_s_per_m * dd + h.tyre_c * ad(g, i)) / w;
    }
    if (!unlocked_) continue;
    // Strut at the wheel, u = u0 + b: F_w = F_s(s(u), u̇/r) / r,
    //   ∂F_w/∂u = (k_s − c_s ṡ r') / r² − F_s r' / r²,  ∂F_w/∂u̇ = c_s / r²,
    // friction F_f(s, ṡ, F_t) at the wheel F_f / r:  ρ_b = −(F_w + F_f/r − F_w0) + k_w b + c_w ḃ.
    s.resize(static_cast<size_t>(n));
    sd.resize(static_cast<size_t>(n));
    ft.resize(static_cast<size_t>(n));
    std::vector<double> ratio(static_cast<size_t>(n)), slope(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      const double u = h.travel0_m + b(g, i);
      ratio[k] = gear.geometry.ratio(u);
      slope[k] = gear.geometry.ratio_slope_per_m(u);
      s[k] = gear.geometry.stroke_m(u);
      sd[k] = bd(g, i) / ratio[k];
      ft[k] = o.tyre_force(g, i);
    }
    if (h.friction)
      march_friction(*gear.strut.friction(), h.presliding_N_per_m, gear.geometry.stroke_m(h.travel0_m), s.data(),
                     sd.data(), ft.data(), static_cast<int>(n), 2.0 * std::numbers::pi / (w * static_cast<double>(n)),
                     fp);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      const double r = ratio[k], rp = slope[k], ud = bd(g, i);
      const double fs = gear.strut.force_N(s[k], sd[k]);
      const gear::Tangent ts = gear.strut.tangent(s[k], sd[k]);
      double kx = (ts.stiffness_N_per_m - ts.damping_N_s_per_m * sd[k] * rp) / (r * r) - fs * rp / (r * r);
      double kv = ts.damping_N_s_per_m / (r * r);
      double fw = fs / r, nu = 0.0, dw = kv * ud / w;
      double ff = 0.0;
      if (h.friction) {
        ff = fp.force[k];
        // d(F_f/r)/du = (∂F_f/∂s / r + ∂F_f/∂ṡ ∂ṡ/∂u) / r − F_f r'/r², ∂ṡ/∂u = −u̇ r'/r²;
        // d(F_f/r)/du̇ = ∂F_f/∂ṡ / r²; d(F_f/r)/dF_t = ∂F_f/∂F_t / r.
        kx += (fp.d_stroke[k] / r - fp.d_rate[k] * ud * rp / (r * r)) / r - ff * rp / (r * r);
        kv += fp.d_rate[k] / (r * r);
        nu = fp.d_tyre_force[k] / r;
        if (fp.transition[k]) {
          o.transition_bb_x(g, i) = (fp.d_stroke[k] / r) / r;
          o.transition(g, i) = 1;
        }
        fw += ff / r;
        dw += fp.d_rate[k] * sd[k] / (r * w);
        o.stuck(g, i) = fp.stuck[k];
        if (fp.anchor[k] >= 0) {
          // F_f = F_a + k_p (s(n) − s_a), s_a ≈ s(anchor sample): for the Floquet anchor state.
          o.anchor(g, i) = fp.anchor[k];
          o.anchor_gain(g, i) = h.presliding_N_per_m / (r * ratio[static_cast<size_t>(fp.anchor[k])]);
        }
      }
      o.stroke(g, i) = s[k];
      o.strut_axis_force(g, i) = fs + ff;
      o.rho_b(g, i) = -(fw - h.wheel_force0_N) + h.wheel_k * b(g, i) + h.wheel_c * ud;
      o.bb_x(g, i) = -kx + h.wheel_k;
      o.bb_v(g, i) = -kv + h.wheel_c;
      // Through the tyre force: ∂F_t/∂a = −k_t(n), ∂F_t/∂ȧ = −c_t(n) (the tangent of this sample).
      const double kt = h.tyre_k - o.aa_x(g, i), ct = h.tyre_c - o.aa_v(g, i);
      o.ba_x(g, i) = nu * kt;
      o.ba_v(g, i) = nu * ct;
      o.b_w(g, i) = -(dw + nu * ct * (xid(g, i) - ad(g, i)) / w) + h.wheel_c * ud / w;
    }
    // ρ_b(n) = −F_f(n)/r_n with s_j = s(u_j), ṡ_j = u̇_j / r_j: ∂ρ_b(n)/∂(b_j or ḃ_j) = −gain/(r_n r_j).
    auto& ex = o.extra[gs];
    ex.clear();
    if (h.friction)
      for (const auto& e : fp.extra)
        ex.push_back({e.n, e.j, e.rate, -e.gain / (ratio[static_cast<size_t>(e.n)] * ratio[static_cast<size_t>(e.j)])});
  }
}

}  // namespace taxi::solvers
