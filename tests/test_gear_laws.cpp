// Gear force laws against closed forms and the published numbers of Daniels and Batill.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gear/daniels_orifice.hpp"
#include "gear/describing_function.hpp"
#include "gear/friction.hpp"
#include "gear/gas_hardening.hpp"
#include "gear/gas_spring.hpp"
#include "gear/gear.hpp"
#include "gear/geometry.hpp"
#include "gear/linear_spring_damper.hpp"
#include "gear/orifice.hpp"
#include "gear/stops.hpp"
#include "gear/tabulated_strut.hpp"
#include "gear/tyre_law.hpp"

using namespace taxi::gear;
constexpr double kPi = std::numbers::pi;
constexpr double kLbf = 4.4482, kIn = 0.0254;  // Daniels' conversions

namespace {
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}
}  // namespace

// ---------------------------------------------------------------- gas spring
TEST(GasSpring, IsothermalKeepsPressureTimesVolumeConstant) {
  const double area = 0.005, p0 = 4.36e6, v0 = 7.0e-4;
  const PolytropicGasSpring gas(area, {p0, v0}, 1.0, 1.0, 0.12);
  for (double s : {0.0, 0.03, 0.0785, 0.119}) {
    const double volume = v0 - area * s;
    // p V = p0 V0 (Boyle), to round-off of one pow and one division.
    EXPECT_NEAR(gas.pressure_Pa(s, 0.0) * volume, p0 * v0, 1e-12 * p0 * v0) << s;
    EXPECT_NEAR(gas.force_N(s, 0.0), area * gas.pressure_Pa(s, 0.0), 1e-9);
  }
}

TEST(GasSpring, TangentStiffnessIsNPASquaredOverV) {
  const double area = 0.005, v0 = 7.0e-4;
  const PolytropicGasSpring gas(area, {4.36e6, v0}, 1.1, 1.1, 0.12);
  for (double s : {0.01, 0.0785, 0.11}) {
    const double p = gas.pressure_Pa(s, 0.0), volume = v0 - area * s;
    EXPECT_NEAR(gas.tangent(s, 0.0).stiffness_N_per_m, 1.1 * p * area * area / volume, 1e-6);
    // Independent check by central differences (h² error ~1e-8 relative at h = 1e-6 m).
    const double h = 1e-6;
    const double fd = (gas.force_N(s + h, 0.0) - gas.force_N(s - h, 0.0)) / (2 * h);
    EXPECT_NEAR(gas.tangent(s, 0.0).stiffness_N_per_m, fd, 1e-6 * fd);
  }
}

TEST(GasSpring, DifferentExponentsInCompressionAndExtension) {
  const PolytropicGasSpring gas(0.005, {4.36e6, 7.0e-4}, 1.3, 1.0, 0.12);
  const double s = 0.05, vol = 7.0e-4 - 0.005 * s;
  EXPECT_NEAR(gas.pressure_Pa(s, +0.1), 4.36e6 * std::pow(7.0e-4 / vol, 1.3), 1e-3);
  EXPECT_NEAR(gas.pressure_Pa(s, -0.1), 4.36e6 * std::pow(7.0e-4 / vol, 1.0), 1e-3);
  // The loop between the two curves dissipates: the first harmonic has positive damping.
  EXPECT_GT(gas.describing_function(s, 0.01, 10.0).damping_N_s_per_m, 0.0);
}

TEST(GasSpring, TwoStageIsothermalFollowsBoyleForBothChambers) {
  const double area = 0.005, p01 = 2e6, v01 = 4e-4, p02 = 6e6, v02 = 3e-4;
  const PolytropicGasSpring gas(area, {p01, v01}, 1.0, 1.0, 0.12, true, {p02, v02});
  // Stage 2 joins where p01 v01 / (v01 − A s*) = p02.
  const double s_star = (v01 - p01 * v01 / p02) / area;
  EXPECT_NEAR(gas.stage2_stroke_m(1.0), s_star, 1e-12);
  // Continuous at the stage change: the pressure slope (~3e8 Pa/m) times the 1e-9 m offset.
  EXPECT_NEAR(gas.pressure_Pa(s_star - 1e-9, 0.0), p02, 1.0);
  EXPECT_NEAR(gas.pressure_Pa(s_star + 1e-9, 0.0), p02, 1.0);
  for (double s : {s_star + 0.005, 0.1}) {
    // Both chambers isothermal at one pressure: p (V01 + V02 − A s) = p01 V01 + p02 V02.
    EXPECT_NEAR(gas.pressure_Pa(s, 0.0) * (v01 + v02 - area * s), p01 * v01 + p02 * v02, 1e-6);
  }
  // The load-stroke curve kinks there: softer just after (a larger gas volume takes over).
  EXPECT_LT(gas.tangent(s_star + 1e-6, 0.0).stiffness_N_per_m, gas.tangent(s_star - 1e-6, 0.0).stiffness_N_per_m);
}

TEST(GasSpring, DanielsFormIsTheSameLaw) {
  const double area = kPi / 4 * 0.1397 * 0.1397, p_si = 2571744.47, x_si = 0.0889, x_max = 0.383286;
  const auto gas = PolytropicGasSpring::daniels(area, p_si, x_si, 1.1, x_max, 0.37);
  for (double remaining_in : {15.09, 11.0, 4.226, 3.5, 1.0}) {
    const double xs = remaining_in * kIn, s = x_max - xs;
    // P_u = P_si (X_si / X_s)^γ  (Daniels eq. 2.3)
    EXPECT_NEAR(gas.pressure_Pa(s, 0.0), p_si * std::pow(x_si / xs, 1.1), 1e-9 * p_si) << remaining_in;
  }
  // Notes §3.3: the tuned curve gives 74.8 psi at full extension and 303 psi at 4.226 in.
  EXPECT_NEAR(gas.pressure_Pa(0.0, 0.0) / 6894.76, 74.8, 0.05);
  EXPECT_NEAR(gas.pressure_Pa(x_max - 4.226 * kIn, 0.0) / 6894.76, 303.0, 0.5);
}

// ---------------------------------------------------------------- orifice
// The hardening element against the gas spring it is the remainder of: the polytropic spring of
// static force F0 and tangent K at s0 (V_s = n A F0 / K, V0 = V_s + A s0, p0 = (F0/A)(V_s/V0)^n,
// any area A), less its tangent line F0 + K (s − s0). Force and potential both come from
// PolytropicGasSpring's own closed forms, not from the element's. Tolerances: the two are the
// same algebra evaluated differently, so they agree to round-off of forces ~1e5 N (1e-9
// relative); the potential's derivative by a central difference of step 1e-6 m has a truncation
// error ~F''' h² / 6 ≪ 1e-6 of the force scale.
TEST(GasHardening, IsTheGasSpringOfTheSameStaticForceAndTangentLessItsTangentLine) {
  const double s0 = 0.06, f0 = 2.2e4, k = 2.0e5, smax = 0.12, area = 4e-3;
  for (const double n : {1.0, 1.1, 1.4, 2.0}) {
    ASSERT_GT(n, k * (smax - s0) / f0);
    const GasHardening h(s0, f0, k, n, smax);
    const double vs = n * area * f0 / k, v0 = vs + area * s0;
    const PolytropicGasSpring gas(area, {f0 / area * std::pow(vs / v0, n), v0}, n, n, smax);
    EXPECT_NEAR(h.force_N(s0, 0.3), 0.0, 1e-9 * f0);
    EXPECT_NEAR(h.tangent(s0, 0.0).stiffness_N_per_m, 0.0, 1e-9 * k);
    EXPECT_EQ(h.equivalent_damping_N_s_per_m(s0, 0.5), 0.0);
    for (const double s : {0.0, 0.02, 0.05, 0.07, 0.1, 0.119}) {
      const double ref = gas.force_N(s, 1.0) - f0 - k * (s - s0);
      EXPECT_NEAR(h.force_N(s, 0.0), ref, 1e-9 * gas.force_N(s, 1.0)) << "n " << n << " s " << s;
      EXPECT_NEAR(h.tangent(s, 0.0).stiffness_N_per_m, gas.tangent(s, 1.0).stiffness_N_per_m - k,
                  1e-9 * gas.tangent(s, 1.0).stiffness_N_per_m);
      const double pe_ref = gas.potential_energy_J(s) - f0 * s - 0.5 * k * ((s - s0) * (s - s0) - s0 * s0);
      EXPECT_NEAR(h.potential_energy_J(s), pe_ref, 1e-9 * f0 * smax) << "n " << n << " s " << s;
      const double step = 1e-6;
      EXPECT_NEAR((h.potential_energy_J(s + step) - h.potential_energy_J(s - step)) / (2 * step), h.force_N(s, 0.0),
                  1e-6 * f0);
    }
    // Hardening both ways: a gas spring is convex, so its remainder beyond the tangent is > 0.
    EXPECT_GT(h.force_N(0.0, 0.0), 0.0);
    EXPECT_GT(h.force_N(0.1, 0.0), 0.0);
    // The describing function (the default numerical first harmonic) has no stiffness in the
    // limit of small amplitude (the linear limit: the tangent at s0 is zero); its leading term
    // comes from the third derivative: for F ≈ F2 x² / 2 + F3 x³ / 6 the first harmonic's
    // stiffness is F3 X² / 8, with F3 = (n + 1)(n + 2) K³ / (n² F0²). At X = 1 mm the next term
    // is below 1 % of it here; 5 % allows the quadrature.
    const double f3 = (n + 1) * (n + 2) * k * k * k / (n * n * f0 * f0);
    const double x = 1e-3;
    const auto df = h.describing_function(s0, x, 10.0);
    EXPECT_NEAR(df.stiffness_N_per_m, f3 * x * x / 8.0, 0.05 * f3 * x * x / 8.0) << "n " << n;
    EXPECT_NEAR(df.damping_N_s_per_m, 0.0, 1e-9 * k);
  }
}

TEST(GasHardening, RefusesAGasVolumeThatVanishesBeforeFullStroke) {
  // n must exceed K (s_max − s0) / F0 = 9.6e5 * 0.06 / 2.2e4 = 2.62.
  try {
    (void)GasHardening(0.06, 2.2e4, 9.6e5, 2.0, 0.12);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gas_hardening.polytropic_n"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((void)GasHardening(0.06, 2.2e4, 9.6e5, 2.7, 0.12));
}

TEST(GasHardening, StaysFiniteAndSmoothBeyondTheGasVolume) {
  // Beyond 2 % of the static gas volume the force continues along its tangent (Newton iterates
  // may go there): finite, continuous and with a continuous slope across that stroke.
  const double s0 = 0.06, f0 = 2.2e4, k = 9.6e5, n = 2.7;
  const GasHardening h(s0, f0, k, n, 0.12);
  const double s_lim = s0 + 0.98 * n * f0 / k;
  for (const double s : {s_lim + 1e-3, s_lim + 1.0}) EXPECT_TRUE(std::isfinite(h.force_N(s, 0.0))) << s;
  // Continuity across s_lim: the difference over ±e is the slope's 2 e F' (no jump), and the
  // slope's difference is 2 e F''; 1e-3 of them allows the curvature's share (F'' e / F' ~ 4e-6).
  const double e = 1e-9;
  const double slope = h.tangent(s_lim, 0.0).stiffness_N_per_m;
  EXPECT_NEAR(h.force_N(s_lim + e, 0.0) - h.force_N(s_lim - e, 0.0), 2 * e * slope, 1e-3 * 2 * e * slope);
  const double curvature = (n + 1) * k * k * std::pow(0.02, -(n + 2)) / (n * f0);  // F'' at u = 0.02 (header)
  EXPECT_NEAR(h.tangent(s_lim + e, 0.0).stiffness_N_per_m, slope, 1e-9 * slope);
  EXPECT_NEAR(h.tangent(s_lim - e, 0.0).stiffness_N_per_m, slope - e * curvature, 1e-3 * e * curvature);
}

TEST(Orifice, ForceGrowsWithTheSquareOfStrokeRate) {
  const OrificeDamper o(870.0, 0.005, 0.8, 2.4e-5, 1.2e-5);
  EXPECT_NEAR(o.force_N(0.0, 0.2) / o.force_N(0.0, 0.1), 4.0, 1e-12);
  // ρ A_h³ ṡ|ṡ| / (2 C_d² A_o²) written out:
  EXPECT_NEAR(o.force_N(0.0, 0.3), 870.0 * std::pow(0.005, 3) * 0.09 / (2 * 0.64 * 2.4e-5 * 2.4e-5), 1e-6);
  EXPECT_NEAR(o.force_N(0.0, -0.3), -870.0 * std::pow(0.005, 3) * 0.09 / (2 * 0.64 * 1.2e-5 * 1.2e-5), 1e-6);
}

TEST(Orifice, DescribingFunctionMatchesNumericalFirstHarmonic) {
  const OrificeDamper o(870.0, 0.005, 0.8, 2.4e-5, 1.2e-5);
  const double x = 0.01, w = 2 * kPi * 3.0;
  const Tangent closed = o.describing_function(0.05, x, w);
  const Tangent numeric = first_harmonic([&](double s, double v) { return o.force_N(s, v); }, 0.05, x, w, 4096);
  EXPECT_NEAR(closed.damping_N_s_per_m, numeric.damping_N_s_per_m, 1e-6 * closed.damping_N_s_per_m);
  EXPECT_NEAR(numeric.stiffness_N_per_m, 0.0, 1e-6 * closed.damping_N_s_per_m * w);
}

namespace {
DanielsOrifice daniels_a6_orifice() {
  // Notes seed_000 §3.1 (piston.dat, pin.dat) and §2.5 (the code's discharge multipliers).
  DanielsOrificeGeometry g;
  g.oil_density_kg_m3 = 912.0;
  g.lower_chamber_diameter_m = 0.1524;
  g.piston_shaft_diameter_m = 0.1397;
  g.orifice_plate_diameter_m = 0.0285877;
  const double x_max = 0.383286;
  const double lng[] = {0.4461, 0.353314, 0.277114, 0.112014, 0.035814, -0.0254};
  const double dpin[] = {0.0133604, 0.021844, 0.022352, 0.022352, 0.026162, 0.026162};
  for (int i = 5; i >= 0; --i) {  // remaining stroke decreasing → stroke increasing
    g.pin_stroke_m.push_back(x_max - lng[i]);
    g.pin_diameter_m.push_back(dpin[i]);
  }
  std::reverse(g.pin_stroke_m.begin(), g.pin_stroke_m.end());
  std::reverse(g.pin_diameter_m.begin(), g.pin_diameter_m.end());
  g.snubber_holes = 12;
  g.snubber_diameter_compression_m = 3.98781e-3;
  g.snubber_diameter_extension_m = 1.587503e-3;
  DischargeModel d;
  d.main_beta2_coefficient = 1.0;
  d.multiplier_main_compression = 0.95;
  d.multiplier_main_extension = 1.1;
  d.multiplier_snubber_compression = 0.95;
  d.multiplier_snubber_extension = 1.0;
  return DanielsOrifice(g, d);
}
}  // namespace

TEST(DanielsOrifice, CoefficientsMatchTheReportTable) {
  const auto o = daniels_a6_orifice();
  // Notes §3.4: C1 (compression) and C3 (extension) in lbf/(in/s)² at remaining strokes.
  struct Row {
    double remaining_in, c1, c3;
  };
  const double unit = kLbf / (kIn * kIn);
  for (const Row& r : {Row{15.09, -3.33, 6.84}, Row{7.5, -6.60, 9.28}, Row{3.5, -9.42, 11.38}, Row{1.0, -36.5, 31.6}}) {
    const auto c = o.coefficients(0.383286 - r.remaining_in * kIn);
    // 1 %: the table is quoted to three significant figures.
    EXPECT_NEAR(c.c1 / unit, r.c1, 0.01 * std::abs(r.c1)) << r.remaining_in;
    EXPECT_NEAR(c.c3 / unit, r.c3, 0.01 * std::abs(r.c3)) << r.remaining_in;
    // C2, C4 are the lower-mass counterparts: opposite sign, within ~2 % (fluid inertia).
    EXPECT_NEAR(-c.c2 / c.c1, 1.0, 0.03);
    EXPECT_NEAR(-c.c4 / c.c3, 1.0, 0.03);
  }
  // Strut force is what the upper mass feels: −C1 ṡ² in compression, −C3 ṡ² in extension.
  const double s = 0.383286 - 3.5 * kIn, v = 10 * kIn;
  EXPECT_NEAR(o.force_N(s, v) / kLbf, 9.42 * 100, 0.01 * 942);  // ≈ 940 lbf at 10 in/s
  EXPECT_NEAR(o.force_N(s, -v) / kLbf, -11.38 * 100, 0.01 * 1138);
}

TEST(DanielsOrifice, PinTableMustBeMonotonic) {
  DanielsOrificeGeometry g;
  g.oil_density_kg_m3 = 912.0;
  g.lower_chamber_diameter_m = 0.1524;
  g.piston_shaft_diameter_m = 0.1397;
  g.orifice_plate_diameter_m = 0.0285877;
  g.pin_stroke_m = {0.0, 0.2, 0.1};
  g.pin_diameter_m = {0.02, 0.021, 0.022};
  g.snubber_holes = 12;
  g.snubber_diameter_compression_m = 4e-3;
  g.snubber_diameter_extension_m = 1.6e-3;
  EXPECT_NE(message_of([&] { DanielsOrifice(g, {}); }).find("orifice.pin.stroke_m"), std::string::npos);
}

// ---------------------------------------------------------------- friction
TEST(Friction, BlockHeldBelowBreakAwayDoesNotMove) {
  // A 100 kg block on a friction interface, pushed by a force ramping to F_applied; Karnopp
  // decides stick or slip each step (explicit Euler, dt = 1e-4 s).
  const StrutFriction f({.breakaway_N = 1500.0, .sliding_N = 1000.0});
  const auto run = [&](double applied_max) {
    double x = 0.0, v = 0.0;
    const double m = 100.0, dt = 1e-4;
    for (int k = 0; k < 20000; ++k) {
      const double applied = applied_max * std::min(1.0, k * dt / 0.5);
      // The friction that would keep the block still: the whole applied force.
      const auto state = f.karnopp(v, applied, 0.0, 0.0);
      const double a = state.stuck ? 0.0 : (applied - state.force_N) / m;
      if (state.stuck) v = 0.0;
      v += a * dt;
      x += v * dt;
    }
    return x;
  };
  EXPECT_EQ(run(0.99 * 1500.0), 0.0);  // exactly at rest: stuck every step
  EXPECT_GT(run(1.01 * 1500.0), 1.0);  // breaks away and slides against 1000 N
}

TEST(Friction, EnergyPerCycleOfHarmonicSlideIsFourFX) {
  const StrutFriction f({.breakaway_N = 1500.0, .sliding_N = 1000.0});
  const double x = 0.02, w = 2 * kPi * 2.0;
  // ∮ F dx over x = X sin ωt by the midpoint rule in time.
  const int n = 200000;
  double work = 0.0;
  for (int k = 0; k < n; ++k) {
    const double th = (k + 0.5) * 2 * kPi / n;
    work += f.sliding_force_N(w * x * std::cos(th), 0.0, 0.0) * x * std::cos(th) * (2 * kPi / n);
  }
  EXPECT_NEAR(work, 4.0 * 1000.0 * x, 1e-6 * 4000 * x);
}

TEST(Friction, CoulombDescribingFunctionIsFourFOverPiOmegaX) {
  const StrutFriction f({.breakaway_N = 1500.0, .sliding_N = 1000.0});
  const double x = 0.003, w = 2 * kPi * 5.0;
  EXPECT_NEAR(f.describing_function(0.0, x, w, 0.0).damping_N_s_per_m, 4 * 1000.0 / (kPi * w * x), 1e-9);
  // Same from the generic numerical first harmonic of the sign law (h² error at the jumps).
  const Tangent numeric =
      first_harmonic([&](double, double v) { return f.sliding_force_N(v, 0.0, 0.0); }, 0.0, x, w, 1 << 16);
  EXPECT_NEAR(numeric.damping_N_s_per_m, 4 * 1000.0 / (kPi * w * x), 1e-4 * 4 * 1000.0 / (kPi * w * x));
  EXPECT_NEAR(numeric.stiffness_N_per_m, 0.0, 1e-6 * 4 * 1000.0 / x);
}

TEST(Friction, OffsetWheelBearingLoadFollowsDaniels) {
  // Daniels' bearing model (eq. 2.24-2.26) with μ = 0.05, ma = 10.5 in, stp = 9.5 in: the
  // notes §2.7 quote 522 lbf at s = 0 and 234 lbf at s = 11.7 in for F_t = 9450 lbf.
  const StrutFriction f({.breakaway_N = 0.0,
                         .sliding_N = 0.0,
                         .bearing_mu = 0.05,
                         .moment_arm_m = 10.5 * kIn,
                         .bearing_separation_m = 9.5 * kIn});
  EXPECT_NEAR(f.bearing_N(0.0, 9450 * kLbf) / kLbf, 522.0, 1.0);
  EXPECT_NEAR(f.bearing_N(11.7 * kIn, 9450 * kLbf) / kLbf, 234.0, 1.0);
}

TEST(Friction, BreakAwayBelowSlidingIsRejected) {
  EXPECT_NE(message_of([] { StrutFriction({.breakaway_N = 500.0, .sliding_N = 1000.0}); }).find("friction.breakaway_n"),
            std::string::npos);
  EXPECT_NE(
      message_of([] { StrutFriction({.breakaway_N = 1.0, .sliding_N = 1.0, .bearing_mu = 0.1}); }).find("moment_arm_m"),
      std::string::npos);
}

// ---------------------------------------------------------------- stops
TEST(Stops, PushBackOnlyBeyondTheEnds) {
  const StrutStops stops(0.12, 1e8, 1e4);
  EXPECT_EQ(stops.force_N(0.06, 1.0), 0.0);
  EXPECT_NEAR(stops.force_N(-1e-3, 0.0), -1e5, 1e-6);  // top-out pulls the strut closed
  EXPECT_NEAR(stops.force_N(0.121, 0.0), 1e5, 1e-3);   // bottoming pushes it open
  EXPECT_EQ(stops.force_N(-1e-6, 1.0), 0.0);           // leaving the stop: never pulls apart
  EXPECT_EQ(stops.force_N(0.12 + 1e-6, -1.0), 0.0);
}

// ---------------------------------------------------------------- tyres
TEST(Tyre, DanielsCubicIsExtrapolatedLinearlyBeyondItsFit) {
  // F = −252 d³ + 1397 d² + 4267 d + 130 [lbf, in] (Daniels Fig. 5-4), fitted to 2.5 in.
  const double c3 = -252 * kLbf / std::pow(kIn, 3), c2 = 1397 * kLbf / std::pow(kIn, 2), c1 = 4267 * kLbf / kIn,
               c0 = 130 * kLbf;
  const PolynomialTyreSpring p({c0, c1, c2, c3}, 2.5 * kIn);
  const double d = 1.59 * kIn;
  EXPECT_NEAR(p.force_N(d) / kLbf, -252 * std::pow(1.59, 3) + 1397 * 1.59 * 1.59 + 4267 * 1.59 + 130, 1e-6);
  // Notes §2.6: tangent 6,799 lbf/in at the 1.59 in operating point.
  EXPECT_NEAR(p.slope_N_per_m(d) / (kLbf / kIn), 6799.0, 1.0);
  // Beyond the fit the slope stays at its 2.5 in value instead of softening toward 4.86 in.
  const double d_fit = 2.5 * kIn;
  EXPECT_NEAR(p.slope_N_per_m(6.0 * kIn), p.slope_N_per_m(d_fit), 1e-9);
  EXPECT_NEAR(p.force_N(6.0 * kIn), p.force_N(d_fit) + p.slope_N_per_m(d_fit) * 3.5 * kIn, 1e-6);
}

TEST(Tyre, BatillSegmentsAreContinuousAtTheBreakpoints) {
  const double lb_ft = kLbf / 0.3048;
  const PiecewiseLinearTyreSpring seg({{0.0, 6000 * lb_ft, 0.0},
                                       {0.085 * 0.3048, 23400 * lb_ft, -1480 * kLbf},
                                       {0.470 * 0.3048, 1.0e5 * lb_ft, -37.5e3 * kLbf}});
  // Notes §1.3: 510 vs 509 lb at 0.085 ft, 9,518 vs 9,500 lb at 0.470 ft.
  EXPECT_NEAR(seg.force_N(0.085 * 0.3048 - 1e-9) / kLbf, 510.0, 0.5);
  EXPECT_NEAR(seg.force_N(0.085 * 0.3048 + 1e-9) / kLbf, 509.0, 0.5);
  EXPECT_NEAR(seg.force_N(0.470 * 0.3048 + 1e-9) / kLbf, 9500.0, 0.5);
  EXPECT_NEAR(seg.slope_N_per_m(0.1), 23400 * lb_ft, 1e-6);
}

TEST(Tyre, NoTensionInSpringOrDamper) {
  const TyreLaw tyre(std::make_shared<PolynomialTyreSpring>(std::vector<double>{0.0, 9e5, 4e6}), 800.0);
  EXPECT_EQ(tyre.force_N(-0.01, 0.0), 0.0);
  EXPECT_EQ(tyre.force_N(-0.01, 5.0), 0.0);
  EXPECT_EQ(tyre.force_N(0.001, -100.0), 0.0);  // the damper would pull: clipped at zero
  EXPECT_NEAR(tyre.force_N(0.02, 0.1), 9e5 * 0.02 + 4e6 * 4e-4 + 80.0, 1e-9);
}

TEST(Tyre, DescribingFunctionSeesLiftOff) {
  // Linear tyre preloaded to d0: below X = d0 it is linear; beyond, lift-off clips it and the
  // equivalent stiffness falls. Closed form for a linear spring clipped at zero:
  // k_eq/k = (1/π)(π/2 + asin(d0/X) + (d0/X) sqrt(1 − (d0/X)²)).
  const double k = 1e6, d0 = 0.02;
  const TyreLaw tyre(std::make_shared<PolynomialTyreSpring>(std::vector<double>{0.0, k}), 0.0);
  EXPECT_NEAR(tyre.describing_function(d0, 0.5 * d0, 10.0).stiffness_N_per_m, k, 1e-9 * k);
  for (double x : {0.03, 0.05, 0.2}) {
    const double r = d0 / x;
    const double closed = k / kPi * (kPi / 2 + std::asin(r) + r * std::sqrt(1 - r * r));
    // The kink limits the 512-point rule to ~1e-5.
    EXPECT_NEAR(tyre.describing_function(d0, x, 10.0).stiffness_N_per_m, closed, 1e-4 * k) << x;
  }
}

TEST(Tyre, PowerLawAndBadParameters) {
  const PowerLawTyreSpring p(5.797e5, 1.34);
  EXPECT_NEAR(p.force_N(0.05), 5.797e5 * std::pow(0.05, 1.34), 1e-9);
  EXPECT_NE(message_of([] { PowerLawTyreSpring(5e5, 0.5); }).find("exponent"), std::string::npos);
  EXPECT_NE(message_of([] {
              PiecewiseLinearTyreSpring({{0.0, 1e5, 0.0}, {0.05, 2e5, -5e3}, {0.04, 3e5, 0.0}});
            }).find("from_m"),
            std::string::npos);
}

// ------------------------------------------------ linear limit of the describing functions
TEST(DescribingFunction, SmallAmplitudeLimitIsTheTangent) {
  const PolytropicGasSpring gas(0.005, {4.36e6, 7.0e-4}, 1.1, 1.1, 0.12);
  const TyreLaw tyre(std::make_shared<PolynomialTyreSpring>(std::vector<double>{0.0, 9e5, 4e6}), 800.0);
  const TyreLaw power(std::make_shared<PowerLawTyreSpring>(5.797e5, 1.34), 0.0);
  const double w = 2 * kPi * 4.0;
  for (double x : {1e-4, 1e-5}) {
    // Error of the first harmonic of a smooth law is O(X²) relative: (X/s)² ~ 1e-6 at 1e-4 m.
    EXPECT_NEAR(gas.describing_function(0.0785, x, w).stiffness_N_per_m, gas.tangent(0.0785, 0).stiffness_N_per_m,
                1e-5 * gas.tangent(0.0785, 0).stiffness_N_per_m);
    EXPECT_NEAR(tyre.describing_function(0.0224, x, w).stiffness_N_per_m, tyre.tangent(0.0224, 0).stiffness_N_per_m,
                1e-5 * tyre.tangent(0.0224, 0).stiffness_N_per_m);
    EXPECT_NEAR(tyre.describing_function(0.0224, x, w).damping_N_s_per_m, 800.0, 1e-6 * 800);
    EXPECT_NEAR(power.describing_function(0.05, x, w).stiffness_N_per_m, power.tangent(0.05, 0).stiffness_N_per_m,
                1e-5 * power.tangent(0.05, 0).stiffness_N_per_m);
  }
  const LinearSpringDamper lin(100.0, 2e5, 3e3);
  EXPECT_EQ(lin.describing_function(0.1, 0.05, w).stiffness_N_per_m, 2e5);
  EXPECT_EQ(lin.describing_function(0.1, 0.05, w).damping_N_s_per_m, 3e3);
}

// Large amplitude, against a closed form. Isothermal (n = 1): F = A p0 V0 / (V − A X sin θ) with
// V = V0 − A s0, i.e. F = C / (1 − a sin θ), C = A p0 V0 / V, a = A X / V. From
// ∫₀^{2π} dθ / (1 − a sin θ) = 2π / √(1 − a²),
//   k_eq = (1/πX) ∫ F sin θ dθ = (2C / (a X)) (1/√(1 − a²) − 1).
// The law is analytic in θ up to Im θ = acosh(1/a) (0.47 at a = 0.9), so the 512-point
// trapezoidal rule is exact to round-off (its error ~ e^(−512·0.47)): 1e-12 relative. The same
// spring with the exponents of compression and extension given apart (equal values) goes through
// the general quadrature (every point, both rates), which must agree to round-off as well.
TEST(DescribingFunction, IsothermalGasSpringAtLargeAmplitudeMatchesTheClosedForm) {
  const double area = 0.005, p0 = 4.36e6, v0 = 7.0e-4, s0 = 0.0785, w = 2 * kPi * 3.0;
  const PolytropicGasSpring gas(area, {p0, v0}, 1.0, 1.0, 0.12);
  const double volume = v0 - area * s0, c = area * p0 * v0 / volume;
  for (double a : {0.05, 0.3, 0.6, 0.9}) {
    const double x = a * volume / area;
    const double exact = 2.0 * c / (a * x) * (1.0 / std::sqrt(1.0 - a * a) - 1.0);
    const Tangent t = gas.describing_function(s0, x, w);
    EXPECT_NEAR(t.stiffness_N_per_m, exact, 1e-12 * exact) << "a = " << a;
    EXPECT_EQ(t.damping_N_s_per_m, 0.0);
    const Tangent general = first_harmonic([&](double s, double v) { return gas.force_N(s, v); }, s0, x, w);
    EXPECT_NEAR(general.stiffness_N_per_m, exact, 1e-12 * exact) << "a = " << a;
    EXPECT_NEAR(general.damping_N_s_per_m, 0.0, 1e-12 * exact / w) << "a = " << a;
    // Other point counts: a multiple of 4 (the half-point sum) and not (the general sum).
    for (int n : {256, 250})
      EXPECT_NEAR(first_harmonic_elastic([&](double s) { return gas.force_N(s, 0.0); }, s0, x, n), exact, 1e-11 * exact)
          << n << " points, a = " << a;
  }
}

// ---------------------------------------------------------------- geometry
TEST(Geometry, RatioTableIntegratesToTheStroke) {
  const GearGeometry g({0.0, 0.1, 0.3}, {2.4, 2.5, 2.7});
  for (double u : {0.0, 0.05, 0.1, 0.2, 0.3, 0.35}) {
    EXPECT_NEAR(g.travel_m(g.stroke_m(u)), u, 1e-14) << u;
    // ds/du = 1/r by central differences.
    const double h = 1e-7;
    EXPECT_NEAR((g.stroke_m(u + h) - g.stroke_m(u - h)) / (2 * h), 1.0 / g.ratio(u), 1e-6) << u;
  }
  // First segment, r = 2.4 + u: s = ln(r(u)/2.4).
  EXPECT_NEAR(g.stroke_m(0.05), std::log(2.45 / 2.4), 1e-15);
  EXPECT_NE(message_of([] {
              GearGeometry({0.0, 0.2, 0.1}, {2.4, 2.5, 2.6});
            }).find("wheel_travel_m"),
            std::string::npos);
}

TEST(Geometry, WheelStiffnessIncludesTheChangingLever) {
  Gear g;
  g.geometry = GearGeometry({0.0, 0.1, 0.3}, {2.4, 2.5, 2.7});
  g.strut = StrutLaw({std::make_shared<PolytropicGasSpring>(0.005, GasChamber{4.36e6, 7.0e-4}, 1.1, 1.1, 0.12)}, 0.12);
  for (double u : {0.05, 0.2}) {
    const double h = 1e-7;
    const double fd = (g.wheel_force_N(u + h, 0) - g.wheel_force_N(u - h, 0)) / (2 * h);
    EXPECT_NEAR(g.wheel_stiffness_N_per_m(u), fd, 1e-6 * fd) << u;
  }
}

// ---------------------------------------------------------------- bad parameters
TEST(GearParameters, EachBadValueIsRejectedWithItsKey) {
  EXPECT_NE(message_of([] {
              PolytropicGasSpring(-0.005, {4e6, 7e-4}, 1.1, 1.1, 0.12);
            }).find("gas.piston_area_m2"),
            std::string::npos);
  EXPECT_NE(message_of([] {
              PolytropicGasSpring(0.005, {4e6, 5e-4}, 1.1, 1.1, 0.12);
            }).find("gas.v0_m3"),
            std::string::npos);  // V0 = 5e-4 ≤ A s_max = 6e-4
  EXPECT_NE(message_of([] { OrificeDamper(870, 0.005, 0.8, -1e-5, 1e-5); }).find("orifice_area_compression_m2"),
            std::string::npos);
  StrutCyclingTable t;
  t.static_stroke_m = {0.0, 0.1};
  t.static_force_N = {1e3, 5e4};
  t.preload_N = {5e4, 7e4};
  t.frequency_hz = {1.0, 0.5};  // not increasing
  t.amplitude_m = {1e-3};
  t.stiffness_N_per_m.assign(4, 1e6);
  t.damping_N_s_per_m.assign(4, 1e4);
  EXPECT_NE(message_of([&] { TabulatedStrut{t}; }).find("table.frequency_hz"), std::string::npos);
}

TEST(TabulatedStrut, InterpolatesTheCyclingTests) {
  StrutCyclingTable t;
  t.static_stroke_m = {0.0, 0.1};
  t.static_force_N = {1e4, 9e4};
  t.preload_N = {4e4, 8e4};
  t.frequency_hz = {1.0, 5.0};
  t.amplitude_m = {1e-3, 1e-2};
  // k = 1e6 (2 − a/1e-2) (1 + F0/1e6), linear in each axis, so trilinear interpolation is exact.
  for (double f0 : t.preload_N)
    for (double f : t.frequency_hz)
      for (double a : t.amplitude_m) {
        t.stiffness_N_per_m.push_back(1e6 * (2 - a / 1e-2) * (1 + f0 / 1e6));
        t.damping_N_s_per_m.push_back(1e4 * f);
      }
  const TabulatedStrut s(t);
  const double s0 = 0.0625;  // static force 6e4 N
  const Tangent df = s.describing_function(s0, 5.5e-3, 2 * kPi * 3.0);
  EXPECT_NEAR(df.stiffness_N_per_m, 1e6 * (2 - 0.55) * (1 + 6e4 / 1e6), 1e-6);
  EXPECT_NEAR(df.damping_N_s_per_m, 3e4, 1e-9);
}
