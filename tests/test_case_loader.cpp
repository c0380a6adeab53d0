// The TOML case loader: the shipped cases load with the values of their source tables, and every
// class of bad input gives a CaseError naming the file, the line and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cases/case.hpp"

namespace {

namespace fs = std::filesystem;
using taxi::cases::Case;
using taxi::cases::CaseError;
using taxi::cases::load_case;
using testing::HasSubstr;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("taxi_case_loader_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) +
            "_" + (info ? std::string(info->name()) : std::string("x")));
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
    std::ofstream(p) << text;
    return p;
  }

 private:
  fs::path dir_;
};

// The error message of loading `path`, or a test failure if it loads or throws something else.
std::string error_of(const fs::path& path) {
  try {
    (void)load_case(path);
  } catch (const CaseError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected CaseError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected CaseError, but " << path << " loaded";
  return {};
}

// ---------------------------------------------------------------------------------------------
// A small case written both inline and as CSV: 3 modes, 2 gear points + 1 response point,
// suspension, a full gear and a same_as gear.

const std::string kHead = R"([case]
name = "mini"
description = "test case"
)";

const std::string kModesInline = R"(
[modes]
table = [
  { name = "heave", description = "rigid heave", symmetry = "S", freq_hz = 0.0, gen_mass_kg = 100.0, damping_pct_crit = 0.0 },
  { name = "bend", description = "wing bending", symmetry = "S", freq_hz = 5.0, gen_mass_kg = 20.0, damping_pct_crit = 2.0 },
  { name = "roll", description = "rigid roll", symmetry = "A", freq_hz = 1.5, gen_mass_kg = 10.0, damping_pct_crit = 0.0 },
]
)";
const std::string kModesFile = "\n[modes]\nfile = \"modes.csv\"\n";
const std::string kModesCsv =
    "mode,description,symmetry,freq_hz,gen_mass_kg,damping_pct_crit\n"
    "heave,rigid heave,S,0.0,100.0,0.0\n"
    "bend,wing bending,S,5.0,20.0,2.0\n"
    "roll,rigid roll,A,1.5,10.0,0.0\n";

const std::string kPointsInline = R"(
[points]
table = [
  { name = "left", x_m = 0.0, y_m = -1.0, z_m = 0.0, role = "gear" },
  { name = "right", x_m = 0.0, y_m = 1.0, z_m = 0.0, role = "gear" },
  { name = "tip", x_m = 2.0, y_m = 0.0, z_m = 0.5, role = "response" },
]
)";
const std::string kPointsFile = "\n[points]\nfile = \"points.csv\"\n";
const std::string kPointsCsv =
    "point,x_m,y_m,z_m,role\n"
    "left,0.0,-1.0,0.0,gear\n"
    "right,0.0,1.0,0.0,gear\n"
    "tip,2.0,0.0,0.5,response\n";

const std::string kShapesInline = R"(
[mode_shapes]
rows = { left = [1.0, 0.5, -1.0], right = [1.0, 0.5, 1.0], tip = [1.0, -2.0, 0.0] }
)";
const std::string kShapesFile = "\n[mode_shapes]\nfile = \"mode_shapes.csv\"\n";
// Columns and rows deliberately in another order than the mode and point tables.
const std::string kShapesCsv =
    "point,roll,heave,bend\n"
    "left,-1.0,1.0,0.5\n"
    "tip,0.0,1.0,-2.0\n"
    "right,1.0,1.0,0.5\n";

const std::string kSuspensionInline = R"(
[suspension]
stiffness_n_per_m = { left = 2.0e4, right = 1.0e4 }
)";
const std::string kSuspensionFile = "\n[suspension]\nfile = \"suspension.csv\"\n";
const std::string kSuspensionCsv = "point,stiffness_n_per_m\nright,1.0e4\nleft,2.0e4\n";

const std::string kTail = R"(
[mass]
mass_kg = 100.0
x_cg_m = 0.0

[[gear]]
point = "left"
unsprung_mass_kg = 5.0
strut_to_wheel_ratio = 2.0
  [gear.strut]
  stroke_max_m = 0.2
    [gear.strut.gas]
    piston_area_m2 = 0.002
    p0_pa = 1.0e6
    v0_m3 = 5.0e-4
    polytropic_n = 1.1
    [gear.strut.orifice]
    oil_density_kg_m3 = 870.0
    hydraulic_area_m2 = 0.002
    discharge_coefficient = 0.8
    orifice_area_compression_m2 = 1.0e-5
    orifice_area_extension_m2 = 0.5e-5
    [gear.strut.linear]
    preload_n = 10.0
    stiffness_n_per_m = 1.0e3
    damping_n_s_per_m = 50.0
  [gear.tyre]
  force_n_of_deflection_m = "5.0e5*d + 3.0e6*d^2"
  damping_n_s_per_m = 100.0

[[gear]]
point = "right"
same_as = "left"

[outputs]
channels = ["tip.acc_z", "left.strut_stroke"]
)";

struct Variant {
  bool modes_csv = false, points_csv = false, shapes_csv = false, suspension_csv = false;
};

std::string mini_case(Variant v = {}) {
  return kHead + (v.modes_csv ? kModesFile : kModesInline) +
         (v.points_csv ? kPointsFile : kPointsInline) +
         (v.shapes_csv ? kShapesFile : kShapesInline) +
         (v.suspension_csv ? kSuspensionFile : kSuspensionInline) + kTail;
}

constexpr Variant kAllCsv{true, true, true, true};

// A broken copy of the mini case in its own directory.
class BrokenCase : public testing::Test {
 public:
  void SetUp() override { reset(); }
  void reset() {
    text_ = mini_case();
    csv_ = {{"modes.csv", kModesCsv},
            {"points.csv", kPointsCsv},
            {"mode_shapes.csv", kShapesCsv},
            {"suspension.csv", kSuspensionCsv}};
  }
  void use(Variant v) {
    reset();
    text_ = mini_case(v);
  }

  // Replaces the one occurrence of `from` in the case file (or in CSV file `file`).
  void replace(const std::string& from, const std::string& to, const std::string& file = {}) {
    std::string& t = file.empty() ? text_ : csv_.at(file);
    const auto pos = t.find(from);
    ASSERT_NE(pos, std::string::npos) << "'" << from << "' not in " << (file.empty() ? "case" : file);
    ASSERT_EQ(t.find(from, pos + 1), std::string::npos) << "'" << from << "' is not unique";
    t.replace(pos, from.size(), to);
  }
  // Removes the text from `from` (inclusive) up to `to` (exclusive).
  void erase_between(const std::string& from, const std::string& to) {
    const auto b = text_.find(from);
    const auto e = text_.find(to, b);
    ASSERT_NE(b, std::string::npos);
    ASSERT_NE(e, std::string::npos);
    text_.erase(b, e - b);
  }

  [[nodiscard]] fs::path case_path() const { return dir_.path() / "case.toml"; }

  // 1-based line of the first occurrence of `needle` in the case file (or CSV `file`).
  [[nodiscard]] int line_of(const std::string& needle, const std::string& file = {}) const {
    const std::string& t = file.empty() ? text_ : csv_.at(file);
    const auto pos = t.find(needle);
    EXPECT_NE(pos, std::string::npos) << needle;
    if (pos == std::string::npos) return -1;
    return 1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<long>(pos), '\n'));
  }
  // "<dir>/case.toml:<line of needle>: <key>"
  [[nodiscard]] std::string at(const std::string& needle, const std::string& key) const {
    return case_path().string() + ":" + std::to_string(line_of(needle)) + ": " + key;
  }
  // "<dir>/<file>:<line of needle in file>: column <column>"
  [[nodiscard]] std::string at_csv(const std::string& file, const std::string& needle,
                                   const std::string& column) const {
    return (dir_.path() / file).string() + ":" + std::to_string(line_of(needle, file)) +
           ": column " + column;
  }

  void write() const {
    dir_.write("case.toml", text_);
    for (const auto& [name, content] : csv_) dir_.write(name, content);
  }
  std::string error() const {
    write();
    return error_of(case_path());
  }
  Case load() const {
    write();
    return load_case(case_path());
  }

  TempDir dir_;
  std::string text_;
  std::map<std::string, std::string> csv_;
};

// ---------------------------------------------------------------------------------------------
// Shipped cases.

TEST(ShippedCases, BuiltinCasePathIsTheYf16Folder) {
  EXPECT_EQ(taxi::cases::builtin_case_path(), fs::path(TAXI_CASES_DIR "/yf16/case.toml"));
  EXPECT_EQ(taxi::cases::builtin_case_path("oscillator_1dof"),
            fs::path(TAXI_CASES_DIR "/oscillator_1dof/case.toml"));
  try {
    (void)taxi::cases::builtin_case_path("no_such_case");
    ADD_FAILURE() << "no CaseError";
  } catch (const CaseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_case"));
    EXPECT_THAT(e.what(), HasSubstr("yf16"));  // lists what exists
  }
}

TEST(ShippedCases, Yf16LoadsWithTheValuesOfItsSourceTables) {
  const Case c = load_case(taxi::cases::builtin_case_path("yf16"));
  EXPECT_EQ(c.name, "yf16");
  const auto& m = c.modal;
  ASSERT_EQ(m.num_modes(), 10);
  const std::vector<std::string> mode_names = {"RB1", "RB2", "RB3", "S1", "S2",
                                               "S3",  "A1",  "A2",  "A3", "A4"};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(m.modes()[static_cast<size_t>(i)].name, mode_names[static_cast<size_t>(i)]);
  // modes.csv (Freymann Table 1).
  EXPECT_EQ(m.modes()[3].description, "symmetric wing bending");
  EXPECT_EQ(m.modes()[3].symmetry, "S");
  EXPECT_DOUBLE_EQ(m.modes()[3].freq_hz, 4.62);
  EXPECT_DOUBLE_EQ(m.modes()[3].gen_mass_kg, 870.0);
  EXPECT_DOUBLE_EQ(m.modes()[3].damping_ratio, 0.016);
  EXPECT_DOUBLE_EQ(m.modes()[1].freq_hz, 1.41);
  EXPECT_DOUBLE_EQ(m.modes()[1].gen_mass_kg, 4611.0);
  EXPECT_DOUBLE_EQ(m.modes()[1].damping_ratio, 0.0);
  EXPECT_EQ(m.modes()[2].symmetry, "A");
  EXPECT_DOUBLE_EQ(m.modes()[8].gen_mass_kg, 33.2);
  EXPECT_DOUBLE_EQ(m.modes()[8].damping_ratio, 0.019);
  EXPECT_DOUBLE_EQ(m.modes()[9].freq_hz, 16.77);

  // points.csv.
  ASSERT_EQ(m.num_points(), 9);
  const std::vector<std::string> point_names = {"nose_gear", "left_main",    "right_main",
                                                "cg",        "cockpit",      "nose_tip",
                                                "tail",      "left_wingtip", "right_wingtip"};
  for (int i = 0; i < 9; ++i) EXPECT_EQ(m.point(i).name, point_names[static_cast<size_t>(i)]);
  EXPECT_EQ(m.point(0).role, taxi::modal::PointRole::gear);
  EXPECT_EQ(m.point(2).role, taxi::modal::PointRole::gear);
  EXPECT_EQ(m.point(3).role, taxi::modal::PointRole::response);
  EXPECT_DOUBLE_EQ(m.point(1).x_m, 9.8);
  EXPECT_DOUBLE_EQ(m.point(1).y_m, -1.18);
  EXPECT_DOUBLE_EQ(m.point(7).y_m, -4.7);
  EXPECT_DOUBLE_EQ(m.point(6).x_m, 14.6);

  // mode_shapes.csv.
  EXPECT_DOUBLE_EQ(m.shape_at(0)(0), 3.652360e-01);       // nose_gear, RB1
  EXPECT_DOUBLE_EQ(m.shape_at(2)(2), -2.329902e-01);      // right_main, RB3
  EXPECT_DOUBLE_EQ(m.shape_at(8)(9), -2.033043e-02);      // right_wingtip, A4
  EXPECT_DOUBLE_EQ(m.shape_at(4)(5), 8.016453e-01);       // cockpit, S3

  // suspension.csv (Freymann Table 2).
  ASSERT_EQ(m.suspension_at_points().size(), 9);
  EXPECT_DOUBLE_EQ(m.suspension_at_points()(0), 134000.0);
  EXPECT_DOUBLE_EQ(m.suspension_at_points()(1), 156000.0);
  EXPECT_DOUBLE_EQ(m.suspension_at_points()(2), 150000.0);
  EXPECT_DOUBLE_EQ(m.suspension_at_points()(3), 0.0);

  // gear.json "static".
  EXPECT_DOUBLE_EQ(c.mass.mass_kg, 5644.15);
  EXPECT_DOUBLE_EQ(c.mass.x_cg_m, 9.0);
  EXPECT_DOUBLE_EQ(c.mass.y_cg_m, 0.0);
  EXPECT_DOUBLE_EQ(c.mass.gravity_m_per_s2, 9.81);

  // gear.json "gears".
  ASSERT_EQ(c.gears.size(), 3u);
  const auto& nose = c.gears[0];
  const auto& left = c.gears[1];
  const auto& right = c.gears[2];
  EXPECT_EQ(nose.point, "nose_gear");
  EXPECT_EQ(left.point, "left_main");
  EXPECT_EQ(right.point, "right_main");
  EXPECT_DOUBLE_EQ(nose.unsprung_mass_kg, 30.0);
  EXPECT_DOUBLE_EQ(nose.strut_to_wheel_ratio, 1.0);
  EXPECT_DOUBLE_EQ(nose.strut.stroke_max_m(), 0.20);
  EXPECT_DOUBLE_EQ(nose.reference_stroke_rate_m_per_s, 0.05);
  EXPECT_EQ(nose.strut.elements().size(), 2u);  // gas + orifice, no friction yet
  EXPECT_EQ(nose.tyre.coefficients(), (std::vector<double>{5.0e5, 3.0e6}));
  EXPECT_DOUBLE_EQ(nose.tyre.damping_N_s_per_m(), 450.0);
  // Gas force at full extension A p0, orifice force at 1 m/s rho A_h^3 / (2 Cd^2 Ao^2).
  EXPECT_NEAR(nose.strut.force_N(0.0, 0.0), 0.0020 * 2.245e6, 1e-9);
  EXPECT_NEAR(nose.strut.force_N(0.0, 1.0) - nose.strut.force_N(0.0, 0.0),
              870.0 * std::pow(0.0020, 3) / (2.0 * 0.8 * 0.8 * 1.0e-5 * 1.0e-5), 1e-6);
  EXPECT_NEAR(nose.strut.force_N(0.0, -1.0) - nose.strut.force_N(0.0, 0.0),
              -870.0 * std::pow(0.0020, 3) / (2.0 * 0.8 * 0.8 * 0.5e-5 * 0.5e-5), 1e-6);
  // Gas spring at s = 0.1: A p0 (V0 / (V0 - A s))^n.
  EXPECT_NEAR(nose.strut.force_N(0.1, 0.0),
              0.0020 * 2.245e6 * std::pow(5.0e-4 / (5.0e-4 - 0.0020 * 0.1), 1.1), 1e-6);

  EXPECT_DOUBLE_EQ(left.unsprung_mass_kg, 60.0);
  EXPECT_DOUBLE_EQ(left.strut_to_wheel_ratio, 2.5);
  EXPECT_DOUBLE_EQ(left.strut.stroke_max_m(), 0.12);
  EXPECT_NEAR(left.strut.force_N(0.0, 0.0), 0.0050 * 4.36e6, 1e-9);
  EXPECT_NEAR(left.strut.force_N(0.05, 0.0),
              0.0050 * 4.36e6 * std::pow(7.0e-4 / (7.0e-4 - 0.0050 * 0.05), 1.1), 1e-6);
  EXPECT_EQ(left.tyre.coefficients(), (std::vector<double>{9.0e5, 4.0e6}));
  EXPECT_DOUBLE_EQ(left.tyre.damping_N_s_per_m(), 800.0);

  // right_main = left_main (same_as).
  EXPECT_DOUBLE_EQ(right.unsprung_mass_kg, left.unsprung_mass_kg);
  EXPECT_DOUBLE_EQ(right.strut_to_wheel_ratio, left.strut_to_wheel_ratio);
  EXPECT_DOUBLE_EQ(right.reference_stroke_rate_m_per_s, left.reference_stroke_rate_m_per_s);
  EXPECT_DOUBLE_EQ(right.strut.stroke_max_m(), left.strut.stroke_max_m());
  EXPECT_EQ(right.strut.elements().size(), left.strut.elements().size());
  for (double s : {0.0, 0.03, 0.09})
    for (double v : {-0.5, 0.0, 0.7})
      EXPECT_DOUBLE_EQ(right.strut.force_N(s, v), left.strut.force_N(s, v));
  EXPECT_EQ(right.tyre.coefficients(), left.tyre.coefficients());
  EXPECT_DOUBLE_EQ(right.tyre.damping_N_s_per_m(), left.tyre.damping_N_s_per_m());

  EXPECT_TRUE(c.output_channels.empty());  // the default channel set applies
}

// A copy of the yf16 case file whose CSV paths are absolute, with `extra` added to [modes].
fs::path yf16_copy(const TempDir& dir, const std::string& extra) {
  std::string text = read_text(TAXI_CASES_DIR "/yf16/case.toml");
  for (const std::string f : {"modes.csv", "points.csv", "mode_shapes.csv", "suspension.csv"}) {
    const std::string from = "file = \"" + f + "\"";
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << f;
    text.replace(pos, from.size(), "file = \"" TAXI_CASES_DIR "/yf16/" + f + "\"");
  }
  const auto pos = text.find("[modes]\n");
  text.insert(pos + 8, extra + "\n");
  return dir.write("case.toml", text);
}

TEST(ShippedCases, Yf16SymmetricSubset) {
  TempDir dir;
  const Case c = load_case(yf16_copy(dir, "symmetry = \"S\""));
  ASSERT_EQ(c.modal.num_modes(), 5);
  const std::vector<std::string> expect = {"RB1", "RB2", "S1", "S2", "S3"};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(c.modal.modes()[static_cast<size_t>(i)].name, expect[static_cast<size_t>(i)]);
  EXPECT_DOUBLE_EQ(c.modal.shape_at(0)(2), -7.074042e-02);  // nose_gear, S1
  EXPECT_DOUBLE_EQ(c.modal.generalized_mass()(4), 317.0);   // S3
  EXPECT_EQ(c.gears.size(), 3u);
}

TEST(ShippedCases, Yf16UseKeepsModeTableOrder) {
  TempDir dir;
  const Case c = load_case(yf16_copy(dir, "use = [\"S1\", \"A4\", \"RB2\"]"));
  ASSERT_EQ(c.modal.num_modes(), 3);
  EXPECT_EQ(c.modal.modes()[0].name, "RB2");
  EXPECT_EQ(c.modal.modes()[1].name, "S1");
  EXPECT_EQ(c.modal.modes()[2].name, "A4");
  EXPECT_DOUBLE_EQ(c.modal.shape_at(8)(2), -2.033043e-02);  // right_wingtip, A4
}

TEST(ShippedCases, Oscillator1dofLoads) {
  const Case c = load_case(taxi::cases::builtin_case_path("oscillator_1dof"));
  ASSERT_EQ(c.modal.num_modes(), 1);
  ASSERT_EQ(c.modal.num_points(), 1);
  EXPECT_EQ(c.modal.modes()[0].name, "heave");
  EXPECT_DOUBLE_EQ(c.modal.modes()[0].freq_hz, 0.0);
  EXPECT_DOUBLE_EQ(c.modal.modes()[0].gen_mass_kg, 1000.0);
  EXPECT_EQ(c.modal.point(0).name, "wheel");
  EXPECT_EQ(c.modal.point(0).role, taxi::modal::PointRole::gear);
  EXPECT_DOUBLE_EQ(c.modal.shape_at(0)(0), 1.0);
  EXPECT_DOUBLE_EQ(c.modal.suspension_at_points()(0), 0.0);
  ASSERT_EQ(c.gears.size(), 1u);
  const double m = 1000.0, f0 = 1.0, zeta = 0.1;
  const double k = m * std::pow(2.0 * std::numbers::pi * f0, 2);
  const double cc = 2.0 * zeta * std::sqrt(k * m);
  ASSERT_EQ(c.gears[0].tyre.coefficients().size(), 1u);
  EXPECT_NEAR(c.gears[0].tyre.coefficients()[0], k, 1e-9 * k);   // 10 significant digits
  EXPECT_NEAR(c.gears[0].tyre.damping_N_s_per_m(), cc, 1e-9 * cc);
  EXPECT_DOUBLE_EQ(c.gears[0].unsprung_mass_kg, 1.0);
  EXPECT_DOUBLE_EQ(c.mass.mass_kg, 1000.0);
  EXPECT_DOUBLE_EQ(c.mass.x_cg_m, c.modal.point(0).x_m);
}

TEST(ShippedCases, Oscillator2dofLoads) {
  const Case c = load_case(taxi::cases::builtin_case_path("oscillator_2dof"));
  ASSERT_EQ(c.modal.num_modes(), 1);
  EXPECT_DOUBLE_EQ(c.modal.modes()[0].gen_mass_kg, 250.0);
  EXPECT_DOUBLE_EQ(c.modal.modes()[0].freq_hz, 0.0);
  ASSERT_EQ(c.gears.size(), 1u);
  const auto& g = c.gears[0];
  EXPECT_DOUBLE_EQ(g.unsprung_mass_kg, 40.0);
  EXPECT_DOUBLE_EQ(g.strut_to_wheel_ratio, 1.0);
  EXPECT_DOUBLE_EQ(g.strut.force_N(0.1, 0.2), 1.6e4 * 0.1 + 1.0e3 * 0.2);
  EXPECT_DOUBLE_EQ(g.strut.force_N(0.0, 0.0), 0.0);
  EXPECT_EQ(g.tyre.coefficients(), std::vector<double>{1.6e5});
  EXPECT_DOUBLE_EQ(g.tyre.damping_N_s_per_m(), 0.0);
  EXPECT_DOUBLE_EQ(c.mass.mass_kg, 250.0);
}

// ---------------------------------------------------------------------------------------------
// The mini case: inline and CSV forms agree.

void expect_same_model(const Case& a, const Case& b) {
  const auto& ma = a.modal;
  const auto& mb = b.modal;
  ASSERT_EQ(ma.num_modes(), mb.num_modes());
  ASSERT_EQ(ma.num_points(), mb.num_points());
  for (int i = 0; i < ma.num_modes(); ++i) {
    const auto& x = ma.modes()[static_cast<size_t>(i)];
    const auto& y = mb.modes()[static_cast<size_t>(i)];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.description, y.description);
    EXPECT_EQ(x.symmetry, y.symmetry);
    EXPECT_EQ(x.freq_hz, y.freq_hz);
    EXPECT_EQ(x.gen_mass_kg, y.gen_mass_kg);
    EXPECT_EQ(x.damping_ratio, y.damping_ratio);
  }
  for (int i = 0; i < ma.num_points(); ++i) {
    EXPECT_EQ(ma.point(i).name, mb.point(i).name);
    EXPECT_EQ(ma.point(i).x_m, mb.point(i).x_m);
    EXPECT_EQ(ma.point(i).y_m, mb.point(i).y_m);
    EXPECT_EQ(ma.point(i).z_m, mb.point(i).z_m);
    EXPECT_EQ(ma.point(i).role, mb.point(i).role);
  }
  EXPECT_EQ(ma.data().shapes, mb.data().shapes);
  EXPECT_EQ(ma.data().suspension_N_per_m, mb.data().suspension_N_per_m);
  EXPECT_EQ(ma.suspension_at_points(), mb.suspension_at_points());
}

TEST_F(BrokenCase, MiniCaseLoadsWithItsValues) {
  const Case c = load();
  EXPECT_EQ(c.name, "mini");
  EXPECT_EQ(c.description, "test case");
  ASSERT_EQ(c.modal.num_modes(), 3);
  EXPECT_DOUBLE_EQ(c.modal.modes()[1].damping_ratio, 0.02);
  EXPECT_DOUBLE_EQ(c.modal.modes()[0].freq_hz, 0.0);  // rigid-body mode: frequency 0 is allowed
  ASSERT_EQ(c.modal.num_points(), 3);
  EXPECT_DOUBLE_EQ(c.modal.point(2).z_m, 0.5);
  EXPECT_DOUBLE_EQ(c.modal.shape_at(2)(1), -2.0);  // tip, bend
  EXPECT_DOUBLE_EQ(c.modal.shape_at(0)(2), -1.0);  // left, roll
  // Suspension in point-table order.
  ASSERT_EQ(c.modal.data().suspension_N_per_m.size(), 2u);
  EXPECT_EQ(c.modal.data().suspension_N_per_m[0].first, "left");
  EXPECT_DOUBLE_EQ(c.modal.data().suspension_N_per_m[0].second, 2.0e4);
  EXPECT_DOUBLE_EQ(c.modal.suspension_at_points()(1), 1.0e4);
  EXPECT_DOUBLE_EQ(c.mass.y_cg_m, 0.0);                 // default
  EXPECT_DOUBLE_EQ(c.mass.gravity_m_per_s2, 9.81);      // default
  ASSERT_EQ(c.gears.size(), 2u);
  EXPECT_EQ(c.gears[1].point, "right");
  EXPECT_DOUBLE_EQ(c.gears[1].strut_to_wheel_ratio, 2.0);
  EXPECT_EQ(c.gears[0].strut.elements().size(), 3u);
  // gas A p0 + linear preload at s = 0, v = 0; linear k s + c v on top.
  EXPECT_NEAR(c.gears[0].strut.force_N(0.0, 0.0), 0.002 * 1.0e6 + 10.0, 1e-9);
  EXPECT_EQ(c.output_channels, (std::vector<std::string>{"tip.acc_z", "left.strut_stroke"}));
}

TEST_F(BrokenCase, EachInlineSectionEqualsItsCsvForm) {
  use(kAllCsv);
  const Case all_csv = load();
  use({});
  expect_same_model(all_csv, load());
  for (int section = 0; section < 4; ++section) {
    SCOPED_TRACE("inline section " + std::to_string(section));
    Variant v = kAllCsv;
    if (section == 0) v.modes_csv = false;
    if (section == 1) v.points_csv = false;
    if (section == 2) v.shapes_csv = false;
    if (section == 3) v.suspension_csv = false;
    use(v);
    expect_same_model(all_csv, load());
  }
}

TEST_F(BrokenCase, CsvWhitespaceAndBlankLinesAreAccepted) {
  use(kAllCsv);
  const Case plain = load();
  csv_["modes.csv"] =
      "\n mode , description , symmetry , freq_hz , gen_mass_kg , damping_pct_crit \n\n"
      "heave, rigid heave ,S,0.0,100.0,0\n   \n"
      "bend,wing bending,S, 5.0 ,20.0,+2.0\r\n"
      "roll,rigid roll,A,1.5,1e1,0.0\n\n";
  expect_same_model(plain, load());
}

TEST_F(BrokenCase, IntegersAreAcceptedForNumbers) {
  replace("unsprung_mass_kg = 5.0", "unsprung_mass_kg = 5");
  replace("mass_kg = 100.0\n", "mass_kg = 100\n");
  const Case c = load();
  EXPECT_DOUBLE_EQ(c.gears[0].unsprung_mass_kg, 5.0);
  EXPECT_DOUBLE_EQ(c.mass.mass_kg, 100.0);
}

// ---------------------------------------------------------------------------------------------
// Bad input, one class per test.

TEST_F(BrokenCase, CaseFileNotFound) {
  const std::string msg = error_of(dir_.path() / "nope.toml");
  EXPECT_THAT(msg, HasSubstr((dir_.path() / "nope.toml").string()));
  EXPECT_THAT(msg, HasSubstr("not found"));
}

TEST_F(BrokenCase, CaseFileIsNotAReadableFile) {
  const std::string msg = error_of(dir_.path());
  EXPECT_THAT(msg, HasSubstr(dir_.path().string()));
  EXPECT_THAT(msg, HasSubstr("directory"));
}

TEST_F(BrokenCase, CsvFileNotFound) {
  use(kAllCsv);
  replace("file = \"points.csv\"", "file = \"absent.csv\"");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr((dir_.path() / "absent.csv").string() + ": file not found"));
  EXPECT_THAT(msg, HasSubstr("points.file"));
  EXPECT_THAT(msg, HasSubstr("case.toml:" + std::to_string(line_of("absent.csv"))));
}

TEST_F(BrokenCase, TomlSyntaxError) {
  replace("x_cg_m = 0.0", "x_cg_m = = 0.0");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(case_path().string() + ":" + std::to_string(line_of("x_cg_m = =")) +
                             ": TOML syntax error"));
}

TEST_F(BrokenCase, TomlSyntaxErrorUnterminatedString) {
  replace("name = \"mini\"", "name = \"mini");
  EXPECT_THAT(error(), HasSubstr(case_path().string() + ":" +
                                 std::to_string(line_of("name = \"mini")) + ": TOML syntax error"));
}

struct Edit {
  std::string from, to;
  std::string line_needle;  // text on the line the error must name
  std::string key;          // key path the error must name
  std::string what;         // further text the message must contain
};

// Applies each edit to a fresh mini case (form `v`) and checks file, line, key and message.
void check_edits(BrokenCase& t, const std::vector<Edit>& edits, Variant v = {}) {
  for (const auto& e : edits) {
    SCOPED_TRACE(e.from + " -> " + e.to);
    t.use(v);
    t.replace(e.from, e.to);
    const std::string msg = t.error();
    EXPECT_THAT(msg, HasSubstr(t.at(e.line_needle, e.key)));
    EXPECT_THAT(msg, HasSubstr(e.what));
  }
}


TEST_F(BrokenCase, UnknownKeysAtEveryLevel) {
  check_edits(*this, {
      {"[mass]", "[masses]", "[masses]", "masses", "unknown key 'masses' (did you mean 'mass'?)"},
      {"description = \"test case\"", "descripton = \"test case\"", "descripton", "case.descripton",
       "allowed keys in case: name, description"},
      {"[modes]\n", "[modes]\nuses = [\"heave\"]\n", "uses", "modes.uses",
       "allowed keys in modes: file, table, use, symmetry"},
      {"gen_mass_kg = 20.0", "gen_mass = 20.0", "gen_mass = 20.0", "modes.table[2].gen_mass",
       "did you mean 'gen_mass_kg'?"},
      {"[points]\n", "[points]\nfiles = \"x.csv\"\n", "files", "points.files", "unknown key"},
      {"role = \"response\"", "rol = \"response\"", "rol =", "points.table[3].rol", "unknown key"},
      {"rows = {", "row = {", "row = {", "mode_shapes.row", "allowed keys in mode_shapes: file, rows"},
      {"stiffness_n_per_m = { left", "stiffness = { left", "stiffness = {", "suspension.stiffness",
       "unknown key"},
      {"x_cg_m = 0.0", "x_cg = 0.0", "x_cg", "mass.x_cg", "did you mean 'x_cg_m'?"},
      {"unsprung_mass_kg = 5.0", "unsprung_mass = 5.0", "unsprung_mass", "gear[1].unsprung_mass",
       "(did you mean 'unsprung_mass_kg'?); allowed keys in gear[1]: point, same_as, "
       "unsprung_mass_kg, strut_to_wheel_ratio, reference_stroke_rate_m_per_s, strut, tyre"},
      {"stroke_max_m = 0.2", "stroke_max = 0.2", "stroke_max", "gear[1].strut.stroke_max",
       "unknown key"},
      {"p0_pa = 1.0e6", "p0 = 1.0e6", "p0 =", "gear[1].strut.gas.p0", "did you mean 'p0_pa'?"},
      {"discharge_coefficient = 0.8", "discharge_coef = 0.8", "discharge_coef",
       "gear[1].strut.orifice.discharge_coef", "unknown key"},
      {"preload_n = 10.0", "preload = 10.0", "preload =", "gear[1].strut.linear.preload",
       "unknown key"},
      {"[gear.strut.orifice]", "[gear.strut.orifce]", "[gear.strut.orifce]", "gear[1].strut.orifce",
       "allowed keys in gear[1].strut: stroke_max_m, gas, orifice, linear"},
      {"damping_n_s_per_m = 100.0", "damping = 100.0", "damping = 100.0", "gear[1].tyre.damping",
       "unknown key"},
      {"channels =", "channel =", "channel =", "outputs.channel", "did you mean 'channels'?"},
      {"same_as = \"left\"", "same_as = \"left\"\nunsprung_mass_kg = 3.0", "unsprung_mass_kg = 3.0",
       "gear[2].unsprung_mass_kg", "no other key is allowed with same_as"},
  });
}

TEST_F(BrokenCase, MissingRequiredKeys) {
  check_edits(*this, {
      {"name = \"mini\"\n", "", "[case]", "case.name", "missing required key, expected a string"},
      {"gen_mass_kg = 100.0, ", "", "name = \"heave\"", "modes.table[1].gen_mass_kg",
       "missing required key, expected a positive number"},
      {", role = \"gear\" },\n  { name = \"right\"", " },\n  { name = \"right\"", "name = \"left\"",
       "points.table[1].role", "missing required key"},
      {"mass_kg = 100.0\n", "", "[mass]", "mass.mass_kg", "missing required key"},
      {"point = \"left\"\n", "", "[[gear]]", "gear[1].point", "missing required key"},
      {"unsprung_mass_kg = 5.0\n", "", "[[gear]]", "gear[1].unsprung_mass_kg",
       "missing required key, expected a positive number"},
      {"  stroke_max_m = 0.2\n", "", "[gear.strut]", "gear[1].strut.stroke_max_m",
       "missing required key"},
      {"v0_m3 = 5.0e-4\n", "", "[gear.strut.gas]", "gear[1].strut.gas.v0_m3",
       "missing required key"},
      {"  force_n_of_deflection_m = \"5.0e5*d + 3.0e6*d^2\"\n", "", "[gear.tyre]", "gear[1].tyre",
       "expected force_n_of_deflection_m"},
      {"  [gear.tyre]\n  force_n_of_deflection_m = \"5.0e5*d + 3.0e6*d^2\"\n  damping_n_s_per_m = 100.0\n",
       "", "[[gear]]", "gear[1].tyre", "missing required key, expected a table [gear[1].tyre]"},
  });
}

TEST_F(BrokenCase, MissingSections) {
  erase_between("[mass]", "[[gear]]");
  std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(case_path().string()));
  EXPECT_THAT(msg, HasSubstr("mass: missing required key, expected a table [mass]"));

  reset();
  erase_between("[[gear]]", "[outputs]");
  msg = error();
  EXPECT_THAT(msg, HasSubstr(case_path().string()));
  EXPECT_THAT(msg, HasSubstr("gear: missing required key"));

  reset();
  erase_between("[mode_shapes]", "[suspension]");
  EXPECT_THAT(error(), HasSubstr("mode_shapes: missing required key"));
}

TEST_F(BrokenCase, FileAndInlineTableTogetherOrNeither) {
  check_edits(*this, {
      {"[modes]\n", "[modes]\nfile = \"modes.csv\"\n", "[modes]", "modes",
       "give either modes.file or modes.table, not both"},
      {"[points]\ntable = [", "[points]\ntablex = [", "tablex", "points.tablex", "unknown key"},
  });
  use({});
  erase_between("table = [\n  { name = \"left\"", "[mode_shapes]");
  EXPECT_THAT(error(), HasSubstr(at("[points]", "points: expected points.file (a CSV file) or "
                                                "points.table (inline)")));
}

TEST_F(BrokenCase, WrongTypes) {
  check_edits(*this, {
      {"unsprung_mass_kg = 5.0", "unsprung_mass_kg = \"5.0\"", "unsprung_mass_kg",
       "gear[1].unsprung_mass_kg", "expected a positive number, got the string \"5.0\""},
      {"name = \"mini\"", "name = 3", "name = 3", "case.name", "expected a string, got 3"},
      {"x_cg_m = 0.0", "x_cg_m = true", "x_cg_m", "mass.x_cg_m",
       "expected a finite number, got the boolean true"},
      {"tip = [1.0, -2.0, 0.0]", "tip = [1.0, \"x\", 0.0]", "tip = [", "mode_shapes.rows.tip[2] (mode bend)",
       "expected a finite number, got the string \"x\""},
      {"channels = [\"tip.acc_z\", \"left.strut_stroke\"]", "channels = \"tip.acc_z\"", "channels",
       "outputs.channels", "expected an array of strings"},
      {"point = \"right\"", "point = [\"right\"]", "point = [", "gear[2].point",
       "expected a string, got an array"},
      {"stiffness_n_per_m = { left = 2.0e4, right = 1.0e4 }", "stiffness_n_per_m = 2.0e4",
       "stiffness_n_per_m = 2.0e4", "suspension.stiffness_n_per_m", "expected a table"},
      {"[case]\nname = \"mini\"\ndescription = \"test case\"\n", "case = \"mini\"\n", "case =",
       "case", "expected a table, got the string \"mini\""},
      {"force_n_of_deflection_m = \"5.0e5*d + 3.0e6*d^2\"", "force_n_of_deflection_m = 5.0e5",
       "force_n_of_deflection_m", "gear[1].tyre.force_n_of_deflection_m", "expected a string"},
  });
}

TEST_F(BrokenCase, NonPositiveValuesWherePositivityIsRequired) {
  check_edits(*this, {
      // The example of the format documentation, to the letter.
      {"unsprung_mass_kg = 5.0", "unsprung_mass_kg = -3", "unsprung_mass_kg",
       "gear[1].unsprung_mass_kg", "gear[1].unsprung_mass_kg: expected a positive number, got -3"},
      {"gen_mass_kg = 20.0", "gen_mass_kg = 0.0", "gen_mass_kg = 0.0",
       "modes.table[2].gen_mass_kg", "expected a positive number, got 0"},
      {"freq_hz = 5.0", "freq_hz = -1.0", "freq_hz = -1.0", "modes.table[2].freq_hz",
       "expected a non-negative number, got -1"},
      {"damping_pct_crit = 2.0", "damping_pct_crit = -1.0", "damping_pct_crit = -1.0",
       "modes.table[2].damping_pct_crit", "expected a non-negative number"},
      {"damping_pct_crit = 2.0", "damping_pct_crit = 150.0", "damping_pct_crit = 150.0",
       "modes.table[2].damping_pct_crit", "0 <= value < 100, got 150"},
      {"mass_kg = 100.0\n", "mass_kg = 0\n", "mass_kg = 0", "mass.mass_kg",
       "expected a positive number, got 0"},
      {"left = 2.0e4", "left = 0.0", "left = 0.0", "suspension.stiffness_n_per_m.left",
       "expected a positive number"},
      {"stroke_max_m = 0.2", "stroke_max_m = 0.0", "stroke_max_m", "gear[1].strut.stroke_max_m",
       "expected a positive number"},
      {"piston_area_m2 = 0.002", "piston_area_m2 = 0", "piston_area_m2",
       "gear[1].strut.gas.piston_area_m2", "expected a positive number, got 0"},
      {"hydraulic_area_m2 = 0.002", "hydraulic_area_m2 = -1e-3", "hydraulic_area_m2",
       "gear[1].strut.orifice.hydraulic_area_m2", "expected a positive number, got -0.001"},
      {"oil_density_kg_m3 = 870.0", "oil_density_kg_m3 = 0.0", "oil_density_kg_m3",
       "gear[1].strut.orifice.oil_density_kg_m3", "expected a positive number"},
      {"discharge_coefficient = 0.8", "discharge_coefficient = 1.2", "discharge_coefficient",
       "gear[1].strut.orifice.discharge_coefficient", "in (0, 1], got 1.2"},
      {"strut_to_wheel_ratio = 2.0", "strut_to_wheel_ratio = -2.0", "strut_to_wheel_ratio",
       "gear[1].strut_to_wheel_ratio", "expected a positive number"},
      {"force_n_of_deflection_m = \"5.0e5*d + 3.0e6*d^2\"", "stiffness_n_per_m = -1.0e5",
       "stiffness_n_per_m = -1.0e5", "gear[1].tyre.stiffness_n_per_m", "expected a positive number"},
      {"damping_n_s_per_m = 100.0", "damping_n_s_per_m = -100.0", "damping_n_s_per_m = -100.0",
       "gear[1].tyre.damping_n_s_per_m", "expected a non-negative number"},
      {"stiffness_n_per_m = 1.0e3\n    damping_n_s_per_m = 50.0",
       "stiffness_n_per_m = 0.0\n    damping_n_s_per_m = 0.0", "[gear.strut.linear]",
       "gear[1].strut.linear", "expected stiffness_n_per_m > 0 or damping_n_s_per_m > 0"},
  });
}

TEST_F(BrokenCase, NanAndInfinityAreRejected) {
  check_edits(*this, {
      {"mass_kg = 100.0\n", "mass_kg = nan\n", "mass_kg = nan", "mass.mass_kg",
       "expected a positive number, got nan"},
      {"x_cg_m = 0.0", "x_cg_m = inf", "x_cg_m", "mass.x_cg_m", "expected a finite number, got inf"},
      {"p0_pa = 1.0e6", "p0_pa = +inf", "p0_pa", "gear[1].strut.gas.p0_pa", "got inf"},
      {"z_m = 0.5", "z_m = -inf", "z_m = -inf", "points.table[3].z_m", "got -inf"},
      {"right = [1.0, 0.5, 1.0]", "right = [1.0, nan, 1.0]", "right = [1.0, nan",
       "mode_shapes.rows.right[2] (mode bend)", "expected a finite number, got nan"},
      {"preload_n = 10.0", "preload_n = nan", "preload_n", "gear[1].strut.linear.preload_n",
       "got nan"},
  });
}

TEST_F(BrokenCase, NanInCsvIsRejected) {
  use(kAllCsv);
  replace("bend,wing bending,S,5.0,20.0,2.0", "bend,wing bending,S,5.0,nan,2.0", "modes.csv");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at_csv("modes.csv", "bend", "gen_mass_kg") +
                             ": expected a finite number, got 'nan'"));
  use(kAllCsv);
  replace("tip,0.0,1.0,-2.0", "tip,0.0,inf,-2.0", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("mode_shapes.csv", "tip", "heave") +
                                 ": expected a finite number, got 'inf'"));
}

TEST_F(BrokenCase, ModeShapeTableLacksOrHasUnknownPointOrMode) {
  // Inline.
  replace(", tip = [1.0, -2.0, 0.0]", "");
  EXPECT_THAT(error(), HasSubstr(at("rows = {", "mode_shapes.rows") +
                                 ": mode-shape table has no row for point 'tip'"));
  reset();
  replace("tip = [", "tipp = [");
  EXPECT_THAT(error(), HasSubstr(at("tipp", "mode_shapes.rows.tipp") +
                                 ": unknown point 'tipp'; points of the point table: left, right, tip"));
  reset();
  replace("tip = [1.0, -2.0, 0.0]", "tip = [1.0, -2.0]");
  EXPECT_THAT(error(), HasSubstr(at("tip = [", "mode_shapes.rows.tip") +
                                 ": expected 3 values (one per mode: heave, bend, roll), got 2"));
  // CSV.
  use(kAllCsv);
  csv_["mode_shapes.csv"] = "point,roll,heave\nleft,-1.0,1.0\ntip,0.0,1.0\nright,1.0,1.0\n";
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "mode_shapes.csv").string() +
                                 ":1: no column for mode 'bend'"));
  use(kAllCsv);
  replace("point,roll,heave,bend", "point,roll,heave,bend,twist", "mode_shapes.csv");
  replace("left,-1.0,1.0,0.5", "left,-1.0,1.0,0.5,0.0", "mode_shapes.csv");
  replace("tip,0.0,1.0,-2.0", "tip,0.0,1.0,-2.0,0.0", "mode_shapes.csv");
  replace("right,1.0,1.0,0.5", "right,1.0,1.0,0.5,0.0", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "mode_shapes.csv").string() +
                                 ":1: column 'twist' is not a mode of the mode table"));
  use(kAllCsv);
  replace("tip,0.0,1.0,-2.0\n", "", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "mode_shapes.csv").string() +
                                 ": mode-shape table has no row for point 'tip'"));
  use(kAllCsv);
  replace("tip,0.0,1.0,-2.0", "top,0.0,1.0,-2.0", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("mode_shapes.csv", "top", "point") +
                                 ": unknown point 'top'"));
  use(kAllCsv);
  replace("point,roll,heave,bend", "pt,roll,heave,bend", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "mode_shapes.csv").string() +
                                 ":1: the first column must be 'point'"));
}

TEST_F(BrokenCase, DuplicateNames) {
  check_edits(*this, {
      {"name = \"tip\"", "name = \"left\"", "name = \"left\", x_m = 2.0", "points.table[3].name",
       "duplicate point name 'left'"},
      {"name = \"roll\"", "name = \"bend\"", "name = \"bend\", description = \"rigid roll\"",
       "modes.table[3].name", "duplicate mode name 'bend'"},
      {"point = \"right\"", "point = \"left\"", "point = \"left\"\nsame_as", "gear[2].point",
       "a second gear at point 'left'"},
      {"right = [1.0, 0.5, 1.0]", "right = [1.0, 0.5, 1.0], left = [1.0, 0.5, 1.0]",
       "rows = {", "", "TOML syntax error"},  // TOML itself forbids a key twice
  });
  use(kAllCsv);
  replace("tip,2.0,0.0,0.5,response", "tip,2.0,0.0,0.5,response\nleft,1.0,0.0,0.0,response",
          "points.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "points.csv").string() +
                                 ":5: column point: duplicate point name 'left' (first at " +
                                 (dir_.path() / "points.csv").string() + ":2)"));
  use(kAllCsv);
  replace("right,1.0,1.0,0.5", "right,1.0,1.0,0.5\nleft,1.0,1.0,0.5", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "mode_shapes.csv").string() +
                                 ":5: column point: second row for point 'left'"));
  use(kAllCsv);
  replace("left,2.0e4", "left,2.0e4\nright,3.0e4", "suspension.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "suspension.csv").string() +
                                 ":4: column point: point 'right' given twice"));
}

TEST_F(BrokenCase, GearPointProblems) {
  check_edits(*this, {
      {"point = \"right\"", "point = \"centre\"", "point = \"centre\"", "gear[2].point",
       "unknown point 'centre'; points of the point table: left, right, tip"},
      {"point = \"right\"", "point = \"tip\"", "point = \"tip\"", "gear[2].point",
       "point 'tip' has role response, expected a point of role gear"},
      {"role = \"response\"", "role = \"gear\"", "name = \"tip\"", "points.table[3].name",
       "point 'tip' has role gear but no [[gear]] entry"},
      {"role = \"response\"", "role = \"wheel\"", "role = \"wheel\"", "points.table[3].role",
       "expected \"gear\" or \"response\", got \"wheel\""},
  });
}

TEST_F(BrokenCase, UnknownChannels) {
  const std::string from = "channels = [\"tip.acc_z\", \"left.strut_stroke\"]";
  check_edits(*this, {
      {from, "channels = [\"tip.accel_z\"]", "channels", "outputs.channels",
       "channel \"tip.accel_z\": unknown quantity 'accel_z' (did you mean 'acc_z'?); quantities: "
       "acc_z, disp_z, axle_acc_z, strut_stroke, tyre_force, strut_force"},
      {from, "channels = [\"nose.acc_z\"]", "channels", "outputs.channels",
       "channel \"nose.acc_z\": unknown point 'nose'"},
      {from, "channels = [\"tip.strut_stroke\"]", "channels", "outputs.channels",
       "quantity 'strut_stroke' exists at gear points only"},
      {from, "channels = [\"tipacc\"]", "channels", "outputs.channels",
       "expected \"point.quantity\", got \"tipacc\""},
      {from, "channels = [\"tip.acc_z\",\n  \"tip.acc_z\"]", "  \"tip.acc_z\"]", "outputs.channels",
       "listed twice"},
  });
}

TEST_F(BrokenCase, SameAsUnknownOrLaterGear) {
  replace("same_as = \"left\"", "same_as = \"centre\"");
  EXPECT_THAT(error(), HasSubstr(at("same_as", "gear[2].same_as") +
                                 ": same_as 'centre' names no earlier gear; earlier gears: left"));
  reset();
  // right (same_as left) first, then left.
  replace("\n[[gear]]\npoint = \"right\"\nsame_as = \"left\"\n", "\n");
  replace("\n[[gear]]\npoint = \"left\"", "\n[[gear]]\npoint = \"right\"\nsame_as = \"left\"\n\n"
                                          "[[gear]]\npoint = \"left\"");
  EXPECT_THAT(error(), HasSubstr(at("same_as", "gear[1].same_as") +
                                 ": same_as 'left' names a later gear (gear[2])"));
}

TEST_F(BrokenCase, ModeSelection) {
  check_edits(*this, {
      {"[modes]\n", "[modes]\nuse = [\"heave\"]\nsymmetry = \"S\"\n", "symmetry = \"S\"\n",
       "modes.symmetry", "give either modes.use or modes.symmetry, not both"},
      {"[modes]\n", "[modes]\nuse = [\"heave\", \"twist\"]\n", "use =", "modes.use",
       "unknown mode 'twist'; modes of the mode table: heave, bend, roll"},
      {"[modes]\n", "[modes]\nuse = [\"heave\", \"heave\"]\n", "use =", "modes.use", "listed twice"},
      {"[modes]\n", "[modes]\nuse = []\n", "use =", "modes.use", "expected a non-empty array"},
      {"[modes]\n", "[modes]\nsymmetry = \"X\"\n", "symmetry = \"X\"", "modes.symmetry",
       "expected \"S\" or \"A\", got \"X\""},
  });
  // Valid selections.
  use({});
  replace("[modes]\n", "[modes]\nuse = [\"roll\", \"heave\"]\n");
  Case c = load();
  ASSERT_EQ(c.modal.num_modes(), 2);
  EXPECT_EQ(c.modal.modes()[0].name, "heave");
  EXPECT_EQ(c.modal.modes()[1].name, "roll");
  EXPECT_DOUBLE_EQ(c.modal.shape_at(0)(1), -1.0);  // left, roll
  use({});
  replace("[modes]\n", "[modes]\nsymmetry = \"A\"\n");
  c = load();
  ASSERT_EQ(c.modal.num_modes(), 1);
  EXPECT_EQ(c.modal.modes()[0].name, "roll");
}

TEST_F(BrokenCase, CsvWrongColumnCountOrNonNumeric) {
  use(kAllCsv);
  replace("bend,wing bending,S,5.0,20.0,2.0", "bend,wing, bending,S,5.0,20.0,2.0", "modes.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "modes.csv").string() +
                                 ":3: expected 6 comma-separated columns as in the header (line 1), got 7"));
  use(kAllCsv);
  replace("roll,rigid roll,A,1.5,10.0,0.0", "roll,rigid roll,A,1.5,heavy,0.0", "modes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("modes.csv", "roll", "gen_mass_kg") +
                                 ": expected a number, got 'heavy'"));
  use(kAllCsv);
  replace("roll,rigid roll,A,1.5,10.0,0.0", "roll,rigid roll,A,1.5 Hz,10.0,0.0", "modes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("modes.csv", "roll", "freq_hz") +
                                 ": expected a number, got '1.5 Hz'"));
  use(kAllCsv);
  replace("right,1.0e4", "right,", "suspension.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("suspension.csv", "right", "stiffness_n_per_m") +
                                 ": expected a number, got ''"));
  // Line numbers count blank lines.
  use(kAllCsv);
  replace("right,0.0,1.0,0.0,gear\n", "\n\nright,0.0,x,0.0,gear\n", "points.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "points.csv").string() + ":5: column y_m"));
  // Header problems.
  use(kAllCsv);
  replace("point,x_m,y_m,z_m,role", "point,x_m,y_m,z_m,rolee", "points.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "points.csv").string() +
                                 ":1: unknown column 'rolee' (did you mean 'role'?)"));
  use(kAllCsv);
  csv_["suspension.csv"] = "point,stiffness_n_per_m\n";
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "suspension.csv").string() +
                                 ":1: no data rows after the header"));
  use(kAllCsv);
  csv_["modes.csv"] = "\n\n";
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "modes.csv").string() + ": empty file"));
}

TEST_F(BrokenCase, CsvValueConstraints) {
  use(kAllCsv);
  replace("bend,wing bending,S,5.0,20.0,2.0", "bend,wing bending,S,5.0,-20.0,2.0", "modes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("modes.csv", "bend", "gen_mass_kg") +
                                 ": expected a positive number, got -20"));
  use(kAllCsv);
  replace("bend,wing bending,S,5.0,20.0,2.0", "bend,wing bending,Q,5.0,20.0,2.0", "modes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("modes.csv", "bend", "symmetry") +
                                 ": expected \"S\", \"A\" or empty, got \"Q\""));
  use(kAllCsv);
  replace("left,2.0e4", "tip,0", "suspension.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("suspension.csv", "tip", "stiffness_n_per_m") +
                                 ": expected a positive number, got 0"));
  use(kAllCsv);
  replace("left,2.0e4", "nose,2.0e4", "suspension.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("suspension.csv", "nose", "point") +
                                 ": unknown point 'nose'"));
}

TEST_F(BrokenCase, GasVolumeMustExceedSweptVolume) {
  // A stroke_max = 0.002 * 0.2 = 4e-4 m^3: equal is not enough.
  check_edits(*this, {
      {"v0_m3 = 5.0e-4", "v0_m3 = 4.0e-4", "v0_m3", "gear[1].strut.gas.v0_m3",
       "expected more than piston_area_m2 * stroke_max_m = 0.002 * 0.2 = 0.0004"},
      {"v0_m3 = 5.0e-4", "v0_m3 = 1.0e-4", "v0_m3", "gear[1].strut.gas.v0_m3", "got 0.0001"},
  });
}

TEST_F(BrokenCase, StrutNeedsAnElement) {
  erase_between("    [gear.strut.gas]", "  [gear.tyre]");
  EXPECT_THAT(error(), HasSubstr(at("[gear.strut]", "gear[1].strut") +
                                 ": expected at least one strut element"));
}

TEST_F(BrokenCase, TyreNeedsExactlyOneLaw) {
  replace("damping_n_s_per_m = 100.0", "damping_n_s_per_m = 100.0\n  stiffness_n_per_m = 1.0e5");
  EXPECT_THAT(error(), HasSubstr(at("stiffness_n_per_m = 1.0e5", "gear[1].tyre") +
                                 ": give either force_n_of_deflection_m or stiffness_n_per_m"));
}

TEST_F(BrokenCase, GearLibraryErrorsAreRethrownWithFileAndKey) {
  // parse_tyre_polynomial rejects the term; TyreLaw rejects a zero linear coefficient. Both throw
  // std::invalid_argument, which must come back as a CaseError naming file, line and key.
  check_edits(*this, {
      {"\"5.0e5*d + 3.0e6*d^2\"", "\"5.0e5*x + 3.0e6*d^2\"", "force_n_of_deflection_m",
       "gear[1].tyre.force_n_of_deflection_m", "tyre polynomial: term '5.0e5*x'"},
      {"\"5.0e5*d + 3.0e6*d^2\"", "\"3.0e6*d^2\"", "[gear.tyre]", "gear[1].tyre",
       "linear coefficient"},
  });
}

TEST_F(BrokenCase, WrongArrayShapes) {
  check_edits(*this, {
      {"table = [\n  { name = \"heave\"", "table = [\n  \"heave\",\n  { name = \"heave\"", "table = [",
       "modes.table", "expected an array of inline tables"},
  });
  use({});
  erase_between("  { name = \"left\"", "]\n\n[mode_shapes]");
  EXPECT_THAT(error(), HasSubstr("points.table: expected at least one entry"));
}

}  // namespace
