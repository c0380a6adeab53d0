// Frequency response: closed forms for the textbook oscillators, the two solution paths against
// each other, locked as the limit of a stiff strut, and the symmetry of the YF-16.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"

using namespace taxi;
using cd = std::complex<double>;

namespace {

struct Built {
  solvers::Aircraft aircraft;
  solvers::StaticState st;
  std::vector<gear::LinearGear> gears;
};

Built build(const std::string& name) {
  solvers::Aircraft a(testing_support::load_shipped(name));
  auto st = solvers::solve_static_equilibrium(a);
  auto g = solvers::linearize_gears(a, st);
  return {std::move(a), std::move(st), std::move(g)};
}

solvers::FrfSettings settings(solvers::Configuration config, std::vector<std::string> channels,
                              std::vector<double> freqs) {
  solvers::FrfSettings s;
  s.configuration = config;
  s.channels = std::move(channels);
  s.freq_hz = std::move(freqs);
  return s;
}

using testing_support::relative_error;

}  // namespace

TEST(Frf, OneDofOscillatorEqualsClosedForm) {
  auto b = build("oscillator_1dof");
  const double m = 1000.0, f0 = 1.0, zeta = 0.1;
  // The case file states k and c to 10 digits; use its values in the closed form, and check
  // they are Olsen's f0 = 1 Hz, ζ = 0.1 to those digits.
  const double k = b.aircraft.gears()[0].tyre.spring().slope_N_per_m(0.0);
  const double c = b.aircraft.gears()[0].tyre.damping_N_s_per_m();
  EXPECT_NEAR(k, m * std::pow(2.0 * std::numbers::pi * f0, 2), 1e-9 * k);
  EXPECT_NEAR(c, 2.0 * zeta * std::sqrt(k * m), 1e-9 * c);
  EXPECT_EQ(b.aircraft.modal().generalized_mass()(0), m);
  const auto sys = solvers::assemble_linear_system(b.aircraft, b.gears, solvers::Configuration::locked);
  const auto s = settings(solvers::Configuration::locked, {"wheel.disp_z", "wheel.acc_z", "wheel.tyre_force"},
                          solvers::frequency_grid(0.05, 5.0, 0.01));
  for (const auto& r : {solvers::frf_direct(b.aircraft, sys, s), solvers::frf_pole_residue(b.aircraft, sys, s)}) {
    for (size_t j = 0; j < s.freq_hz.size(); ++j) {
      const double w = 2.0 * std::numbers::pi * s.freq_hz[j];
      // m ẍ + c ẋ + k x = c ẏ + k y  ⇒  x/y = (k + iωc) / (k − mω² + iωc)
      const cd h = cd(k, w * c) / cd(k - m * w * w, w * c);
      // Round-off of a 1-DOF solve: 1e-12 relative is generous, 1e-6 would hide a wrong c.
      EXPECT_NEAR(std::abs(r.response[0][j] - h), 0.0, 1e-12 * std::abs(h));
      EXPECT_NEAR(std::abs(r.response[1][j] - (-w * w) * h), 0.0, 1e-12 * std::abs(w * w * h));
      const cd tyre = cd(k, w * c) * (1.0 - h);
      EXPECT_NEAR(std::abs(r.response[2][j] - tyre), 0.0, 1e-9 * std::abs(cd(k, w * c)));
    }
  }
}

TEST(Frf, TwoDofQuarterCarEqualsClosedForm) {
  auto b = build("oscillator_2dof");
  // Freymann's M already contains the wheel in its locked position: sprung mass = M − m_u.
  const double m_total = 250.0, m_u = 40.0, m_s = m_total - m_u;
  const double k_s = 1.6e4, c_s = 1.0e3, k_t = 1.6e5;
  const auto sys = solvers::assemble_linear_system(b.aircraft, b.gears, solvers::Configuration::unlocked);
  const auto s =
      settings(solvers::Configuration::unlocked,
               {"wheel.acc_z", "wheel.axle_acc_z", "wheel.strut_stroke", "wheel.tyre_force", "wheel.strut_force"},
               solvers::frequency_grid(0.1, 30.0, 0.05));
  for (const auto& r : {solvers::frf_direct(b.aircraft, sys, s), solvers::frf_pole_residue(b.aircraft, sys, s)}) {
    for (size_t j = 0; j < s.freq_hz.size(); ++j) {
      const double w = 2.0 * std::numbers::pi * s.freq_hz[j];
      // Body z_s and wheel z_u in absolute coordinates, a = k_s + iω c_s:
      // [a − ω² m_s, −a; −a, a + k_t − ω² m_u] [Z_s; Z_u] = [0; k_t]  (Cramer's rule)
      const cd a(k_s, w * c_s);
      const cd det = (a - w * w * m_s) * (a + k_t - w * w * m_u) - a * a;
      const cd zs = a * k_t / det, zu = (a - w * w * m_s) * k_t / det;
      const cd expected[5] = {-w * w * zs, -w * w * zu, zu - zs, k_t * (1.0 - zu), a * (zu - zs)};
      for (int c = 0; c < 5; ++c) {
        const double scale = std::max(std::abs(expected[c]), c == 3 ? k_t * 1e-3 : 1e-12);
        EXPECT_NEAR(std::abs(r.response[static_cast<size_t>(c)][j] - expected[c]), 0.0, 1e-9 * scale)
            << "channel " << c << " at " << s.freq_hz[j] << " Hz";
      }
    }
  }
}

TEST(Frf, PoleResidueEqualsDirectOnYf16) {
  auto b = build("yf16");
  for (auto config : {solvers::Configuration::unlocked, solvers::Configuration::locked}) {
    const auto sys = solvers::assemble_linear_system(b.aircraft, b.gears, config);
    auto s = settings(config, {}, solvers::frequency_grid(0.5, 20.0, 0.05));
    s.driven_gears = {"nose_gear", "left_main"};
    s.phase_deg = {0.0, 90.0};
    const auto d = solvers::frf_direct(b.aircraft, sys, s);
    const auto p = solvers::frf_pole_residue(b.aircraft, sys, s);
    ASSERT_EQ(d.response.size(), p.response.size());
    for (size_t c = 0; c < d.response.size(); ++c) {
      if (config == solvers::Configuration::locked && d.settings.channels[c].find("strut_stroke") != std::string::npos)
        continue;  // identically zero when locked
      // 1e-9 of the channel's peak: both are round-off-limited (condition of the eigenvector
      // basis ~1e4 times machine epsilon); a wrong residue or direct term is off by O(1).
      EXPECT_LT(relative_error(p.response[c], d.response[c]), 1e-9) << d.settings.channels[c];
    }
  }
}

TEST(Frf, StiffStrutConvergesToLocked) {
  auto b = build("yf16");
  const std::vector<std::string> channels = {"cg.acc_z", "left_wingtip.acc_z", "nose_gear.tyre_force",
                                             "left_main.strut_force", "cockpit.acc_z"};
  const auto s_locked = settings(solvers::Configuration::locked, channels, solvers::frequency_grid(0.5, 20.0, 0.05));
  const auto locked = solvers::frf_direct(
      b.aircraft, solvers::assemble_linear_system(b.aircraft, b.gears, solvers::Configuration::locked), s_locked);
  double previous = 1.0;
  for (double factor : {1e2, 1e4, 1e6}) {
    auto stiff = b.gears;
    for (auto& g : stiff) {
      g.strut_stiffness_N_per_m = factor * g.tyre_stiffness_N_per_m;
      g.strut_axis_stiffness_N_per_m = g.strut_stiffness_N_per_m * g.ratio * g.ratio;
    }
    auto s = s_locked;
    s.configuration = solvers::Configuration::unlocked;
    const auto unlocked = solvers::frf_direct(
        b.aircraft, solvers::assemble_linear_system(b.aircraft, stiff, solvers::Configuration::unlocked), s);
    double worst = 0.0;
    for (size_t c = 0; c < channels.size(); ++c)
      worst = std::max(worst, relative_error(unlocked.response[c], locked.response[c]));
    // The unlocked wheel adds a compliance c_T/c_L in series with the tyre: the error falls
    // like 1/factor (measured constant ~40, from the resonant amplification of that shift).
    EXPECT_LT(worst, 100.0 / factor) << factor;
    if (factor > 1e2) {
      EXPECT_NEAR(previous / worst, 100.0, 20.0) << factor;
    }
    previous = worst;
  }
}

TEST(Frf, SymmetricGearsAndExcitationLeaveAntisymmetricChannelsAtRest) {
  // The structure behind the GVT modes is symmetric; the GVT modes themselves are slightly
  // mixed (the suspension was 1.56 vs 1.50e5 N/m under the mains). Stiffness and mass carry
  // that mixing exactly, but a modal damping that is diagonal in the *mixed* GVT modes does
  // not: it couples symmetric and antisymmetric motion at the level (mixing x damping).
  // So: without structural damping the left-right difference is round-off of the 7-digit shape
  // data; with it, it stays at the small level that the measured damping implies.
  auto c = testing_support::load_shipped("yf16");
  auto undamped_data = c.modal.data();
  for (auto& m : undamped_data.modes) m.damping_ratio = 0.0;
  auto c_undamped = c;
  c_undamped.modal = modal::ModalModel(undamped_data);
  const std::vector<std::string> channels = {"left_wingtip.acc_z", "right_wingtip.acc_z"};
  const auto s = settings(solvers::Configuration::unlocked, channels, solvers::frequency_grid(0.5, 20.0, 0.02));
  const auto antisymmetric_ratio = [&](const solvers::Aircraft& a, std::vector<gear::LinearGear> gears,
                                       double right_strut_factor) {
    gears[2].strut_stiffness_N_per_m *= right_strut_factor;
    const auto r =
        solvers::frf_direct(a, solvers::assemble_linear_system(a, gears, solvers::Configuration::unlocked), s);
    double diff = 0.0, peak = 0.0;
    for (size_t j = 0; j < s.freq_hz.size(); ++j) {
      diff = std::max(diff, std::abs(r.response[0][j] - r.response[1][j]));
      peak = std::max(peak, std::abs(r.response[0][j]));
    }
    return diff / peak;
  };
  const solvers::Aircraft damped(c), undamped(c_undamped);
  const auto gears = solvers::linearize_gears(damped, solvers::solve_static_equilibrium(damped));
  // Left and right gears of the case are the same law; their static loads agree to ~1e-7 (the
  // data's own symmetry), so use the left one on both sides to test the airframe alone.
  auto symmetric_gears = gears;
  symmetric_gears[2] = symmetric_gears[1];
  // Shapes have 7 significant digits; the free-free elastic modes come out symmetric to ~1e-7
  // and the resonant amplification (1/2ζ ≈ 30) lifts that to ~1e-5 at most.
  const double round_off = antisymmetric_ratio(undamped, symmetric_gears, 1.0);
  EXPECT_LT(round_off, 2e-5);
  // With the GVT damping: mixing (~4e-3 in the S1 shape at the tips) times the damping.
  const double with_damping = antisymmetric_ratio(damped, symmetric_gears, 1.0);
  EXPECT_LT(with_damping, 1e-3);
  // One main strut 20 % softer: the antisymmetric modes answer at the percent level.
  for (const auto* a : {&undamped, &damped}) {
    const double asymmetric = antisymmetric_ratio(*a, symmetric_gears, 0.8);
    EXPECT_GT(asymmetric, 1e-2);
    EXPECT_GT(asymmetric, 1e2 * with_damping);
  }
}

TEST(Frf, DriveVectorRejectsBadGearsAndPhases) {
  auto b = build("yf16");
  solvers::FrfSettings s;
  s.driven_gears = {"nose_gear", "tail"};
  EXPECT_THROW(solvers::drive_vector(b.aircraft, s), std::invalid_argument);
  s.driven_gears = {"nose_gear", "nose_gear"};
  EXPECT_THROW(solvers::drive_vector(b.aircraft, s), std::invalid_argument);
  s.driven_gears = {"nose_gear"};
  s.phase_deg = {0.0, 10.0};
  EXPECT_THROW(solvers::drive_vector(b.aircraft, s), std::invalid_argument);
  s.phase_deg = {180.0};
  const auto xi = solvers::drive_vector(b.aircraft, s);
  EXPECT_NEAR(xi[0].real(), -1.0, 1e-15);
  EXPECT_EQ(xi[1], cd(0.0, 0.0));
}

TEST(Frf, UnknownChannelIsRejectedByName) {
  auto b = build("yf16");
  const auto sys = solvers::assemble_linear_system(b.aircraft, b.gears, solvers::Configuration::unlocked);
  try {
    solvers::build_output_map(b.aircraft, sys, {"cg.strut_stroke"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cg.strut_stroke"), std::string::npos);
  }
  EXPECT_THROW(solvers::build_output_map(b.aircraft, sys, {"wing.acc_z"}), std::invalid_argument);
  EXPECT_THROW(solvers::build_output_map(b.aircraft, sys, {"cg.vel_z"}), std::invalid_argument);
}
