// Multi-harmonic balance: linear limit, convergence, and agreement with the time domain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "gear/strut_law.hpp"

#include "den_hartog.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"

using namespace taxi;
using cd = std::complex<double>;
using testing_support::relative_error;

TEST(MultiHarmonicBalance, LinearGearGivesTheLinearFrf) {
  const solvers::Aircraft a(testing_support::load_shipped("oscillator_2dof"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.freq_hz = solvers::frequency_grid(0.2, 25.0, 0.1);
  s.amplitude_m = 1e-4;
  s.channels = {"wheel.acc_z", "wheel.strut_stroke", "wheel.tyre_force", "wheel.strut_force"};
  solvers::MultiHarmonicReport rep;
  const auto hb = solvers::frf_multi_harmonic_balance(a, st, s, {}, &rep);
  const auto lin =
      solvers::frf_direct(a, solvers::assemble_linear_system(a, solvers::linearize_gears(a, st), s.configuration), s);
  EXPECT_EQ(rep.unconverged_lines, 0);
  for (size_t c = 0; c < s.channels.size(); ++c)
    EXPECT_LT(relative_error(hb.response[c], lin.response[c]), 1e-9) << s.channels[c];
}

TEST(MultiHarmonicBalance, FloquetMultipliersOfALinearGearAreThoseOfItsPoles) {
  // Linear gear (the quarter car of oscillator_2dof at 0.1 mm: no lift-off): the variational
  // equations are the linear system itself, whose monodromy over T = 2π/ω has the multipliers
  // e^{λT} of its poles λ (system_modes: ζ, ω_n), so the largest is e^{−ζ_min ω_n T} of the least
  // damped mode. The trapezoidal rule maps λ to (1 + λh/2)/(1 − λh/2) per step, h = T/64: its
  // error for ω_n h ≲ 0.2 is ~(ω_n h)³/12 per step, 1e-3 relative over the period at most for
  // these lines; 2e-3 on the multiplier.
  const solvers::Aircraft a(testing_support::load_shipped("oscillator_2dof"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.freq_hz = {2.0, 5.0, 10.0};
  s.amplitude_m = 1e-4;
  s.channels = {"wheel.acc_z"};
  solvers::MultiHarmonicReport rep;
  (void)solvers::frf_multi_harmonic_balance(a, st, s, {}, &rep);
  const auto modes =
      solvers::system_modes(solvers::assemble_linear_system(a, solvers::linearize_gears(a, st), s.configuration));
  ASSERT_FALSE(modes.empty());
  for (size_t k = 0; k < s.freq_hz.size(); ++k) {
    const double period = 1.0 / s.freq_hz[k];
    double expected = 0.0;
    for (const auto& m : modes)
      expected = std::max(expected, std::exp(-m.damping_ratio * 2.0 * std::numbers::pi * m.freq_hz * period));
    EXPECT_EQ(rep.lines[k].stability, solvers::LineStability::stable);
    EXPECT_NEAR(rep.lines[k].max_floquet_multiplier, expected, 2e-3) << s.freq_hz[k] << " Hz";
  }
}

TEST(MultiHarmonicBalance, FoldsAreFollowedAndTheirMiddleBranchIsUnstable) {
  // The locked YF-16 at 3 mm: near the 3.38 Hz heave mode the tyres leave the ground over part
  // of the cycle, which softens the resonance: the branch leans towards low frequency and folds
  // twice, so lines below the lift-off band are crossed by the branch more than once (measured:
  // 2.5-3.0 Hz three times, 3.25 Hz twice). The continuation must find those crossings, the
  // middle one unstable (a fold's middle branch), and report at each such line a stable
  // solution, the lower one an upward sweep follows (tests/test_mhb_accuracy.cpp compares the
  // reported lines with the stepped sine in time).
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::locked;
  s.freq_hz = solvers::frequency_grid(1.0, 15.0, 0.25);
  s.amplitude_m = 0.003;
  s.channels = {"cg.acc_z"};
  solvers::MultiHarmonicReport rep;
  (void)solvers::frf_multi_harmonic_balance(a, st, s, {}, &rep);
  EXPECT_GE(rep.multiple_solution_lines, 1);
  EXPECT_GE(rep.unstable_crossings, 1);
  double first_lift_off = 1e9;
  for (const auto& l : rep.lines)
    if (!l.contact_lost.empty()) first_lift_off = std::min(first_lift_off, l.freq_hz);
  ASSERT_LT(first_lift_off, 1e9) << "no tyre leaves the ground at 3 mm";
  for (const auto& l : rep.lines)
    if (l.periodic_solutions > 1) {
      EXPECT_EQ(l.stability, solvers::LineStability::stable) << l.freq_hz << " Hz";
      // Softening: the folds lie below the lift-off band, within a hertz of it.
      EXPECT_LE(l.freq_hz, first_lift_off + 1e-9) << l.freq_hz << " Hz";
      EXPECT_GE(l.freq_hz, first_lift_off - 1.0) << l.freq_hz << " Hz";
    }
}

TEST(MultiHarmonicBalance, AnalyticJacobianMatchesFiniteDifferences) {
  // The YF-16 without strut friction (gas spring, orifice, stops, polynomial tyres with
  // lift-off: smooth away from the kinks), unlocked at 10 mm where the tyres leave the ground,
  // and locked. Central differences with a step of 1e-7 A have a truncation error ~1e-14 of the
  // second derivative and round-off ~1e-16 |R| / 1e-7: the tolerance 1e-5 leaves room for the
  // samples that sit next to a kink.
  auto c = testing_support::load_shipped("yf16");
  c = testing_support::without_strut_friction(std::move(c));
  const solvers::Aircraft a(c);
  const auto st = solvers::solve_static_equilibrium(a);
  for (auto config : {solvers::Configuration::unlocked, solvers::Configuration::locked}) {
    solvers::FrfSettings s;
    s.configuration = config;
    s.amplitude_m = 0.01;
    for (double f : {2.0, 3.5, 9.0}) {
      const auto chk = solvers::detail::check_multi_harmonic_jacobian(a, st, s, f, 6, 1e-3);
      EXPECT_LT(chk.state, 1e-5) << f << " Hz " << solvers::to_string(config);
      EXPECT_LT(chk.frequency, 1e-5) << f << " Hz " << solvers::to_string(config);
    }
  }
}

TEST(MultiHarmonicBalance, AnalyticJacobianWithStickSlipFrictionMatchesFiniteDifferences) {
  // The shipped YF-16 with its strut friction (break-away above sliding), unlocked, at
  // amplitudes where the struts stick over part of the cycle: the Jenkins element's forces
  // depend on the samples around each turn and break-away (gear_harmonic_forces.cpp), and those
  // derivatives are part of the Jacobian. Piecewise smooth: the tolerance allows for a sample
  // whose state changes within the ±1e-7 A of the differences.
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  for (double amp : {0.002, 0.005}) {
    s.amplitude_m = amp;
    for (double f : {3.0, 7.0}) {
      // At three distances from the solution: a wrong derivative is wrong at every one, a
      // sample that changes regime within the differences' ±1e-7 A spoils one at most.
      double state = 1.0, frequency = 1.0;
      for (double pert : {1e-4, 3e-4, 1e-3}) {
        const auto chk = solvers::detail::check_multi_harmonic_jacobian(a, st, s, f, 8, pert);
        std::printf("jac friction %g Hz %g m at %g: %g %g\n", f, amp, pert, chk.state, chk.frequency);
        state = std::min(state, chk.state);
        frequency = std::min(frequency, chk.frequency);
      }
      EXPECT_LT(state, 1e-5) << f << " Hz " << amp << " m";
      EXPECT_LT(frequency, 1e-5) << f << " Hz " << amp << " m";
    }
  }
}

TEST(MultiHarmonicBalance, CoulombOscillatorConvergesToDenHartogInH) {
  // cases/coulomb_1dof (1000 kg on a 1 Hz strut with 500 N sliding / 750 N break-away friction,
  // shaken through a rigid tyre) at the points of test_den_hartog.cpp, all in Den Hartog's
  // non-stop region, against the exact first harmonics of his closed-form periodic solution
  // (tests/den_hartog.hpp, samples_per_period = 0: the balance integrates the Fourier
  // coefficients of its samples exactly). The friction force jumps at every reversal, so the
  // velocity has a kink there and its truncated series places the reversal with an error ~ 1/H:
  // the first harmonic converges like 1/H, not spectrally (measured: the worst line, 1.5 Hz at
  // 10 mm next to the non-stop boundary, 3.3e-2 at H = 12 and 1.7e-2 at H = 24). Asserted: at
  // H = 24 every line within 2e-2 in ln|H| and 2.5e-2 rad, and the worst error at least 1.5x
  // smaller than at H = 12 (convergence, not a coincidence of one H). The describing function is
  // 17 % off at 1.5 Hz.
  const solvers::Aircraft a(testing_support::load_shipped("coulomb_1dof"));
  const auto st = solvers::solve_static_equilibrium(a);
  namespace dh = testing_support::den_hartog;
  const dh::ShakenStrut strut = dh::shaken_strut_of(a);
  struct Group {
    double amplitude_m;
    std::vector<double> freq_hz;
  };
  const auto worst_at = [&](int h, bool assert_tolerance) {
    double worst = 0.0;
    for (const Group& g :
         {Group{0.06, {0.7}}, Group{0.01, {1.5, 2.5}}, Group{0.008, {2.0}}, Group{0.005, {2.5, 3.0}}}) {
      solvers::FrfSettings s;
      s.configuration = solvers::Configuration::unlocked;
      s.amplitude_m = g.amplitude_m;
      s.freq_hz = g.freq_hz;
      s.channels = {"wheel.strut_stroke", "wheel.acc_z"};
      solvers::MultiHarmonicOptions mo;
      mo.initial_harmonics = mo.max_harmonics = h;
      solvers::MultiHarmonicReport rep;
      const auto r = solvers::frf_multi_harmonic_balance(a, st, s, mo, &rep);
      EXPECT_EQ(rep.unconverged_lines, 0);
      for (const char* ch : {"wheel.strut_stroke", "wheel.acc_z"}) {
        const auto c = dh::compare_frf(r, strut, ch, 0);
        for (const auto& l : c.lines)
          std::printf("H %d %s %.3g m %.2f Hz: ln|H/H_o| %+.2e, phase %+.2e rad\n", h, ch, g.amplitude_m, l.freq_hz,
                      l.log_amplitude_error, l.phase_error_rad);
        if (assert_tolerance) {
          EXPECT_LT(c.worst_log_amplitude_error, 2e-2) << ch << " at " << g.amplitude_m << " m";
          EXPECT_LT(c.worst_phase_error_rad, 2.5e-2) << ch << " at " << g.amplitude_m << " m";
        }
        worst = std::max({worst, c.worst_log_amplitude_error, c.worst_phase_error_rad});
      }
    }
    return worst;
  };
  const double coarse = worst_at(12, false), fine = worst_at(24, true);
  EXPECT_LT(1.5 * fine, coarse) << "no convergence in H: " << coarse << " at H = 12, " << fine << " at H = 24";
}

namespace {
// The shipped YF-16 with its strut friction, unlocked, every shaker in phase at 5 mm, the lines
// 1-4 Hz (where the struts stick over part of the cycle), with or without the homotopy.
solvers::MultiHarmonicReport stick_slip_band(bool homotopy, solvers::FrfResult* out) {
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  for (const auto& g : a.gears()) {
    s.driven_gears.push_back(g.point);
    s.phase_deg.push_back(0.0);
  }
  s.freq_hz = solvers::frequency_grid(1.0, 4.0, 0.25);
  s.amplitude_m = 0.005;
  s.channels = {"left_wingtip.acc_z", "left_main.strut_stroke"};
  solvers::MultiHarmonicOptions o;
  o.presliding_homotopy = homotopy;
  solvers::MultiHarmonicReport rep;
  *out = solvers::frf_multi_harmonic_balance(a, st, s, o, &rep);
  return rep;
}
}  // namespace

TEST(MultiHarmonicBalance, PreslidingHomotopyConvergesStickSlipLinesTheStiffNewtonMisses) {
  // Where Newton on the stiff pre-sliding spring (k_p = 1000 x the stiffness the stuck strut
  // works against) fails, the line is solved again from k_p / 10 up to k_p; the solution is that
  // of the stiff spring. Measured on these 13 lines: 8 not converged without, 6 with (16
  // homotopies). Lines both runs converge on are the same periodic solution to what the
  // stick/slip sampling floor leaves (a residual of 1e-3 of the amplitude is accepted where it
  // stalls there): 0.43 % apart at 3.25 Hz, the largest; 1 % allowed. Against the time domain:
  // tests/test_mhb_accuracy.cpp.
  solvers::FrfResult with, without;
  const auto r1 = stick_slip_band(true, &with);
  const auto r0 = stick_slip_band(false, &without);
  std::string f0, f1;
  for (std::size_t k = 0; k < r0.lines.size(); ++k) {
    f0 += r0.lines[k].converged ? '.' : 'X';
    f1 += r1.lines[k].converged ? '.' : 'X';
  }
  std::printf("converged without the homotopy %s, with %s (%d homotopies); Newton iterations %ld / %ld\n", f0.c_str(),
              f1.c_str(), r1.homotopies, r0.newton_iterations, r1.newton_iterations);
  EXPECT_GT(r1.homotopies, 0);
  EXPECT_EQ(r0.homotopies, 0);
  EXPECT_LT(r1.unconverged_lines, r0.unconverged_lines);
  for (std::size_t k = 0; k < r0.lines.size(); ++k) {
    if (!r0.lines[k].converged || !r1.lines[k].converged) continue;
    for (std::size_t c = 0; c < with.response.size(); ++c)
      EXPECT_LT(std::abs(std::log(with.response[c][k] / without.response[c][k])), 1e-2)
          << r0.lines[k].freq_hz << " Hz, channel " << c;
  }
}
