// Sweeps (docs/sweep.md): spec and product order, case overrides, the per-case reduction against
// the closed-form step response of Olsen's 1-DOF oscillator, threads 1 vs 2 bit-identical,
// resume after an interruption, recovery from the journal after a kill, failed cases, CSV = HDF5,
// bounded memory.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "cases/case.hpp"
#include "studies/sweep_journal.hpp"
#include "studies/sweep_runner.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace taxi;
using namespace taxi::solvers;
using namespace taxi::studies;

namespace {

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("taxi_test_sweep_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

fs::path write_spec(const std::string& name, const std::string& text) {
  fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p;
}

const std::string kCase = std::string(TAXI_CASES_DIR) + "/oscillator_1dof/case.toml";

// 2 masses x 2 heights x 3 speeds = 12 oscillator cases over a repair mat, strut locked.
std::string small_spec(const std::string& extra_case = "") {
  return "[case]\nfile = \"" + kCase + "\"\n" +
         "[case.parameters]\n\"modes.table[1].gen_mass_kg\" = [1000.0, 800.0]\n" + extra_case +
         "[profile]\nkind = \"repair_mat\"\nheight_m = [0.01, 0.03]\nramp_length_m = 0.5\nflat_length_m = 1.0\n"
         "[run]\nspeed_m_per_s = { from = 5.0, to = 15.0, count = 3 }\nconfiguration = \"locked\"\n"
         "settle_s = 0.5\noutput_rate_hz = 200.0\n";
}

SweepOptions quiet(int threads) {
  SweepOptions o;
  o.threads = threads;
  o.progress = false;
  o.overwrite = true;
  return o;
}

// Everything of a record that must be reproducible (not wall_time_s).
void expect_same(const SweepRecord& a, const SweepRecord& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.error, b.error);
  // vector<double> == compares exactly: bit-identical results (no NaN in an ok record).
  EXPECT_EQ(a.peak, b.peak) << "case " << a.index;
  EXPECT_EQ(a.peak_time_s, b.peak_time_s);
  EXPECT_EQ(a.peak_position_m, b.peak_position_m);
  EXPECT_EQ(a.rms, b.rms);
  EXPECT_EQ(a.tyre_left_ground, b.tyre_left_ground);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.stats, b.stats);
  // The ride columns may hold NaN (no figure): compared bit for bit.
  EXPECT_EQ(a.ride.size(), b.ride.size()) << "case " << a.index;
  EXPECT_TRUE(a.ride.size() == b.ride.size() &&
              std::memcmp(a.ride.data(), b.ride.data(), a.ride.size() * sizeof(double)) == 0)
      << "ride columns of case " << a.index;
}

// Reruns the sweep on `part` (a resume) and checks that it completes with `done` cases taken
// from before and the others run, every record equal to the uninterrupted run's.
SweepSummary expect_resume_completes(const SweepSpec& spec, const fs::path& part, const SweepTable& clean,
                                     std::int64_t done) {
  SweepOptions again = quiet(2);
  again.overwrite = false;
  const SweepSummary s = run_sweep(spec, part, again);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.already_done, done);
  EXPECT_EQ(s.run_now, static_cast<std::int64_t>(clean.records.size()) - done);
  const SweepTable b = read_sweep_file(part);
  EXPECT_EQ(b.records.size(), clean.records.size());
  for (size_t i = 0; i < std::min(b.records.size(), clean.records.size()); ++i)
    expect_same(clean.records[i], b.records[i]);
  return s;
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace

TEST(SweepSpec, ProductOrderSpeedFastestCaseParametersSlowest) {
  const SweepSpec s = load_sweep_spec(write_spec("order.toml", small_spec()));
  ASSERT_EQ(s.case_count(), 12);
  const auto names = s.parameter_names();
  EXPECT_EQ(names.front(), "modes.table[1].gen_mass_kg");
  EXPECT_EQ(names.back(), "speed_m_per_s");
  // index = ((mass * 2 + height) * 3 + speed): decode every index independently.
  for (std::int64_t i = 0; i < 12; ++i) {
    const SweepPoint p = s.point(i);
    EXPECT_DOUBLE_EQ(p.speed_m_per_s, 5.0 + 5.0 * static_cast<double>(i % 3));
    EXPECT_DOUBLE_EQ(p.height_m, (i / 3) % 2 == 0 ? 0.01 : 0.03);
    EXPECT_EQ(p.case_variant, i / 6);
    EXPECT_EQ(p.overrides.at(0), std::string("modes.table[1].gen_mass_kg = ") + (i < 6 ? "1000.0" : "800.0"));
    EXPECT_EQ(p.configuration, Configuration::locked);
  }
  EXPECT_THROW((void)s.point(12), std::out_of_range);
}

TEST(SweepSpec, ErrorsNameTheKey) {
  const auto message = [](const std::string& text) {
    try {
      (void)load_sweep_spec(write_spec("bad.toml", text));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string spec = small_spec();
  const std::string typo = message(spec + "sped_m_per_s = 3\n");
  EXPECT_NE(typo.find("run.sped_m_per_s: unknown key 'sped_m_per_s' (did you mean 'speed_m_per_s'?)"),
            std::string::npos)
      << typo;
  std::string no_flat = spec;
  no_flat.replace(no_flat.find("flat_length_m = 1.0\n"), 20, "");
  EXPECT_NE(message(no_flat).find("profile.flat_length_m"), std::string::npos) << message(no_flat);
  std::string unused = spec;
  unused.replace(unused.find("flat_length_m = 1.0\n"), 20, "flat_length_m = 1.0\nwavelength_m = 3.0\n");
  EXPECT_NE(message(unused).find("profile.wavelength_m: not a parameter"), std::string::npos) << message(unused);
  std::string bad_kind = spec;
  bad_kind.replace(bad_kind.find("\"repair_mat\""), 12, "\"repair_mta\"");
  EXPECT_NE(message(bad_kind).find("did you mean \"repair_mat\""), std::string::npos) << message(bad_kind);
}

TEST(CaseOverrides, ReplaceExistingKeysOnly) {
  const cases::Case c = cases::load_case(
      kCase, {"mass.mass_kg = 1234.5", "modes.table[1].gen_mass_kg = 900", "gear[1].tyre.stiffness_n_per_m = 5.0e4"});
  EXPECT_EQ(c.mass.mass_kg, 1234.5);
  EXPECT_EQ(c.modal.generalized_mass()(0), 900.0);
  const auto expect_error = [](const std::vector<std::string>& o, const std::string& part) {
    try {
      (void)cases::load_case(kCase, o);
      ADD_FAILURE() << "no error for " << o.front();
    } catch (const cases::CaseError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_error({"mass.mass_kgg = 1"}, "no key 'mass_kgg' in mass (did you mean 'mass_kg'?)");
  expect_error({"gear[2].unsprung_mass_kg = 1"}, "gear has 1 element(s), got [2]");
  expect_error({"mass.mass_kg = [1"}, "not a TOML value");
  expect_error({"mass.mass_kg"}, "expected \"key = value\"");
  // The overridden value is validated like one of the file.
  expect_error({"modes.table[1].gen_mass_kg = -5.0"}, "gen_mass_kg");
}

// Olsen's 1-DOF oscillator (strut locked) over a step of height h met at t0 = start / v. With a
// point contact the step moves the tyre spring's base only (no c·δ impulse), so
//   x(t) = h [1 − e^{−ζω(t−t0)} (cos ω_d (t−t0) + ζ/√(1−ζ²) sin ω_d (t−t0))],
// first peak at t0 + π/ω_d with overshoot x_max = h (1 + e^{−πζ/√(1−ζ²)}). Locked, the mass is the
// heave mode's generalized mass (Freymann's M already holds the wheel): m = 1000 kg, so
// f0 = 1 Hz and ζ = 0.1 as the case file states (ω = √(k/m), ζ = c / (2√(k m))).
TEST(SweepCase, PeakOfTheOscillatorStepResponseMatchesClosedForm) {
  const std::string text = "[case]\nfile = \"" + kCase +
                           "\"\n[profile]\nkind = \"step\"\nstart_m = 2.0\n"
                           "height_m = 0.01\n[run]\nspeed_m_per_s = 10.0\nconfiguration = \"locked\"\n"
                           "duration_s = 2.0\noutput_rate_hz = 2000.0\nrelative_tolerance = 1e-9\n"
                           "absolute_tolerance = 1e-12\nchannels = [\"wheel.disp_z\"]\nhistories = true\n";
  const SweepSpec spec = load_sweep_spec(write_spec("step.toml", text));
  SweepWorker w(spec, sweep_channels(spec));
  const SweepRecord r = w.run(0);
  ASSERT_EQ(r.status, SweepStatus::ok) << r.error;
  const double m = 1000.0, k = 3.947841760e4, c = 1.256637061e3, h = 0.01, t0 = 0.2;
  const double omega = std::sqrt(k / m), zeta = c / (2.0 * std::sqrt(k * m));
  const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);
  const double t_peak = t0 + std::numbers::pi / omega_d;
  const double x_peak = h * (1.0 + std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta)));
  // Sampling at 2 kHz misses the true maximum by at most ½ x'' (Δt/2)² ~ 2e-8 m (x'' ≈ ω² h ≈ 0.4
  // m/s²), the integrator's tolerance adds ~1e-9 relative: 1e-6 relative is far above both.
  EXPECT_NEAR(r.peak.at(0), x_peak, 1e-6 * x_peak);
  EXPECT_NEAR(r.peak_time_s.at(0), t_peak, 0.5 / 2000.0 + 1e-9);  // within half a sample
  EXPECT_NEAR(r.peak_position_m.at(0), 10.0 * r.peak_time_s.at(0), 1e-12);
  EXPECT_EQ(r.tyre_left_ground, 0);
  // RMS of the stored history, recomputed here.
  ASSERT_EQ(r.history.size(), r.t_s.size());
  double sum = 0.0;
  for (double v : r.history) sum += v * v;
  EXPECT_DOUBLE_EQ(r.rms.at(0), std::sqrt(sum / static_cast<double>(r.history.size())));
}

TEST(SweepRun, ThreadsGiveBitIdenticalResultsAndCsvMatches) {
  const SweepSpec spec = load_sweep_spec(write_spec("threads.toml", small_spec()));
  const fs::path one = temp_dir() / "one.h5", two = temp_dir() / "two.h5";
  const SweepSummary s1 = run_sweep(spec, one, quiet(1));
  const SweepSummary s2 = run_sweep(spec, two, quiet(2));
  EXPECT_TRUE(s1.complete && s2.complete);
  EXPECT_EQ(s1.run_now, 12);
  const SweepTable a = read_sweep_file(one), b = read_sweep_file(two);
  ASSERT_EQ(a.records.size(), 12u);
  ASSERT_EQ(b.records.size(), 12u);
  EXPECT_TRUE(a.complete);
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(a.records[i].index, static_cast<std::int64_t>(i));
    EXPECT_EQ(a.records[i].status, SweepStatus::ok) << a.records[i].error;
    expect_same(a.records[i], b.records[i]);
  }
  // Higher bump, same speed and mass: larger peak tyre force (a sanity check of the mapping).
  const auto tyre =
      static_cast<size_t>(std::find(a.channels.begin(), a.channels.end(), "wheel.tyre_force") - a.channels.begin());
  ASSERT_LT(tyre, a.channels.size());
  EXPECT_GT(std::abs(a.records[3].peak[tyre]), std::abs(a.records[0].peak[tyre]));

  // CSV: every number reads back to the HDF5 value (shortest round-trip text).
  const fs::path csv = temp_dir() / "one.csv";
  write_sweep_csv(one, csv, 5);  // 5 rows at a time: three blocks
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> cols;
  for (std::stringstream hs(header); std::getline(hs, line, ',');) cols.push_back(line);
  const auto col = [&](const std::string& n) {
    return static_cast<size_t>(std::find(cols.begin(), cols.end(), n) - cols.begin());
  };
  size_t row = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream ls(line); std::getline(ls, header, ',');) cells.push_back(header);
    ASSERT_EQ(cells.size(), cols.size());
    const SweepRecord& r = a.records[row];
    EXPECT_EQ(std::stoll(cells[col("case_index")]), r.index);
    EXPECT_EQ(cells[col("configuration")], "locked");
    EXPECT_EQ(std::stod(cells[col("speed_m_per_s")]), r.parameters.back());
    for (size_t c = 0; c < a.channels.size(); ++c) {
      EXPECT_EQ(std::stod(cells[col(a.channels[c] + ".peak")]), r.peak[c]);
      EXPECT_EQ(std::stod(cells[col(a.channels[c] + ".rms")]), r.rms[c]);
      EXPECT_EQ(std::stod(cells[col(a.channels[c] + ".peak_position_m")]), r.peak_position_m[c]);
    }
    EXPECT_EQ(std::stoll(cells[col("steps")]), r.stats[0]);
    ++row;
  }
  EXPECT_EQ(row, 12u);

  // The rows in another completion order (reversed, in two batches), read 5 at a time: the same
  // CSV, byte for byte.
  const fs::path reversed = temp_dir() / "reversed.h5", csv2 = temp_dir() / "reversed.csv";
  {
    const SweepChannels ch = sweep_channels(spec);
    SweepFileWriter w(reversed, spec, SweepFileInfo{"test", "test", ch.names, ch.units, {}, ch.ride_columns}, true);
    const std::vector<SweepRecord> rs(a.records.rbegin(), a.records.rend());
    w.append({rs.begin(), rs.begin() + 7});
    w.append({rs.begin() + 7, rs.end()});
    w.finish(true);
  }
  write_sweep_csv(reversed, csv2, 5);
  EXPECT_EQ(file_bytes(csv2), file_bytes(csv));
}

TEST(SweepRun, ResumeAfterInterruptionEqualsCleanRunAndRefusesOtherSpec) {
  const fs::path spec_path = write_spec("resume.toml", small_spec());
  const SweepSpec spec = load_sweep_spec(spec_path);
  const fs::path clean = temp_dir() / "clean.h5", part = temp_dir() / "part.h5";
  (void)run_sweep(spec, clean, quiet(1));
  SweepOptions first = quiet(2);
  first.stop_after = 5;
  const SweepSummary s1 = run_sweep(spec, part, first);
  EXPECT_FALSE(s1.complete);
  EXPECT_EQ(s1.rows, 5);
  EXPECT_FALSE(read_sweep_file(part).complete);
  (void)expect_resume_completes(spec, part, read_sweep_file(clean), 5);
  SweepOptions again = quiet(2);
  again.overwrite = false;

  // Another spec (one more speed) must not resume this file.
  std::string other = small_spec();
  other.replace(other.find("count = 3"), 9, "count = 4");
  const SweepSpec spec2 = load_sweep_spec(write_spec("resume2.toml", other));
  try {
    (void)run_sweep(spec2, part, again);
    ADD_FAILURE() << "resumed a file of another spec";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("refusing to resume"), std::string::npos) << e.what();
  }
}

// A sweep killed (SIGKILL, in a child process) after two journaled batches: the old file at the
// output is untouched, and the rerun takes the five journaled cases and runs the other seven.
TEST(SweepJournal, AKilledSweepLosesNoJournaledCaseAndLeavesTheOldFileUntouched) {
  const SweepSpec spec = load_sweep_spec(write_spec("journal1.toml", small_spec()));
  std::string other = small_spec();
  other.replace(other.find("count = 3"), 9, "count = 2");
  const SweepSpec old_spec = load_sweep_spec(write_spec("journal1_old.toml", other));
  const fs::path clean = temp_dir() / "journal1_clean.h5", part = temp_dir() / "journal1_part.h5";
  (void)run_sweep(spec, clean, quiet(1));
  EXPECT_FALSE(fs::exists(sweep_journal_path(clean))) << "a complete sweep keeps no journal";
  (void)run_sweep(old_spec, part, quiet(1));  // an older result at the output
  const std::string old_bytes = file_bytes(part);
  const SweepTable table = read_sweep_file(clean);
  const SweepChannels channels = sweep_channels(spec);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    SweepFileWriter w(part, spec,
                      SweepFileInfo{"test", "test", channels.names, channels.units, {}, channels.ride_columns}, true);
    w.append({table.records[0], table.records[1], table.records[2]});
    w.append({table.records[7], table.records[4]});
    std::raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_EQ(file_bytes(part), old_bytes) << "the old file was touched";
  ASSERT_TRUE(fs::exists(sweep_journal_path(part)));
  (void)expect_resume_completes(spec, part, table, 5);
  EXPECT_FALSE(fs::exists(sweep_journal_path(part))) << "removed once complete";
}

// The last journal record damaged in its payload (a double's bits: only the checksum can tell)
// and a record cut short after it (a kill in the middle of its write): both are dropped, and
// the damaged record's case is rerun, not taken.
TEST(SweepJournal, ADamagedOrTornRecordEndsTheJournalAndItsCaseIsRerun) {
  const SweepSpec spec = load_sweep_spec(write_spec("journal2.toml", small_spec()));
  const fs::path clean = temp_dir() / "journal2_clean.h5", part = temp_dir() / "journal2_part.h5";
  const fs::path journal = sweep_journal_path(part);
  (void)run_sweep(spec, clean, quiet(1));
  SweepOptions first = quiet(1);
  first.stop_after = 5;
  (void)run_sweep(spec, part, first);
  ASSERT_EQ(read_sweep_file(part).records.size(), 5u) << "an interrupted sweep writes its cases so far";
  {
    std::fstream f(journal, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-20, std::ios::end);
    char c = 0;
    f.read(&c, 1);
    f.seekp(-20, std::ios::end);
    c = static_cast<char>(c ^ 0x10);
    f.write(&c, 1);
  }
  {
    std::ofstream f(journal, std::ios::app | std::ios::binary);
    const std::uint64_t size = 1000;
    f.write(reinterpret_cast<const char*>(&size), sizeof size);
    f << "torn";
  }
  (void)expect_resume_completes(spec, part, read_sweep_file(clean), 4);
}

// A partial sweep file without its journal (written by an earlier version, or the journal
// deleted): its cases, histories included, are taken from the file.
TEST(SweepJournal, AFileWithoutJournalIsResumedFromItsRows) {
  const std::string text = small_spec() + "histories = true\n";
  const SweepSpec spec = load_sweep_spec(write_spec("journal3.toml", text));
  const fs::path clean = temp_dir() / "journal3_clean.h5", part = temp_dir() / "journal3_part.h5";
  (void)run_sweep(spec, clean, quiet(1));
  SweepOptions first = quiet(1);
  first.stop_after = 5;
  (void)run_sweep(spec, part, first);
  fs::remove(sweep_journal_path(part));
  (void)expect_resume_completes(spec, part, read_sweep_file(clean), 5);
  for (size_t i = 0; i < 12; ++i) {
    std::vector<double> ta, ha, tb, hb;
    read_sweep_history(clean, static_cast<std::int64_t>(i), ta, ha);
    read_sweep_history(part, static_cast<std::int64_t>(i), tb, hb);
    ASSERT_FALSE(ta.empty());
    EXPECT_EQ(ta, tb) << "case " << i;
    EXPECT_EQ(ha, hb) << "case " << i;
  }
}

// A snapshot beside a running sweep (one holding its journal, as a running sweep does): the
// cases journaled so far, as a sweep file marked incomplete; the sweep itself is not disturbed.
TEST(SweepJournal, ASnapshotBesideARunningSweepHoldsTheCasesSoFar) {
  const SweepSpec spec = load_sweep_spec(write_spec("journal5.toml", small_spec()));
  const fs::path clean = temp_dir() / "journal5_clean.h5", part = temp_dir() / "journal5_part.h5";
  const fs::path snap = temp_dir() / "journal5_snap.h5";
  (void)run_sweep(spec, clean, quiet(1));
  const SweepTable table = read_sweep_file(clean);
  const SweepChannels ch = sweep_channels(spec);
  const SweepFileInfo info{"test", "test", ch.names, ch.units, {}, ch.ride_columns};
  fs::remove(part);
  fs::remove(sweep_journal_path(part));
  {
    SweepFileWriter running(part, spec, info, true);
    running.append({table.records[3], table.records[1]});
    running.append({table.records[10]});
    write_sweep_snapshot(part, snap, spec, info);
    const SweepTable s = read_sweep_file(snap);
    EXPECT_FALSE(s.complete);
    ASSERT_EQ(s.records.size(), 3u);
    expect_same(s.records[0], table.records[1]);
    expect_same(s.records[1], table.records[3]);
    expect_same(s.records[2], table.records[10]);
    EXPECT_FALSE(fs::exists(part)) << "the sweep's own file is written only when it ends";
    try {
      write_sweep_snapshot(part, part, spec, info);
      ADD_FAILURE() << "snapshot over the sweep's own output";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("must not be the sweep's own output"), std::string::npos) << e.what();
    }
    running.append({table.records[0]});
    running.finish(false);
  }
  EXPECT_EQ(read_sweep_file(part).records.size(), 4u);
  try {
    write_sweep_snapshot(temp_dir() / "no_such_sweep.h5", snap, spec, info);
    ADD_FAILURE() << "snapshot without a journal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no sweep journal"), std::string::npos) << e.what();
  }
}

// A journal cut short in its header (killed right after creating it) holds nothing: the sweep
// starts (a mutation treating it as "not a journal" would refuse to run).
TEST(SweepJournal, AJournalCutInItsHeaderIsTakenAsNone) {
  const SweepSpec spec = load_sweep_spec(write_spec("journal6.toml", small_spec()));
  const fs::path part = temp_dir() / "journal6_part.h5", journal = sweep_journal_path(part);
  SweepOptions o = quiet(1);
  o.overwrite = false;
  for (const char* torn : {"", "taxi-sweep-jour", "taxi-sweep-journal 1\n12ab"}) {
    fs::remove(part);
    std::ofstream(journal, std::ios::binary) << torn;
    const SweepSummary s = run_sweep(spec, part, o);
    EXPECT_TRUE(s.complete) << "header '" << torn << "'";
    EXPECT_EQ(s.already_done, 0);
    EXPECT_EQ(s.run_now, 12);
  }
}

TEST(SweepJournal, AJournalOfAnotherSpecOrInUseOrNotAJournalIsRefused) {
  const SweepSpec spec = load_sweep_spec(write_spec("journal3.toml", small_spec()));
  const fs::path part = temp_dir() / "journal3_part.h5", journal = sweep_journal_path(part);
  SweepOptions first = quiet(1);
  first.stop_after = 2;
  (void)run_sweep(spec, part, first);
  // Another spec's journal beside a fresh output: refused, and named.
  std::string other = small_spec();
  other.replace(other.find("count = 3"), 9, "count = 4");
  const SweepSpec spec2 = load_sweep_spec(write_spec("journal3b.toml", other));
  fs::remove(part);
  SweepOptions again = quiet(1);
  again.overwrite = false;
  try {
    (void)run_sweep(spec2, part, again);
    ADD_FAILURE() << "took the journal of another spec";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(journal.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("another spec"), std::string::npos) << e.what();
  }
  // Not a journal at all.
  std::ofstream(journal) << "hello\n";
  try {
    (void)run_sweep(spec, part, again);
    ADD_FAILURE() << "took a file that is not a journal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a taxi sweep journal"), std::string::npos) << e.what();
  }
  // A journal another sweep is appending to (it holds the lock) is refused.
  {
    fs::remove(journal);
    const SweepJournalWriter running(journal, SweepJournalHeader{spec.hash});
    try {
      (void)run_sweep(spec, part, again);
      ADD_FAILURE() << "ran beside another sweep on the same output";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("another taxi sweep is running"), std::string::npos) << e.what();
    }
  }
  // --overwrite starts again whatever lies there.
  const SweepSummary s = run_sweep(spec, part, quiet(1));
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.run_now, 12);
}

// `taxi sweep --overwrite` started beside a running sweep on the same output must be refused
// before it touches the running sweep's journal (it used to unlink the journal first: the running
// sweep then wrote a "complete" file with part of its rows).
TEST(SweepJournal, OverwriteBesideARunningSweepIsRefusedAndLeavesItsJournalAlone) {
  const SweepSpec spec = load_sweep_spec(write_spec("journal7.toml", small_spec()));
  const fs::path part = temp_dir() / "journal7_part.h5", journal = sweep_journal_path(part);
  const fs::path clean = temp_dir() / "journal7_clean.h5";
  (void)run_sweep(spec, clean, quiet(1));
  const SweepTable table = read_sweep_file(clean);
  const SweepChannels ch = sweep_channels(spec);
  fs::remove(part);
  fs::remove(journal);
  SweepFileWriter running(part, spec, SweepFileInfo{"test", "test", ch.names, ch.units, {}, ch.ride_columns}, true);
  running.append({table.records[2], table.records[5], table.records[7]});
  try {
    (void)run_sweep(spec, part, quiet(1));  // quiet() sets overwrite
    ADD_FAILURE() << "--overwrite ran beside another sweep on the same output";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another taxi sweep is running"), std::string::npos) << e.what();
  }
  ASSERT_TRUE(fs::exists(journal)) << "the running sweep's journal was removed";
  std::uint64_t intact = 0;
  std::int64_t records = 0;
  (void)read_sweep_journal(journal, {}, intact, records);
  EXPECT_EQ(records, 3) << "the running sweep's journal lost records";
  running.append({table.records[0]});
  running.finish(false);
  EXPECT_EQ(read_sweep_file(part).records.size(), 4u);
}

// Property: whatever the thread count and wherever a sweep is interrupted and resumed (each
// part with its own thread count), the file holds every case once with the values of a clean
// one-thread run, bit for bit. Draws from a fixed seed: reproducible, and different splits.
TEST(SweepRun, ResultIsIndependentOfThreadsAndInterruptions) {
  const SweepSpec spec = load_sweep_spec(write_spec("property.toml", small_spec()));
  const fs::path clean = temp_dir() / "property_clean.h5";
  (void)run_sweep(spec, clean, quiet(1));
  const SweepTable reference = read_sweep_file(clean);
  ASSERT_EQ(reference.records.size(), 12u);
  std::mt19937 rng(20261220);
  for (int draw = 0; draw < 4; ++draw) {
    const fs::path part = temp_dir() / ("property_" + std::to_string(draw) + ".h5");
    fs::remove(part);
    fs::remove(sweep_journal_path(part));
    std::int64_t done = 0;
    bool first = true;
    while (done < 12) {
      SweepOptions o = quiet(1 + static_cast<int>(rng() % 4));
      o.overwrite = first;
      o.stop_after = 1 + static_cast<std::int64_t>(rng() % 6);
      const SweepSummary s = run_sweep(spec, part, o);
      EXPECT_EQ(s.already_done, done) << "draw " << draw;
      done = s.rows;
      first = false;
    }
    const SweepTable t = read_sweep_file(part);
    EXPECT_TRUE(t.complete);
    ASSERT_EQ(t.records.size(), 12u) << "draw " << draw;
    std::vector<SweepRecord> by_index = t.records;
    std::sort(by_index.begin(), by_index.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
    for (size_t i = 0; i < 12; ++i) expect_same(reference.records[i], by_index[i]);
  }
}

TEST(SweepRun, FailingCaseIsRecordedAndTheSweepGoesOn) {
  std::string text = small_spec();
  text.replace(text.find("[1000.0, 800.0]"), 15, "[1000.0, -5.0]");
  const SweepSpec spec = load_sweep_spec(write_spec("fail.toml", text));
  const fs::path out = temp_dir() / "fail.h5";
  const SweepSummary s = run_sweep(spec, out, quiet(2));
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.failed_now, 6);
  const SweepTable t = read_sweep_file(out);
  for (const auto& r : t.records) {
    if (r.index < 6) {
      EXPECT_EQ(r.status, SweepStatus::ok) << r.error;
    } else {
      EXPECT_EQ(r.status, SweepStatus::failed);
      EXPECT_NE(r.error.find("gen_mass_kg"), std::string::npos) << r.error;
      EXPECT_TRUE(r.peak.empty());
    }
  }
}

// Streaming: the peak RSS of `taxi sweep` grows by less than 10 MB from 1,000 to 5,000 cases
// (everything per case is streamed to the file; the case list costs 8 bytes per case).
TEST(SweepRun, MemoryDoesNotGrowWithTheNumberOfCases) {
  const auto spec_with = [&](int n_speeds) {
    return "[case]\nfile = \"" + kCase +
           "\"\n[profile]\nkind = \"step\"\nstart_m = 0.5\n"
           "height_m = 0.01\n[run]\nspeed_m_per_s = { from = 5.0, to = 50.0, count = " +
           std::to_string(n_speeds) + " }\nconfiguration = \"locked\"\nduration_s = 0.05\noutput_rate_hz = 100.0\n";
  };
  const auto peak_rss_kb = [&](int n) {
    const fs::path spec = write_spec("mem" + std::to_string(n) + ".toml", spec_with(n));
    const fs::path out = temp_dir() / ("mem" + std::to_string(n) + ".h5");
    const fs::path csv = temp_dir() / ("mem" + std::to_string(n) + ".csv");
    const pid_t pid = fork();
    if (pid == 0) {
      execl(TAXI_BINARY, TAXI_BINARY, "sweep", spec.c_str(), "-o", out.c_str(), "--overwrite", "-q", "--threads", "2",
            "--csv", csv.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    rusage ru{};
    wait4(pid, &status, 0, &ru);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    EXPECT_EQ(read_sweep_file(out).records.size(), static_cast<size_t>(n));
    std::ifstream in(csv);
    const auto lines = std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
    EXPECT_EQ(lines, n + 1) << "header + one row per case";
    return ru.ru_maxrss;
  };
  const long small = peak_rss_kb(1000), large = peak_rss_kb(5000);
  RecordProperty("rss_1000_kB", std::to_string(small));
  RecordProperty("rss_5000_kB", std::to_string(large));
  EXPECT_LT(large - small, 10 * 1024) << small << " kB -> " << large << " kB";
}

// A spec that every case would fail on is refused before the sweep starts (it used to give a
// file of failed cases and exit status 0): an override key the case does not have, a 0-based
// index, an unknown quantity, footprints for another number of gears. One bad value among good
// ones stays a failed case (SweepRun.FailingCaseIsRecordedAndTheSweepGoesOn).
TEST(SweepSpec, ASpecEveryCaseWouldFailOnIsRefusedBeforeItStarts) {
  struct Bad {
    std::string from, to, expected;
  };
  for (const Bad& b : {Bad{"\"modes.table[1].gen_mass_kg\"", "\"mass.mass_kgg\"", "mass.mass_kgg"},
                       Bad{"\"modes.table[1].gen_mass_kg\"", "\"modes.table[0].gen_mass_kg\"", "table[0]"},
                       Bad{"settle_s = 0.5", "settle_s = 0.5\nchannels = [\"wheel.bogus\"]", "wheel.bogus"},
                       Bad{"settle_s = 0.5", "settle_s = 0.5\ncontact_length_m = [0.1, 0.2]", "2 lengths"}}) {
    std::string text = small_spec();
    text.replace(text.find(b.from), b.from.size(), b.to);
    const SweepSpec spec = load_sweep_spec(write_spec("refused.toml", text));
    const fs::path out = temp_dir() / "refused.h5";
    try {
      (void)run_sweep(spec, out, quiet(1));
      ADD_FAILURE() << "ran: " << b.to;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(b.expected), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out)) << b.to;
  }
}
