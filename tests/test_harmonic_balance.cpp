// Harmonic balance: its linear limit, and the amplitude dependence a friction strut must show.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gear/friction.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"

using namespace taxi;
using cd = std::complex<double>;

namespace {
using testing_support::relative_error;
}  // namespace

TEST(HarmonicBalance, LinearGearGivesTheLinearFrf) {
  const solvers::Aircraft a(testing_support::load_shipped("oscillator_2dof"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.freq_hz = solvers::frequency_grid(0.2, 25.0, 0.1);
  s.amplitude_m = 1e-4;  // tyre deflection amplitude stays far below its 15 mm static value: no lift-off
  s.channels = {"wheel.acc_z", "wheel.strut_stroke", "wheel.tyre_force", "wheel.strut_force"};
  solvers::HarmonicBalanceReport rep;
  const auto hb = solvers::frf_harmonic_balance(a, st, s, {}, &rep);
  const auto lin =
      solvers::frf_direct(a, solvers::assemble_linear_system(a, solvers::linearize_gears(a, st), s.configuration), s);
  EXPECT_EQ(rep.unconverged_frequencies, 0);
  for (size_t c = 0; c < s.channels.size(); ++c)
    EXPECT_LT(relative_error(hb.response[c], lin.response[c]), 1e-12) << s.channels[c];
  EXPECT_FALSE(solvers::has_nonlinear_gear(a, s.configuration));
}

TEST(HarmonicBalance, StuckFrictionStrutRespondsLikeTheLockedGear) {
  // YF-16 with strut friction: at a shaker amplitude far too small to break the struts loose the
  // unlocked aircraft must answer like the locked one; at large amplitude the struts slide and
  // the response moves away from it.
  auto c = testing_support::load_shipped("yf16");
  for (auto& g : c.gears)
    g.strut = gear::StrutLaw(g.strut.elements(), g.strut.stroke_max_m(),
                             gear::StrutFriction({.breakaway_N = 1500.0, .sliding_N = 1000.0}));
  const solvers::Aircraft a(c);
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.freq_hz = solvers::frequency_grid(1.0, 15.0, 0.25);
  s.channels = {"cg.acc_z", "left_wingtip.acc_z", "nose_gear.tyre_force"};
  s.amplitude_m = 1e-6;
  s.configuration = solvers::Configuration::locked;
  const auto locked = solvers::frf_harmonic_balance(a, st, s);
  s.configuration = solvers::Configuration::unlocked;
  solvers::HarmonicBalanceReport rep;
  const auto tiny = solvers::frf_harmonic_balance(a, st, s, {}, &rep);
  EXPECT_EQ(rep.unconverged_frequencies, 0);
  s.amplitude_m = 0.02;
  const auto large = solvers::frf_harmonic_balance(a, st, s);
  for (size_t ch = 0; ch < s.channels.size(); ++ch) {
    // Coulomb's equivalent damping 4F/(πωX) at X ~ 1e-9 m makes the strut rigid to ~1e-4.
    EXPECT_LT(relative_error(tiny.response[ch], locked.response[ch]), 1e-3) << s.channels[ch];
    EXPECT_GT(relative_error(large.response[ch], locked.response[ch]), 0.05) << s.channels[ch];
  }
}

TEST(HarmonicBalance, OrificeDampingGrowsWithAmplitude) {
  // The shipped gears without their friction, so the orifice's amplitude dependence shows alone.
  auto c = testing_support::load_shipped("yf16");
  c = testing_support::without_strut_friction(std::move(c));
  const solvers::Aircraft a(c);
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.freq_hz = solvers::frequency_grid(0.5, 20.0, 0.1);
  s.channels = {"cg.acc_z", "left_main.strut_stroke"};
  ASSERT_TRUE(solvers::has_nonlinear_gear(a, s.configuration));
  std::vector<std::vector<cd>> stroke;
  for (double amp : {0.002, 0.02}) {
    s.amplitude_m = amp;
    solvers::HarmonicBalanceReport rep;
    const auto r = solvers::frf_harmonic_balance(a, st, s, {}, &rep);
    EXPECT_EQ(rep.unconverged_frequencies, 0) << amp;
    stroke.push_back(r.response[1]);
  }
  // The orifice's equivalent damping grows with amplitude: the stroke resonance per metre of
  // shaker motion is lower at 20 mm than at 2 mm.
  const auto peak = [](const std::vector<cd>& v) {
    double p = 0.0;
    for (const auto& x : v) p = std::max(p, std::abs(x));
    return p;
  };
  EXPECT_LT(peak(stroke[1]), 0.9 * peak(stroke[0]));
}

TEST(HarmonicBalance, AutoSwitchesToTheBalanceWhenALinearTyreLiftsOff) {
  // Quarter car, linear strut and tyre: static tyre load 250 kg · g. At 1e-4 m no frequency
  // unloads the tyre and auto keeps the linear path; at 0.05 m the wheel-hop resonance would
  // need tension, so auto must solve the unilateral contact.
  const solvers::Aircraft a(testing_support::load_shipped("oscillator_2dof"));
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.freq_hz = solvers::frequency_grid(0.5, 20.0, 0.25);
  s.channels = {"wheel.tyre_force"};
  s.amplitude_m = 1e-4;
  EXPECT_EQ(solvers::compute_frf(a, s).settings.method, "pole-residue");
  s.amplitude_m = 0.05;
  const auto r = solvers::compute_frf(a, s);
  EXPECT_EQ(r.settings.method, "multi-harmonic-balance");
  // Lift-off clips the spring (its describing stiffness is below k, TyreDescribingFunction
  // closed form): the resonant tyre-force peak per metre falls below the linear one.
  s.method = "pole-residue";
  const auto lin = solvers::compute_frf(a, s);
  const auto peak = [](const std::vector<cd>& v) {
    double p = 0.0;
    for (const auto& x : v) p = std::max(p, std::abs(x));
    return p;
  };
  EXPECT_LT(peak(r.response[0]), 0.95 * peak(lin.response[0]));
}

// The report flags, per line, a tyre that leaves the ground over part of the cycle. Oracle, from
// the written result and not from the solver's amplitudes: locked, the axle moves with the
// airframe, so the tyre deflection amplitude is A |1 − H_disp(gear point)| (H per metre of shaker
// displacement, every shaker in phase), and contact is lost where it exceeds the static
// deflection. 10 mm over 4-6 Hz crosses lift-off around the 4.6 Hz bounce (YF-16, locked); at
// 0.1 mm no tyre leaves the ground and every line converges.
TEST(HarmonicBalance, ReportFlagsTheLinesWhereATyreLeavesTheGround) {
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::locked;
  s.freq_hz = solvers::frequency_grid(4.0, 6.0, 0.05);
  s.channels = {"nose_gear.disp_z", "left_main.disp_z", "right_main.disp_z"};
  for (const double amplitude_m : {1e-4, 1e-2}) {
    s.amplitude_m = amplitude_m;
    solvers::HarmonicBalanceReport rep;
    const auto r = solvers::frf_harmonic_balance(a, st, s, {}, &rep);
    ASSERT_EQ(rep.frequencies.size(), s.freq_hz.size());
    int lost_lines = 0, unconverged = 0, disagreements = 0;
    for (size_t k = 0; k < s.freq_hz.size(); ++k) {
      const auto& fq = rep.frequencies[k];
      lost_lines += fq.contact_lost.empty() ? 0 : 1;
      unconverged += fq.converged ? 0 : 1;
      if (!fq.converged) continue;  // the last iterate of a fixed point that was not found
      EXPECT_LE(fq.relative_change, 1e-8);
      for (int g = 0; g < 3; ++g) {
        const double deflection_m = amplitude_m * std::abs(1.0 - r.response[static_cast<size_t>(g)][k]);
        const double static_m = st.gears[static_cast<size_t>(g)].tyre_deflection_m;
        const bool lost = std::find(fq.contact_lost.begin(), fq.contact_lost.end(), g) != fq.contact_lost.end();
        // A converged line's amplitudes are its response's to 1e-8 (the fixed-point tolerance);
        // 1e-6 relative keeps a line exactly at the threshold from deciding the test.
        if (std::abs(deflection_m - static_m) > 1e-6 * static_m && lost != (deflection_m > static_m)) ++disagreements;
      }
    }
    EXPECT_EQ(disagreements, 0) << "A = " << amplitude_m;
    EXPECT_EQ(rep.contact_lost_frequencies, lost_lines);
    EXPECT_EQ(rep.unconverged_frequencies, unconverged);
    if (amplitude_m < 1e-3) {
      EXPECT_EQ(lost_lines, 0);
      EXPECT_EQ(unconverged, 0);
    } else {
      EXPECT_GT(lost_lines, 0);
    }
  }
}

// The Anderson mixing of the fixed-point iteration (HarmonicBalanceOptions::anderson_depth) is
// an acceleration, not another model: on the shipped YF-16 with its strut friction (stick/slip and
// lift-off make the describing functions only piecewise smooth), unlocked at 2, 5 and 10 mm, every
// line the relaxed iteration alone (depth 0, the iteration before the mixing) converges on must
// converge mixed too, to the same first harmonic, in fewer iterations.
TEST(HarmonicBalance, AndersonMixingReachesTheRelaxedIterationsFixedPointInFewerIterations) {
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.freq_hz = solvers::frequency_grid(1.0, 15.0, 0.25);
  s.channels = {"cg.acc_z", "left_wingtip.acc_z", "nose_gear.strut_stroke", "left_main.strut_stroke",
                "right_main.tyre_force"};
  solvers::HarmonicBalanceOptions relaxed;
  relaxed.anderson_depth = 0;
  solvers::HarmonicBalanceOptions negative;
  negative.anderson_depth = -1;
  s.amplitude_m = 2e-3;
  EXPECT_THROW((void)solvers::frf_harmonic_balance(a, st, s, negative), std::invalid_argument);
  for (const double amplitude_m : {2e-3, 5e-3, 10e-3}) {
    s.amplitude_m = amplitude_m;
    solvers::HarmonicBalanceReport rep_relaxed, rep_mixed;
    const auto r = solvers::frf_harmonic_balance(a, st, s, relaxed, &rep_relaxed);
    const auto m = solvers::frf_harmonic_balance(a, st, s, {}, &rep_mixed);
    int iterations_relaxed = 0, iterations_mixed = 0, accelerated = 0;
    for (size_t k = 0; k < s.freq_hz.size(); ++k) {
      const auto& fr = rep_relaxed.frequencies[k];
      const auto& fm = rep_mixed.frequencies[k];
      iterations_relaxed += fr.iterations;
      iterations_mixed += fm.iterations;
      accelerated += fm.accelerated_steps;
      EXPECT_EQ(fr.accelerated_steps, 0);
      if (!fr.converged) continue;
      EXPECT_TRUE(fm.converged) << s.freq_hz[k] << " Hz, A = " << amplitude_m;
      // Both stop when one more step would move every amplitude by < 1e-8; the iterates are then
      // within 1e-8 / (1 − ρ) of the fixed point, and the relaxed iteration's contraction ρ comes
      // near 1 where a strut is about to stick (up to 7e-7 apart measured). 1e-5 is 14x that and
      // 2000x below the 2 % noise the diagnosis' replays are compared at.
      for (size_t c = 0; c < s.channels.size(); ++c)
        EXPECT_LT(std::abs(std::log(m.response[c][k] / r.response[c][k])), 1e-5)
            << s.channels[c] << " at " << s.freq_hz[k] << " Hz, A = " << amplitude_m;
    }
    EXPECT_LE(rep_mixed.unconverged_frequencies, rep_relaxed.unconverged_frequencies) << "A = " << amplitude_m;
    EXPECT_GT(accelerated, 0);
    // Measured: 19-30 relaxed iterations a line against 6.5-9.6 mixed. Half is the claim kept.
    EXPECT_LT(2 * iterations_mixed, iterations_relaxed) << "A = " << amplitude_m;
  }
}
