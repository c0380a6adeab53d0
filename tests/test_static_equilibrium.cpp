// Static equilibrium of the YF-16 on the ground against the three-point balance of its stated
// mass properties and the static state quoted with the case data.
#include <gtest/gtest.h>

#include <cmath>

#include "cases/case_document.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"

using namespace taxi;

TEST(StaticEquilibrium, Yf16GearLoadsEqualThreePointBalance) {
  const solvers::Aircraft aircraft(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(aircraft);
  const auto balance = solvers::rigid_body_gear_loads(aircraft);
  ASSERT_EQ(st.gears.size(), 3u);
  // Issue/Freymann data: nose 11.07 kN, each main 22.15 kN, to 0.1 %.
  const double expected[3] = {11074.0, 22148.0, 22148.0};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(st.gears[i].tyre_force_N, expected[i], 1e-3 * expected[i]) << i;
    // The balance uses only mass, CG and gear positions: an independent answer. 0.1 % covers
    // the case's mass properties being quoted to 6 digits against the modal data.
    EXPECT_NEAR(st.gears[i].tyre_force_N, balance[i], 1e-3 * balance[i]) << i;
  }
  double total = 0.0;
  for (const auto& g : st.gears) total += g.tyre_force_N;
  // The stated weight is carried, to the Newton tolerance.
  EXPECT_NEAR(total, aircraft.source().mass.mass_kg * 9.81, 1e-6 * total);
  EXPECT_LT(st.residual_N, 1e-6);
}

TEST(StaticEquilibrium, Yf16StrokesAndTyreDeflectionsMatchTheData) {
  const solvers::Aircraft aircraft(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(aircraft);
  // Quoted in the data README to three digits: main s ≈ 0.0785 m, d ≈ 0.0224 m; nose
  // s ≈ 0.137 m, d ≈ 0.0198 m. Tolerance: half a unit of the last quoted digit.
  EXPECT_NEAR(st.gears[0].stroke_m, 0.137, 0.0005);
  EXPECT_NEAR(st.gears[0].tyre_deflection_m, 0.0198, 0.00005);
  for (size_t i : {1u, 2u}) {
    EXPECT_NEAR(st.gears[i].stroke_m, 0.0785, 0.00005);
    EXPECT_NEAR(st.gears[i].tyre_deflection_m, 0.0224, 0.00005);
  }
  // Strut carries the tyre load less the unsprung weight: F_s / r = F_t − m_u g.
  for (size_t i = 0; i < 3; ++i) {
    const auto& g = aircraft.gears()[i];
    EXPECT_NEAR(st.gears[i].strut_force_N / g.geometry.ratio(st.gears[i].wheel_travel_m),
                st.gears[i].tyre_force_N - g.unsprung_mass_kg * 9.81, 1e-6);
  }
}

TEST(StaticEquilibrium, SolvedLoadsBalanceAboutTheStatedCg) {
  // The data README puts the CG at x = 9.0 m, y = 0: the solved loads must have no moment about it.
  const solvers::Aircraft aircraft(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(aircraft);
  double moment_x = 0.0, moment_y = 0.0, total = 0.0;
  for (size_t i = 0; i < 3; ++i) {
    const auto& p = aircraft.modal().point(aircraft.gear_points()[i]);
    moment_x += st.gears[i].tyre_force_N * (p.x_m - 9.0);
    moment_y += st.gears[i].tyre_force_N * p.y_m;
    total += st.gears[i].tyre_force_N;
  }
  EXPECT_NEAR(moment_x / total, 0.0, 1e-3);  // CG at x = 9.0 m to 1 mm
  EXPECT_NEAR(moment_y / total, 0.0, 1e-3);
}

// The linear-gear baseline with one-sided (no-tension) tyres: the diagnosis candidate
// tyre_liftoff builds exactly this case. A level start loads the gears unequally and leaves some
// tyres unloaded, where a one-sided linear tyre has no stiffness; the rigid-body start (sink and
// attitude) must still converge to the three-point balance.
TEST(StaticEquilibrium, OneSidedLinearTyresConvergeToTheBalance) {
  auto doc = cases::CaseDocument::read(std::string(TAXI_CASES_DIR) + "/yf16_linear/case.toml");
  // right_main is same_as left_main, so two edits make every tyre one-sided (asserted below).
  for (const char* g : {"nose_gear", "left_main"}) doc.set(std::string("gear.") + g + ".tyre.tension", false);
  const solvers::Aircraft aircraft(doc.load());
  for (const auto& g : aircraft.gears()) ASSERT_TRUE(g.tyre.lifts_off());
  const auto st = solvers::solve_static_equilibrium(aircraft);
  const auto balance = solvers::rigid_body_gear_loads(aircraft);
  // Same bounds as the nonlinear YF-16 above (mass properties quoted to 6 digits).
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(st.gears[i].tyre_force_N, balance[i], 1e-3 * balance[i]) << i;
  EXPECT_LT(st.residual_N, 1e-6);
}

TEST(StaticEquilibrium, ExtraModeWithLargeGearShapesConverges) {
  // The YF-16 (one-sided polynomial tyres) plus an elastic mode that moves the three gear points
  // by 0.05-0.2 m per unit coordinate (what the diagnosis' missing_mode candidate and its tests
  // add): the Newton iterates once passed through lift-off of a tyre, where a one-sided tyre
  // has no stiffness, and never came back. The state must be found, every tyre loaded, and equal
  // the state of the same case with bilateral tyres (tension = true): with every tyre in contact
  // the two cases have the same equations, so the same root (to the solver's 1e-13 tolerance
  // on residuals scaled by the weight, i.e. ~1e-9 m on travels).
  auto doc = cases::CaseDocument::read(std::string(TAXI_CASES_DIR) + "/yf16/case.toml");
  // (Aggregate initialization: assigning the one-letter symmetry trips GCC 12's -Wrestrict.)
  const cases::ExtraMode mode{"X1",
                              "test mode with gear participation",
                              "S",
                              9.0,
                              150.0,
                              2.0,
                              {{"nose_gear", 0.2}, {"left_main", -0.05}, {"right_main", -0.05}, {"cg", 0.1}}};
  doc.add_extra_mode(mode);
  const solvers::Aircraft one_sided(doc.load());
  const auto st = solvers::solve_static_equilibrium(one_sided);
  for (const auto& g : st.gears) EXPECT_GT(g.tyre_deflection_m, 0.0);
  for (const char* key : {"gear.nose_gear.tyre.tension", "gear.left_main.tyre.tension"})  // right_main: same_as left
    doc.set(key, true, true);
  const solvers::Aircraft bilateral(doc.load());
  const auto sb = solvers::solve_static_equilibrium(bilateral);
  ASSERT_EQ(st.gears.size(), sb.gears.size());
  for (size_t i = 0; i < st.gears.size(); ++i)
    EXPECT_NEAR(st.gears[i].wheel_travel_m, sb.gears[i].wheel_travel_m, 1e-9) << i;
  EXPECT_LT((st.q - sb.q).cwiseAbs().maxCoeff(), 1e-9);
}

// The stated [mass] sets the static loads, the modal model the inertia: a stated mass of another
// aircraft is said with both numbers and carried (never replaced by the modal model's), a CG
// outside the gears is said; the shipped case, whose stated 5644.15 kg is its modal mass to
// rounding, says nothing.
TEST(StaticEquilibrium, StatedMassPropertiesThatContradictTheModalModelAreNoted) {
  cases::Case c = testing_support::load_shipped("yf16");
  EXPECT_TRUE(solvers::mass_property_notes(solvers::Aircraft(c)).empty());
  c.mass.mass_kg = 99999.0;
  auto notes = solvers::mass_property_notes(solvers::Aircraft(c));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("mass_kg = 99999"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("5644"), std::string::npos) << notes[0];  // the modal model's mass
  EXPECT_NE(notes[0].find("follow [mass]"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find(c.source.string()), std::string::npos) << notes[0];
  {
    // The gears carry the stated weight, whatever the modal model says (15 % heavier: the struts
    // still have stroke for it; 99999 kg would bottom them out).
    c.mass.mass_kg = 6500.0;
    const solvers::Aircraft heavy(c);
    const auto st = solvers::solve_static_equilibrium(heavy);
    double total_N = 0.0;
    for (const auto& g : st.gears) total_N += g.tyre_force_N;
    EXPECT_NEAR(total_N, 6500.0 * c.mass.gravity_m_per_s2, 1e-6 * total_N);
  }
  c = testing_support::load_shipped("yf16");
  c.mass.x_cg_m = 50.0;  // far aft of the mains: the nose gear would have to pull
  notes = solvers::mass_property_notes(solvers::Aircraft(c));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("nose_gear"), std::string::npos) << notes[0];
}
