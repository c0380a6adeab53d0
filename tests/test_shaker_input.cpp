// Shaker inputs of a rig test: the swept sine's frequency law, recorded histories, [shaker].
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "cases/case.hpp"
#include "cases/shaker_history_csv.hpp"
#include "runway/shaker_input.hpp"

using namespace taxi;
namespace fs = std::filesystem;

TEST(SweptSine, InstantaneousFrequencyIsTheDerivativeOfThePhase) {
  const runway::SweptSine s{0.0254, 0.75, 3.75, 40.0};
  s.validate();
  for (double t : {1.0, 10.0, 25.0, 39.0}) {
    // ż / (2π f A) = cos φ and z / A = sin φ, so (z/A)² + (ż/(2πfA))² = 1 at every t.
    const double z = s.elevation_m(t) / s.amplitude_m;
    const double zd = s.rate_m_per_s(t) / (2 * std::numbers::pi * s.frequency_hz(t) * s.amplitude_m);
    EXPECT_NEAR(z * z + zd * zd, 1.0, 1e-12) << t;
    // and ż is the time derivative of z (central differences, h² ~ 1e-10 relative).
    const double h = 1e-5;
    EXPECT_NEAR(s.rate_m_per_s(t), (s.elevation_m(t + h) - s.elevation_m(t - h)) / (2 * h), 1e-6) << t;
  }
  EXPECT_DOUBLE_EQ(s.frequency_hz(20.0), 2.25);  // linear in time: midway at half time
  EXPECT_EQ(s.elevation_m(-1.0), 0.0);
  EXPECT_THROW((runway::SweptSine{0.0, 1.0, 2.0, 10.0}.validate()), std::invalid_argument);
}

TEST(ShakerHistory, InterpolatesAndRejectsBadRows) {
  const fs::path dir = fs::temp_directory_path() / ("taxi_shaker_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const auto h = cases::read_shaker_history(write("ok.csv", "t_s,z_m\n0,0\n1,0.01\n3,-0.01\n"));
  EXPECT_DOUBLE_EQ(h.elevation_m(0.5), 0.005);
  EXPECT_DOUBLE_EQ(h.rate_m_per_s(2.0), -0.01);
  EXPECT_DOUBLE_EQ(h.elevation_m(10.0), -0.01);  // held after the end
  const auto message = [&](const std::string& text) {
    try {
      cases::read_shaker_history(write("bad.csv", text));
    } catch (const cases::CaseError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("t_s,z_m\n0,0\n2,1\n1,2\n").find("bad.csv:4: column t_s"), std::string::npos);
  EXPECT_NE(message("t_s,z_m\n0,0\n1,abc\n").find("bad.csv:3: column z_m"), std::string::npos);
  EXPECT_NE(message("time,z\n0,0\n").find("t_s and z_m"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ShakerSpec, A6CaseCarriesDanielsTuningSweep) {
  const auto c = cases::load_case(std::string(TAXI_CASES_DIR) + "/a6/case.toml");
  ASSERT_TRUE(c.shaker.has_value());
  EXPECT_EQ(c.shaker->kind, "swept_sine");
  EXPECT_DOUBLE_EQ(c.shaker->sweep.amplitude_m, 0.0254);  // 1.0 in
  EXPECT_DOUBLE_EQ(c.shaker->sweep.f_start_hz, 0.75);
  EXPECT_DOUBLE_EQ(c.shaker->sweep.f_end_hz, 3.75);
  EXPECT_DOUBLE_EQ(c.shaker->sweep.duration_s, 40.0);
}
