// Benchmark of `taxi diagnose` (issue 6): wall time of one diagnosis of a 6-test file on the
// YF-16 (FRFs at three shaker amplitudes and taxi runs over a short bump at three speeds, one
// effect hidden by the test generator, tests/diagnosis_generator.hpp) and the number of
// simulations it ran (summed from the candidates' notes in diagnosis.json, plus the baseline's
// and the extended case's replays of every test).
//
//   bench_diagnosis --taxi build/app/taxi --case cases/yf16_linear/case.toml [--cause strut_friction]
//                   [--seed 6] [--out /tmp/bench_diagnosis] [--repeat 1]
//
// A plain program rather than a Google Benchmark loop: one diagnosis takes tens of seconds and
// runs the taxi binary (as a user would), so the figure is its wall time per run.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>

#include "tests/diagnosis_generator.hpp"

namespace {

std::string arg(int argc, char** argv, const std::string& name, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return argv[i + 1];
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const std::string taxi = arg(argc, argv, "--taxi", "");
  const std::string case_path = arg(argc, argv, "--case", "");
  if (taxi.empty() || case_path.empty()) {
    std::cerr << "usage: bench_diagnosis --taxi TAXI_BINARY --case CASE.toml [--cause C] [--seed N] [--out DIR] [--repeat N]\n";
    return 2;
  }
  const std::string cause = arg(argc, argv, "--cause", "strut_friction");
  const auto seed = static_cast<std::uint64_t>(std::stoull(arg(argc, argv, "--seed", "6")));
  const fs::path out = arg(argc, argv, "--out", (fs::temp_directory_path() / "bench_diagnosis").string());
  const int repeat = std::stoi(arg(argc, argv, "--repeat", "1"));
  fs::remove_all(out);
  taxi::diagnosis_testing::GeneratorOptions o;
  o.plan = "six";
  const auto t_gen = std::chrono::steady_clock::now();
  const auto g = taxi::diagnosis_testing::generate(case_path, cause, seed, out / "data", o);
  const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_gen).count();
  std::printf("%s\ngenerated in %.2f s: %s\n", g.planted.describe().c_str(), gen_s, g.measured.c_str());
  for (int r = 0; r < repeat; ++r) {
    const fs::path dir = out / ("diagnosis_" + std::to_string(r));
    const std::string cmd = taxi + " diagnose --case " + case_path + " --measured " + g.measured.string() + " --out " +
                            dir.string() + " --no-plots > " + (out / "diagnose.log").string() + " 2>&1";
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = std::system(cmd.c_str());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rc != 0) {
      std::cerr << "taxi diagnose failed, see " << (out / "diagnose.log") << "\n";
      return 1;
    }
    std::ifstream in(dir / "diagnosis.json");
    std::stringstream text;
    text << in.rdbuf();
    const std::string json = text.str();
    long sims = 0;
    int candidates = 0;
    const std::regex re("([0-9]+) simulations");
    for (auto it = std::sregex_iterator(json.begin(), json.end(), re); it != std::sregex_iterator(); ++it) {
      sims += std::stol((*it)[1].str());
      ++candidates;
    }
    std::smatch m;
    std::string found = "?";
    if (std::regex_search(json, m, std::regex("\"cause\": *\"([a-z_]+)\""))) found = m[1].str();
    sims += 2 * 6;  // baseline replay and extended-case replay of the 6 tests
    std::printf("run %d: wall %.1f s, cause %s, %ld simulations (%d candidates' notes + 12 replays)\n", r, s,
                found.c_str(), sims, candidates);
  }
  return 0;
}
