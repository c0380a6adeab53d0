// The ride and loads columns of a sweep (docs/sweep.md, issue 20): equal to `taxi run`'s /ride
// figures of the same case, speed and profile; physically ordered in bump height; NaN (never 0)
// where a case has no figure; carried by the journal and the file (old formats read or refused);
// drawn by `taxi plot --map`.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "io/hdf5_util.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/static_equilibrium.hpp"
#include "studies/fnv1a.hpp"
#include "studies/sweep_journal.hpp"
#include "studies/sweep_runner.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace taxi;
using namespace taxi::studies;
using taxi::testing_support::run_taxi;

namespace {

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("taxi_test_sweep_ride_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

fs::path write_spec(const std::string& name, const std::string& text) {
  fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p;
}

SweepOptions quiet() {
  SweepOptions o;
  o.progress = false;
  o.overwrite = true;
  return o;
}

std::size_t column(const SweepTable& t, const std::string& name) {
  const auto it = std::find(t.ride_columns.begin(), t.ride_columns.end(), name);
  EXPECT_NE(it, t.ride_columns.end()) << "no ride column " << name;
  return static_cast<std::size_t>(it - t.ride_columns.begin());
}

double value(const SweepTable& t, std::size_t row, const std::string& name) {
  return t.records.at(row).ride.at(column(t, name));
}

// The built-in YF-16 (pilot station "cockpit") over a short repair mat, `heights` x `speeds`,
// 2 s each (the mat is behind the main gears by 0.9 s at 15 m/s), the sweep's defaults otherwise
// (1000 Hz output, rtol 1e-6, atol 1e-8, point contact, unlocked).
std::string yf16_spec(const std::string& heights, const std::string& speeds, const std::string& extra = "") {
  return "[case]\nbuiltin = \"yf16\"\n[profile]\nkind = \"repair_mat\"\nheight_m = " + heights +
         "\nramp_length_m = 1.2192\nflat_length_m = 3.0\nstart_m = 5.0\n[run]\nspeed_m_per_s = " + speeds +
         "\nduration_s = 2.0\n" + extra;
}

const std::string kOscillator = std::string(TAXI_CASES_DIR) + "/oscillator_1dof/case.toml";

}  // namespace

// Each case's columns against `taxi run` of the same case, speed and profile (the CLI, its own
// file, read back from /ride): the sweep computes them with the same simulate() and
// ride_summary() on the same inputs (the profile's numbers parse to the same doubles from the
// TOML spec and from the --profile text; the channels the sweep adds are outputs and do not
// change the integration), so they agree to the last bit here; 1e-12 relative only leaves room
// for a compiler contracting a sum differently in the two callers, far below any physics.
TEST(SweepRide, ColumnsEqualTheRideFiguresOfTaxiRunOfTheSameCase) {
  const SweepSpec spec = load_sweep_spec(write_spec("yf16.toml", yf16_spec("[0.02, 0.04]", "[15.0, 25.0]")));
  const fs::path out = temp_dir() / "yf16.h5";
  ASSERT_TRUE(run_sweep(spec, out, quiet()).complete);
  const SweepTable t = read_sweep_file(out);
  ASSERT_EQ(t.records.size(), 4u);
  ASSERT_EQ(t.ride_columns.size(), 12u + 4u * 3u);  // pilot, CG, three gears
  const std::size_t i_height = 3, i_speed = 6;      // configuration, kind, start_m, height_m, ramp, flat, speed
  ASSERT_EQ(t.parameter_names[i_height], "profile.height_m");
  ASSERT_EQ(t.parameter_names[i_speed], "speed_m_per_s");
  double largest_difference = 0.0;
  for (const SweepRecord& r : t.records) {
    ASSERT_EQ(r.status, SweepStatus::ok) << r.error;
    std::ostringstream args;
    args.precision(17);
    const fs::path run = temp_dir() / ("run_" + std::to_string(r.index) + ".h5");
    fs::remove(run);
    args << "run -q -o " << run.string() << " --profile repair-mat:height=" << r.parameters[i_height]
         << ",ramp=1.2192,flat=3,start=5 --speed " << r.parameters[i_speed] << " --duration 2 --atol 1e-8";
    const auto cmd = run_taxi(args.str());
    ASSERT_EQ(cmd.status, 0) << cmd.output;
    const std::string ctx = run.string() + ": ";
    const io::h5::Handle f = io::h5::open_file_read(run, ctx);
    const io::h5::Handle ride = io::h5::open_group(f.get(), "ride", ctx);
    EXPECT_EQ(io::h5::read_string_attribute(ride.get(), "pilot_point", ctx, "pilot_point"), "cockpit");
    const auto expect_equal = [&](const std::string& col, hid_t g, const char* attr) {
      const double run_value = io::h5::read_double_attribute(g, attr, ctx, attr);
      const double sweep_value = r.ride.at(column(t, col));
      ASSERT_TRUE(std::isfinite(sweep_value)) << col << " of case " << r.index;
      EXPECT_NEAR(sweep_value, run_value, 1e-12 * std::abs(run_value)) << col << " of case " << r.index;
      largest_difference = std::max(largest_difference, std::abs(sweep_value - run_value) / std::abs(run_value));
    };
    for (const auto& [prefix, point] : {std::pair{"pilot_", "cockpit"}, std::pair{"cg_", "cg"}}) {
      const io::h5::Handle p = io::h5::open_group(ride.get(), std::string("points/") + point, ctx);
      ASSERT_EQ(io::h5::read_integer_attribute(p.get(), "weighted", ctx, "weighted"), 1);
      const std::string pre(prefix);
      expect_equal(pre + "aw_m_s2", p.get(), "a_w_rms_m_s2");
      expect_equal(pre + "mtvv_m_s2", p.get(), "mtvv_m_s2");
      expect_equal(pre + "vdv_m_s1_75", p.get(), "vdv_m_s1_75");
      expect_equal(pre + "crest", p.get(), "crest_factor");
      expect_equal(pre + "peak_g", p.get(), "peak_g");
      expect_equal(pre + "peak_distance_m", p.get(), "peak_distance_m");
    }
    for (const char* gear : {"nose_gear", "left_main", "right_main"}) {
      const io::h5::Handle g = io::h5::open_group(ride.get(), std::string("gears/") + gear, ctx);
      const std::string pre = std::string(gear) + "_";
      expect_equal(pre + "peak_tyre_force_N", g.get(), "peak_tyre_force_N");
      expect_equal(pre + "tyre_load_factor", g.get(), "tyre_load_factor");
      expect_equal(pre + "peak_strut_force_N", g.get(), "peak_strut_force_N");
      expect_equal(pre + "strut_load_factor", g.get(), "strut_load_factor");
    }
  }
  std::cout << "largest relative difference sweep column / taxi run /ride: " << largest_difference << "\n";

  // The CSV has the columns, each cell reading back to the file's value.
  const fs::path csv = temp_dir() / "yf16.csv";
  write_sweep_csv(out, csv);
  std::ifstream in(csv);
  std::string header, line, cell;
  std::getline(in, header);
  std::vector<std::string> cols;
  for (std::stringstream hs(header); std::getline(hs, cell, ',');) cols.push_back(cell);
  for (const SweepRecord& r : t.records) {
    ASSERT_TRUE(std::getline(in, line));
    std::vector<std::string> cells;
    for (std::stringstream ls(line); std::getline(ls, cell, ',');) cells.push_back(cell);
    for (std::size_t c = 0; c < t.ride_columns.size(); ++c) {
      const auto k = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), t.ride_columns[c]) - cols.begin());
      ASSERT_LT(k, cells.size()) << t.ride_columns[c];
      EXPECT_EQ(std::stod(cells[k]), r.ride[c]) << t.ride_columns[c];
    }
  }
}

// Physics, not construction: a higher mat at the same speed throws the cockpit and the gears
// harder (the YF-16 stays in contact and near-linear up to 40 mm at these speeds: monotone), and
// each load factor is the peak over the static load of the case's own static equilibrium, whose
// tyre loads carry the aircraft's weight.
TEST(SweepRide, HigherBumpGivesHigherPilotPeakAndLoadFactorOverTheCasesStaticLoad) {
  const SweepSpec spec =
      load_sweep_spec(write_spec("heights.toml", yf16_spec("[0.01, 0.02, 0.03, 0.04]", "[15.0, 25.0]")));
  const fs::path out = temp_dir() / "heights.h5";
  ASSERT_TRUE(run_sweep(spec, out, quiet()).complete);
  const SweepTable t = read_sweep_file(out);
  ASSERT_EQ(t.records.size(), 8u);  // height slower than speed: row = 2 i_height + i_speed
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t h = 1; h < 4; ++h) {
      const std::size_t lo = 2 * (h - 1) + s, hi = 2 * h + s;
      for (const char* c : {"pilot_peak_g", "pilot_aw_m_s2", "cg_peak_g", "nose_gear_tyre_load_factor",
                            "left_main_tyre_load_factor", "nose_gear_strut_load_factor"})
        EXPECT_GT(value(t, hi, c), value(t, lo, c)) << c << " at speed index " << s << ", height index " << h;
    }
  const solvers::Aircraft aircraft(cases::load_case(spec.case_path));
  const solvers::StaticState st = solvers::solve_static_equilibrium(aircraft);
  double weight_N = 0.0;
  for (const auto& g : st.gears) weight_N += g.tyre_force_N;
  EXPECT_NEAR(weight_N, aircraft.source().mass.mass_kg * aircraft.gravity_m_per_s2(), 1e-6 * weight_N);
  for (std::size_t row = 0; row < t.records.size(); ++row)
    for (std::size_t g = 0; g < aircraft.gears().size(); ++g) {
      const std::string pre = aircraft.gears()[g].point + "_";
      const double tyre = value(t, row, pre + "peak_tyre_force_N"), strut = value(t, row, pre + "peak_strut_force_N");
      EXPECT_DOUBLE_EQ(value(t, row, pre + "tyre_load_factor"), tyre / st.gears[g].tyre_force_N);
      EXPECT_DOUBLE_EQ(value(t, row, pre + "strut_load_factor"), strut / st.gears[g].strut_force_N);
      EXPECT_GT(value(t, row, pre + "tyre_load_factor"), 1.0);  // a mat only adds load at its peak
    }
  std::cout << "pilot peak g at 15 m/s over 10/20/30/40 mm:";
  for (std::size_t h = 0; h < 4; ++h) std::cout << " " << value(t, 2 * h, "pilot_peak_g");
  std::cout << "\nnose tyre load factor at 25 m/s:";
  for (std::size_t h = 0; h < 4; ++h) std::cout << " " << value(t, 2 * h + 1, "nose_gear_tyre_load_factor");
  std::cout << "\n";
}

// The 1-DOF oscillator has one point ("wheel"), no pilot station: pilot columns NaN, CG (the
// wheel, nearest the CG) and gear columns finite. Below 200 Hz output the weighting is not valid:
// the weighted figures are NaN too, the peaks stay.
TEST(SweepRide, NoPilotStationGivesNaNPilotColumnsAndFiniteCgColumns) {
  const auto spec_text = [](double rate) {
    return "[case]\nfile = \"" + kOscillator +
           "\"\n[profile]\nkind = \"repair_mat\"\nheight_m = 0.02\nramp_length_m = 0.5\nflat_length_m = 1.0\n"
           "[run]\nspeed_m_per_s = [5.0, 10.0]\nconfiguration = \"locked\"\nsettle_s = 1.0\noutput_rate_hz = " +
           std::to_string(rate) + "\n";
  };
  const SweepSpec spec = load_sweep_spec(write_spec("osc.toml", spec_text(1000.0)));
  const fs::path out = temp_dir() / "osc.h5";
  ASSERT_TRUE(run_sweep(spec, out, quiet()).complete);
  const SweepTable t = read_sweep_file(out);
  ASSERT_EQ(t.records.size(), 2u);
  for (std::size_t row = 0; row < 2; ++row) {
    ASSERT_EQ(t.records[row].status, SweepStatus::ok) << t.records[row].error;
    for (const char* c : kSweepRidePointColumns) {
      EXPECT_TRUE(std::isnan(value(t, row, std::string("pilot_") + c))) << c;
      EXPECT_TRUE(std::isfinite(value(t, row, std::string("cg_") + c))) << c;
    }
    for (const char* c : kSweepRideGearColumns) EXPECT_TRUE(std::isfinite(value(t, row, std::string("wheel_") + c)));
    EXPECT_GT(value(t, row, "cg_peak_g"), 0.0);
  }
  // The CSV writes the missing figures as "nan", not 0.
  const fs::path csv = temp_dir() / "osc.csv";
  write_sweep_csv(out, csv);
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_NE(header.find("pilot_aw_m_s2"), std::string::npos);
  EXPECT_NE(row.find(",nan,nan,nan,nan,nan,nan,"), std::string::npos) << row;

  const SweepSpec slow = load_sweep_spec(write_spec("osc_slow.toml", spec_text(100.0)));
  const fs::path out_slow = temp_dir() / "osc_slow.h5";
  ASSERT_TRUE(run_sweep(slow, out_slow, quiet()).complete);
  const SweepTable s = read_sweep_file(out_slow);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_TRUE(std::isnan(value(s, r, "cg_aw_m_s2")));
    EXPECT_TRUE(std::isnan(value(s, r, "cg_vdv_m_s1_75")));
    EXPECT_TRUE(std::isfinite(value(s, r, "cg_peak_g")));
    EXPECT_TRUE(std::isfinite(value(s, r, "wheel_tyre_load_factor")));
  }
}

// [ride] weighting and pilot_point: errors name the spec file and the key; the pilot point and
// the weighting change the columns they should (and only those).
TEST(SweepRide, RideKeysOfTheSpecAreCheckedAndUsed) {
  const auto message = [](const std::string& name, const std::string& text) -> std::string {
    try {
      const SweepSpec s = load_sweep_spec(write_spec(name, text));
      (void)sweep_channels(s);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  const std::string base = yf16_spec("0.03", "20.0");
  std::string m = message("bad_w.toml", base + "[ride]\nweighting = \"Wz\"\n");
  EXPECT_NE(m.find("bad_w.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("ride.weighting"), std::string::npos) << m;
  EXPECT_NE(m.find("Wk"), std::string::npos) << m;
  m = message("bad_p.toml", base + "[ride]\npilot_point = \"seat\"\n");
  EXPECT_NE(m.find("bad_p.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("ride.pilot_point"), std::string::npos) << m;
  EXPECT_NE(m.find("cockpit"), std::string::npos) << m;  // the points it could be
  m = message("bad_k.toml", base + "[ride]\nwieghting = \"Wk\"\n");
  EXPECT_NE(m.find("ride.wieghting"), std::string::npos) << m;

  const auto run = [](const std::string& name, const std::string& text) {
    const SweepSpec s = load_sweep_spec(write_spec(name + ".toml", text));
    const fs::path out = temp_dir() / (name + ".h5");
    EXPECT_TRUE(run_sweep(s, out, quiet()).complete);
    return std::make_pair(read_sweep_file(out), s.hash);
  };
  const auto [wk, hash_wk] = run("wk", base);
  const auto [wd, hash_wd] = run("wd", base + "[ride]\nweighting = \"Wd\"\n");
  const auto [cg, hash_cg] = run("cgpilot", base + "[ride]\npilot_point = \"cg\"\n");
  EXPECT_NE(hash_wk, hash_wd);  // another weighting is another sweep (no resume across them)
  EXPECT_NE(hash_wk, hash_cg);
  EXPECT_NE(value(wd, 0, "pilot_aw_m_s2"), value(wk, 0, "pilot_aw_m_s2"));
  EXPECT_EQ(value(wd, 0, "pilot_peak_g"), value(wk, 0, "pilot_peak_g"));  // unweighted
  EXPECT_EQ(wd.records[0].peak, wk.records[0].peak);                      // the channels do not change
  for (const char* c : kSweepRidePointColumns)
    EXPECT_EQ(value(cg, 0, std::string("pilot_") + c), value(cg, 0, std::string("cg_") + c)) << c;
}

// The records carry the ride values through pack/unpack (journal, MPI); a record of journal
// format 1 (no ride vector) unpacks with none, and is written as NaN; a format-1 journal is read
// but not resumed; a v2 file (no ride columns) is read, its CSV without them, and not resumed.
TEST(SweepRide, JournalAndFileCarryTheColumnsAndOldFormatsAreReadButNotResumed) {
  SweepRecord r;
  r.index = 7;
  r.parameters = {1.0, 2.0};
  r.peak = {3.0};
  r.peak_time_s = {0.1};
  r.peak_position_m = {2.0};
  r.rms = {1.5};
  r.ride = {0.5, std::numeric_limits<double>::quiet_NaN(), 2.5};
  std::vector<char> bytes = pack(r);
  const SweepRecord back = unpack(bytes.data(), bytes.size());
  ASSERT_EQ(back.ride.size(), 3u);
  EXPECT_EQ(std::memcmp(back.ride.data(), r.ride.data(), 3 * sizeof(double)), 0);
  // Format 1: the same image without the trailing ride vector (its length and three values).
  bytes.resize(bytes.size() - sizeof(std::uint64_t) - 3 * sizeof(double));
  EXPECT_TRUE(unpack(bytes.data(), bytes.size()).ride.empty());

  const SweepSpec spec = load_sweep_spec(write_spec("old.toml", yf16_spec("[0.02, 0.04]", "20.0")));
  const fs::path out = temp_dir() / "old.h5";
  SweepOptions stop = quiet();
  stop.stop_after = 1;
  ASSERT_FALSE(run_sweep(spec, out, stop).complete);
  const fs::path journal = sweep_journal_path(out);
  ASSERT_TRUE(fs::exists(journal));
  {
    // The journal as an older taxi wrote it: first line format 1, records without ride values.
    std::uint64_t intact = 0;
    std::int64_t count = 0;
    std::vector<SweepRecord> records;
    const auto head = read_sweep_journal(
        journal, [&](SweepRecord&& x) { records.push_back(std::move(x)); }, intact, count);
    ASSERT_TRUE(head && head->version == 2 && records.size() == 1u);
    EXPECT_EQ(records[0].ride.size(), read_sweep_file(out).ride_columns.size());
    std::ofstream o(journal, std::ios::binary | std::ios::trunc);
    o << "taxi-sweep-journal 1\n" << head->spec_hash << "\n";
    SweepRecord old = records[0];
    std::vector<char> image = pack(old);
    image.resize(image.size() - sizeof(std::uint64_t) - old.ride.size() * sizeof(double));
    const std::uint64_t frame[2] = {image.size(), fnv1a64(image.data(), image.size())};
    o.write(reinterpret_cast<const char*>(frame), sizeof frame);
    o.write(image.data(), static_cast<std::streamsize>(image.size()));
  }
  {
    std::uint64_t intact = 0;
    std::int64_t count = 0;
    std::vector<SweepRecord> records;
    const auto head = read_sweep_journal(
        journal, [&](SweepRecord&& x) { records.push_back(std::move(x)); }, intact, count);
    ASSERT_TRUE(head.has_value());
    EXPECT_EQ(head->version, 1);
    ASSERT_EQ(records.size(), 1u);
    EXPECT_TRUE(records[0].ride.empty());
  }
  SweepOptions resume = quiet();
  resume.overwrite = false;
  try {
    (void)run_sweep(spec, out, resume);
    ADD_FAILURE() << "a format-1 journal was resumed";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("format 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
  }

  // A complete file, made a v2 one (no ride columns, version 2): read with none, CSV without
  // them, and a resume from it refused.
  ASSERT_TRUE(run_sweep(spec, out, quiet()).complete);
  EXPECT_FALSE(fs::exists(journal));
  {
    const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const int two = 2;
    const hid_t a = H5Aopen(f, "version", H5P_DEFAULT);
    EXPECT_GE(H5Awrite(a, H5T_NATIVE_INT, &two), 0);
    H5Aclose(a);
    const hid_t g = H5Gopen2(f, "cases", H5P_DEFAULT);
    EXPECT_GE(H5Adelete(g, "ride_columns"), 0);
    H5Gclose(g);
    H5Fclose(f);
  }
  const SweepTable v2 = read_sweep_file(out);
  EXPECT_TRUE(v2.ride_columns.empty());
  ASSERT_EQ(v2.records.size(), 2u);
  EXPECT_TRUE(v2.records[0].ride.empty());
  const fs::path csv = temp_dir() / "v2.csv";
  write_sweep_csv(out, csv);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.find("pilot_"), std::string::npos) << header;
  try {
    (void)run_sweep(spec, out, resume);
    ADD_FAILURE() << "a v2 file was resumed";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("taxi-sweep v2"), std::string::npos) << e.what();
  }
}

// taxi plot --map: a PNG of a ride column over speed and height; an unknown column is refused
// naming the ones there are; --help lists the column names.
TEST(SweepRide, PlotMapDrawsAColumnAndRefusesAnUnknownOne) {
  const SweepSpec spec = load_sweep_spec(write_spec("map.toml", yf16_spec("[0.02, 0.04]", "[15.0, 25.0]")));
  const fs::path out = temp_dir() / "map.h5", png = temp_dir() / "map.png";
  ASSERT_TRUE(run_sweep(spec, out, quiet()).complete);
  fs::remove(png);
  auto r = run_taxi("plot " + out.string() + " --map pilot_peak_g -o " + png.string());
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 1000u);
  std::ifstream p(png, std::ios::binary);
  char sig[8] = {};
  p.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  fs::remove(png);
  r = run_taxi("plot " + out.string() + " --map nose_gear.tyre_force.peak -o " + png.string());
  EXPECT_EQ(r.status, 0) << r.output;  // a channel's peak maps too

  fs::remove(png);
  r = run_taxi("plot " + out.string() + " --map pilot_peak_q -o " + png.string());
  EXPECT_NE(r.status, 0);
  EXPECT_FALSE(fs::exists(png));
  for (const char* name : {"pilot_peak_q", "pilot_peak_g", "cg_aw_m_s2", "nose_gear_tyre_load_factor",
                           "right_main_strut_load_factor", "nose_gear.tyre_force.peak"})
    EXPECT_NE(r.output.find(name), std::string::npos) << name << " not in: " << r.output;

  r = run_taxi("plot --help");
  EXPECT_EQ(r.status, 0);
  for (const char* name : {"--map", "pilot_aw_m_s2", "cg_vdv_m_s1_75", "<gear>_tyre_load_factor"})
    EXPECT_NE(r.output.find(name), std::string::npos) << name;
}
