// The taxi program as a user meets it: exit codes, messages, files written.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "solvers/measured_data.hpp"
#include "solvers/results_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using taxi::testing_support::CommandRun;
CommandRun run(const std::string& args) { return taxi::testing_support::run_taxi(args); }

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("taxi_cli_" + std::to_string(::getpid()) + "_" +
                                                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Cli, EveryCommandHasHelpWithExamples) {
  for (const char* cmd : {"", "info", "frf", "plot"}) {
    const CommandRun r = run(std::string(cmd) + " --help");
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.output.find("Example"), std::string::npos) << cmd;
  }
}

TEST(Cli, InfoPrintsStaticLoadsAndConfigurations) {
  const CommandRun r = run("info");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* s :
       {"nose_gear", "left_main", "gvt configuration", "locked configuration", "unlocked configuration", "0.621"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
}

TEST(Cli, FrfWritesAResultWithTheRequestedGrid) {
  const fs::path out = temp_dir() / "frf.h5";
  const CommandRun r = run("frf --config locked --fmin 1 --fmax 2 --df 0.5 --channels cg.acc_z -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto res = taxi::solvers::read_frf_result(out);
  EXPECT_EQ(res.settings.freq_hz, (std::vector<double>{1.0, 1.5, 2.0}));
  ASSERT_EQ(res.settings.channels, (std::vector<std::string>{"cg.acc_z"}));
  EXPECT_EQ(res.settings.configuration, taxi::solvers::Configuration::locked);
}

TEST(Cli, AsMeasuredWritesTheMeasuredLayout) {
  const fs::path out = temp_dir() / "sim.h5";
  const CommandRun r =
      run("frf --drive nose_gear,left_main --phase 0,90 --amplitude 0.005 --df 0.5 --as-measured -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto m = taxi::solvers::read_measured(out, {"nose_gear", "left_main", "right_main", "cg", "cockpit", "nose_tip",
                                                    "tail", "left_wingtip", "right_wingtip"});
  ASSERT_EQ(m.tests.size(), 1u);
  EXPECT_EQ(m.tests[0].kind, "frf");
  EXPECT_EQ(m.tests[0].configuration, "unlocked");
  EXPECT_EQ(m.tests[0].driven_gears, (std::vector<std::string>{"nose_gear", "left_main"}));
  EXPECT_EQ(m.tests[0].shaker_phase_deg, (std::vector<double>{0.0, 90.0}));
  EXPECT_EQ(m.tests[0].shaker_amplitude_m, 0.005);
}

TEST(Cli, BadInputGivesAClearMessageAndStatus2) {
  struct Case {
    std::string args, expected;
  };
  const fs::path d = temp_dir();
  for (const Case& c : {Case{"info /nonexistent/case.toml", "/nonexistent/case.toml"},
                        Case{"frf --drive tail -o " + (d / "x.h5").string(), "tail"},
                        Case{"frf --drive nose_gear --phase 0,90 -o " + (d / "x.h5").string(), "phases"},
                        Case{"frf --channels cg.strut_stroke -o " + (d / "x.h5").string(), "cg.strut_stroke"},
                        Case{"frf --fmin 5 --fmax 1 -o " + (d / "x.h5").string(), "fmax"},
                        Case{"frf --config gvt --as-measured -o " + (d / "x.h5").string(), "locked or unlocked"},
                        Case{"plot /nonexistent.h5 -o " + (d / "x.png").string(), "/nonexistent.h5"}}) {
    const CommandRun r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(d / "x.h5")) << c.args;  // nothing half-written
  }
}

TEST(Cli, PlotDrawsAPng) {
  const fs::path d = temp_dir();
  ASSERT_EQ(run("frf --df 0.25 -o " + (d / "r.h5").string()).status, 0);
  const CommandRun r = run("plot " + (d / "r.h5").string() + " -o " + (d / "r.png").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream png(d / "r.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}
