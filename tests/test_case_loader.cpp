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
#include "gear/daniels_orifice.hpp"
#include "gear/gas_hardening.hpp"
#include "gear/gas_spring.hpp"
#include "gear/linear_spring_damper.hpp"
#include "gear/orifice.hpp"
#include "gear/stops.hpp"
#include "gear/tabulated_strut.hpp"
#include "gear/tyre_spring.hpp"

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
           ("taxi_case_loader_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
            (info ? std::string(info->name()) : std::string("x")));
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

// The polynomial coefficients (from d^0) of a tyre with a polynomial spring.
std::vector<double> poly(const taxi::gear::TyreLaw& tyre) {
  const auto* p = dynamic_cast<const taxi::gear::PolynomialTyreSpring*>(&tyre.spring());
  EXPECT_NE(p, nullptr) << tyre.describe();
  return p ? p->coefficients() : std::vector<double>{};
}

// Element i of a strut as type T (nullptr and a test failure if it is another law).
template <class T>
const T* element(const taxi::gear::StrutLaw& strut, size_t i) {
  if (i >= strut.elements().size()) {
    ADD_FAILURE() << "strut has " << strut.elements().size() << " elements, no element " << i;
    return nullptr;
  }
  const auto* e = dynamic_cast<const T*>(strut.elements()[i].get());
  EXPECT_NE(e, nullptr) << "element " << i << " is " << strut.elements()[i]->describe();
  return e;
}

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
  return kHead + (v.modes_csv ? kModesFile : kModesInline) + (v.points_csv ? kPointsFile : kPointsInline) +
         (v.shapes_csv ? kShapesFile : kShapesInline) + (v.suspension_csv ? kSuspensionFile : kSuspensionInline) +
         kTail;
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
    return (dir_.path() / file).string() + ":" + std::to_string(line_of(needle, file)) + ": column " + column;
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
  EXPECT_EQ(taxi::cases::builtin_case_path("oscillator_1dof"), fs::path(TAXI_CASES_DIR "/oscillator_1dof/case.toml"));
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
  const std::vector<std::string> mode_names = {"RB1", "RB2", "RB3", "S1", "S2", "S3", "A1", "A2", "A3", "A4"};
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
  const std::vector<std::string> point_names = {"nose_gear", "left_main", "right_main",   "cg",           "cockpit",
                                                "nose_tip",  "tail",      "left_wingtip", "right_wingtip"};
  for (int i = 0; i < 9; ++i) EXPECT_EQ(m.point(i).name, point_names[static_cast<size_t>(i)]);
  EXPECT_EQ(m.point(0).role, taxi::modal::PointRole::gear);
  EXPECT_EQ(m.point(2).role, taxi::modal::PointRole::gear);
  EXPECT_EQ(m.point(3).role, taxi::modal::PointRole::response);
  EXPECT_DOUBLE_EQ(m.point(1).x_m, 9.8);
  EXPECT_DOUBLE_EQ(m.point(1).y_m, -1.18);
  EXPECT_DOUBLE_EQ(m.point(7).y_m, -4.7);
  EXPECT_DOUBLE_EQ(m.point(6).x_m, 14.6);

  // mode_shapes.csv.
  EXPECT_DOUBLE_EQ(m.shape_at(0)(0), 3.652360e-01);   // nose_gear, RB1
  EXPECT_DOUBLE_EQ(m.shape_at(2)(2), -2.329902e-01);  // right_main, RB3
  EXPECT_DOUBLE_EQ(m.shape_at(8)(9), -2.033043e-02);  // right_wingtip, A4
  EXPECT_DOUBLE_EQ(m.shape_at(4)(5), 8.016453e-01);   // cockpit, S3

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
  EXPECT_TRUE(nose.geometry.is_constant());
  EXPECT_DOUBLE_EQ(nose.geometry.ratio(0.0), 1.0);
  EXPECT_DOUBLE_EQ(nose.strut.stroke_max_m(), 0.20);
  EXPECT_DOUBLE_EQ(nose.reference_stroke_rate_m_per_s, 0.05);
  ASSERT_EQ(nose.strut.elements().size(), 3u);  // gas, orifice, stops
  EXPECT_NE(element<taxi::gear::PolytropicGasSpring>(nose.strut, 0), nullptr);
  EXPECT_NE(element<taxi::gear::OrificeDamper>(nose.strut, 1), nullptr);
  EXPECT_NE(element<taxi::gear::StrutStops>(nose.strut, 2), nullptr);
  EXPECT_EQ(poly(nose.tyre), (std::vector<double>{0.0, 5.0e5, 3.0e6}));
  EXPECT_DOUBLE_EQ(nose.tyre.damping_N_s_per_m(), 450.0);
  // Gas force at full extension A p0, orifice force at 1 m/s rho A_h^3 / (2 Cd^2 Ao^2).
  EXPECT_NEAR(nose.strut.force_N(0.0, 0.0), 0.0020 * 2.245e6, 1e-9);
  EXPECT_NEAR(nose.strut.force_N(0.0, 1.0) - nose.strut.force_N(0.0, 0.0),
              870.0 * std::pow(0.0020, 3) / (2.0 * 0.8 * 0.8 * 1.0e-5 * 1.0e-5), 1e-6);
  EXPECT_NEAR(nose.strut.force_N(0.0, -1.0) - nose.strut.force_N(0.0, 0.0),
              -870.0 * std::pow(0.0020, 3) / (2.0 * 0.8 * 0.8 * 0.5e-5 * 0.5e-5), 1e-6);
  // Gas spring at s = 0.1: A p0 (V0 / (V0 - A s))^n.
  EXPECT_NEAR(nose.strut.force_N(0.1, 0.0), 0.0020 * 2.245e6 * std::pow(5.0e-4 / (5.0e-4 - 0.0020 * 0.1), 1.1), 1e-6);

  EXPECT_DOUBLE_EQ(left.unsprung_mass_kg, 60.0);
  EXPECT_DOUBLE_EQ(left.geometry.ratio(0.0), 2.5);
  EXPECT_DOUBLE_EQ(left.geometry.stroke_m(0.1), 0.1 / 2.5);
  EXPECT_DOUBLE_EQ(left.strut.stroke_max_m(), 0.12);
  EXPECT_NEAR(left.strut.force_N(0.0, 0.0), 0.0050 * 4.36e6, 1e-9);
  EXPECT_NEAR(left.strut.force_N(0.05, 0.0), 0.0050 * 4.36e6 * std::pow(7.0e-4 / (7.0e-4 - 0.0050 * 0.05), 1.1), 1e-6);
  EXPECT_EQ(poly(left.tyre), (std::vector<double>{0.0, 9.0e5, 4.0e6}));
  EXPECT_DOUBLE_EQ(left.tyre.damping_N_s_per_m(), 800.0);

  // right_main = left_main (same_as).
  EXPECT_DOUBLE_EQ(right.unsprung_mass_kg, left.unsprung_mass_kg);
  EXPECT_DOUBLE_EQ(right.geometry.ratio(0.0), left.geometry.ratio(0.0));
  EXPECT_DOUBLE_EQ(right.reference_stroke_rate_m_per_s, left.reference_stroke_rate_m_per_s);
  EXPECT_DOUBLE_EQ(right.strut.stroke_max_m(), left.strut.stroke_max_m());
  EXPECT_EQ(right.strut.elements().size(), left.strut.elements().size());
  for (double s : {0.0, 0.03, 0.09})
    for (double v : {-0.5, 0.0, 0.7}) EXPECT_DOUBLE_EQ(right.strut.force_N(s, v), left.strut.force_N(s, v));
  EXPECT_EQ(poly(right.tyre), poly(left.tyre));
  ASSERT_TRUE(right.strut.friction().has_value());
  EXPECT_DOUBLE_EQ(right.strut.friction()->parameters().breakaway_N, 1500.0);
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
  ASSERT_EQ(poly(c.gears[0].tyre).size(), 2u);
  EXPECT_EQ(poly(c.gears[0].tyre)[0], 0.0);
  EXPECT_NEAR(poly(c.gears[0].tyre)[1], k, 1e-9 * k);  // 10 significant digits
  EXPECT_TRUE(c.gears[0].tyre.is_linear_spring());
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
  EXPECT_DOUBLE_EQ(g.geometry.ratio(0.0), 1.0);
  EXPECT_TRUE(g.is_linear());
  EXPECT_DOUBLE_EQ(g.strut.force_N(0.1, 0.2), 1.6e4 * 0.1 + 1.0e3 * 0.2);
  EXPECT_DOUBLE_EQ(g.strut.force_N(0.0, 0.0), 0.0);
  EXPECT_EQ(poly(g.tyre), (std::vector<double>{0.0, 1.6e5}));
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
  EXPECT_DOUBLE_EQ(c.mass.y_cg_m, 0.0);             // default
  EXPECT_DOUBLE_EQ(c.mass.gravity_m_per_s2, 9.81);  // default
  ASSERT_EQ(c.gears.size(), 2u);
  EXPECT_EQ(c.gears[1].point, "right");
  EXPECT_DOUBLE_EQ(c.gears[1].geometry.ratio(0.0), 2.0);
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
  EXPECT_THAT(msg,
              HasSubstr(case_path().string() + ":" + std::to_string(line_of("x_cg_m = =")) + ": TOML syntax error"));
}

TEST_F(BrokenCase, TomlSyntaxErrorUnterminatedString) {
  replace("name = \"mini\"", "name = \"mini");
  EXPECT_THAT(error(),
              HasSubstr(case_path().string() + ":" + std::to_string(line_of("name = \"mini")) + ": TOML syntax error"));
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
  check_edits(
      *this,
      {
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
          {"stiffness_n_per_m = { left", "stiffness = { left", "stiffness = {", "suspension.stiffness", "unknown key"},
          {"x_cg_m = 0.0", "x_cg = 0.0", "x_cg", "mass.x_cg", "did you mean 'x_cg_m'?"},
          {"unsprung_mass_kg = 5.0", "unsprung_mass = 5.0", "unsprung_mass", "gear[1].unsprung_mass",
           "(did you mean 'unsprung_mass_kg'?); allowed keys in gear[1]: point, same_as, "
           "unsprung_mass_kg, strut_to_wheel_ratio, reference_stroke_rate_m_per_s, strut, tyre"},
          {"stroke_max_m = 0.2", "stroke_max = 0.2", "stroke_max", "gear[1].strut.stroke_max", "unknown key"},
          {"p0_pa = 1.0e6", "p0 = 1.0e6", "p0 =", "gear[1].strut.gas.p0", "did you mean 'p0_pa'?"},
          {"discharge_coefficient = 0.8", "discharge_coef = 0.8", "discharge_coef",
           "gear[1].strut.orifice.discharge_coef", "unknown key"},
          {"preload_n = 10.0", "preload = 10.0", "preload =", "gear[1].strut.linear.preload", "unknown key"},
          {"[gear.strut.orifice]", "[gear.strut.orifce]", "[gear.strut.orifce]", "gear[1].strut.orifce",
           "allowed keys in gear[1].strut: stroke_max_m, gas, orifice, linear"},
          {"damping_n_s_per_m = 100.0", "damping = 100.0", "damping = 100.0", "gear[1].tyre.damping", "unknown key"},
          {"channels =", "channel =", "channel =", "outputs.channel", "did you mean 'channels'?"},
          {"same_as = \"left\"", "same_as = \"left\"\nunsprung_mass_kg = 3.0", "unsprung_mass_kg = 3.0",
           "gear[2].unsprung_mass_kg", "no other key is allowed with same_as"},
      });
}

TEST_F(BrokenCase, MissingRequiredKeys) {
  check_edits(*this,
              {
                  {"name = \"mini\"\n", "", "[case]", "case.name", "missing required key, expected a string"},
                  {"gen_mass_kg = 100.0, ", "", "name = \"heave\"", "modes.table[1].gen_mass_kg",
                   "missing required key, expected a positive number"},
                  {", role = \"gear\" },\n  { name = \"right\"", " },\n  { name = \"right\"", "name = \"left\"",
                   "points.table[1].role", "missing required key"},
                  {"mass_kg = 100.0\n", "", "[mass]", "mass.mass_kg", "missing required key"},
                  {"point = \"left\"\n", "", "[[gear]]", "gear[1].point", "missing required key"},
                  {"unsprung_mass_kg = 5.0\n", "", "[[gear]]", "gear[1].unsprung_mass_kg",
                   "missing required key, expected a positive number"},
                  {"  stroke_max_m = 0.2\n", "", "[gear.strut]", "gear[1].strut.stroke_max_m", "missing required key"},
                  {"v0_m3 = 5.0e-4\n", "", "[gear.strut.gas]", "gear[1].strut.gas.v0_m3", "missing required key"},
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
  EXPECT_THAT(error(), HasSubstr(at("[points]",
                                    "points: expected points.file (a CSV file) or "
                                    "points.table (inline)")));
}

TEST_F(BrokenCase, WrongTypes) {
  check_edits(
      *this,
      {
          {"unsprung_mass_kg = 5.0", "unsprung_mass_kg = \"5.0\"", "unsprung_mass_kg", "gear[1].unsprung_mass_kg",
           "expected a positive number, got the string \"5.0\""},
          {"name = \"mini\"", "name = 3", "name = 3", "case.name", "expected a string, got 3"},
          {"x_cg_m = 0.0", "x_cg_m = true", "x_cg_m", "mass.x_cg_m", "expected a finite number, got the boolean true"},
          {"tip = [1.0, -2.0, 0.0]", "tip = [1.0, \"x\", 0.0]", "tip = [", "mode_shapes.rows.tip[2] (mode bend)",
           "expected a finite number, got the string \"x\""},
          {"channels = [\"tip.acc_z\", \"left.strut_stroke\"]", "channels = \"tip.acc_z\"", "channels",
           "outputs.channels", "expected an array of strings"},
          {"point = \"right\"", "point = [\"right\"]", "point = [", "gear[2].point", "expected a string, got an array"},
          {"stiffness_n_per_m = { left = 2.0e4, right = 1.0e4 }", "stiffness_n_per_m = 2.0e4",
           "stiffness_n_per_m = 2.0e4", "suspension.stiffness_n_per_m", "expected a table"},
          {"[case]\nname = \"mini\"\ndescription = \"test case\"\n", "case = \"mini\"\n", "case =", "case",
           "expected a table, got the string \"mini\""},
          {"force_n_of_deflection_m = \"5.0e5*d + 3.0e6*d^2\"", "force_n_of_deflection_m = 5.0e5",
           "force_n_of_deflection_m", "gear[1].tyre.force_n_of_deflection_m", "expected a string"},
      });
}

TEST_F(BrokenCase, NonPositiveValuesWherePositivityIsRequired) {
  check_edits(*this, {
                         // The example of the format documentation, to the letter.
                         {"unsprung_mass_kg = 5.0", "unsprung_mass_kg = -3", "unsprung_mass_kg",
                          "gear[1].unsprung_mass_kg", "gear[1].unsprung_mass_kg: expected a positive number, got -3"},
                         {"gen_mass_kg = 20.0", "gen_mass_kg = 0.0", "gen_mass_kg = 0.0", "modes.table[2].gen_mass_kg",
                          "expected a positive number, got 0"},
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
  check_edits(*this,
              {
                  {"mass_kg = 100.0\n", "mass_kg = nan\n", "mass_kg = nan", "mass.mass_kg",
                   "expected a positive number, got nan"},
                  {"x_cg_m = 0.0", "x_cg_m = inf", "x_cg_m", "mass.x_cg_m", "expected a finite number, got inf"},
                  {"p0_pa = 1.0e6", "p0_pa = +inf", "p0_pa", "gear[1].strut.gas.p0_pa", "got inf"},
                  {"z_m = 0.5", "z_m = -inf", "z_m = -inf", "points.table[3].z_m", "got -inf"},
                  {"right = [1.0, 0.5, 1.0]", "right = [1.0, nan, 1.0]", "right = [1.0, nan",
                   "mode_shapes.rows.right[2] (mode bend)", "expected a finite number, got nan"},
                  {"preload_n = 10.0", "preload_n = nan", "preload_n", "gear[1].strut.linear.preload_n", "got nan"},
              });
}

TEST_F(BrokenCase, NanInCsvIsRejected) {
  use(kAllCsv);
  replace("bend,wing bending,S,5.0,20.0,2.0", "bend,wing bending,S,5.0,nan,2.0", "modes.csv");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at_csv("modes.csv", "bend", "gen_mass_kg") + ": expected a finite number, got 'nan'"));
  use(kAllCsv);
  replace("tip,0.0,1.0,-2.0", "tip,0.0,inf,-2.0", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("mode_shapes.csv", "tip", "heave") + ": expected a finite number, got 'inf'"));
}

TEST_F(BrokenCase, ModeShapeTableLacksOrHasUnknownPointOrMode) {
  // Inline.
  replace(", tip = [1.0, -2.0, 0.0]", "");
  EXPECT_THAT(error(), HasSubstr(at("rows = {", "mode_shapes.rows") + ": mode-shape table has no row for point 'tip'"));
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
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "mode_shapes.csv").string() + ":1: no column for mode 'bend'"));
  use(kAllCsv);
  replace("point,roll,heave,bend", "point,roll,heave,bend,twist", "mode_shapes.csv");
  replace("left,-1.0,1.0,0.5", "left,-1.0,1.0,0.5,0.0", "mode_shapes.csv");
  replace("tip,0.0,1.0,-2.0", "tip,0.0,1.0,-2.0,0.0", "mode_shapes.csv");
  replace("right,1.0,1.0,0.5", "right,1.0,1.0,0.5,0.0", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "mode_shapes.csv").string() +
                                 ":1: column 'twist' is not a mode of the mode table"));
  use(kAllCsv);
  replace("tip,0.0,1.0,-2.0\n", "", "mode_shapes.csv");
  EXPECT_THAT(error(),
              HasSubstr((dir_.path() / "mode_shapes.csv").string() + ": mode-shape table has no row for point 'tip'"));
  use(kAllCsv);
  replace("tip,0.0,1.0,-2.0", "top,0.0,1.0,-2.0", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("mode_shapes.csv", "top", "point") + ": unknown point 'top'"));
  use(kAllCsv);
  replace("point,roll,heave,bend", "pt,roll,heave,bend", "mode_shapes.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "mode_shapes.csv").string() + ":1: the first column must be 'point'"));
}

TEST_F(BrokenCase, DuplicateNames) {
  check_edits(*this, {
                         {"name = \"tip\"", "name = \"left\"", "name = \"left\", x_m = 2.0", "points.table[3].name",
                          "duplicate point name 'left'"},
                         {"name = \"roll\"", "name = \"bend\"", "name = \"bend\", description = \"rigid roll\"",
                          "modes.table[3].name", "duplicate mode name 'bend'"},
                         {"point = \"right\"", "point = \"left\"", "point = \"left\"\nsame_as", "gear[2].point",
                          "a second gear at point 'left'"},
                         {"right = [1.0, 0.5, 1.0]", "right = [1.0, 0.5, 1.0], left = [1.0, 0.5, 1.0]", "rows = {", "",
                          "TOML syntax error"},  // TOML itself forbids a key twice
                     });
  use(kAllCsv);
  replace("tip,2.0,0.0,0.5,response", "tip,2.0,0.0,0.5,response\nleft,1.0,0.0,0.0,response", "points.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "points.csv").string() +
                                 ":5: column point: duplicate point name 'left' (first at " +
                                 (dir_.path() / "points.csv").string() + ":2)"));
  use(kAllCsv);
  replace("right,1.0,1.0,0.5", "right,1.0,1.0,0.5\nleft,1.0,1.0,0.5", "mode_shapes.csv");
  EXPECT_THAT(error(),
              HasSubstr((dir_.path() / "mode_shapes.csv").string() + ":5: column point: second row for point 'left'"));
  use(kAllCsv);
  replace("left,2.0e4", "left,2.0e4\nright,3.0e4", "suspension.csv");
  EXPECT_THAT(error(),
              HasSubstr((dir_.path() / "suspension.csv").string() + ":4: column point: point 'right' given twice"));
}

// A point named "wing.tip" loaded, and its channel "wing.tip.acc_z" too (the loader split it at
// the last dot), but the solvers split at the first and found no point "wing"; '/' would split
// HDF5 paths and ',' the driven_gears list. Such names are refused where the point is defined.
TEST_F(BrokenCase, PointNamesThatChannelsPathsOrListsWouldSplit) {
  for (const std::string bad : {"wing.tip", "wing/tip", "wing,tip", "wing tip"}) {
    SCOPED_TRACE(bad);
    if (bad.find(',') == std::string::npos) {  // in a CSV a ',' separates columns (refused as such)
      use(kAllCsv);
      replace("tip,2.0,0.0,0.5,response", bad + ",2.0,0.0,0.5,response", "points.csv");
      replace("tip,0.0,1.0,-2.0", bad + ",0.0,1.0,-2.0", "mode_shapes.csv");
      replace("tip.acc_z", bad + ".acc_z");
      EXPECT_THAT(error(), HasSubstr(at_csv("points.csv", bad, "point") +
                                     ": expected a point name without '.', '/', ',', blanks or control characters, "
                                     "got \"" +
                                     bad + "\""));
    }
    reset();
    replace("name = \"tip\"", "name = \"" + bad + "\"");
    replace("tip = [1.0, -2.0, 0.0]", "\"" + bad + "\" = [1.0, -2.0, 0.0]");
    replace("tip.acc_z", bad + ".acc_z");
    EXPECT_THAT(error(), HasSubstr(at(bad, "points.table[3].name") + ": expected a point name without '.'"));
  }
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
  replace("\n[[gear]]\npoint = \"left\"",
          "\n[[gear]]\npoint = \"right\"\nsame_as = \"left\"\n\n"
          "[[gear]]\npoint = \"left\"");
  EXPECT_THAT(error(), HasSubstr(at("same_as", "gear[1].same_as") + ": same_as 'left' names a later gear (gear[2])"));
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
  EXPECT_THAT(error(), HasSubstr(at_csv("modes.csv", "roll", "gen_mass_kg") + ": expected a number, got 'heavy'"));
  use(kAllCsv);
  replace("roll,rigid roll,A,1.5,10.0,0.0", "roll,rigid roll,A,1.5 Hz,10.0,0.0", "modes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("modes.csv", "roll", "freq_hz") + ": expected a number, got '1.5 Hz'"));
  use(kAllCsv);
  replace("right,1.0e4", "right,", "suspension.csv");
  EXPECT_THAT(error(),
              HasSubstr(at_csv("suspension.csv", "right", "stiffness_n_per_m") + ": expected a number, got ''"));
  // Line numbers count blank lines.
  use(kAllCsv);
  replace("right,0.0,1.0,0.0,gear\n", "\n\nright,0.0,x,0.0,gear\n", "points.csv");
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "points.csv").string() + ":5: column y_m"));
  // Header problems.
  use(kAllCsv);
  replace("point,x_m,y_m,z_m,role", "point,x_m,y_m,z_m,rolee", "points.csv");
  EXPECT_THAT(error(),
              HasSubstr((dir_.path() / "points.csv").string() + ":1: unknown column 'rolee' (did you mean 'role'?)"));
  use(kAllCsv);
  csv_["suspension.csv"] = "point,stiffness_n_per_m\n";
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "suspension.csv").string() + ":1: no data rows after the header"));
  use(kAllCsv);
  csv_["modes.csv"] = "\n\n";
  EXPECT_THAT(error(), HasSubstr((dir_.path() / "modes.csv").string() + ": empty file"));
}

TEST_F(BrokenCase, CsvValueConstraints) {
  use(kAllCsv);
  replace("bend,wing bending,S,5.0,20.0,2.0", "bend,wing bending,S,5.0,-20.0,2.0", "modes.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("modes.csv", "bend", "gen_mass_kg") + ": expected a positive number, got -20"));
  use(kAllCsv);
  replace("bend,wing bending,S,5.0,20.0,2.0", "bend,wing bending,Q,5.0,20.0,2.0", "modes.csv");
  EXPECT_THAT(error(),
              HasSubstr(at_csv("modes.csv", "bend", "symmetry") + ": expected \"S\", \"A\" or empty, got \"Q\""));
  use(kAllCsv);
  replace("left,2.0e4", "tip,0", "suspension.csv");
  EXPECT_THAT(error(),
              HasSubstr(at_csv("suspension.csv", "tip", "stiffness_n_per_m") + ": expected a positive number, got 0"));
  use(kAllCsv);
  replace("left,2.0e4", "nose,2.0e4", "suspension.csv");
  EXPECT_THAT(error(), HasSubstr(at_csv("suspension.csv", "nose", "point") + ": unknown point 'nose'"));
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
  EXPECT_THAT(error(), HasSubstr(at("[gear.strut]", "gear[1].strut") + ": expected at least one strut element"));
}

TEST_F(BrokenCase, TyreNeedsExactlyOneLaw) {
  replace("damping_n_s_per_m = 100.0", "damping_n_s_per_m = 100.0\n  stiffness_n_per_m = 1.0e5");
  EXPECT_THAT(error(), HasSubstr(at("stiffness_n_per_m = 1.0e5", "gear[1].tyre") +
                                 ": give either force_n_of_deflection_m or stiffness_n_per_m"));
}

TEST_F(BrokenCase, GearLibraryErrorsAreRethrownWithFileAndKey) {
  // parse_tyre_polynomial rejects the term; PolynomialTyreSpring rejects a zero linear
  // coefficient or a negative constant. They throw std::invalid_argument, which must come back as
  // a CaseError naming file, line, the gear (index and point) and the key.
  check_edits(*this,
              {
                  {"\"5.0e5*d + 3.0e6*d^2\"", "\"5.0e5*x + 3.0e6*d^2\"", "force_n_of_deflection_m",
                   "gear[1] (left).tyre.force_n_of_deflection_m", "tyre polynomial: term '5.0e5*x'"},
                  {"\"5.0e5*d + 3.0e6*d^2\"", "\"3.0e6*d^2\"", "force_n_of_deflection_m",
                   "gear[1] (left).tyre.force_n_of_deflection_m", "linear coefficient"},
                  {"\"5.0e5*d + 3.0e6*d^2\"", "\"-10.0 + 5.0e5*d\"", "force_n_of_deflection_m",
                   "gear[1] (left).tyre.force_n_of_deflection_m", "constant term (force at contact) must be >= 0"},
              });
}

TEST_F(BrokenCase, WrongArrayShapes) {
  check_edits(*this, {
                         {"table = [\n  { name = \"heave\"", "table = [\n  \"heave\",\n  { name = \"heave\"",
                          "table = [", "modes.table", "expected an array of inline tables"},
                     });
  use({});
  erase_between("  { name = \"left\"", "]\n\n[mode_shapes]");
  EXPECT_THAT(error(), HasSubstr("points.table: expected at least one entry"));
}

// ---------------------------------------------------------------------------------------------
// The gear sections added with the gear library: shipped cases and a rich test case.

constexpr double kLbf = 4.4482;          // N, as Daniels' code
constexpr double kIn = 0.0254;           // m
constexpr double kPsi = 6894.757293168;  // Pa

TEST(ShippedCases, Yf16HasTheFrictionOfGearJsonAndStops) {
  const Case c = load_case(taxi::cases::builtin_case_path("yf16"));
  ASSERT_EQ(c.gears.size(), 3u);
  const std::vector<std::pair<double, double>> friction = {{600.0, 400.0}, {1500.0, 1000.0}, {1500.0, 1000.0}};
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(c.gears[i].point);
    const auto& strut = c.gears[i].strut;
    ASSERT_TRUE(strut.friction().has_value());
    const auto& f = strut.friction()->parameters();
    EXPECT_DOUBLE_EQ(f.breakaway_N, friction[i].first);
    EXPECT_DOUBLE_EQ(f.sliding_N, friction[i].second);
    EXPECT_DOUBLE_EQ(f.smoothing_velocity_m_per_s, 0.0);  // sign function
    EXPECT_DOUBLE_EQ(f.stick_velocity_m_per_s, 1.0e-3);   // default
    EXPECT_DOUBLE_EQ(f.bearing_mu, 0.0);
    // Stops: zero inside the stroke range, 1e8 N/m + 1e4 N s/m outside.
    const auto* stops = element<taxi::gear::StrutStops>(strut, 2);
    ASSERT_NE(stops, nullptr);
    const double s_max = strut.stroke_max_m();
    EXPECT_DOUBLE_EQ(stops->stroke_max_m(), s_max);
    EXPECT_DOUBLE_EQ(stops->force_N(0.5 * s_max, 1.0), 0.0);
    EXPECT_NEAR(stops->force_N(-1.0e-3, 0.0), -1.0e5, 1e-6);
    EXPECT_NEAR(stops->force_N(s_max + 1.0e-3, 0.01), 1.0e5 + 1.0e2, 1e-6);
  }
}

TEST(ShippedCases, A6LoadsDanielsGear) {
  const Case c = load_case(taxi::cases::builtin_case_path("a6"));
  EXPECT_EQ(c.name, "a6");
  ASSERT_EQ(c.modal.num_modes(), 1);
  EXPECT_DOUBLE_EQ(c.modal.modes()[0].freq_hz, 0.0);
  EXPECT_DOUBLE_EQ(c.modal.modes()[0].damping_ratio, 0.0);
  EXPECT_DOUBLE_EQ(c.modal.modes()[0].gen_mass_kg, 4139.8841 + 145.1);  // M_u + M_L
  ASSERT_EQ(c.modal.num_points(), 1);
  EXPECT_EQ(c.modal.point(0).name, "main_gear");
  EXPECT_DOUBLE_EQ(c.modal.shape_at(0)(0), 1.0);
  EXPECT_DOUBLE_EQ(c.modal.suspension_at_points()(0), 0.0);
  EXPECT_DOUBLE_EQ(c.mass.mass_kg, c.modal.modes()[0].gen_mass_kg);
  EXPECT_DOUBLE_EQ(c.mass.gravity_m_per_s2, 9.81);

  ASSERT_EQ(c.gears.size(), 1u);
  const auto& g = c.gears[0];
  EXPECT_EQ(g.point, "main_gear");
  EXPECT_DOUBLE_EQ(g.unsprung_mass_kg, 145.1);
  EXPECT_DOUBLE_EQ(g.geometry.ratio(0.1), 1.0);
  EXPECT_DOUBLE_EQ(g.strut.stroke_max_m(), 0.37);
  ASSERT_EQ(g.strut.elements().size(), 3u);  // gas, orifice, stops

  // Gas: P = P_si (X_si / X_s)^1.1 on A_pis = pi/4 0.1397^2, X_s = 0.383286 - s.
  const auto* gas = element<taxi::gear::PolytropicGasSpring>(g.strut, 0);
  ASSERT_NE(gas, nullptr);
  const double area = std::numbers::pi / 4.0 * 0.1397 * 0.1397;
  const double x_max = 0.383286;
  // At 3.5 in remaining stroke the charge pressure, 373 psi.
  EXPECT_NEAR(gas->force_N(x_max - 3.5 * kIn, 0.0), 2571744.47 * area, 1e-9 * 2571744.47 * area);
  EXPECT_NEAR(gas->force_N(x_max - 3.5 * kIn, 0.0), 373.0 * kPsi * area, 1e-6 * 373.0 * kPsi * area);
  // At full extension 74.8 psi (notes §3.3), and 384.3 psi carries M_u g at 3.406 in remaining.
  EXPECT_NEAR(gas->pressure_Pa(0.0, 0.0) / kPsi, 74.8, 0.05);
  EXPECT_NEAR(gas->force_N(x_max - 3.406 * kIn, 0.0), 4139.8841 * 9.81, 0.001 * 4139.8841 * 9.81);

  // Orifice: Daniels' geometry and pin table (pin.dat in remaining-stroke form).
  const auto* orifice = element<taxi::gear::DanielsOrifice>(g.strut, 1);
  ASSERT_NE(orifice, nullptr);
  const std::vector<double> d_pin = {0.0133604, 0.021844, 0.022352, 0.022352, 0.026162, 0.026162};
  const std::vector<double> lng = {0.4461, 0.353314, 0.277114, 0.112014, 0.035814, -0.0254};
  for (size_t i = 0; i < 6; ++i) EXPECT_NEAR(orifice->pin_diameter_m(x_max - lng[i]), d_pin[i], 1e-12) << i;
  // At 3.5 in remaining: 0.880 + 0.150 (4.41 - 3.5) / 3.0 in (METPIN interpolation).
  EXPECT_NEAR(orifice->pin_diameter_m(x_max - 3.5 * kIn), (0.88 + 0.15 * 0.91 / 3.0) * kIn, 1e-6);
  const double d_op = 0.0285877;
  EXPECT_NEAR(orifice->main_orifice_area_m2(x_max - 6.0 * kIn),
              std::numbers::pi / 4.0 * (d_op * d_op - 0.022352 * 0.022352), 1e-15);
  // Upper-mass coefficients of notes §3.4 (from Daniels' code with its multipliers),
  // lbf s^2/in^2: full extension C1 = -3.33, C3 = +6.84; 3.5 in remaining -9.42, +11.38.
  const double to_si = kLbf / (kIn * kIn);
  const auto at_ext = orifice->coefficients(0.0);
  EXPECT_NEAR(at_ext.c1 / to_si, -3.33, 0.02 * 3.33);
  EXPECT_NEAR(at_ext.c3 / to_si, 6.84, 0.02 * 6.84);
  const auto at_static = orifice->coefficients(x_max - 3.5 * kIn);
  EXPECT_NEAR(at_static.c1 / to_si, -9.42, 0.02 * 9.42);
  EXPECT_NEAR(at_static.c3 / to_si, 11.38, 0.02 * 11.38);
  // The strut force is -C1 v^2 in compression, -C3 v^2 in extension.
  EXPECT_DOUBLE_EQ(orifice->force_N(0.1, 0.5), -orifice->coefficients(0.1).c1 * 0.25);
  EXPECT_DOUBLE_EQ(orifice->force_N(0.1, -0.5), -orifice->coefficients(0.1).c3 * 0.25);

  const auto* stops = element<taxi::gear::StrutStops>(g.strut, 2);
  ASSERT_NE(stops, nullptr);
  EXPECT_DOUBLE_EQ(stops->stroke_max_m(), 0.37);
  EXPECT_NEAR(stops->force_N(-1.0e-3, -0.01), -1.0e5 - 1.0e2, 1e-6);

  // Friction: sliding 400 lbf over a 0.008 m/s tanh band, stick window 0.0009 m/s, break-away
  // on the true sticking force, half Daniels' |F1 - F2| threshold of 2689 lbf.
  ASSERT_TRUE(g.strut.friction().has_value());
  const auto& f = g.strut.friction()->parameters();
  EXPECT_NEAR(f.sliding_N, 400.0 * kLbf, 0.05);
  EXPECT_NEAR(f.breakaway_N, 2689.0 / 2.0 * kLbf, 0.05);
  EXPECT_DOUBLE_EQ(f.smoothing_velocity_m_per_s, 0.008);
  EXPECT_DOUBLE_EQ(f.stick_velocity_m_per_s, 0.0009);
  EXPECT_DOUBLE_EQ(f.bearing_mu, 0.0);

  // Tyre: Daniels' cubic in lbf and inches, converted; linear beyond 2.5 in.
  const auto cubic_lbf = [](double d_in) {
    return -252.0 * d_in * d_in * d_in + 1397.0 * d_in * d_in + 4267.0 * d_in + 130.0;
  };
  for (double d_in : {0.1, 1.0, 1.59, 2.5}) {
    const double expect = cubic_lbf(d_in) * kLbf;
    EXPECT_NEAR(g.tyre.force_N(d_in * kIn, 0.0), expect, 1e-11 * expect) << d_in;
  }
  const double slope_25 = (-756.0 * 6.25 + 2794.0 * 2.5 + 4267.0) * kLbf / kIn;  // N/m at 2.5 in
  EXPECT_NEAR(g.tyre.force_N(3.5 * kIn, 0.0), cubic_lbf(2.5) * kLbf + slope_25 * kIn, 1e-9 * cubic_lbf(3.5) * kLbf);
  EXPECT_NEAR(g.tyre.tangent(3.5 * kIn, 0.0).stiffness_N_per_m, slope_25, 1e-9 * slope_25);
  EXPECT_DOUBLE_EQ(g.tyre.damping_N_s_per_m(), 5000.0);
  EXPECT_DOUBLE_EQ(g.tyre.force_N(0.0, 0.0), 0.0);  // lift-off: the 130 lbf contact force drops
  // The ic.dat tyre deflection 1.5925 in carries the total weight 9450 lbf (notes §3.3).
  EXPECT_NEAR(g.tyre.static_deflection_m((4139.8841 + 145.1) * 9.81) / kIn, 1.5925, 1e-3);
}

// The three Batill cases: same strut, the three tyres of Table 2.
TEST(ShippedCases, BatillLoadsTable1AndTheThreeTyres) {
  const double g0 = 9.80665;
  const double m_s = 1093.2, m_u = 58.97;
  const double area = 5.352e-3, p0 = 310.3e3, v0 = 1.0041e-3;
  struct Expect {
    std::string file, name;
    double static_deflection_m, report_ft;
  };
  const std::vector<Expect> cases = {{"case.toml", "batill", 0.052363, 0.172},
                                     {"linear_tyre.toml", "batill_linear_tyre", 0.041848, 0.137},
                                     {"power_law_tyre.toml", "batill_power_law_tyre", 0.052937, 0.174}};
  for (const auto& e : cases) {
    SCOPED_TRACE(e.file);
    const Case c = load_case(fs::path(TAXI_CASES_DIR) / "batill" / e.file);
    EXPECT_EQ(c.name, e.name);
    ASSERT_EQ(c.modal.num_modes(), 1);
    EXPECT_DOUBLE_EQ(c.modal.modes()[0].gen_mass_kg, 1152.17);
    EXPECT_DOUBLE_EQ(c.mass.mass_kg, 1152.17);
    EXPECT_DOUBLE_EQ(c.mass.gravity_m_per_s2, g0);
    ASSERT_EQ(c.gears.size(), 1u);
    const auto& g = c.gears[0];
    EXPECT_DOUBLE_EQ(g.unsprung_mass_kg, m_u);
    EXPECT_DOUBLE_EQ(g.strut.stroke_max_m(), 0.185);
    EXPECT_LT(g.strut.stroke_max_m(), v0 / area);  // short of the gas singularity 0.1876 m
    ASSERT_EQ(g.strut.elements().size(), 2u);
    EXPECT_FALSE(g.strut.friction().has_value());
    // Gas: p0 A at full extension; the static stroke carries the sprung weight (n = 1):
    // s = V0/A - p0 V0 / W = 0.15855 m = 0.520 ft.
    EXPECT_NEAR(g.strut.force_N(0.0, 0.0), p0 * area, 1e-9);
    const double w = m_s * g0;
    const double s_static = v0 / area - p0 * v0 / w;
    EXPECT_NEAR(s_static, 0.15855, 1e-5);
    EXPECT_NEAR(s_static / 0.3048, 0.520, 5e-4);
    EXPECT_NEAR(g.strut.force_N(s_static, 0.0), w, 1e-9 * w);
    // Orifice: K_h = rho A_hy^3 / (2 Cd^2 A_or^2) = 16441 N s^2/m^2 (343.4 lb s^2/ft^2).
    const double k_h = 857.0 * std::pow(4.374e-3, 3) / (2.0 * 0.81 * 5.189e-5 * 5.189e-5);
    EXPECT_NEAR(k_h, 16441.2, 0.1);
    EXPECT_NEAR(g.strut.force_N(0.1, 2.0) - g.strut.force_N(0.1, 0.0), 4.0 * k_h, 1e-9 * k_h);
    EXPECT_NEAR(g.strut.force_N(0.1, -2.0) - g.strut.force_N(0.1, 0.0), -4.0 * k_h, 1e-9 * k_h);
    // Tyre: static deflection under the total weight (notes §3.3, README).
    EXPECT_DOUBLE_EQ(g.tyre.damping_N_s_per_m(), 0.0);
    const double d = g.tyre.static_deflection_m((m_s + m_u) * g0);
    EXPECT_NEAR(d, e.static_deflection_m, 1e-6);
    EXPECT_NEAR(d / 0.3048, e.report_ft, 1e-3);
  }
  // The laws themselves at 0.10 m.
  const Case seg = load_case(taxi::cases::builtin_case_path("batill"));
  const auto& tyre = seg.gears[0].tyre;
  EXPECT_NEAR(tyre.force_N(0.01, 0.0), 8.756e4 * 0.01, 1e-9);
  EXPECT_NEAR(tyre.force_N(0.10, 0.0), 3.415e5 * 0.10 - 6.583e3, 1e-9);  // 27567 N
  EXPECT_NEAR(tyre.force_N(0.20, 0.0), 1.459e6 * 0.20 - 1.668e5, 1e-9);
  EXPECT_DOUBLE_EQ(tyre.tangent(0.10, 0.0).stiffness_N_per_m, 3.415e5);
  const Case lin = load_case(fs::path(TAXI_CASES_DIR) / "batill" / "linear_tyre.toml");
  EXPECT_NEAR(lin.gears[0].tyre.force_N(0.10, 0.0), 2.7e4, 1e-9);
  EXPECT_TRUE(lin.gears[0].tyre.is_linear_spring());
  const Case pw = load_case(fs::path(TAXI_CASES_DIR) / "batill" / "power_law_tyre.toml");
  EXPECT_NEAR(pw.gears[0].tyre.force_N(0.10, 0.0), 5.797e5 * std::pow(0.10, 1.34), 1e-9);
}

// A case with every new gear section: gear[1] (left) has a ratio table, Daniels' gas and orifice
// (stroke-form pin, constant C_d), a cycling table, friction with bearing term, stops and a
// segmented tyre; gear[2] (right) a two-stage gas spring with two exponents, Daniels' orifice
// (remaining-stroke pin, correlation with multipliers) and a power-law tyre.
const std::string kRichTail = R"(
[mass]
mass_kg = 100.0
x_cg_m = 0.0

[[gear]]
point = "left"
unsprung_mass_kg = 5.0
reference_stroke_rate_m_per_s = 0.1
  [gear.strut_to_wheel_ratio_table]
  wheel_travel_m = [0.0, 0.1, 0.3]
  ratio = [2.4, 2.5, 2.7]
  [gear.strut]
  stroke_max_m = 0.2
    [gear.strut.gas_daniels]
    piston_area_m2 = 0.002
    p_si_pa = 2.0e6
    x_si_m = 0.05
    gamma = 1.1
    x_max_m = 0.25
    [gear.strut.orifice_daniels]
    oil_density_kg_m3 = 912.0
    lower_chamber_diameter_m = 0.1524
    piston_shaft_diameter_m = 0.1397
    orifice_plate_diameter_m = 0.0285877
    pin_diameter_m = [0.020, 0.022, 0.026]
    pin_stroke_m = [0.0, 0.1, 0.2]
    snubber_holes = 12
    snubber_diameter_compression_m = 3.98781e-3
    snubber_diameter_extension_m = 1.587503e-3
    discharge_coefficient = 0.8
    [gear.strut.table]
    static_stroke_m = [0.0, 0.1, 0.2]
    static_force_n = [100.0, 1000.0, 5000.0]
    preload_n = [500.0, 2000.0]
    frequency_hz = [1.0, 10.0]
    amplitude_m = [0.001, 0.01, 0.02]
    stiffness_n_per_m = [[[1.0e5, 9.0e4, 8.0e4], [1.1e5, 1.0e5, 9.0e4]], [[2.0e5, 1.9e5, 1.8e5], [2.1e5, 2.0e5, 1.9e5]]]
    damping_n_s_per_m = [[[1.0e3, 9.0e2, 8.0e2], [1.1e3, 1.0e3, 9.0e2]], [[2.0e3, 1.9e3, 1.8e3], [2.1e3, 2.0e3, 1.9e3]]]
    [gear.strut.friction]
    breakaway_n = 1500.0
    sliding_n = 1000.0
    smoothing_velocity_m_per_s = 0.01
    stick_velocity_m_per_s = 2.0e-3
    bearing_mu = 0.05
    moment_arm_m = 0.2667
    bearing_separation_m = 0.2413
    [gear.strut.stops]
    stiffness_n_per_m = 1.0e8
    damping_n_s_per_m = 1.0e4
  [gear.tyre]
  segments = [
    { from_m = 0.0, slope_n_per_m = 1.0e5, intercept_n = 0.0 },
    { from_m = 0.02, slope_n_per_m = 3.0e5, intercept_n = -4.0e3 },
  ]
  damping_n_s_per_m = 100.0

[[gear]]
point = "right"
unsprung_mass_kg = 6.0
strut_to_wheel_ratio = 1.5
  [gear.strut]
  stroke_max_m = 0.2
    [gear.strut.gas]
    piston_area_m2 = 0.002
    p0_pa = 1.0e6
    v0_m3 = 3.0e-4
    polytropic_n = 1.3
    polytropic_n_extension = 1.05
      [gear.strut.gas.stage2]
      p0_pa = 4.0e6
      v0_m3 = 2.0e-4
    [gear.strut.orifice_daniels]
    oil_density_kg_m3 = 912.0
    lower_chamber_diameter_m = 0.1524
    piston_shaft_diameter_m = 0.1397
    orifice_plate_diameter_m = 0.0285877
    pin_diameter_m = [0.020, 0.022, 0.026]
    pin_remaining_stroke_m = [0.3, 0.2, 0.1]
    full_stroke_m = 0.3
    snubber_holes = 12
    snubber_diameter_compression_m = 3.98781e-3
    snubber_diameter_extension_m = 1.587503e-3
    annulus_diameter_factor = 0.9
    main_beta2_coefficient = 1.0
    cd_multiplier_main_compression = 0.95
    cd_multiplier_main_extension = 1.1
    cd_multiplier_snubber_compression = 0.9
    cd_multiplier_snubber_extension = 1.05
  [gear.tyre]
  power_law = { coefficient = 5.797e5, exponent = 1.34 }
)";

class RichCase : public BrokenCase {
 public:
  void SetUp() override { use_rich(); }
  void use_rich() {
    reset();
    text_ = kHead + kModesInline + kPointsInline + kShapesInline + kSuspensionInline + kRichTail;
  }
};

// Applies each edit to a fresh rich case and checks file, line, key and message.
void check_rich_edits(RichCase& t, const std::vector<Edit>& edits) {
  for (const auto& e : edits) {
    SCOPED_TRACE(e.from + " -> " + e.to);
    t.use_rich();
    t.replace(e.from, e.to);
    const std::string msg = t.error();
    EXPECT_THAT(msg, HasSubstr(t.at(e.line_needle, e.key)));
    EXPECT_THAT(msg, HasSubstr(e.what));
  }
}

TEST_F(RichCase, EveryNewSectionBuildsItsElement) {
  const Case c = load();
  ASSERT_EQ(c.gears.size(), 2u);
  const auto& left = c.gears[0];
  const auto& right = c.gears[1];
  EXPECT_DOUBLE_EQ(left.reference_stroke_rate_m_per_s, 0.1);

  // Ratio table: r linear in u, s(u) = ∫ du / r = ln(r(u) / r_i) / b on each segment (b = 1/m).
  EXPECT_FALSE(left.geometry.is_constant());
  EXPECT_DOUBLE_EQ(left.geometry.ratio(0.05), 2.45);
  EXPECT_DOUBLE_EQ(left.geometry.ratio(0.2), 2.6);
  EXPECT_DOUBLE_EQ(left.geometry.ratio(0.5), 2.7);  // held beyond the end
  EXPECT_NEAR(left.geometry.stroke_m(0.1), std::log(2.5 / 2.4), 1e-12);
  EXPECT_NEAR(left.geometry.stroke_m(0.3), std::log(2.5 / 2.4) + std::log(2.7 / 2.5), 1e-12);
  EXPECT_NEAR(left.geometry.travel_m(std::log(2.5 / 2.4)), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(right.geometry.ratio(0.1), 1.5);

  // left: gas, orifice, table, stops; friction apart.
  ASSERT_EQ(left.strut.elements().size(), 4u);
  const auto* gas = element<taxi::gear::PolytropicGasSpring>(left.strut, 0);
  const auto* orifice = element<taxi::gear::DanielsOrifice>(left.strut, 1);
  const auto* table = element<taxi::gear::TabulatedStrut>(left.strut, 2);
  const auto* stops = element<taxi::gear::StrutStops>(left.strut, 3);
  ASSERT_TRUE(gas && orifice && table && stops);
  // Daniels' gas: P_si (X_si / (x_max - s))^gamma A.
  EXPECT_NEAR(gas->force_N(0.2, 0.0), 2.0e6 * 0.002, 1e-9);
  EXPECT_NEAR(gas->force_N(0.0, 0.0), 2.0e6 * std::pow(0.05 / 0.25, 1.1) * 0.002, 1e-9);
  EXPECT_NEAR(gas->force_N(0.1, -1.0), 2.0e6 * std::pow(0.05 / 0.15, 1.1) * 0.002, 1e-9);
  // Daniels' orifice: pin table as given, main orifice pi/4 (D_op^2 - D_pin^2).
  EXPECT_DOUBLE_EQ(orifice->pin_diameter_m(0.05), 0.021);
  EXPECT_DOUBLE_EQ(orifice->pin_diameter_m(0.2), 0.026);
  EXPECT_NEAR(orifice->main_orifice_area_m2(0.1), std::numbers::pi / 4.0 * (0.0285877 * 0.0285877 - 0.022 * 0.022),
              1e-15);
  EXPECT_GT(orifice->force_N(0.1, 1.0), 0.0);   // resists compression
  EXPECT_LT(orifice->force_N(0.1, -1.0), 0.0);  // and extension
  // Cycling table: static curve linear in between; at the midpoint of every axis the trilinear
  // interpolation is the mean of the 8 corners.
  EXPECT_DOUBLE_EQ(table->static_force_N(0.05), 550.0);
  EXPECT_DOUBLE_EQ(table->static_force_N(0.15), 3000.0);
  const auto mid = table->lookup(1250.0, 5.5, 0.0055);
  EXPECT_NEAR(mid.stiffness_N_per_m, 1.5e5, 1e-6);
  EXPECT_NEAR(mid.damping_N_s_per_m, 1.5e3, 1e-9);
  const auto corner = table->lookup(2000.0, 1.0, 0.02);  // [2][1][3]
  EXPECT_DOUBLE_EQ(corner.stiffness_N_per_m, 1.8e5);
  EXPECT_DOUBLE_EQ(corner.damping_N_s_per_m, 1.8e3);
  // Stops at 0 and stroke_max.
  EXPECT_NEAR(stops->force_N(0.201, 0.0), 1.0e5, 1e-6);
  EXPECT_DOUBLE_EQ(stops->force_N(0.1, 1.0), 0.0);
  // Friction with the offset-wheel bearing term mu ma |F_t| / (s + stp).
  ASSERT_TRUE(left.strut.friction().has_value());
  const auto& fr = *left.strut.friction();
  EXPECT_DOUBLE_EQ(fr.parameters().breakaway_N, 1500.0);
  EXPECT_DOUBLE_EQ(fr.parameters().sliding_N, 1000.0);
  EXPECT_DOUBLE_EQ(fr.parameters().smoothing_velocity_m_per_s, 0.01);
  EXPECT_DOUBLE_EQ(fr.parameters().stick_velocity_m_per_s, 2.0e-3);
  EXPECT_NEAR(fr.bearing_N(0.0, 1000.0), 0.05 * 0.2667 * 1000.0 / 0.2413, 1e-9);
  EXPECT_NEAR(fr.sliding_level_N(0.1, 1000.0), 1000.0 + 0.05 * 0.2667 * 1000.0 / 0.3413, 1e-9);
  // Segmented tyre.
  EXPECT_NEAR(left.tyre.force_N(0.01, 0.0), 1000.0, 1e-9);
  EXPECT_NEAR(left.tyre.force_N(0.03, 0.0), 3.0e5 * 0.03 - 4.0e3, 1e-9);
  EXPECT_DOUBLE_EQ(left.tyre.damping_N_s_per_m(), 100.0);

  // right: two-stage gas with n = 1.3 in compression and 1.05 in extension.
  ASSERT_EQ(right.strut.elements().size(), 2u);
  const auto* gas2 = element<taxi::gear::PolytropicGasSpring>(right.strut, 0);
  const auto* orifice2 = element<taxi::gear::DanielsOrifice>(right.strut, 1);
  ASSERT_TRUE(gas2 && orifice2);
  const double a = 0.002, v1 = 3.0e-4, v2 = 2.0e-4, p1 = 1.0e6, p2 = 4.0e6;
  EXPECT_NEAR(gas2->force_N(0.05, 1.0), a * p1 * std::pow(v1 / (v1 - a * 0.05), 1.3), 1e-6);
  EXPECT_NEAR(gas2->force_N(0.05, -1.0), a * p1 * std::pow(v1 / (v1 - a * 0.05), 1.05), 1e-6);
  const double s2 = (v1 - v1 * std::pow(p1 / p2, 1.0 / 1.3)) / a;  // stage 2 joins
  EXPECT_NEAR(gas2->stage2_stroke_m(1.3), s2, 1e-12);
  const double both = std::pow(p1, 1.0 / 1.3) * v1 + std::pow(p2, 1.0 / 1.3) * v2;
  EXPECT_NEAR(gas2->force_N(0.15, 1.0), a * std::pow(both / (v1 + v2 - a * 0.15), 1.3), 1e-6);
  // Remaining-stroke pin: s = 0.3 - LNG.
  EXPECT_DOUBLE_EQ(orifice2->pin_diameter_m(0.0), 0.020);
  EXPECT_DOUBLE_EQ(orifice2->pin_diameter_m(0.1), 0.022);
  EXPECT_DOUBLE_EQ(orifice2->pin_diameter_m(0.2), 0.026);
  // Every orifice key reaches the law: the same law built by hand gives the same forces.
  taxi::gear::DanielsOrificeGeometry geo;
  geo.oil_density_kg_m3 = 912.0;
  geo.lower_chamber_diameter_m = 0.1524;
  geo.piston_shaft_diameter_m = 0.1397;
  geo.orifice_plate_diameter_m = 0.0285877;
  geo.pin_stroke_m = {0.0, 0.1, 0.2};
  geo.pin_diameter_m = {0.020, 0.022, 0.026};
  geo.snubber_holes = 12;
  geo.snubber_diameter_compression_m = 3.98781e-3;
  geo.snubber_diameter_extension_m = 1.587503e-3;
  geo.annulus_diameter_factor = 0.9;
  taxi::gear::DischargeModel dm;
  dm.main_beta2_coefficient = 1.0;
  dm.multiplier_main_compression = 0.95;
  dm.multiplier_main_extension = 1.1;
  dm.multiplier_snubber_compression = 0.9;
  dm.multiplier_snubber_extension = 1.05;
  const taxi::gear::DanielsOrifice by_hand(geo, dm);
  for (double s : {0.0, 0.05, 0.13, 0.2})
    for (double v : {-0.7, 0.3, 1.2})  // pin strokes 0.3 - LNG differ by round-off only
      EXPECT_NEAR(orifice2->force_N(s, v), by_hand.force_N(s, v), 1e-12 * std::abs(by_hand.force_N(s, v)));
  // Power-law tyre.
  EXPECT_NEAR(right.tyre.force_N(0.05, 0.0), 5.797e5 * std::pow(0.05, 1.34), 1e-9);
}

TEST_F(RichCase, FlatCyclingTableEqualsNested) {
  const Case nested = load();
  replace(
      "stiffness_n_per_m = [[[1.0e5, 9.0e4, 8.0e4], [1.1e5, 1.0e5, 9.0e4]], [[2.0e5, 1.9e5, 1.8e5], [2.1e5, 2.0e5, "
      "1.9e5]]]",
      "stiffness_n_per_m = [1.0e5, 9.0e4, 8.0e4, 1.1e5, 1.0e5, 9.0e4, 2.0e5, 1.9e5, 1.8e5, 2.1e5, 2.0e5, 1.9e5]");
  const Case flat = load();
  const auto* a = element<taxi::gear::TabulatedStrut>(nested.gears[0].strut, 2);
  const auto* b = element<taxi::gear::TabulatedStrut>(flat.gears[0].strut, 2);
  ASSERT_TRUE(a && b);
  for (double f0 : {400.0, 900.0, 2500.0})
    for (double hz : {0.5, 3.0, 12.0})
      for (double x : {0.0005, 0.004, 0.015, 0.03})
        EXPECT_EQ(a->lookup(f0, hz, x).stiffness_N_per_m, b->lookup(f0, hz, x).stiffness_N_per_m);
}

TEST_F(BrokenCase, PolynomialTyreWithConstantTermAndFitRange) {
  replace("\"5.0e5*d + 3.0e6*d^2\"", "\"130.0 + 5.0e5*d + 3.0e6*d^2\"\n  max_fit_deflection_m = 0.05");
  const Case c = load();
  const auto& tyre = c.gears[0].tyre;
  EXPECT_EQ(poly(tyre), (std::vector<double>{130.0, 5.0e5, 3.0e6}));
  EXPECT_FALSE(tyre.is_linear_spring());
  EXPECT_NEAR(tyre.force_N(0.04, 0.0), 130.0 + 5.0e5 * 0.04 + 3.0e6 * 0.0016, 1e-9);
  // Beyond 0.05 m: linear with the slope there, 5e5 + 6e6 * 0.05.
  EXPECT_NEAR(tyre.force_N(0.06, 0.0), 130.0 + 2.5e4 + 7.5e3 + 8.0e5 * 0.01, 1e-9);
  // same_as copies the new laws too.
  EXPECT_EQ(poly(c.gears[1].tyre), poly(tyre));
}

TEST_F(RichCase, NegativeOrZeroValuesInNewSections) {
  check_rich_edits(
      *this,
      {
          {"piston_area_m2 = 0.002\n    p_si_pa", "piston_area_m2 = -0.002\n    p_si_pa", "piston_area_m2 = -0.002",
           "gear[1].strut.gas_daniels.piston_area_m2", "expected a positive number, got -0.002"},
          {"p_si_pa = 2.0e6", "p_si_pa = 0", "p_si_pa", "gear[1].strut.gas_daniels.p_si_pa",
           "expected a positive number, got 0"},
          {"ratio = [2.4, 2.5, 2.7]", "ratio = [2.4, -2.5, 2.7]", "ratio = [",
           "gear[1].strut_to_wheel_ratio_table.ratio[2]", "expected a positive number, got -2.5"},
          {"lower_chamber_diameter_m = 0.1524\n    piston_shaft_diameter_m = 0.1397\n    orifice_plate_diameter_m = "
           "0.0285877\n    pin_diameter_m = [0.020, 0.022, 0.026]\n    pin_remaining",
           "lower_chamber_diameter_m = 0.1524\n    piston_shaft_diameter_m = 0.1397\n    orifice_plate_diameter_m = "
           "0.0285877\n    pin_diameter_m = [0.020, -0.022, 0.026]\n    pin_remaining",
           "pin_diameter_m = [0.020, -0.022", "gear[2].strut.orifice_daniels.pin_diameter_m[2]",
           "expected a non-negative number, got -0.022"},
          {"pin_diameter_m = [0.020, 0.022, 0.026]\n    pin_stroke_m",
           "pin_diameter_m = [0.020, 0.03, 0.026]\n    pin_stroke_m", "pin_diameter_m = [0.020, 0.03",
           "gear[1].strut.orifice_daniels.pin_diameter_m[2]",
           "expected less than orifice_plate_diameter_m = 0.0285877 m"},
          {"piston_shaft_diameter_m = 0.1397\n    orifice_plate_diameter_m = 0.0285877\n    pin_diameter_m = [0.020, "
           "0.022, 0.026]\n    pin_stroke_m",
           "piston_shaft_diameter_m = 0.16\n    orifice_plate_diameter_m = 0.0285877\n    pin_diameter_m = [0.020, "
           "0.022, 0.026]\n    pin_stroke_m",
           "piston_shaft_diameter_m = 0.16", "gear[1].strut.orifice_daniels.piston_shaft_diameter_m",
           "expected less than lower_chamber_diameter_m = 0.1524 m"},
          {"snubber_holes = 12\n    snubber_diameter_compression_m = 3.98781e-3\n    snubber_diameter_extension_m = "
           "1.587503e-3\n    discharge",
           "snubber_holes = 12.0\n    snubber_diameter_compression_m = 3.98781e-3\n    snubber_diameter_extension_m = "
           "1.587503e-3\n    discharge",
           "snubber_holes = 12.0", "gear[1].strut.orifice_daniels.snubber_holes",
           "expected a positive integer (the number of snubber holes), got 12"},
          {"cd_multiplier_main_extension = 1.1", "cd_multiplier_main_extension = 0.0", "cd_multiplier_main_extension",
           "gear[2].strut.orifice_daniels.cd_multiplier_main_extension", "expected a positive number, got 0"},
          {"discharge_coefficient = 0.8", "discharge_coefficient = 1.2", "discharge_coefficient",
           "gear[1].strut.orifice_daniels.discharge_coefficient", "in (0, 1], got 1.2"},
          {"amplitude_m = [0.001, 0.01, 0.02]", "amplitude_m = [0.0, 0.01, 0.02]", "amplitude_m",
           "gear[1].strut.table.amplitude_m[1]", "expected a positive number, got 0"},
          {"[1.0e3, 9.0e2, 8.0e2]", "[1.0e3, -9.0e2, 8.0e2]", "damping_n_s_per_m = [[[",
           "gear[1].strut.table.damping_n_s_per_m[1][1][2]", "expected a non-negative number, got -900"},
          {"sliding_n = 1000.0", "sliding_n = -1.0", "sliding_n", "gear[1].strut.friction.sliding_n",
           "expected a non-negative number, got -1"},
          {"stick_velocity_m_per_s = 2.0e-3", "stick_velocity_m_per_s = 0.0", "stick_velocity_m_per_s",
           "gear[1].strut.friction.stick_velocity_m_per_s", "expected a positive number, got 0"},
          {"stiffness_n_per_m = 1.0e8", "stiffness_n_per_m = 0.0", "stiffness_n_per_m = 0.0",
           "gear[1].strut.stops.stiffness_n_per_m", "expected a positive number, got 0"},
          {"slope_n_per_m = 3.0e5", "slope_n_per_m = -3.0e5", "slope_n_per_m = -3.0e5",
           "gear[1].tyre.segments[2].slope_n_per_m", "expected a positive number, got -300000"},
          {"coefficient = 5.797e5", "coefficient = -5.797e5", "power_law =", "gear[2].tyre.power_law.coefficient",
           "expected a positive number, got -579700"},
      });
}

TEST_F(RichCase, GasVolumeAndGasColumnMustOutlastTheStroke) {
  check_rich_edits(
      *this,
      {
          // Two stages: 3e-4 + 0.5e-4 m^3 < A stroke_max = 4e-4 m^3.
          {"      v0_m3 = 2.0e-4", "      v0_m3 = 0.5e-4", "      v0_m3 = 0.5e-4", "gear[2].strut.gas.stage2.v0_m3",
           "to exceed piston_area_m2 * stroke_max_m = 0.002 * 0.2 = 0.0004 m^3"},
          {"      p0_pa = 4.0e6", "      p0_pa = 0.5e6", "      p0_pa = 0.5e6", "gear[2].strut.gas.stage2.p0_pa",
           "expected more than gear[2].strut.gas.p0_pa = 1e+06 Pa"},
          // Daniels' gas column x_max - s must stay positive up to stroke_max = 0.2.
          {"x_max_m = 0.25", "x_max_m = 0.2", "x_max_m", "gear[1].strut.gas_daniels.x_max_m",
           "expected more than stroke_max_m = 0.2 m"},
      });
  // Without stage 2 the single volume must exceed it.
  use_rich();
  erase_between("      [gear.strut.gas.stage2]",
                "    [gear.strut.orifice_daniels]\n    oil_density_kg_m3 = 912.0\n    lower_chamber_diameter_m = "
                "0.1524\n    piston_shaft_diameter_m = 0.1397\n    orifice_plate_diameter_m = 0.0285877\n    "
                "pin_diameter_m = [0.020, 0.022, 0.026]\n    pin_remaining");
  EXPECT_THAT(error(), HasSubstr(at("v0_m3 = 3.0e-4", "gear[2].strut.gas.v0_m3") +
                                 ": expected more than piston_area_m2 * stroke_max_m"));
}

// [gear.strut.gas_hardening] beside a table strut: built as the element after the table, and
// its three refusals (a gas volume that vanishes before full stroke, a static stroke beyond it,
// a hardening with no spring beside it), each naming the key and its line.
TEST_F(RichCase, GasHardeningBesideATableStrut) {
  const std::string hardening =
      "    [gear.strut.gas_hardening]\n    static_stroke_m = 0.1\n    static_force_n = 1000.0\n"
      "    stiffness_n_per_m = 9000.0\n    polytropic_n = 1.2\n";
  replace("    [gear.strut.friction]\n    breakaway_n = 1500.0",
          hardening + "    [gear.strut.friction]\n    breakaway_n = 1500.0");
  const Case c = load();
  const auto& left = c.gears[0];
  ASSERT_EQ(left.strut.elements().size(), 5u);  // gas, orifice, table, hardening, stops
  const auto* h = element<taxi::gear::GasHardening>(left.strut, 3);
  ASSERT_NE(h, nullptr);
  EXPECT_NEAR(h->force_N(0.1, 0.0), 0.0, 1e-9);
  // F(s0 + 0.05) = F0 ((1 − K·0.05/(n F0))^−n − 1) − K·0.05
  const double u = 1.0 - 9000.0 * 0.05 / (1.2 * 1000.0);
  EXPECT_NEAR(h->force_N(0.15, 0.0), 1000.0 * (std::pow(u, -1.2) - 1.0) - 9000.0 * 0.05, 1e-9);

  // n must exceed K (s_max − s0) / F0 = 9000 * 0.1 / 1000 = 0.9.
  check_rich_edits(*this,
                   {{"    [gear.strut.friction]\n    breakaway_n = 1500.0",
                     "    [gear.strut.gas_hardening]\n    static_stroke_m = 0.1\n    static_force_n = 1000.0\n"
                     "    stiffness_n_per_m = 9000.0\n    polytropic_n = 0.8\n    [gear.strut.friction]\n"
                     "    breakaway_n = 1500.0",
                     "polytropic_n = 0.8", "gear[1].strut.gas_hardening.polytropic_n",
                     "expected more than stiffness_n_per_m * (stroke_max_m - static_stroke_m) / static_force_n = "
                     "9000 * (0.2 - 0.1) / 1000 = 0.9 (the gas volume at full stroke must stay positive)"},
                    {"    [gear.strut.friction]\n    breakaway_n = 1500.0",
                     "    [gear.strut.gas_hardening]\n    static_stroke_m = 0.25\n    static_force_n = 1000.0\n"
                     "    stiffness_n_per_m = 9000.0\n    polytropic_n = 1.2\n    [gear.strut.friction]\n"
                     "    breakaway_n = 1500.0",
                     "static_stroke_m = 0.25", "gear[1].strut.gas_hardening.static_stroke_m",
                     "expected less than stroke_max_m = 0.2, got 0.25"}});
  // The right gear without its gas spring: an orifice beside the hardening is no spring.
  use_rich();
  erase_between("    [gear.strut.gas]\n    piston_area_m2 = 0.002\n    p0_pa = 1.0e6\n    v0_m3 = 3.0e-4",
                "    [gear.strut.orifice_daniels]\n    oil_density_kg_m3 = 912.0\n    lower_chamber_diameter_m = "
                "0.1524\n    piston_shaft_diameter_m = 0.1397\n    orifice_plate_diameter_m = 0.0285877\n    "
                "pin_diameter_m = [0.020, 0.022, 0.026]\n    pin_remaining");
  replace(
      "    [gear.strut.orifice_daniels]\n    oil_density_kg_m3 = 912.0\n    lower_chamber_diameter_m = "
      "0.1524\n    piston_shaft_diameter_m = 0.1397\n    orifice_plate_diameter_m = 0.0285877\n    "
      "pin_diameter_m = [0.020, 0.022, 0.026]\n    pin_remaining",
      "    [gear.strut.gas_hardening]\n    static_stroke_m = 0.1\n    static_force_n = 1000.0\n"
      "    stiffness_n_per_m = 9000.0\n    polytropic_n = 1.2\n"
      "    [gear.strut.orifice_daniels]\n    oil_density_kg_m3 = 912.0\n    lower_chamber_diameter_m = "
      "0.1524\n    piston_shaft_diameter_m = 0.1397\n    orifice_plate_diameter_m = 0.0285877\n    "
      "pin_diameter_m = [0.020, 0.022, 0.026]\n    pin_remaining");
  EXPECT_THAT(error(), HasSubstr("gear[2].strut.gas_hardening"));
  EXPECT_THAT(error(), HasSubstr("expected a strut spring beside it (gas, gas_daniels, linear or table)"));
}

TEST_F(RichCase, NonMonotonicAxes) {
  check_rich_edits(
      *this,
      {
          // Checked by the gear library: named with the point.
          {"pin_stroke_m = [0.0, 0.1, 0.2]", "pin_stroke_m = [0.0, 0.2, 0.1]", "pin_stroke_m",
           "gear[1] (left).strut.orifice_daniels.pin_stroke_m",
           "must be strictly increasing (table is not monotonic at entry 3)"},
          {"wheel_travel_m = [0.0, 0.1, 0.3]", "wheel_travel_m = [0.0, 0.3, 0.1]", "wheel_travel_m",
           "gear[1] (left).strut_to_wheel_ratio_table.wheel_travel_m",
           "must be strictly increasing (table is not monotonic at entry 3)"},
          {"wheel_travel_m = [0.0, 0.1, 0.3]", "wheel_travel_m = [0.05, 0.1, 0.3]", "wheel_travel_m",
           "gear[1] (left).strut_to_wheel_ratio_table.wheel_travel_m", "must start at 0"},
          {"amplitude_m = [0.001, 0.01, 0.02]", "amplitude_m = [0.001, 0.02, 0.01]", "amplitude_m",
           "gear[1] (left).strut.table.amplitude_m", "must be strictly increasing (not monotonic at entry 3)"},
          {"preload_n = [500.0, 2000.0]", "preload_n = [500.0, 500.0]", "preload_n = [500.0, 500.0]",
           "gear[1] (left).strut.table.preload_n", "must be strictly increasing"},
          {"static_force_n = [100.0, 1000.0, 5000.0]", "static_force_n = [100.0, 1000.0, 900.0]", "static_force_n",
           "gear[1] (left).strut.table.static_force_n", "must be strictly increasing"},
          {"{ from_m = 0.02, slope", "{ from_m = 0.0, slope", "{ from_m = 0.0, slope_n_per_m = 3.0e5",
           "gear[1] (left).tyre.segments[2].from_m", "must be strictly increasing"},
          {"{ from_m = 0.0, slope_n_per_m = 1.0e5", "{ from_m = 0.01, slope_n_per_m = 1.0e5", "segments = [",
           "gear[1] (left).tyre.segments", "the first segment must start at from_m = 0"},
          // Checked by the loader, which names the entry of the list as written.
          {"pin_remaining_stroke_m = [0.3, 0.2, 0.1]", "pin_remaining_stroke_m = [0.3, 0.1, 0.2]",
           "pin_remaining_stroke_m", "gear[2].strut.orifice_daniels.pin_remaining_stroke_m[3]",
           "expected strictly decreasing remaining strokes (the list is not monotonic at entry 3: 0.2 after 0.1)"},
      });
}

TEST_F(RichCase, ListsOfDifferentLengths) {
  check_rich_edits(
      *this, {
                 {"pin_stroke_m = [0.0, 0.1, 0.2]", "pin_stroke_m = [0.0, 0.1]", "pin_stroke_m",
                  "gear[1].strut.orifice_daniels.pin_stroke_m", "expected as many values as pin_diameter_m (3), got 2"},
                 {"pin_remaining_stroke_m = [0.3, 0.2, 0.1]", "pin_remaining_stroke_m = [0.3, 0.2, 0.1, 0.05]",
                  "pin_remaining_stroke_m", "gear[2].strut.orifice_daniels.pin_remaining_stroke_m",
                  "expected as many values as pin_diameter_m (3), got 4"},
                 {"ratio = [2.4, 2.5, 2.7]", "ratio = [2.4, 2.5]", "ratio = [",
                  "gear[1].strut_to_wheel_ratio_table.ratio", "expected as many values as wheel_travel_m (3), got 2"},
                 {"static_force_n = [100.0, 1000.0, 5000.0]", "static_force_n = [100.0, 1000.0]", "static_force_n",
                  "gear[1].strut.table.static_force_n", "expected as many values as static_stroke_m (3), got 2"},
             });
}

TEST_F(RichCase, CyclingTableSizeMismatch) {
  const std::string nested =
      "stiffness_n_per_m = [[[1.0e5, 9.0e4, 8.0e4], [1.1e5, 1.0e5, 9.0e4]], [[2.0e5, 1.9e5, 1.8e5], [2.1e5, 2.0e5, "
      "1.9e5]]]";
  check_rich_edits(
      *this,
      {
          {nested, "stiffness_n_per_m = [1.0e5, 9.0e4, 8.0e4, 1.1e5, 1.0e5, 9.0e4, 2.0e5, 1.9e5, 1.8e5, 2.1e5, 2.0e5]",
           "stiffness_n_per_m = [1.0e5", "gear[1].strut.table.stiffness_n_per_m",
           "expected preload_n x frequency_hz x amplitude_m = 2 x 2 x 3 = 12 values"},
          {nested,
           "stiffness_n_per_m = [[[1.0e5, 9.0e4, 8.0e4], [1.1e5, 1.0e5, 9.0e4]], [[2.0e5, 1.9e5], [2.1e5, 2.0e5, "
           "1.9e5]]]",
           "stiffness_n_per_m = [[[", "gear[1].strut.table.stiffness_n_per_m[2][1]",
           "expected 3 entries (one per amplitude_m value), got 2"},
          {nested, "stiffness_n_per_m = [[[1.0e5, 9.0e4, 8.0e4], [1.1e5, 1.0e5, 9.0e4]]]", "stiffness_n_per_m = [[[",
           "gear[1].strut.table.stiffness_n_per_m", "expected 2 entries (one per preload_n value), got 1"},
          {"preload_n = [500.0, 2000.0]", "preload_n = [500.0, 2000.0, 4000.0]", "stiffness_n_per_m = [[[",
           "gear[1].strut.table.stiffness_n_per_m", "expected 3 entries (one per preload_n value), got 2"},
      });
}

TEST_F(RichCase, AlternativesGivenTogether) {
  check_rich_edits(
      *this,
      {
          {"  damping_n_s_per_m = 100.0\n", "  damping_n_s_per_m = 100.0\n  stiffness_n_per_m = 1.0e5\n",
           "stiffness_n_per_m = 1.0e5", "gear[1].tyre",
           "give either stiffness_n_per_m or segments, not both (one tyre force law"},
          {"  power_law = {", "  stiffness_n_per_m = 1.0e5\n  force_n_of_deflection_m = \"1.0e5*d\"\n  power_law = {",
           "  power_law = {", "gear[2].tyre", "give only one of force_n_of_deflection_m, stiffness_n_per_m, power_law"},
          {"    [gear.strut.gas_daniels]\n",
           "    [gear.strut.gas]\n    piston_area_m2 = 0.002\n    p0_pa = 1.0e6\n    v0_m3 = 5.0e-4\n    polytropic_n "
           "= 1.1\n    [gear.strut.gas_daniels]\n",
           "[gear.strut.gas_daniels]", "gear[1].strut.gas_daniels",
           "give either gear[1].strut.gas or gear[1].strut.gas_daniels, not both"},
          {"    [gear.strut.table]\n",
           "    [gear.strut.orifice]\n    oil_density_kg_m3 = 870.0\n    hydraulic_area_m2 = 0.002\n    "
           "discharge_coefficient = 0.8\n    orifice_area_compression_m2 = 1.0e-5\n    orifice_area_extension_m2 = "
           "0.5e-5\n    [gear.strut.table]\n",
           "[gear.strut.orifice]", "gear[1].strut.orifice",
           "give either gear[1].strut.orifice or gear[1].strut.orifice_daniels, not both"},
          {"reference_stroke_rate_m_per_s = 0.1\n", "reference_stroke_rate_m_per_s = 0.1\nstrut_to_wheel_ratio = 2.0\n",
           "[gear.strut_to_wheel_ratio_table]", "gear[1].strut_to_wheel_ratio_table",
           "give either gear[1].strut_to_wheel_ratio or gear[1].strut_to_wheel_ratio_table, not both"},
          {"pin_stroke_m = [0.0, 0.1, 0.2]",
           "pin_stroke_m = [0.0, 0.1, 0.2]\n    pin_remaining_stroke_m = [0.2, 0.1, 0.0]",
           "pin_remaining_stroke_m = [0.2", "gear[1].strut.orifice_daniels.pin_remaining_stroke_m",
           "give either gear[1].strut.orifice_daniels.pin_stroke_m or "
           "gear[1].strut.orifice_daniels.pin_remaining_stroke_m, not both"},
          {"pin_stroke_m = [0.0, 0.1, 0.2]", "pin_stroke_m = [0.0, 0.1, 0.2]\n    full_stroke_m = 0.3", "full_stroke_m",
           "gear[1].strut.orifice_daniels.full_stroke_m", "goes with pin_remaining_stroke_m only"},
          {"discharge_coefficient = 0.8", "discharge_coefficient = 0.8\n    main_beta2_coefficient = 1.0",
           "main_beta2_coefficient = 1.0", "gear[1].strut.orifice_daniels.main_beta2_coefficient",
           "which a constant discharge_coefficient replaces"},
          {"  power_law = {", "  max_fit_deflection_m = 0.05\n  power_law = {", "max_fit_deflection_m",
           "gear[2].tyre.max_fit_deflection_m", "goes with force_n_of_deflection_m only"},
      });
}

TEST_F(RichCase, MissingKeysOfNewSections) {
  check_rich_edits(
      *this,
      {
          {"    full_stroke_m = 0.3\n", "",
           "[gear.strut.orifice_daniels]\n    oil_density_kg_m3 = 912.0\n    lower_chamber_diameter_m = 0.1524\n    "
           "piston_shaft_diameter_m = 0.1397\n    orifice_plate_diameter_m = 0.0285877\n    pin_diameter_m = [0.020, "
           "0.022, 0.026]\n    pin_remaining",
           "gear[2].strut.orifice_daniels.full_stroke_m", "missing required key, expected a positive number"},
          {"    pin_stroke_m = [0.0, 0.1, 0.2]\n", "", "[gear.strut.orifice_daniels]",
           "gear[1].strut.orifice_daniels.pin_stroke_m", "missing required key"},
          {"    gamma = 1.1\n", "", "[gear.strut.gas_daniels]", "gear[1].strut.gas_daniels.gamma",
           "missing required key, expected a positive number"},
          {"    amplitude_m = [0.001, 0.01, 0.02]\n", "", "[gear.strut.table]", "gear[1].strut.table.amplitude_m",
           "missing required key, expected an array of numbers"},
          {"    breakaway_n = 1500.0\n", "", "[gear.strut.friction]", "gear[1].strut.friction.breakaway_n",
           "missing required key"},
          {"  ratio = [2.4, 2.5, 2.7]\n", "", "[gear.strut_to_wheel_ratio_table]",
           "gear[1].strut_to_wheel_ratio_table.ratio", "missing required key"},
          {"coefficient = 5.797e5, ", "", "power_law =", "gear[2].tyre.power_law.coefficient", "missing required key"},
      });
}

TEST_F(RichCase, FrictionLevelsAndBearingKeys) {
  check_rich_edits(
      *this, {
                 // The library's check: the break-away level is at least the sliding level.
                 {"breakaway_n = 1500.0", "breakaway_n = 900.0", "breakaway_n",
                  "gear[1] (left).strut.friction.breakaway_n", "must be >= sliding_n"},
                 // bearing_mu > 0 needs the moment arm and the bearing separation.
                 {"    moment_arm_m = 0.2667\n", "", "[gear.strut.friction]", "gear[1].strut.friction.moment_arm_m",
                  "missing required key, expected a positive number (the offset-wheel moment arm, which "
                  "bearing_mu > 0 needs)"},
                 {"    bearing_separation_m = 0.2413\n", "", "[gear.strut.friction]",
                  "gear[1].strut.friction.bearing_separation_m", "missing required key"},
                 // ... and they mean nothing without it.
                 {"    bearing_mu = 0.05\n", "", "moment_arm_m", "gear[1].strut.friction.moment_arm_m",
                  "belongs to the offset-wheel bearing friction; give bearing_mu too"},
                 {"moment_arm_m = 0.2667", "moment_arm_m = -0.2667", "moment_arm_m",
                  "gear[1].strut.friction.moment_arm_m", "expected a positive number"},
             });
  // bearing_mu = 0 switches the bearing term off and needs no geometry.
  use_rich();
  replace("    bearing_mu = 0.05\n    moment_arm_m = 0.2667\n    bearing_separation_m = 0.2413\n",
          "    bearing_mu = 0.0\n");
  const Case c = load();
  EXPECT_DOUBLE_EQ(c.gears[0].strut.friction()->bearing_N(0.1, 5000.0), 0.0);
}

TEST_F(RichCase, LibraryChecksOfTyreLaws) {
  check_rich_edits(*this, {
                              {"exponent = 1.34", "exponent = 0.9",
                               "power_law =", "gear[2] (right).tyre.power_law.exponent", "must be >= 1"},
                          });
}

TEST_F(RichCase, UnknownKeysInNewSections) {
  check_rich_edits(
      *this, {
                 {"p_si_pa = 2.0e6", "p_si = 2.0e6", "p_si =", "gear[1].strut.gas_daniels.p_si",
                  "(did you mean 'p_si_pa'?); allowed keys in gear[1].strut.gas_daniels: piston_area_m2, "
                  "p_si_pa, x_si_m, gamma, x_max_m"},
                 {"snubber_holes = 12\n    snubber_diameter_compression_m = 3.98781e-3\n    "
                  "snubber_diameter_extension_m = 1.587503e-3\n    discharge",
                  "snubber_hole = 12\n    snubber_diameter_compression_m = 3.98781e-3\n    "
                  "snubber_diameter_extension_m = 1.587503e-3\n    discharge",
                  "snubber_hole =", "gear[1].strut.orifice_daniels.snubber_hole", "did you mean 'snubber_holes'?"},
                 {"    stick_velocity_m_per_s = 2.0e-3", "    stick_velocity = 2.0e-3", "stick_velocity =",
                  "gear[1].strut.friction.stick_velocity", "did you mean 'stick_velocity_m_per_s'?"},
                 {"  wheel_travel_m =", "  travel_m =", "travel_m =", "gear[1].strut_to_wheel_ratio_table.travel_m",
                  "allowed keys in gear[1].strut_to_wheel_ratio_table: wheel_travel_m, ratio"},
                 {"intercept_n = -4.0e3", "intercept = -4.0e3", "intercept = -4.0e3",
                  "gear[1].tyre.segments[2].intercept", "did you mean 'intercept_n'?"},
                 {"exponent = 1.34", "exponent = 1.34, offset = 0.0", "power_law =", "gear[2].tyre.power_law.offset",
                  "allowed keys in gear[2].tyre.power_law: coefficient, exponent"},
                 {"      v0_m3 = 2.0e-4", "      v0 = 2.0e-4", "      v0 = 2.0e-4", "gear[2].strut.gas.stage2.v0",
                  "did you mean 'v0_m3'?"},
                 {"    [gear.strut.stops]", "    [gear.strut.stop]", "[gear.strut.stop]", "gear[1].strut.stop",
                  "did you mean 'stops'?"},
             });
}

TEST_F(RichCase, WrongTypesInNewSections) {
  check_rich_edits(
      *this, {
                 {"  segments = [", "  segments = 3\n  old_segments = [", "old_segments", "gear[1].tyre.old_segments",
                  "unknown key"},
                 {"power_law = { coefficient = 5.797e5, exponent = 1.34 }", "power_law = 5.797e5",
                  "power_law =", "gear[2].tyre.power_law", "expected a table, got 579700"},
                 {"pin_stroke_m = [0.0, 0.1, 0.2]", "pin_stroke_m = 0.1", "pin_stroke_m",
                  "gear[1].strut.orifice_daniels.pin_stroke_m", "expected an array of numbers, got 0.1"},
                 {"pin_stroke_m = [0.0, 0.1, 0.2]", "pin_stroke_m = [0.0, \"a\", 0.2]", "pin_stroke_m",
                  "gear[1].strut.orifice_daniels.pin_stroke_m[2]", "expected a finite number, got the string \"a\""},
                 {"pin_stroke_m = [0.0, 0.1, 0.2]", "pin_stroke_m = []", "pin_stroke_m",
                  "gear[1].strut.orifice_daniels.pin_stroke_m", "expected a non-empty array of numbers"},
                 {"p_si_pa = 2.0e6", "p_si_pa = nan", "p_si_pa", "gear[1].strut.gas_daniels.p_si_pa", "got nan"},
             });
  // A segments value that is not an array of tables.
  use_rich();
  replace(
      "  segments = [\n    { from_m = 0.0, slope_n_per_m = 1.0e5, intercept_n = 0.0 },\n    { from_m = 0.02, "
      "slope_n_per_m = 3.0e5, intercept_n = -4.0e3 },\n  ]",
      "  segments = [1.0, 2.0]");
  EXPECT_THAT(error(), HasSubstr(at("segments = [1.0", "gear[1].tyre.segments") +
                                 ": expected a non-empty array of inline tables"));
}

TEST_F(RichCase, StrutNeedsAForceElementBesidesStopsAndFriction) {
  use_rich();
  erase_between("    [gear.strut.gas_daniels]", "    [gear.strut.friction]");
  const std::string msg = error();
  EXPECT_THAT(msg, HasSubstr(at("  [gear.strut]", "gear[1].strut") +
                             ": expected at least one strut element: gear[1].strut.gas, "
                             "gear[1].strut.gas_daniels, gear[1].strut.orifice, "
                             "gear[1].strut.orifice_daniels, gear[1].strut.linear or "
                             "gear[1].strut.table"));
}

}  // namespace
