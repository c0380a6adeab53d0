// `taxi roughness` and the ride table of `taxi run` as a user meets them: exit codes, messages
// naming the file, line and column of bad input, the files written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "io/hdf5_util.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using taxi::testing_support::CommandRun;
CommandRun run(const std::string& args) { return taxi::testing_support::run_taxi(args); }

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("taxi_cli_rough_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// 80 m at 0.25 m: flat with a (1−cos) bump 20 mm high, 10 m long, from x = 30 m.
std::string bump_profile() {
  std::ostringstream s;
  s << "x_m,z_m\n";
  for (int k = 0; k <= 320; ++k) {
    const double x = 0.25 * k;
    const double z = x >= 30.0 && x <= 40.0 ? 0.01 * (1.0 - std::cos(2.0 * std::numbers::pi * (x - 30.0) / 10.0)) : 0.0;
    s << x << ',' << z << '\n';
  }
  return s.str();
}

std::string read_all(const fs::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(CliRoughness, BumpIndexAndIriOfASmallProfile) {
  const fs::path d = temp_dir();
  write(d / "p.csv", bump_profile());
  // A constant allowed height of 10 mm: the worst BBI is 20 mm / 10 mm = 2 at the bump's centre.
  write(d / "allowed.csv", "length_m,height_m\n0,0.01\n60,0.01\n");
  const CommandRun r2 = run("roughness " + (d / "p.csv").string() + " --allowed " + (d / "allowed.csv").string() +
                            " -o " + (d / "out").string() + " --segment 40");
  ASSERT_EQ(r2.status, 0) << r2.output;
  EXPECT_NE(r2.output.find("worst bump: at x 35.00 m, bump height 0.02 m"), std::string::npos) << r2.output;
  EXPECT_NE(r2.output.find("BBI 2.000"), std::string::npos) << r2.output;
  EXPECT_NE(r2.output.find("IRI overall"), std::string::npos);
  const std::string bbi = read_all(d / "out_bbi.csv");
  EXPECT_EQ(bbi.rfind("start_m,straightedge_m,location_m,length_m,height_m,deviation_m,bbi\n", 0), 0u);
  const std::string seg = read_all(d / "out_segments.csv");
  EXPECT_EQ(seg.rfind("from_m,to_m,iri_m_per_km,max_bbi\n", 0), 0u);
  // 80 m in 40 m segments, less the 0.25 m smoothing base: two segments.
  EXPECT_EQ(std::count(seg.begin(), seg.end(), '\n'), 3);
  fs::remove_all(d);
}

TEST(CliRoughness, BadInputsNameTheFileLineAndColumn) {
  const fs::path d = temp_dir();
  const std::string p = (d / "p.csv").string();
  write(p, "x,z\n0,0\n1,0\n2,0\n");
  CommandRun r = run("roughness " + p);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(p + ": needs columns x_m and z_m (has x, z)"), std::string::npos) << r.output;
  write(p, "x_m,z_m\n0,0\n1,abc\n2,0\n");
  r = run("roughness " + p);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(p + ":3: column z_m: expected a number, got 'abc'"), std::string::npos) << r.output;
  write(p, "x_m,z_m\n0,0\n1,0\n1,0\n3,0\n");
  r = run("roughness " + p);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(p + ":4: column x_m: x_m must increase"), std::string::npos) << r.output;
  write(p, "x_m,z_m\n0,0\n1,0\n");
  r = run("roughness " + p);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("needs at least three survey points, has 2"), std::string::npos) << r.output;
  write(p, "x_m,z_m\n0,0\n1,0\n2,0\n3,0\n");
  r = run("roughness " + p);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(p + ": IRI: the profile (3 m) is shorter than the 11 m lead-in"), std::string::npos)
      << r.output;
  r = run("roughness " + (d / "missing.csv").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("missing.csv"), std::string::npos) << r.output;
  // The allowed-height table.
  write(p, bump_profile());
  const std::string a = (d / "a.csv").string();
  write(a, "length_m,height_m\n0,0.01\n10,0\n");
  r = run("roughness " + p + " --allowed " + a);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(a + ":3: column height_m: expected an allowed height > 0 m"), std::string::npos) << r.output;
  write(a, "length_m,height_m\n5,0.01\n5,0.02\n");
  r = run("roughness " + p + " --allowed " + a);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(a + ":3: column length_m: length_m must increase"), std::string::npos) << r.output;
  // An output over the input is refused before anything is computed.
  r = run("roughness " + p + " --allowed " + a + " -o " + (d / "p").string() + " --plot " + p);
  EXPECT_EQ(r.status, 2);
  // --case without --speeds.
  r = run("roughness " + p + " --case yf16");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--case needs --speeds"), std::string::npos) << r.output;
  fs::remove_all(d);
}

// The built-in YF-16 over the 80 m bump profile at two speeds (500 Hz output: the Wk weighting
// holds 2 % to 37.5 Hz): the per-speed table, the response file and the picture.
TEST(CliRoughness, TheAircraftOverTheProfile) {
  const fs::path d = temp_dir();
  write(d / "p.csv", bump_profile());
  const CommandRun r = run("roughness " + (d / "p.csv").string() + " --speeds 10,25 --rate 500 -q -o " +
                           (d / "out").string() + " --plot " + (d / "out.png").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("aircraft yf16 (pilot cockpit station)"), std::string::npos) << r.output;
  const std::string speeds = read_all(d / "out_speeds.csv");
  EXPECT_EQ(std::count(speeds.begin(), speeds.end(), '\n'), 3) << speeds;
  EXPECT_TRUE(fs::exists(d / "out_response.csv"));
  EXPECT_GT(fs::file_size(d / "out.png"), 10000u);
  fs::remove_all(d);
}

// taxi run prints the ride and loads table on stdout and stores /ride.
TEST(CliRoughness, TaxiRunReportsRideAndLoads) {
  const fs::path d = temp_dir();
  const std::string out = (d / "run.h5").string();
  const CommandRun r = run("run -q -o " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ride (ISO 2631-1 Wk, 1000 Hz output"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cockpit"), std::string::npos);
  EXPECT_NE(r.output.find("left_main"), std::string::npos);
  namespace h5 = taxi::io::h5;
  h5::Handle f = h5::open_file_read(out, "t: ");
  h5::Handle g = h5::open_group(f.get(), "ride/gears/left_main", "t: ");
  EXPECT_GT(h5::read_double_attribute(g.get(), "tyre_load_factor", "t: ", "f"), 1.0);
  h5::Handle p = h5::open_group(f.get(), "ride/points/cockpit", "t: ");
  EXPECT_GT(h5::read_double_attribute(p.get(), "mtvv_m_s2", "t: ", "m"), 0.0);
  const CommandRun bad = run("run -q --pilot nowhere -o " + (d / "bad.h5").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--pilot: case 'yf16'"), std::string::npos) << bad.output;
  fs::remove_all(d);
}

// The known limit of the bump index: bumps in a row whose responses add up. 200 m at 0.25 m,
// flat but for six (1−cos) bumps 6 mm high and 2 m long, 4.33 m apart (the shipped example's
// train, cases/roughness/README.md), from x = 60 m, and a long bump three times as high (20 mm,
// 20 m from x = 140 m: a slow heave). At 20 m/s the pilot station feels the train most (measured:
// 0.78 g against 0.66 g for one of its bumps alone and well below that over the long bump),
// while the largest bump height (no --allowed: the bump index's numerator) is the long bump's.
// The disagreement lines name both segments (50 m segments: the train in 50-100 m, the long
// bump in 100-150 m and 150-200 m).
std::string train_profile(int bumps, bool long_bump) {
  std::ostringstream s;
  s << "x_m,z_m\n";
  for (int k = 0; k <= 800; ++k) {
    const double x = 0.25 * k;
    double z = 0.0;
    for (int b = 0; b < bumps; ++b) {
      const double x0 = 60.0 + 4.33 * b;
      if (x >= x0 && x <= x0 + 2.0) z += 0.003 * (1.0 - std::cos(2.0 * std::numbers::pi * (x - x0) / 2.0));
    }
    if (long_bump && x >= 140.0 && x <= 160.0)
      z += 0.01 * (1.0 - std::cos(2.0 * std::numbers::pi * (x - 140.0) / 20.0));
    s << x << ',' << z << '\n';
  }
  return s.str();
}

TEST(CliRoughness, ABumpTrainIsNamedWhereTheBumpIndexSeesLittle) {
  const fs::path d = temp_dir();
  write(d / "both.csv", train_profile(6, true));
  const CommandRun both = run("roughness " + (d / "both.csv").string() + " --speeds 20 --rate 500 --segment 50 -q -o " +
                              (d / "both").string());
  ASSERT_EQ(both.status, 0) << both.output;
  EXPECT_NE(both.output.find("disagreement: x 50-100 m at 20 m/s: the pilot-station response is 100 %"),
            std::string::npos)
      << both.output;
  EXPECT_NE(both.output.find("several bumps whose responses add up"), std::string::npos) << both.output;
  EXPECT_NE(both.output.find("is not tuned to that bump"), std::string::npos) << both.output;
  fs::remove_all(d);
}

}  // namespace
