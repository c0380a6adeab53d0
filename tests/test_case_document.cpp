// cases::CaseDocument (editable case files), the case-file extensions the diagnosis writes
// (tyre tension, [[extra_mode]], tyre footprint, negative linear preload) and the two shipped
// diagnosis baselines, cases/yf16_linear and cases/yf16_symmetric.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cases/case.hpp"
#include "cases/case_document.hpp"
#include "gear/tyre_law.hpp"
#include "gear/tyre_spring.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using taxi::cases::Case;
using taxi::cases::CaseDocument;
using taxi::cases::CaseError;
using taxi::cases::CsvPaths;
using taxi::cases::ExtraMode;
using taxi::cases::load_case;
using testing::HasSubstr;
using namespace taxi;

fs::path shipped(const std::string& name) { return fs::path(TAXI_CASES_DIR) / name / "case.toml"; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    dir_ = fs::temp_directory_path() /
           ("taxi_case_document_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return dir_; }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }

 private:
  fs::path dir_;
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const CaseError& e) {
    return e.what();
  }
  return "(no error)";
}

// Two gears are the same law when forces and tangents agree over their working range: strokes
// from full extension to full stroke, rates of both signs, tyre deflections with lift-off.
void expect_same_gear(const gear::Gear& a, const gear::Gear& b) {
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.unsprung_mass_kg, b.unsprung_mass_kg);
  EXPECT_EQ(a.reference_stroke_rate_m_per_s, b.reference_stroke_rate_m_per_s);
  EXPECT_EQ(a.footprint_length_m, b.footprint_length_m);
  EXPECT_EQ(a.strut.stroke_max_m(), b.strut.stroke_max_m());
  EXPECT_EQ(a.strut.friction().has_value(), b.strut.friction().has_value());
  EXPECT_EQ(a.tyre.tension(), b.tyre.tension());
  EXPECT_EQ(a.tyre.damping_N_s_per_m(), b.tyre.damping_N_s_per_m());
  for (double u = 0.0; u <= a.geometry.travel_m(a.strut.stroke_max_m()) * 1.05; u += 0.01) {
    EXPECT_EQ(a.geometry.ratio(u), b.geometry.ratio(u));
    for (double v : {-0.3, -0.01, 0.0, 0.02, 0.4}) EXPECT_EQ(a.wheel_force_N(u, v), b.wheel_force_N(u, v)) << u;
  }
  for (double d = -0.01; d < 0.08; d += 0.005)
    for (double v : {-0.5, 0.0, 0.5}) EXPECT_EQ(a.tyre.force_N(d, v), b.tyre.force_N(d, v)) << d;
}

void expect_same_case(const Case& a, const Case& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  ASSERT_EQ(a.modal.num_modes(), b.modal.num_modes());
  ASSERT_EQ(a.modal.num_points(), b.modal.num_points());
  for (int i = 0; i < a.modal.num_modes(); ++i) {
    const auto& ma = a.modal.modes()[static_cast<size_t>(i)];
    const auto& mb = b.modal.modes()[static_cast<size_t>(i)];
    EXPECT_EQ(ma.name, mb.name);
    EXPECT_EQ(ma.symmetry, mb.symmetry);
    EXPECT_EQ(ma.freq_hz, mb.freq_hz);
    EXPECT_EQ(ma.gen_mass_kg, mb.gen_mass_kg);
    EXPECT_EQ(ma.damping_ratio, mb.damping_ratio);
  }
  for (int i = 0; i < a.modal.num_modes(); ++i)
    EXPECT_EQ(a.modal.modes()[static_cast<size_t>(i)].description, b.modal.modes()[static_cast<size_t>(i)].description);
  for (int p = 0; p < a.modal.num_points(); ++p) {
    const auto &pa = a.modal.point(p), &pb = b.modal.point(p);
    EXPECT_EQ(pa.name, pb.name);
    EXPECT_EQ(pa.x_m, pb.x_m);
    EXPECT_EQ(pa.y_m, pb.y_m);
    EXPECT_EQ(pa.z_m, pb.z_m);
    EXPECT_EQ(pa.role, pb.role);
  }
  // Bit-identical inputs give bit-identical derived matrices.
  EXPECT_EQ(a.modal.data().shapes, b.modal.data().shapes);
  EXPECT_EQ(a.modal.suspension_at_points(), b.modal.suspension_at_points());
  EXPECT_EQ(a.modal.stiffness(), b.modal.stiffness());
  EXPECT_EQ(a.mass.mass_kg, b.mass.mass_kg);
  EXPECT_EQ(a.mass.x_cg_m, b.mass.x_cg_m);
  EXPECT_EQ(a.mass.y_cg_m, b.mass.y_cg_m);
  EXPECT_EQ(a.mass.gravity_m_per_s2, b.mass.gravity_m_per_s2);
  EXPECT_EQ(a.output_channels, b.output_channels);
  ASSERT_EQ(a.gears.size(), b.gears.size());
  for (size_t g = 0; g < a.gears.size(); ++g) expect_same_gear(a.gears[g], b.gears[g]);
  ASSERT_EQ(a.shaker.has_value(), b.shaker.has_value());
  if (a.shaker) {
    EXPECT_EQ(a.shaker->kind, b.shaker->kind);
    EXPECT_EQ(a.shaker->driven_gears, b.shaker->driven_gears);
    EXPECT_EQ(a.shaker->sweep.amplitude_m, b.shaker->sweep.amplitude_m);
    EXPECT_EQ(a.shaker->sweep.f_start_hz, b.shaker->sweep.f_start_hz);
    EXPECT_EQ(a.shaker->sweep.f_end_hz, b.shaker->sweep.f_end_hz);
    EXPECT_EQ(a.shaker->sweep.duration_s, b.shaker->sweep.duration_s);
    ASSERT_EQ(a.shaker->history.has_value(), b.shaker->history.has_value());
    if (a.shaker->history) {
      EXPECT_EQ(a.shaker->history->times_s(), b.shaker->history->times_s());
      for (double t : a.shaker->history->times_s())
        EXPECT_EQ(a.shaker->history->elevation_m(t), b.shaker->history->elevation_m(t));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Round trip and path rule.

TEST(CaseDocument, RoundTripOfYf16IsTheSameCase) {
  TempDir dir;
  const auto doc = CaseDocument::read(shipped("yf16"));
  const fs::path out = dir.path() / "elsewhere" / "extended.toml";
  fs::create_directories(out.parent_path());
  doc.write(out);
  const Case original = load_case(shipped("yf16"));
  const Case written = load_case(out);
  expect_same_case(original, written);
  expect_same_case(original, doc.load());
  // The static state, through the solver: the same inputs give the same answer to round-off.
  const auto s1 = solvers::solve_static_equilibrium(solvers::Aircraft(original));
  const auto s2 = solvers::solve_static_equilibrium(solvers::Aircraft(written));
  for (size_t g = 0; g < 3; ++g) {
    EXPECT_EQ(s1.gears[g].tyre_force_N, s2.gears[g].tyre_force_N);
    EXPECT_EQ(s1.gears[g].stroke_m, s2.gears[g].stroke_m);
  }
  // Path rule: every CSV is the absolute path of the original table; nothing was copied.
  const std::string text = read_text(out);
  const std::string yf16_dir = fs::weakly_canonical(shipped("yf16").parent_path()).generic_string();
  for (const char* csv : {"modes.csv", "points.csv", "mode_shapes.csv", "suspension.csv"})
    EXPECT_THAT(text, HasSubstr(yf16_dir + "/" + csv)) << text;
  EXPECT_FALSE(fs::exists(out.parent_path() / "modes.csv"));
  // Floats in their shortest round-trip form (the equality above shows nothing was lost).
  EXPECT_THAT(text, HasSubstr("mass_kg = 5644.15\n"));
  EXPECT_THAT(text, HasSubstr("g_m_per_s2 = 9.81\n"));
  EXPECT_THAT(text, HasSubstr("orifice_area_compression_m2 = 2.4e-05\n"));
  EXPECT_THAT(text, HasSubstr("force_n_of_deflection_m = '9.0e5*d + 4.0e6*d^2'"));  // strings untouched
  // No temporary left behind by the atomic write.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out.parent_path())) ++files;
  EXPECT_EQ(files, 1);
}

// Property: every shipped case file (cases/*/*.toml), read, written elsewhere with its CSV paths
// absolute or relative, and loaded again, is the same case: modes, points, shapes, suspension,
// mass properties and channels bit for bit (floats are written in their shortest round-trip
// form, so nothing is lost), gears equal in force and tangent over their range, the shaker test
// alike. And the written file, read and written once more, is the same text (a fixed point)
// but for its header comment.
TEST(CaseDocument, EveryShippedCaseWrittenAndLoadedAgainIsTheSameCase) {
  TempDir dir;
  std::vector<fs::path> files;
  for (const auto& folder : fs::directory_iterator(TAXI_CASES_DIR))
    if (folder.is_directory())
      for (const auto& f : fs::directory_iterator(folder.path()))
        if (f.path().extension() == ".toml") files.push_back(f.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 10u);  // 8 case folders, batill with two variants
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const Case original = load_case(file);
    const auto doc = CaseDocument::read(file);
    for (const CsvPaths paths : {CsvPaths::absolute, CsvPaths::relative}) {
      const bool absolute = paths == CsvPaths::absolute;
      SCOPED_TRACE(absolute ? "absolute CSV paths" : "relative CSV paths");
      const fs::path out = dir.path() / (absolute ? "abs" : "rel") / file.parent_path().filename() / file.filename();
      fs::create_directories(out.parent_path());
      doc.write(out, paths);
      expect_same_case(original, load_case(out));
      const fs::path again = out.parent_path() / ("again_" + file.filename().string());
      CaseDocument::read(out).write(again, paths);
      // The same text after the header comment (which names the file each was written from).
      const auto body = [](const std::string& t) { return t.substr(std::min(t.find("\n\n"), t.size())); };
      EXPECT_EQ(body(read_text(again)), body(read_text(out)));
    }
  }
}

TEST(CaseDocument, RelativePathsResolveFromTheNewFolder) {
  TempDir dir;
  const auto doc = CaseDocument::read(shipped("yf16_symmetric"));  // CSVs "../yf16/..."
  const fs::path out = dir.path() / "a" / "b" / "case.toml";
  fs::create_directories(out.parent_path());
  doc.write(out, CsvPaths::relative);
  const std::string text = read_text(out);
  EXPECT_THAT(text, testing::Not(HasSubstr("'/")));  // no absolute path (either quoting)
  EXPECT_THAT(text, testing::Not(HasSubstr("\"/")));
  // From a/b/ the path climbs to the root of the temp tree and back down to the cases.
  EXPECT_THAT(text, HasSubstr("yf16_symmetric/modes.csv"));
  EXPECT_THAT(text, HasSubstr("yf16/points.csv"));
  expect_same_case(load_case(shipped("yf16_symmetric")), load_case(out));
}

TEST(CaseDocument, WrittenCaseRunsInTheTaxiProgram) {
  TempDir dir;
  auto doc = CaseDocument::read(shipped("yf16"));
  doc.unshare_gear("right_main");
  doc.set("gear.right_main.strut.orifice.orifice_area_compression_m2", 1.5e-5);
  const fs::path out = dir.path() / "extended.toml";
  doc.write(out);
  const auto run = testing_support::run_taxi("info " + out.string());
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("right_main"));
}

// ---------------------------------------------------------------------------------------------
// Editing.

TEST(CaseDocument, GetAndSetByGearPoint) {
  auto doc = CaseDocument::read(shipped("yf16"));
  EXPECT_EQ(doc.get_number("gear.left_main.strut.gas.p0_pa"), 4.36e6);
  EXPECT_EQ(doc.get_number("mass.mass_kg"), 5644.15);
  EXPECT_EQ(doc.get_string("gear.nose_gear.tyre.force_n_of_deflection_m"), "5.0e5*d + 3.0e6*d^2");
  // A same_as gear reads the gear it copies.
  EXPECT_EQ(doc.get_number("gear.right_main.strut.friction.breakaway_n"), 1500.0);
  EXPECT_EQ(doc.get_string("gear.right_main.same_as"), "left_main");
  // Index addressing, as in the loader's messages.
  EXPECT_EQ(doc.get_number("gear[2].unsprung_mass_kg"), 60.0);
  EXPECT_TRUE(doc.has("gear.nose_gear.strut.stops.stiffness_n_per_m"));
  EXPECT_FALSE(doc.has("gear.nose_gear.strut.linear.stiffness_n_per_m"));
  EXPECT_FALSE(doc.has("gear.no_such_gear.unsprung_mass_kg"));

  doc.set("gear.nose_gear.strut.friction.breakaway_n", 700.0);
  doc.set("gear.nose_gear.tyre.force_n_of_deflection_m", "5.5e5*d + 3.0e6*d^2");
  doc.set("mass.g_m_per_s2", 9.80665);
  const Case c = doc.load();
  EXPECT_EQ(c.gears[0].strut.friction()->parameters().breakaway_N, 700.0);
  // P(d) = 5.5e5 d + 3e6 d² at d = 0.01: 5500 + 300 N.
  EXPECT_NEAR(c.gears[0].tyre.force_N(0.01, 0.0), 5800.0, 1e-9);
  EXPECT_EQ(c.mass.gravity_m_per_s2, 9.80665);
}

TEST(CaseDocument, SameAsGearMustBeUnsharedBeforeItDiffers) {
  auto doc = CaseDocument::read(shipped("yf16"));
  const std::string err =
      error_of([&] { doc.set("gear.right_main.strut.orifice.orifice_area_compression_m2", 1.5e-5); });
  EXPECT_THAT(err, HasSubstr("yf16/case.toml"));
  EXPECT_THAT(err, HasSubstr("gear.right_main.strut.orifice.orifice_area_compression_m2"));
  EXPECT_THAT(err, HasSubstr("unshare_gear(\"right_main\")"));
  EXPECT_FALSE(doc.unshare_gear("left_main"));  // not a copy
  EXPECT_TRUE(doc.unshare_gear("right_main"));
  EXPECT_FALSE(doc.has("gear.right_main.same_as"));
  EXPECT_EQ(doc.get_string("gear.right_main.point"), "right_main");
  doc.set("gear.right_main.strut.orifice.orifice_area_compression_m2", 1.5e-5);
  EXPECT_EQ(doc.get_number("gear.left_main.strut.orifice.orifice_area_compression_m2"), 2.4e-5);

  const Case c = doc.load();
  ASSERT_EQ(c.gears[2].point, "right_main");
  const auto& left = c.gears[1];
  const auto& right = c.gears[2];
  // Compression at 0.1 m/s: the orifice force scales as 1/A_o², so (2.4/1.5)² = 2.56 times the
  // left one; the gas spring (same in both) cancels in the difference taken at zero rate.
  const double s = 0.05, v = 0.1;
  const double left_orifice = left.strut.force_N(s, v) - left.strut.force_N(s, 0.0);
  const double right_orifice = right.strut.force_N(s, v) - right.strut.force_N(s, 0.0);
  EXPECT_NEAR(right_orifice / left_orifice, 2.56, 1e-9);
  EXPECT_EQ(right.strut.force_N(s, 0.0), left.strut.force_N(s, 0.0));
  EXPECT_EQ(right.unsprung_mass_kg, left.unsprung_mass_kg);
  EXPECT_THAT(error_of([&] { doc.unshare_gear("tail"); }), HasSubstr("no [[gear]] with point = \"tail\""));
}

TEST(CaseDocument, MissingTablesNeedCreate) {
  auto doc = CaseDocument::read(shipped("yf16_linear"));
  const std::string err = error_of([&] { doc.set("gear.left_main.strut.friction.breakaway_n", 1500.0); });
  EXPECT_THAT(err, HasSubstr("yf16_linear/case.toml: set 'gear.left_main.strut.friction.breakaway_n'"));
  EXPECT_THAT(err, HasSubstr("no key 'friction' in gear.left_main.strut"));
  EXPECT_THAT(err, HasSubstr("create = true"));
  // A typo gets a suggestion; a failed edit leaves the document unchanged.
  EXPECT_THAT(error_of([&] { doc.set("gear.left_main.strt.linear.stiffness_n_per_m", 1.0); }),
              HasSubstr("did you mean 'strut'?"));
  EXPECT_THAT(error_of([&] { doc.set("gear.left_man.unsprung_mass_kg", 1.0); }),
              HasSubstr("did you mean 'left_main'?"));
  EXPECT_THAT(error_of([&] { doc.set("gear.left_main.strut", 1.0); }), HasSubstr("is a table"));
  EXPECT_THAT(error_of([&] { doc.set("gear.left_main.strut.x[0]", 1.0); }), HasSubstr("1-based"));
  EXPECT_THAT(error_of([&] { (void)doc.get_number("gear.left_main.tyre.tension"); }),
              HasSubstr("expected a number, got the boolean true"));

  doc.set("gear.left_main.strut.friction.breakaway_n", 1500.0, true);
  doc.set("gear.left_main.strut.friction.sliding_n", 1000.0);
  const Case c = doc.load();
  ASSERT_TRUE(c.gears[1].strut.friction().has_value());
  EXPECT_EQ(c.gears[1].strut.friction()->parameters().sliding_N, 1000.0);
  EXPECT_FALSE(c.gears[1].is_linear());
  // The same_as copy follows (it was not unshared).
  EXPECT_TRUE(c.gears[2].strut.friction().has_value());
  EXPECT_FALSE(c.gears[0].strut.friction().has_value());
}

TEST(CaseDocument, RemoveAndReplaceALaw) {
  auto doc = CaseDocument::read(shipped("yf16_linear"));
  // Tyre stiffening: swap the linear tyre law for a polynomial.
  EXPECT_TRUE(doc.remove("gear.nose_gear.tyre.stiffness_n_per_m"));
  EXPECT_FALSE(doc.remove("gear.nose_gear.tyre.stiffness_n_per_m"));
  EXPECT_FALSE(doc.remove("gear.nose_gear.strut.friction.breakaway_n"));  // no such table
  doc.set("gear.nose_gear.tyre.force_n_of_deflection_m", "6.0e5*d + 2.0e6*d^2");
  // Orifice damping in place of the strut's linear damper (the whole table goes).
  EXPECT_TRUE(doc.remove("gear.nose_gear.strut.linear.damping_n_s_per_m"));
  const Case c = doc.load();
  // P = 6e5 d + 2e6 d² at 0.02 m: 12000 + 800 N.
  EXPECT_NEAR(c.gears[0].tyre.force_N(0.02, 0.0), 12800.0, 1e-9);
  EXPECT_EQ(c.gears[0].strut.force_N(0.1, 1.0), c.gears[0].strut.force_N(0.1, 0.0));  // undamped
  EXPECT_THAT(error_of([&] { doc.remove("gear.right_main.tyre.damping_n_s_per_m"); }), HasSubstr("same_as"));
}

TEST(CaseDocument, LoadErrorsNameTheOriginalFileKeyAndLine) {
  auto doc = CaseDocument::read(shipped("yf16"));
  doc.set("mass.mass_kg", -3.0);
  const std::string err = error_of([&] { (void)doc.load(); });
  EXPECT_THAT(err, HasSubstr(shipped("yf16").string()));
  EXPECT_THAT(err, HasSubstr("mass.mass_kg: expected a positive number, got -3"));

  // A key that came from the file keeps its line: drop sliding_n of the left main gear, and the
  // loader reports the missing key at the line of that gear's [gear.strut.friction] table.
  auto doc2 = CaseDocument::read(shipped("yf16"));
  ASSERT_TRUE(doc2.remove("gear.left_main.strut.friction.sliding_n"));
  const std::string text = read_text(shipped("yf16"));
  const auto first = text.find("[gear.strut.friction]");
  const auto second = text.find("[gear.strut.friction]", first + 1);
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(second), '\n');
  const std::string err2 = error_of([&] { (void)doc2.load(); });
  EXPECT_THAT(err2, HasSubstr("case.toml:" + std::to_string(line) + ": gear[2].strut.friction.sliding_n: missing"));
}

TEST(CaseDocument, CopiesAreIndependent) {
  const auto base = CaseDocument::read(shipped("yf16"));
  auto a = base;
  a.set("mass.x_cg_m", 9.1);
  EXPECT_EQ(base.get_number("mass.x_cg_m"), 9.0);
  EXPECT_EQ(a.load().mass.x_cg_m, 9.1);
  EXPECT_EQ(base.load().mass.x_cg_m, 9.0);
}

TEST(CaseDocument, ReadErrors) {
  EXPECT_THAT(error_of([] { (void)CaseDocument::read("/nonexistent/case.toml"); }),
              HasSubstr("/nonexistent/case.toml: case file not found"));
  TempDir dir;
  const fs::path bad = dir.write("bad.toml", "[case]\nname = \n");
  EXPECT_THAT(error_of([&] { (void)CaseDocument::read(bad); }), HasSubstr("bad.toml:2: TOML syntax error"));
}

// ---------------------------------------------------------------------------------------------
// [[extra_mode]]

TEST(ExtraMode, AppendedAfterTheSubsetAndInTheStiffnessReconstruction) {
  // yf16 reduced to its S modes (suspended GVT modes on the Table 2 suspension) plus one mode.
  auto doc = CaseDocument::read(shipped("yf16"));
  doc.set("modes.symmetry", "S");
  ExtraMode x;
  x.name = "X1";
  x.description = "missing wing mode";
  x.symmetry = "S";
  x.freq_hz = 9.3;
  x.gen_mass_kg = 120.0;
  x.damping_pct_crit = 2.0;
  x.shape = {{"left_wingtip", 1.0}, {"right_wingtip", 1.0}, {"left_main", 0.05}, {"right_main", 0.05}};
  doc.add_extra_mode(x);
  EXPECT_THAT(error_of([&] { doc.add_extra_mode(x); }), HasSubstr("an extra mode of that name exists"));
  EXPECT_EQ(doc.get_number("extra_mode.X1.freq_hz"), 9.3);

  const Case c = doc.load();
  const auto& m = c.modal;
  ASSERT_EQ(m.num_modes(), 6);  // RB1, RB2, S1, S2, S3 (symmetry = "S"), then X1
  EXPECT_EQ(m.modes()[0].name, "RB1");
  EXPECT_EQ(m.modes()[4].name, "S3");
  EXPECT_EQ(m.modes()[5].name, "X1");
  EXPECT_EQ(m.modes()[5].freq_hz, 9.3);
  EXPECT_EQ(m.modes()[5].damping_ratio, 0.02);
  EXPECT_EQ(m.shape_at(m.point_index("left_wingtip"))(5), 1.0);
  EXPECT_EQ(m.shape_at(m.point_index("cockpit"))(5), 0.0);  // not listed: 0
  // Eq. 8 for the new mode: K_xx = ω² M − Σ_p c_p φ_p², K_ix = −Σ_p c_p φ_pi φ_px over the
  // suspension points (Freymann Table 2: nose 1.34e5, left 1.56e5, right 1.50e5 N/m).
  const double w = 2.0 * std::numbers::pi * 9.3;
  const std::vector<std::pair<std::string, double>> susp = {
      {"nose_gear", 1.34e5}, {"left_main", 1.56e5}, {"right_main", 1.50e5}};
  double kxx = w * w * 120.0;
  for (const auto& [p, k] : susp) kxx -= k * std::pow(m.shape_at(m.point_index(p))(5), 2);
  EXPECT_NEAR(m.stiffness()(5, 5), kxx, 1e-9 * kxx);
  for (int i = 0; i < 5; ++i) {
    double kix = 0.0;
    for (const auto& [p, k] : susp) kix -= k * m.shape_at(m.point_index(p))(i) * m.shape_at(m.point_index(p))(5);
    EXPECT_NEAR(m.stiffness()(i, 5), kix, 1e-9 * kxx) << i;
    EXPECT_EQ(m.stiffness()(i, 5), m.stiffness()(5, i));
  }
  // Written and read back as a case file: the same model.
  TempDir dir;
  doc.write(dir.path() / "x.toml");
  expect_same_case(c, load_case(dir.path() / "x.toml"));
  EXPECT_THAT(read_text(dir.path() / "x.toml"), HasSubstr("[[extra_mode]]"));
}

TEST(ExtraMode, LoaderChecks) {
  TempDir dir;
  const auto doc = CaseDocument::read(shipped("yf16"));
  const fs::path p = dir.path() / "case.toml";
  doc.write(p);
  const std::string text = read_text(p);
  const auto with = [&](const std::string& extra) { return dir.write("e.toml", text + "\n" + extra); };
  // One more mode: 11, the extra one last.
  const Case c =
      load_case(with("[[extra_mode]]\nname = 'X1'\nfreq_hz = 20.0\ngen_mass_kg = 50\n"
                     "damping_pct_crit = 1.5\nshape = { tail = 1.0 }\n"));
  ASSERT_EQ(c.modal.num_modes(), 11);
  EXPECT_EQ(c.modal.modes().back().name, "X1");
  EXPECT_EQ(c.modal.modes().back().freq_hz, 20.0);
  EXPECT_THAT(error_of([&] {
                (void)load_case(
                    with("[[extra_mode]]\nname = 'S1'\nfreq_hz = 20.0\ngen_mass_kg = 50\n"
                         "damping_pct_crit = 1.5\nshape = { tail = 1.0 }\n"));
              }),
              HasSubstr("extra_mode[1].name: mode name 'S1' is already used"));
  EXPECT_THAT(error_of([&] {
                (void)load_case(
                    with("[[extra_mode]]\nname = 'X1'\nfreq_hz = 20.0\ngen_mass_kg = 50\n"
                         "damping_pct_crit = 1.5\nshape = { tial = 1.0 }\n"));
              }),
              HasSubstr("extra_mode[1].shape.tial: unknown point 'tial'"));
  EXPECT_THAT(error_of([&] {
                (void)load_case(
                    with("[[extra_mode]]\nname = 'X1'\nfreq_hz = 20.0\ngen_mass_kg = 0\n"
                         "damping_pct_crit = 1.5\nshape = { tail = 1.0 }\n"));
              }),
              HasSubstr("extra_mode[1].gen_mass_kg: expected a positive number, got 0"));
  EXPECT_THAT(error_of([&] {
                (void)load_case(
                    with("[[extra_mode]]\nname = 'X1'\nfreq_hz = 20.0\ngen_mass_kg = 5\n"
                         "damping_pct_crit = 1.5\n"));
              }),
              HasSubstr("extra_mode[1].shape: missing required key"));
  EXPECT_THAT(error_of([&] { (void)load_case(with("[[extra_mode]]\nname = 'X1'\nfrq_hz = 20.0\n")); }),
              HasSubstr("unknown key 'frq_hz' (did you mean 'freq_hz'?)"));
}

// ---------------------------------------------------------------------------------------------
// Tyre tension.

TEST(TyreTension, BilateralTyreIsItsTangentLawBelowContact) {
  const auto poly = std::make_shared<const gear::PolynomialTyreSpring>(std::vector<double>{0.0, 9.0e5, 4.0e6});
  const gear::TyreLaw one_sided(poly, 800.0);
  const gear::TyreLaw bilateral(poly, 800.0, true);
  EXPECT_FALSE(one_sided.tension());
  EXPECT_TRUE(one_sided.lifts_off());
  EXPECT_FALSE(bilateral.lifts_off());
  // Above contact both are P(d) + c ḋ while that is positive; at d = 0.01, ḋ = 0.2:
  // 9000 + 400 + 160 N.
  EXPECT_NEAR(bilateral.force_N(0.01, 0.2), 9560.0, 1e-9);
  EXPECT_EQ(one_sided.force_N(0.01, 0.2), bilateral.force_N(0.01, 0.2));
  // Below contact the bilateral tyre continues as P(0) + P'(0) d + c ḋ = 9e5 d + 800 ḋ; the
  // one-sided one is off the ground.
  EXPECT_NEAR(bilateral.force_N(-0.01, 0.1), -9000.0 + 80.0, 1e-9);
  EXPECT_EQ(one_sided.force_N(-0.01, 0.1), 0.0);
  // The damper pulls too: at d = 0.001 moving out fast, P + c ḋ = 904 − 8000 < 0.
  EXPECT_NEAR(bilateral.force_N(0.001, -10.0), 904.0 - 8000.0, 1e-9);
  EXPECT_EQ(one_sided.force_N(0.001, -10.0), 0.0);
  EXPECT_EQ(bilateral.tangent(-0.02, 0.0).stiffness_N_per_m, 9.0e5);
  EXPECT_EQ(bilateral.tangent(-0.02, 0.0).damping_N_s_per_m, 800.0);
  EXPECT_EQ(one_sided.tangent(-0.02, 0.0).stiffness_N_per_m, 0.0);
  EXPECT_NEAR(bilateral.elastic_force_N(-0.01), -9000.0, 1e-9);
  EXPECT_EQ(one_sided.elastic_force_N(-0.01), 0.0);
}

TEST(TyreTension, DescribingFunctionOfALinearBilateralTyreIsExact) {
  // k d + c ḋ for every d: the first harmonic at any amplitude is (k, c) itself. The one-sided
  // tyre at an amplitude of twice its static deflection spends part of the cycle off the
  // ground, so its equivalent stiffness is well below k (Olsen-type lift-off).
  const double k = 1.079e6, c = 800.0, d0 = 0.0205, w = 2.0 * std::numbers::pi * 8.0;
  const auto lin = std::make_shared<const gear::PolynomialTyreSpring>(std::vector<double>{0.0, k});
  const gear::TyreLaw bilateral(lin, c, true), one_sided(lin, c);
  const auto df = bilateral.describing_function(d0, 2.0 * d0, w);
  // Quadrature of the first harmonic (512 points) of a smooth law: to 1e-9 relative.
  EXPECT_NEAR(df.stiffness_N_per_m, k, 1e-9 * k);
  EXPECT_NEAR(df.damping_N_s_per_m, c, 1e-9 * c);
  EXPECT_LT(one_sided.describing_function(d0, 2.0 * d0, w).stiffness_N_per_m, 0.9 * k);
}

TEST(TyreTension, LoaderReadsTensionAndFootprint) {
  auto doc = CaseDocument::read(shipped("yf16"));
  doc.set("gear.nose_gear.tyre.tension", true);
  doc.set("gear.nose_gear.tyre.footprint_length_m", 0.25);
  const Case c = doc.load();
  EXPECT_TRUE(c.gears[0].tyre.tension());
  EXPECT_FALSE(c.gears[1].tyre.tension());  // default
  EXPECT_EQ(c.gears[0].footprint_length_m, 0.25);
  EXPECT_EQ(c.gears[1].footprint_length_m, 0.0);  // default: point contact
  const solvers::Aircraft aircraft(c);
  EXPECT_EQ(solvers::gear_contact_lengths_m(aircraft), (std::vector<double>{0.25, 0.0, 0.0}));

  doc.set("gear.nose_gear.tyre.tension", "yes");
  EXPECT_THAT(
      error_of([&] { (void)doc.load(); }),
      HasSubstr(
          "gear[1].tyre.tension: expected true (a bilateral tyre, no lift-off) or false, got the string \"yes\""));
  doc.set("gear.nose_gear.tyre.tension", false);
  doc.set("gear.nose_gear.tyre.footprint_length_m", -0.1);
  EXPECT_THAT(error_of([&] { (void)doc.load(); }),
              HasSubstr("gear[1].tyre.footprint_length_m: expected a non-negative number, got -0.1"));
}

// ---------------------------------------------------------------------------------------------
// Shipped baselines.

TEST(ShippedBaselines, StaticLoadsAreTheThreePointBalance) {
  for (const char* name : {"yf16_linear", "yf16_symmetric"}) {
    const solvers::Aircraft aircraft(testing_support::load_shipped(name));
    const auto st = solvers::solve_static_equilibrium(aircraft);
    const auto balance = solvers::rigid_body_gear_loads(aircraft);
    ASSERT_EQ(st.gears.size(), 3u);
    // As tests/test_static_equilibrium.cpp: nose 11.07 kN, each main 22.15 kN, to 0.1 % (the
    // mass properties are quoted to 6 digits against the modal data).
    const double expected[3] = {11074.0, 22148.0, 22148.0};
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(st.gears[i].tyre_force_N, expected[i], 1e-3 * expected[i]) << name << " " << i;
      EXPECT_NEAR(st.gears[i].tyre_force_N, balance[i], 1e-3 * balance[i]) << name << " " << i;
    }
    EXPECT_LT(st.residual_N, 1e-6) << name;
  }
}

TEST(ShippedBaselines, SymmetricCaseHasTheSymmetricModesOnly) {
  const Case c = testing_support::load_shipped("yf16_symmetric");
  std::vector<std::string> names;
  for (const auto& m : c.modal.modes()) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"heave", "pitch", "S1", "S2", "S3"}));
  // Every kept shape is symmetric: equal at the mirror points. The free-free shapes come from
  // the 7-digit yf16 shape table, so they are mirror images to ~1e-7 of their unit scale.
  const auto& m = c.modal;
  for (int k = 0; k < m.num_modes(); ++k) {
    EXPECT_NEAR(m.shape_at(m.point_index("left_main"))(k), m.shape_at(m.point_index("right_main"))(k), 1e-6) << k;
    EXPECT_NEAR(m.shape_at(m.point_index("left_wingtip"))(k), m.shape_at(m.point_index("right_wingtip"))(k), 1e-6) << k;
  }
  const solvers::Aircraft aircraft(c);
  EXPECT_EQ(aircraft.num_rigid_body_modes(), 2);  // heave and pitch; roll is antisymmetric
  EXPECT_LT(aircraft.heave_fit_residual_m(), 1e-6);
  // Its gears are those of yf16, the right main the same as the left.
  const Case full = testing_support::load_shipped("yf16");
  for (size_t g = 0; g < 3; ++g) expect_same_gear(c.gears[g], full.gears[g]);
}

TEST(ShippedBaselines, SymmetricCaseFreeFreeModesReproduceFreymannTable1OnTheSuspension) {
  // The ten free-free modes of yf16_symmetric/modes.csv put back on the GVT suspension
  // (Table 2) must have the suspended frequencies of Table 1 (../yf16/modes.csv): the
  // eigenvalues of K_ff + Phi_L^T c_S Phi_L with respect to M. An independent check of the
  // derivation (derive.py) and of the tables it wrote.
  auto doc = CaseDocument::read(shipped("yf16_symmetric"));
  ASSERT_TRUE(doc.remove("modes.symmetry"));
  const Case c = doc.load();
  ASSERT_EQ(c.modal.num_modes(), 10);
  const auto& m = c.modal;
  const Case yf16 = testing_support::load_shipped("yf16");
  ASSERT_EQ(yf16.modal.num_points(), m.num_points());  // the same points.csv, the same order
  // No suspension in this case: its K is the free-free diag(w_ff^2 M). On the suspension:
  // K_s = K_ff + Phi^T c_S Phi.
  const Eigen::MatrixXd phi = m.data().shapes;
  const Eigen::MatrixXd ks = m.stiffness() + phi.transpose() * yf16.modal.suspension_at_points().asDiagonal() * phi;
  const Eigen::VectorXd minv_sqrt = m.generalized_mass().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd a = minv_sqrt.asDiagonal() * ks * minv_sqrt.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (a + a.transpose()));
  std::vector<double> f;
  for (int k = 0; k < 10; ++k) f.push_back(std::sqrt(std::max(es.eigenvalues()(k), 0.0)) / (2.0 * std::numbers::pi));
  std::vector<double> table1;
  for (const auto& mode : yf16.modal.modes()) table1.push_back(mode.freq_hz);
  std::sort(table1.begin(), table1.end());
  // Table 1 is quoted to 3-4 digits and the shapes to 7: 1e-5 relative (1e-4 Hz on 12 Hz).
  for (size_t k = 0; k < 10; ++k) EXPECT_NEAR(f[k], table1[k], 1e-5 * table1[k]) << k;
}

TEST(ShippedBaselines, LinearCaseIsTheLinearizedYf16) {
  const solvers::Aircraft lin(testing_support::load_shipped("yf16_linear"));
  const solvers::Aircraft nonlin(testing_support::load_shipped("yf16"));
  for (const auto& g : lin.gears()) {
    EXPECT_TRUE(g.is_linear()) << g.point;
    EXPECT_TRUE(g.tyre.tension()) << g.point;
    EXPECT_FALSE(g.strut.friction().has_value()) << g.point;
  }
  EXPECT_FALSE(solvers::has_nonlinear_gear(lin, solvers::Configuration::unlocked));
  const auto st_lin = solvers::solve_static_equilibrium(lin);
  const auto st = solvers::solve_static_equilibrium(nonlin);
  const auto a = solvers::linearize_gears(lin, st_lin);
  const auto b = solvers::linearize_gears(nonlin, st);
  for (size_t g = 0; g < 3; ++g) {
    // The case quotes its numbers to 10 digits, from the three-point loads of the stated mass;
    // the solver's loads carry the modal model's own mass, equal to 1e-5 (see the balance
    // test): strokes agree to 1e-6 m, the linear coefficients to 1e-5 relative.
    EXPECT_NEAR(st_lin.gears[g].stroke_m, st.gears[g].stroke_m, 1e-6) << g;
    EXPECT_NEAR(a[g].strut_stiffness_N_per_m, b[g].strut_stiffness_N_per_m, 1e-5 * b[g].strut_stiffness_N_per_m) << g;
    EXPECT_NEAR(a[g].strut_damping_N_s_per_m, b[g].strut_damping_N_s_per_m, 1e-5 * b[g].strut_damping_N_s_per_m) << g;
    EXPECT_NEAR(a[g].tyre_stiffness_N_per_m, b[g].tyre_stiffness_N_per_m, 1e-5 * b[g].tyre_stiffness_N_per_m) << g;
    EXPECT_EQ(a[g].tyre_damping_N_s_per_m, b[g].tyre_damping_N_s_per_m) << g;
  }
}

TEST(ShippedBaselines, LinearCaseNeverSwitchesToHarmonicBalance) {
  // A bilateral tyre cannot lift off: at a shaker amplitude whose linear tyre force exceeds the
  // static load, "auto" keeps the linear (pole-residue) answer for yf16_linear.
  const solvers::Aircraft lin(testing_support::load_shipped("yf16_linear"));
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 0.2;
  s.freq_hz = solvers::frequency_grid(1.0, 20.0, 1.0);
  const auto st = solvers::solve_static_equilibrium(lin);
  const auto sys = solvers::assemble_linear_system(lin, solvers::linearize_gears(lin, st), s.configuration);
  EXPECT_FALSE(solvers::linear_response_lifts_off(lin, st, sys, s));
  // The same gears with one-sided tyres do lift off at this amplitude (the check is live).
  auto doc = CaseDocument::read(shipped("yf16_linear"));
  doc.set("gear.nose_gear.tyre.tension", false);
  doc.set("gear.left_main.tyre.tension", false);
  const solvers::Aircraft one_sided(doc.load());
  // Its static state is that of yf16_linear (the laws agree where the tyres are compressed).
  // (solve_static_equilibrium itself does not converge for these one-sided linear tyres: its
  // heave-only starting point lifts the main tyres off; see the report of this change.)
  const auto sys1 =
      solvers::assemble_linear_system(one_sided, solvers::linearize_gears(one_sided, st), s.configuration);
  EXPECT_TRUE(solvers::linear_response_lifts_off(one_sided, st, sys1, s));
}

}  // namespace
