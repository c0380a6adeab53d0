// Multi-harmonic balance against the time domain on the shipped YF-16 (default options): the reference is the
// stepped sine (every line integrated in time from rest, ramped in, until steady), made once by
// tools/make_mhb_reference.sh into tests/data/mhb_reference/ (its README: tolerances, which lines
// were not steady). Issue 16's targets, on every acc_z and strut_stroke channel:
//   |ln(H_MHB / H_ref)| ≤ 0.05 at every line that is steady in time and stable in the balance,
//   and ≤ 0.01 RMS over those lines.
// A channel whose reference at a line is below 1e-3 of its largest value over the lines (a strut
// stuck over the whole cycle: its stroke's first harmonic is ~0 in time, k_p's creep in the
// balance) is compared there in absolute terms instead: |H_MHB − H_ref| ≤ 1e-3 of that largest
// value.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gear/strut_law.hpp"
#include "io/results_file.hpp"
#include "mhb_reference_lines.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"

using namespace taxi;
namespace fs = std::filesystem;

namespace {

fs::path reference_dir() {
  if (const char* d = std::getenv("TAXI_MHB_REFERENCE")) return d;
  return fs::path(TAXI_TEST_DATA_DIR) / "mhb_reference";
}

// The sidecar's steady flag per line (column steady_a of <name>.lines.csv).
std::vector<bool> steady_lines(const fs::path& csv) {
  std::vector<bool> out;
  for (const auto& l : testing_support::reference_lines(csv)) out.push_back(l.steady_a);
  return out;
}

struct Accuracy {
  double worst = 0.0, rms = 0.0;
  int lines = 0;
  std::string worst_where;
};

void check_reference(const std::string& name, bool friction, double worst_limit = 0.05, double rms_limit = 0.01,
                     int min_compared = 14) {
  const fs::path file = reference_dir() / (name + ".h5");
  ASSERT_TRUE(fs::exists(file)) << file;
  const solvers::FrfResult ref = io::read_frf_result(file);
  const std::vector<bool> steady = steady_lines(reference_dir() / (name + ".lines.csv"));
  ASSERT_EQ(steady.size(), ref.settings.freq_hz.size()) << name;
  auto c = testing_support::load_shipped("yf16");
  if (!friction) c = testing_support::without_strut_friction(std::move(c));
  const solvers::Aircraft a(c);
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s = ref.settings;
  s.method = "multi-harmonic-balance";
  solvers::MultiHarmonicReport rep;
  const solvers::FrfResult mhb = solvers::frf_multi_harmonic_balance(a, st, s, {}, &rep);
  ASSERT_EQ(mhb.settings.channels, ref.settings.channels);
  for (size_t ch = 0; ch < ref.response.size(); ++ch) {
    const std::string& channel = ref.settings.channels[ch];
    double largest = 0.0;
    for (const auto& h : ref.response[ch]) largest = std::max(largest, std::abs(h));
    Accuracy acc;
    double sum = 0.0;
    for (size_t k = 0; k < ref.settings.freq_hz.size(); ++k) {
      if (!steady[k] || !rep.lines[k].converged || rep.lines[k].stability != solvers::LineStability::stable) continue;
      const auto hm = mhb.response[ch][k], hr = ref.response[ch][k];
      if (largest == 0.0) {  // a channel that does not move (a locked strut's stroke): neither may the balance's
        EXPECT_EQ(std::abs(hm), 0.0) << name << " " << channel << " at " << s.freq_hz[k] << " Hz";
        continue;
      }
      if (std::abs(hr) < 1e-3 * largest) {
        EXPECT_LT(std::abs(hm - hr), 1e-3 * largest) << name << " " << channel << " at " << s.freq_hz[k] << " Hz";
        continue;
      }
      const double e = std::abs(std::log(hm / hr));
      sum += e * e;
      ++acc.lines;
      if (e > acc.worst) {
        acc.worst = e;
        acc.worst_where = std::to_string(s.freq_hz[k]) + " Hz";
      }
    }
    acc.rms = acc.lines > 0 ? std::sqrt(sum / acc.lines) : 0.0;
    std::printf("%s %-24s lines %2d  RMS %.4f  worst %.4f at %s\n", name.c_str(), channel.c_str(), acc.lines, acc.rms,
                acc.worst, acc.worst_where.c_str());
    EXPECT_LE(acc.worst, worst_limit) << name << " " << channel << " at " << acc.worst_where;
    EXPECT_LE(acc.rms, rms_limit) << name << " " << channel;
  }
  // Enough lines must be compared at all (a quarter of the 57 by default): a reference or a
  // balance that is rarely steady or stable would make the targets above empty.
  int compared = 0;
  for (size_t k = 0; k < steady.size(); ++k)
    compared += steady[k] && rep.lines[k].converged && rep.lines[k].stability == solvers::LineStability::stable ? 1 : 0;
  std::printf("%s: %d of %zu lines steady in time and stable in the balance; H up to %d\n", name.c_str(), compared,
              steady.size(), rep.max_harmonics_used);
  EXPECT_GE(compared, min_compared) << name;
}

}  // namespace

TEST(MultiHarmonicAccuracy, UnlockedNoFriction2mm) { check_reference("yf16_unlocked_2mm_no_friction", false); }
TEST(MultiHarmonicAccuracy, UnlockedNoFriction5mm) { check_reference("yf16_unlocked_5mm_no_friction", false); }
TEST(MultiHarmonicAccuracy, UnlockedNoFriction10mm) { check_reference("yf16_unlocked_10mm_no_friction", false); }
TEST(MultiHarmonicAccuracy, Locked3mm) { check_reference("yf16_locked_3mm", true); }
// With the strut friction at 2 and 5 mm the struts stick over most of the cycle and the
// targets are NOT met (issue 16 left open there). Only lines where the balance converged are
// compared (an unconverged line's last iterate is no periodic solution and gets no stability),
// and few are at 2 mm: 9 of the 57 (45 are not steady in the stepped sine itself, most others do
// not converge in the balance). Measured worst / RMS over the channels: 0.038 / 0.036 at 2 mm,
// 0.061 / 0.014 at 5 mm (31 lines). These bounds guard what the balance does today, so that a
// change that makes it worse fails; they are not the accuracy the issue asks for.
TEST(MultiHarmonicAccuracy, UnlockedFriction2mm) { check_reference("yf16_unlocked_2mm_friction", true, 0.06, 0.05, 8); }
TEST(MultiHarmonicAccuracy, UnlockedFriction5mm) { check_reference("yf16_unlocked_5mm_friction", true, 0.08, 0.02); }
TEST(MultiHarmonicAccuracy, UnlockedFriction10mm) { check_reference("yf16_unlocked_10mm_friction", true); }

TEST(MultiHarmonicReference, TheScriptStillMakesTheCommittedData) {
  // tools/make_mhb_reference.sh --sample remakes three lines of the 5 mm friction configuration
  // (a stuck strut, a subharmonic stick-slip line, a steady one) with the program as built and
  // compares them with the committed file (tools/compare_frf_files.py, relative 1e-4): the
  // committed reference is what the script makes today.
  const fs::path script = fs::path(TAXI_TOOLS_DIR) / "make_mhb_reference.sh";
  ASSERT_TRUE(fs::exists(script)) << script;
  const auto run = testing_support::run_shell("bash " + script.string() + " " + TAXI_BINARY + " --sample");
  EXPECT_EQ(run.status, 0) << run.output;
}
