// UFF reader and writer: real files written by other tools load (tests/data/uff, values
// read from the files by eye), every supported dataset round-trips, each class of malformed file
// is rejected with its line and dataset.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>

#include "modal/uff.hpp"
#include "test_support.hpp"

namespace {

namespace uff = taxi::modal::uff;
namespace fs = std::filesystem;

const fs::path kSamples = fs::path(TAXI_TEST_DATA_DIR) / "uff";  // pyuff's test files, tests/data/uff/README.md

template <class T>
const T& get(const uff::File& f, size_t i) {
  return std::get<T>(f.datasets.at(i).content);
}

TEST(UffSamples, TestLabHeaderUnitsNodesAndUnsupported) {
  const uff::File f = uff::read(kSamples / "TestLab 161 164 18 15 82.uff");
  ASSERT_EQ(f.datasets.size(), 7u);
  const int types[] = {151, 164, 18, 15, 82, 82, 82};
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(f.datasets[i].type, types[i]);
  const auto& h = get<uff::Header151>(f, 0);
  ASSERT_EQ(h.records.size(), 7u);
  EXPECT_EQ(h.records[0], "AME_Test");
  EXPECT_EQ(h.records[2], "LMS Test.Lab Rev project-15A");
  const auto& u = get<uff::Units164>(f, 1);
  EXPECT_EQ(u.code, 9);
  EXPECT_EQ(u.description, "USER_DEFINED");
  EXPECT_EQ(u.temperature_mode, 0);  // field absent in this file
  EXPECT_DOUBLE_EQ(u.length, 1.0);
  EXPECT_DOUBLE_EQ(u.temperature_offset, -273.15);
  const auto& n = get<uff::Nodes>(f, 3);
  ASSERT_EQ(n.nodes.size(), 36u);
  EXPECT_EQ(n.nodes[0].label, 1);
  EXPECT_EQ(n.nodes[0].displacement_cs, 1);
  EXPECT_DOUBLE_EQ(n.nodes[0].x, -2.4);
  EXPECT_DOUBLE_EQ(n.nodes[0].y, -0.95);
  EXPECT_DOUBLE_EQ(n.nodes[35].y, 8.4);
  EXPECT_TRUE(std::holds_alternative<uff::Unsupported>(f.datasets[2].content));
  EXPECT_EQ(f.datasets[2].line, 17);
}

TEST(UffSamples, ModalData55) {
  const uff::File f = uff::read(kSamples / "uff55_translation.uff");
  ASSERT_EQ(f.datasets.size(), 3u);
  const auto& d = get<uff::NodalData55>(f, 1);
  EXPECT_TRUE(d.is_normal_mode());
  EXPECT_EQ(d.mode_number(), 2);
  EXPECT_EQ(d.load_case(), 1);
  EXPECT_DOUBLE_EQ(d.frequency_hz(), 12.0);
  EXPECT_EQ(d.values_per_node, 3);
  ASSERT_EQ(d.nodes.size(), 4u);
  EXPECT_DOUBLE_EQ(d.values[0].real(), 1.82904);
  EXPECT_DOUBLE_EQ(d.values[3 * 3 + 2].real(), 1.98289);
  EXPECT_EQ(f.datasets[2].line, 39);
}

TEST(UffSamples, FunctionData58SingleRealEvenTimeHistory) {
  const uff::File f = uff::read(kSamples / "Sample_UFF58_ascii.uff");
  ASSERT_EQ(f.datasets.size(), 1u);
  const auto& d = get<uff::Function58>(f, 0);
  EXPECT_EQ(d.function_type, 1);
  EXPECT_EQ(d.response_entity, "Mic 01");
  EXPECT_EQ(d.response_direction, 1);
  EXPECT_EQ(d.ordinate_data_type, 2);
  ASSERT_EQ(d.y.size(), 79292u);
  EXPECT_TRUE(d.even);
  EXPECT_DOUBLE_EQ(d.abscissa_increment, 1.52588e-05);
  EXPECT_DOUBLE_EQ(d.y[0].real(), -1.47553e-02);
  EXPECT_DOUBLE_EQ(d.y[7].real(), -1.56589e-02);
  EXPECT_EQ(d.abscissa.specific_data_type, 17);
  EXPECT_EQ(d.ordinate.units_label, "Pa");
}

TEST(UffSamples, NonAsciiHeaderComplexFrf) {
  const uff::File f = uff::read(kSamples / "non_ascii_header.uff");
  ASSERT_EQ(f.datasets.size(), 1u);
  const auto& d = get<uff::Function58>(f, 0);
  EXPECT_EQ(d.function_type, 4);
  EXPECT_EQ(d.ordinate_data_type, 5);
  ASSERT_EQ(d.y.size(), 6u);
  EXPECT_DOUBLE_EQ(d.y[0].real(), 4.07994e-01);
  EXPECT_DOUBLE_EQ(d.y[1].imag(), -5.53260e-02);
  EXPECT_DOUBLE_EQ(d.y[5].imag(), 2.93363);
  EXPECT_DOUBLE_EQ(d.x[1], 1.95313e-01);
  // The Latin-1 superscript two (0xB2) is kept as a byte and shown as UTF-8.
  EXPECT_EQ(d.ordinate.units_label, "(1/N)*(m/s\xb2)");
  EXPECT_EQ(uff::to_utf8(d.ordinate.units_label), "(1/N)*(m/s\xc2\xb2)");
}

TEST(UffSamples, HeatEngineMillimetreUnitsAndNodes2411) {
  const uff::File f = uff::read(kSamples / "heat_engine_housing.uff");
  ASSERT_EQ(f.datasets.size(), 5u);
  const auto& u = get<uff::Units164>(f, 1);
  EXPECT_EQ(u.code, 5);
  EXPECT_EQ(u.temperature_mode, 2);
  EXPECT_DOUBLE_EQ(u.length, 1000.0);
  EXPECT_DOUBLE_EQ(u.force, 1000.0);
  const auto& n = get<uff::Nodes>(f, 2);
  EXPECT_EQ(n.type, 2411);
  ASSERT_EQ(n.nodes.size(), 10u);
  EXPECT_EQ(n.nodes[9].color, 11);
  EXPECT_DOUBLE_EQ(n.nodes[0].x, -1.711755676269531e+02);
  EXPECT_DOUBLE_EQ(uff::si_factor(f.units_for(2), 1, 0, 0), 1e-3);
  EXPECT_DOUBLE_EQ(uff::si_factor(f.units_for(2), -1, 1, 0), 1.0);  // mN s²/mm = kg
}

// A dataset opens with '-1' and the dataset number on the very next line. With that line of the
// units (164) blanked, the reader skipped the blank and took 164's record 1 ("    5 ... 2") as a
// dataset 5, so the file loaded without its units and the nodes read 1000x too large.
TEST(UffMalformed, BlankOrMissingDatasetNumberLineOfARealFileIsRefused) {
  std::ifstream in(kSamples / "heat_engine_housing.uff");
  std::vector<std::string> lines;
  for (std::string s; std::getline(in, s);) lines.push_back(s);
  ASSERT_GT(lines.size(), 12u);
  ASSERT_EQ(lines[10], "    -1");  // line 11 opens the units dataset, line 12 holds its number
  ASSERT_EQ(lines[11], "   164");
  const fs::path dir = fs::temp_directory_path() / ("taxi_uff_number_line_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto mutated = [&](const std::string& name, bool erase) {
    std::vector<std::string> m = lines;
    if (erase)
      m.erase(m.begin() + 11);
    else
      m[11] = "";
    const fs::path p = dir / name;
    std::ofstream out(p);
    for (const auto& s : m) out << s << '\n';
    return p;
  };
  for (const bool erase : {false, true}) {
    const fs::path p = mutated(erase ? "missing.uff" : "blank.uff", erase);
    SCOPED_TRACE(p.string());
    try {
      (void)uff::read(p);
      ADD_FAILURE() << "accepted " << p;
    } catch (const uff::UffError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(p.string() + ":12: "), std::string::npos) << msg;
      EXPECT_NE(msg.find("expected the dataset number"), std::string::npos) << msg;
    }
    const auto run = taxi::testing_support::run_taxi("uff '" + p.string() + "'");
    EXPECT_NE(run.status, 0) << run.output;
    EXPECT_NE(run.output.find(p.string() + ":12: "), std::string::npos) << run.output;
  }
  fs::remove_all(dir);
}

TEST(UffSamples, EverySampleRoundTrips) {
  for (const auto& e : fs::directory_iterator(kSamples)) {
    if (e.path().extension() != ".uff") continue;
    SCOPED_TRACE(e.path().string());
    const uff::File a = uff::read(e.path());
    const uff::File b = uff::parse(uff::format(a), "round-trip");
    ASSERT_EQ(a.datasets.size(), b.datasets.size());
    EXPECT_EQ(uff::format(a), uff::format(b));  // the writer is a fixed point after one pass
  }
}

// ---- round trip of every supported dataset, every variant --------------------------------------

uff::File every_dataset() {
  uff::File f;
  uff::Header151 h;
  h.records = {"model", "description", "taxi", "01-Jan-24 10:00:00", "01-Jan-24 10:00:00", "taxi", "02-Jan-24"};
  f.datasets.push_back({151, 0, h});
  uff::Units164 u;
  u.code = 7;
  u.description = "IN";
  u.length = 39.37007874015748;
  u.force = 0.2248089430997105;
  u.temperature = 1.8;
  u.temperature_offset = 459.67;
  f.datasets.push_back({164, 0, u});
  uff::Nodes n15;
  n15.type = 15;
  n15.nodes = {{1, 0, 0, 8, 1.5, -2.25, 3.0}, {12, 1, 2, 3, -0.125, 0.5, 1e-3}};
  f.datasets.push_back({15, 0, n15});
  uff::Nodes n2411;
  n2411.type = 2411;
  n2411.nodes = {{7, 0, 0, 11, 0.1234567890123456, -9.87654321e5, 1e-20}};
  f.datasets.push_back({2411, 0, n2411});
  uff::NodalData55 real;
  real.id = {"mode 1", "NONE", "NONE", "NONE", "NONE"};
  real.int_params = {1, 1};
  real.real_params = {4.62, 870.0, 0.016, 0.0};
  real.nodes = {1, 12};
  real.values = {1.0, -0.5, 0.25, 2.5e-3, 0.0, -1.0};
  f.datasets.push_back({55, 0, real});
  uff::NodalData55 cplx;
  cplx.analysis_type = 3;
  cplx.data_type = 5;
  cplx.int_params = {1, 2};
  cplx.real_params = {-0.5, 30.0, 0.0, 60.0, 0.0, 0.0};
  cplx.nodes = {1};
  cplx.values = {{1.0, 0.1}, {-0.5, 0.05}, {0.0, 0.0}};
  f.datasets.push_back({55, 0, cplx});
  uff::NodalData55 six;
  six.data_characteristic = 3;
  six.values_per_node = 6;
  six.int_params = {1, 3};
  six.real_params = {12.0, 1.0, 0.02, 0.0};
  six.nodes = {5};
  six.values = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  six.wide_values = true;
  f.datasets.push_back({55, 0, six});
  for (int type : {2, 4, 5, 6})
    for (bool even : {true, false}) {
      uff::Function58 d;
      d.id[0] = "FRF type " + std::to_string(type);
      d.ordinate_data_type = type;
      d.even = even;
      d.response_entity = "Acc 1";
      d.response_node = 12;
      d.response_direction = -3;
      d.reference_node = 1;
      d.reference_direction = 3;
      d.load_case = 2;
      d.abscissa = {18, 0, 0, 0, "Frequency", "Hz"};
      d.ordinate = {12, 1, 0, 0, "Acceleration", "in/s^2"};
      d.denominator = {13, 0, 1, 0, "Force", "lbf"};
      d.abscissa_min = 0.5;
      d.abscissa_increment = 0.25;
      for (int k = 0; k < 7; ++k) {
        d.x.push_back(even ? 0.5 + 0.25 * k : 0.5 + 0.25 * k * k);
        const bool c = type == 5 || type == 6;
        d.y.emplace_back(1.0 / (k + 1.5), c ? -0.125 * k : 0.0);
      }
      f.datasets.push_back({58, 0, d});
    }
  uff::Unsupported other;
  other.header = "    82";
  other.lines = {"         1         2         8", "line", "         1         2"};
  f.datasets.push_back({82, 0, other});
  return f;
}

TEST(UffRoundTrip, EverySupportedDataset) {
  const uff::File a = every_dataset();
  const std::string text = uff::format(a);
  const uff::File b = uff::parse(text, "written.uff");
  ASSERT_EQ(b.datasets.size(), a.datasets.size());
  EXPECT_EQ(get<uff::Header151>(b, 0).records, get<uff::Header151>(a, 0).records);
  const auto& u = get<uff::Units164>(b, 1);
  EXPECT_EQ(u.code, 7);
  EXPECT_EQ(u.description, "IN");
  EXPECT_DOUBLE_EQ(u.length, 39.37007874015748);  // D25.17: lossless
  EXPECT_DOUBLE_EQ(u.temperature_offset, 459.67);
  const auto& n15 = get<uff::Nodes>(b, 2);
  EXPECT_EQ(n15.type, 15);
  EXPECT_EQ(n15.nodes[1].label, 12);
  EXPECT_EQ(n15.nodes[1].displacement_cs, 2);
  EXPECT_DOUBLE_EQ(n15.nodes[1].z, 1e-3);
  const auto& n2411 = get<uff::Nodes>(b, 3);
  EXPECT_DOUBLE_EQ(n2411.nodes[0].x, 0.1234567890123456);
  EXPECT_DOUBLE_EQ(n2411.nodes[0].y, -9.87654321e5);
  const auto& real = get<uff::NodalData55>(b, 4);
  EXPECT_DOUBLE_EQ(real.frequency_hz(), 4.62);
  EXPECT_DOUBLE_EQ(real.modal_mass(), 870.0);
  EXPECT_DOUBLE_EQ(real.viscous_damping_ratio(), 0.016);
  EXPECT_EQ(real.nodes, (std::vector<int>{1, 12}));
  EXPECT_DOUBLE_EQ(real.values[3].real(), 2.5e-3);
  const auto& cplx = get<uff::NodalData55>(b, 5);
  EXPECT_TRUE(cplx.is_complex_mode());
  EXPECT_TRUE(cplx.is_complex());
  EXPECT_DOUBLE_EQ(cplx.values[1].imag(), 0.05);
  EXPECT_NEAR(cplx.frequency_hz(), std::abs(std::complex<double>(-0.5, 30.0)) / (2 * M_PI), 1e-12);
  EXPECT_DOUBLE_EQ(cplx.modal_a().imag(), 60.0);
  const auto& six = get<uff::NodalData55>(b, 6);
  EXPECT_EQ(six.values_per_node, 6);
  EXPECT_DOUBLE_EQ(six.values[5].real(), 6.0);
  for (size_t i = 7; i < 15; ++i) {
    const auto& x = get<uff::Function58>(a, i);
    const auto& y = get<uff::Function58>(b, i);
    SCOPED_TRACE(x.id[0] + (x.even ? " even" : " uneven"));
    EXPECT_EQ(y.ordinate_data_type, x.ordinate_data_type);
    EXPECT_EQ(y.even, x.even);
    EXPECT_EQ(y.response_entity, "Acc 1");
    EXPECT_EQ(y.response_node, 12);
    EXPECT_EQ(y.response_direction, -3);
    EXPECT_EQ(y.load_case, 2);
    EXPECT_EQ(y.ordinate.units_label, "in/s^2");
    EXPECT_EQ(y.denominator.force_exp, 1);
    ASSERT_EQ(y.y.size(), x.y.size());
    const double tol = x.is_double() ? 1e-12 : 1e-5;
    for (size_t k = 0; k < x.y.size(); ++k) {
      EXPECT_NEAR(y.x[k], x.x[k], 1e-5 * std::abs(x.x[k]));
      EXPECT_NEAR(y.y[k].real(), x.y[k].real(), tol * std::abs(x.y[k].real()));
      EXPECT_NEAR(y.y[k].imag(), x.y[k].imag(), tol * std::abs(x.y[k].imag()) + 1e-300);
    }
  }
  const auto& other = get<uff::Unsupported>(b, 15);
  EXPECT_EQ(other.lines.size(), 3u);
  EXPECT_EQ(uff::format(b), text);
}

TEST(UffRoundTrip, FileOnDisk) {
  const fs::path p = fs::temp_directory_path() / "taxi_test_uff_roundtrip.uff";
  uff::write(p, every_dataset());
  const uff::File b = uff::read(p);
  EXPECT_EQ(b.datasets.size(), every_dataset().datasets.size());
  EXPECT_EQ(b.datasets[4].line, uff::parse(uff::format(every_dataset()), "x").datasets[4].line);
  fs::remove(p);
}

// ---- property: pseudo-random datasets survive a write and a read ------------------------------
//
// Tolerances follow the field widths the writer uses: E13.5 keeps 6 significant digits, so a
// value comes back within half a unit of the 5th decimal of its mantissa (in [1, 10)): a relative
// error <= 5e-6; E20.12 keeps 13 digits: <= 5e-13; E25.16/D25.16 and D25.17 keep 17 or more,
// which is enough for any double to come back exactly. Integers and text come back exactly (text
// right-trimmed, labels and entity names trimmed and cut to their 20 and 10 columns: the
// generator makes them fit).

class RandomUff {
 public:
  explicit RandomUff(unsigned seed) : rng_(seed) {}

  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool coin() { return integer(0, 1) == 1; }
  // Values of either sign over 60 decades, and some zeros.
  double value() {
    if (integer(0, 19) == 0) return 0.0;
    const double v = std::pow(10.0, std::uniform_real_distribution<double>(-30.0, 30.0)(rng_));
    return coin() ? -v : v;
  }
  double positive() { return std::pow(10.0, std::uniform_real_distribution<double>(-6.0, 6.0)(rng_)); }
  // Printable text of 1..max_len characters that starts with a letter (no line can read as the
  // '-1' delimiter) and ends with a non-blank, blanks inside.
  std::string text(size_t max_len) {
    static const std::string letters = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
    static const std::string chars = letters + "0123456789 _-+*/()^.,:;=[]#%&'\"";
    const auto n = static_cast<size_t>(integer(1, static_cast<int>(max_len)));
    std::string t(1, letters[static_cast<size_t>(integer(0, static_cast<int>(letters.size()) - 1))]);
    while (t.size() < n) t += chars[static_cast<size_t>(integer(0, static_cast<int>(chars.size()) - 1))];
    while (t.back() == ' ') t.back() = 'x';
    return t;
  }
  std::array<std::string, 5> ids() { return {text(80), text(80), text(80), text(80), text(80)}; }
  uff::AxisUnits axis() { return {integer(0, 23), integer(-3, 3), integer(-3, 3), integer(-2, 2), text(20), text(20)}; }

  uff::Dataset dataset() {
    switch (integer(0, 5)) {
      case 0: {
        uff::Header151 h;
        for (int k = integer(1, 7); k > 0; --k) h.records.push_back(text(80));
        return {151, 0, h};
      }
      case 1: {
        uff::Units164 u;
        u.code = integer(1, 10);
        u.description = text(20);
        u.temperature_mode = integer(0, 2);
        u.length = positive();
        u.force = positive();
        u.temperature = positive();
        u.temperature_offset = value();
        return {164, 0, u};
      }
      case 2:
      case 3: {
        uff::Nodes n;
        n.type = integer(0, 1) == 0 ? 15 : 2411;
        for (int k = integer(1, 30); k > 0; --k)
          n.nodes.push_back(
              {integer(1, 99999999), integer(0, 999), integer(0, 999), integer(0, 15), value(), value(), value()});
        return {n.type, 0, n};
      }
      case 4: {
        uff::NodalData55 d;
        d.id = ids();
        d.analysis_type = coin() ? 2 : 3;
        d.data_type = coin() ? 2 : 5;
        d.data_characteristic = coin() ? 2 : 3;
        d.values_per_node = d.data_characteristic == 2 ? 3 : 6;
        d.specific_data_type = integer(0, 23);
        for (int k = integer(0, 10); k > 0; --k) d.int_params.push_back(integer(-99999999, 99999999));
        for (int k = integer(0, 12); k > 0; --k) d.real_params.push_back(value());
        d.wide_values = coin();
        for (int k = integer(1, 12); k > 0; --k) {
          d.nodes.push_back(integer(1, 99999999));
          for (int j = 0; j < d.values_per_node; ++j) d.values.emplace_back(value(), d.data_type == 5 ? value() : 0.0);
        }
        return {55, 0, d};
      }
      default: {
        uff::Function58 f;
        f.id = ids();
        f.function_type = integer(0, 27);
        f.function_id = integer(0, 99999);
        f.version = integer(0, 9999);
        f.load_case = integer(0, 99999);
        f.response_entity = text(10);
        f.response_node = integer(1, 99999999);
        f.response_direction = integer(-6, 6);
        f.reference_entity = text(10);
        f.reference_node = integer(1, 99999999);
        f.reference_direction = integer(-6, 6);
        f.ordinate_data_type = std::array{2, 4, 5, 6}[static_cast<size_t>(integer(0, 3))];
        f.even = coin();
        f.abscissa_min = value();
        f.abscissa_increment = positive();
        f.z_axis_value = value();
        f.abscissa = axis();
        f.ordinate = axis();
        f.denominator = axis();
        f.z_axis = axis();
        // Uneven abscissae grow by 0.1 % to 100 % a step, far more than E13.5's rounding, so
        // they still increase when read.
        double x = value();
        for (int k = integer(1, 40); k > 0; --k) {
          f.x.push_back(f.even ? f.abscissa_min + static_cast<double>(f.x.size()) * f.abscissa_increment : x);
          x += (std::abs(x) > 0.0 ? std::abs(x) : 1.0) * std::uniform_real_distribution<double>(1e-3, 1.0)(rng_);
          f.y.emplace_back(value(), f.is_complex() ? value() : 0.0);
        }
        return {58, 0, f};
      }
    }
  }

 private:
  std::mt19937 rng_;
};

// |read - written| within `rel` of |written| (0 for a lossless field: equal).
void expect_close(double read, double written, double rel, const std::string& what) {
  if (rel == 0.0)
    EXPECT_EQ(read, written) << what;
  else
    EXPECT_LE(std::abs(read - written), rel * std::abs(written)) << what << ": read " << read << ", wrote " << written;
}

void expect_same_axis(const uff::AxisUnits& a, const uff::AxisUnits& b) {
  EXPECT_EQ(a.specific_data_type, b.specific_data_type);
  EXPECT_EQ(a.length_exp, b.length_exp);
  EXPECT_EQ(a.force_exp, b.force_exp);
  EXPECT_EQ(a.temperature_exp, b.temperature_exp);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.units_label, b.units_label);
}

void expect_same_dataset(const uff::Dataset& r, const uff::Dataset& w) {
  constexpr double kE13 = 5e-6, kE20 = 5e-13, kExact = 0.0;
  ASSERT_EQ(r.type, w.type);
  ASSERT_EQ(r.content.index(), w.content.index());
  if (const auto* h = std::get_if<uff::Header151>(&w.content)) {
    EXPECT_EQ(std::get<uff::Header151>(r.content).records, h->records);
  } else if (const auto* u = std::get_if<uff::Units164>(&w.content)) {
    const auto& b = std::get<uff::Units164>(r.content);
    EXPECT_EQ(b.code, u->code);
    EXPECT_EQ(b.description, u->description);
    EXPECT_EQ(b.temperature_mode, u->temperature_mode);
    expect_close(b.length, u->length, kExact, "164 length");  // D25.17
    expect_close(b.force, u->force, kExact, "164 force");
    expect_close(b.temperature, u->temperature, kExact, "164 temperature");
    expect_close(b.temperature_offset, u->temperature_offset, kExact, "164 offset");
  } else if (const auto* n = std::get_if<uff::Nodes>(&w.content)) {
    const auto& b = std::get<uff::Nodes>(r.content);
    EXPECT_EQ(b.type, n->type);
    ASSERT_EQ(b.nodes.size(), n->nodes.size());
    const double rel = n->type == 15 ? kE13 : kExact;  // 3E13.5 or 3D25.16
    for (size_t i = 0; i < n->nodes.size(); ++i) {
      const auto &x = b.nodes[i], &y = n->nodes[i];
      EXPECT_EQ(x.label, y.label);
      EXPECT_EQ(x.definition_cs, y.definition_cs);
      EXPECT_EQ(x.displacement_cs, y.displacement_cs);
      EXPECT_EQ(x.color, y.color);
      expect_close(x.x, y.x, rel, "node x");
      expect_close(x.y, y.y, rel, "node y");
      expect_close(x.z, y.z, rel, "node z");
    }
  } else if (const auto* d = std::get_if<uff::NodalData55>(&w.content)) {
    const auto& b = std::get<uff::NodalData55>(r.content);
    EXPECT_EQ(b.id, d->id);
    EXPECT_EQ(b.model_type, d->model_type);
    EXPECT_EQ(b.analysis_type, d->analysis_type);
    EXPECT_EQ(b.data_characteristic, d->data_characteristic);
    EXPECT_EQ(b.specific_data_type, d->specific_data_type);
    EXPECT_EQ(b.data_type, d->data_type);
    EXPECT_EQ(b.values_per_node, d->values_per_node);
    EXPECT_EQ(b.int_params, d->int_params);
    ASSERT_EQ(b.real_params.size(), d->real_params.size());
    for (size_t i = 0; i < d->real_params.size(); ++i)
      expect_close(b.real_params[i], d->real_params[i], kE13, "55 record 8");  // 6E13.5
    EXPECT_EQ(b.nodes, d->nodes);
    EXPECT_EQ(b.wide_values, d->wide_values);
    ASSERT_EQ(b.values.size(), d->values.size());
    const double rel = d->wide_values ? kExact : kE13;  // 3E25.16 or 6E13.5
    for (size_t i = 0; i < d->values.size(); ++i) {
      expect_close(b.values[i].real(), d->values[i].real(), rel, "55 value re");
      expect_close(b.values[i].imag(), d->values[i].imag(), rel, "55 value im");
    }
  } else if (const auto* f = std::get_if<uff::Function58>(&w.content)) {
    const auto& b = std::get<uff::Function58>(r.content);
    EXPECT_EQ(b.id, f->id);
    EXPECT_EQ(b.function_type, f->function_type);
    EXPECT_EQ(b.function_id, f->function_id);
    EXPECT_EQ(b.version, f->version);
    EXPECT_EQ(b.load_case, f->load_case);
    EXPECT_EQ(b.response_entity, f->response_entity);
    EXPECT_EQ(b.response_node, f->response_node);
    EXPECT_EQ(b.response_direction, f->response_direction);
    EXPECT_EQ(b.reference_entity, f->reference_entity);
    EXPECT_EQ(b.reference_node, f->reference_node);
    EXPECT_EQ(b.reference_direction, f->reference_direction);
    EXPECT_EQ(b.ordinate_data_type, f->ordinate_data_type);
    EXPECT_EQ(b.even, f->even);
    expect_close(b.z_axis_value, f->z_axis_value, kE13, "58 z-axis value");  // record 7: 3E13.5
    expect_same_axis(b.abscissa, f->abscissa);
    expect_same_axis(b.ordinate, f->ordinate);
    expect_same_axis(b.denominator, f->denominator);
    expect_same_axis(b.z_axis, f->z_axis);
    ASSERT_EQ(b.y.size(), f->y.size());
    ASSERT_EQ(b.x.size(), f->x.size());
    const double rel = f->is_double() ? kE20 : kE13;
    for (size_t k = 0; k < f->y.size(); ++k) {
      if (f->even) {
        // x_k = min + k inc from record 7's E13.5 minimum and increment: each off by kE13 of
        // itself, plus the rounding of the product and sum on both sides (a few 1e-16 of
        // |min| + k inc, which bounds |x_k|).
        const double kd = static_cast<double>(k);
        const double bound = (kE13 + 1e-15) * (std::abs(f->abscissa_min) + kd * f->abscissa_increment);
        EXPECT_LE(std::abs(b.x[k] - f->x[k]), bound) << "58 even abscissa " << k;
      } else {
        expect_close(b.x[k], f->x[k], kE13, "58 uneven abscissa");  // E13.5 in every layout
      }
      expect_close(b.y[k].real(), f->y[k].real(), rel, "58 ordinate re");
      expect_close(b.y[k].imag(), f->y[k].imag(), rel, "58 ordinate im");
    }
  }
}

TEST(UffRoundTrip, PseudoRandomFilesReadBackToTheFieldPrecision) {
  for (unsigned seed = 1; seed <= 300; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomUff gen(seed);
    uff::File a;
    for (int k = gen.integer(1, 8); k > 0; --k) a.datasets.push_back(gen.dataset());
    const std::string text = uff::format(a);
    uff::File b;
    ASSERT_NO_THROW(b = uff::parse(text, "random.uff")) << text;
    ASSERT_EQ(b.datasets.size(), a.datasets.size());
    for (size_t i = 0; i < a.datasets.size(); ++i) {
      SCOPED_TRACE("dataset " + std::to_string(i) + " (" + std::to_string(a.datasets[i].type) + ")");
      expect_same_dataset(b.datasets[i], a.datasets[i]);
    }
    EXPECT_EQ(uff::format(b), text);         // and what was read is written back the same
    if (testing::Test::HasFailure()) break;  // one seed's report is enough
  }
}

TEST(UffUnits, OrdinateFactorsAndExponents) {
  uff::Units164 in;
  in.length = 39.37007874015748;
  in.force = 0.2248089430997105;
  uff::Function58 f;
  f.ordinate = {12, 1, 0, 0, "", ""};
  f.denominator = {13, 0, 1, 0, "", ""};
  // (in/s²)/lbf to (m/s²)/N: × 0.0254 / 4.448222
  EXPECT_NEAR(uff::ordinate_si_factor(f, in), 0.0254 / 4.4482216152605, 1e-12);
  f.ordinate = {12, 0, 0, 0, "", ""};  // exponents left 0: the data type's dimension is used
  EXPECT_NEAR(uff::ordinate_si_factor(f, in), 0.0254 / 4.4482216152605, 1e-12);
  EXPECT_EQ(uff::parse_direction("-Z"), -3);
  EXPECT_EQ(uff::parse_direction("+ry"), 5);
  EXPECT_EQ(uff::parse_direction("3"), 3);
  EXPECT_EQ(uff::parse_direction("Y-"), -2);
  EXPECT_THROW(uff::parse_direction("W"), std::invalid_argument);
  EXPECT_EQ(uff::direction_name(-4), "-RX");
}

TEST(UffRead, FortranDoubleExponentsTouchingNumbersAndCrLf) {
  const std::string text =
      "    -1\r\n   164\r\n         1SI                           2\r\n"
      "  1.0D+00  1.0d+00  1.00000000000000000D+00\r\n  2.73150000000000000D+02\r\n    -1\r\n"
      "    -1\n    15\n         3         0         0         1 1.00000E+00-2.00000E-120 3.00000E+00\n    -1\n";
  const uff::File f = uff::parse(text, "t.uff");
  ASSERT_EQ(f.datasets.size(), 2u);
  EXPECT_DOUBLE_EQ(get<uff::Units164>(f, 0).temperature_offset, 273.15);
  const auto& n = get<uff::Nodes>(f, 1).nodes.at(0);
  EXPECT_DOUBLE_EQ(n.y, -2e-120);
  EXPECT_DOUBLE_EQ(n.z, 3.0);
}

// ---- malformed files: each class names its line and dataset -----------------------------------

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
  try {
    (void)uff::parse(text, "bad.uff");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const uff::UffError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(where), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

const std::string k58Head =
    "    -1\n    58\nid1\nid2\nid3\nid4\nid5\n"
    "    4         0    0         0 NONE               5   3 NONE               1   3\n";
const std::string k58Axes =
    "        18    0    0    0 Frequency            Hz\n"
    "        12    0    0    0 Acceleration         m/s^2\n"
    "        13    0    0    0 Force                N\n"
    "         0    0    0    0 NONE                 NONE\n";

TEST(UffMalformed, EachClassIsRejectedWithItsLine) {
  expect_error("garbage\n", "bad.uff:1: ", "expected the dataset delimiter '-1'");
  expect_error("    -1\n   abc\n    -1\n", "bad.uff:2: ", "expected the dataset number alone");
  expect_error("    -1\n    58\nid\n", "bad.uff:1: dataset 58: ", "no closing '-1'");
  expect_error("    -1\n    58b     1     2        11        48     0     0           0           0\n",
               "bad.uff:2: dataset 58: ", "binary dataset 58b is not supported");
  // 58: a bad integer in record 6, an unknown ordinate type, too few and too many values, a bad
  // number, a record missing.
  expect_error(
      "    -1\n    58\nid1\nid2\nid3\nid4\nid5\n    4         0    0         0 NONE              x5   3 NONE           "
      "    1   3\n    -1\n",
      "bad.uff:8: dataset 58: ", "record 6 field 6 (response node)");
  expect_error(
      k58Head + "         3         2         1  1.0E+00  1.0E+00  0.0E+00\n" + k58Axes + "  1.0 2.0\n    -1\n",
      "bad.uff:9: dataset 58: ", "ordinate data type");
  expect_error(
      k58Head + "         5         2         1  1.0E+00  1.0E+00  0.0E+00\n" + k58Axes + "  1.0 2.0 3.0\n    -1\n",
      "bad.uff:15: dataset 58: ", "expected 4 values, the dataset closes after 3");
  expect_error(
      k58Head + "         2         2         1  1.0E+00  1.0E+00  0.0E+00\n" + k58Axes + "  1.0 2.0 3.0\n    -1\n",
      "bad.uff:14: dataset 58: ", "expected 2 values, this line brings the count to 3");
  expect_error(
      k58Head + "         2         2         1  1.0E+00  1.0E+00  0.0E+00\n" + k58Axes + "  1.0 x.0\n    -1\n",
      "bad.uff:14: dataset 58: ", "value 2: expected a finite number, got 'x.0'");
  expect_error(k58Head + "         2         2         1  1.0E+00  1.0E+00  0.0E+00\n    -1\n",
               "bad.uff:10: dataset 58: ", "record 8 (abscissa data characteristics) is missing");
  expect_error(
      k58Head + "         2         2         0  0.0E+00  0.0E+00  0.0E+00\n" + k58Axes + " 2.0 1.0 1.0 1.0\n    -1\n",
      "bad.uff:14: dataset 58: ", "the abscissa must increase");
  // 55: wrong count of values at a node, a bad data type.
  const std::string h55 = "    -1\n    55\nNONE\nNONE\nNONE\nNONE\nNONE\n";
  expect_error(
      h55 +
          "         1         2         2         8         2         3\n         2         4         1         1\n"
          "  1.0E+01  0.0E+00  0.0E+00  0.0E+00\n         1\n  1.0 2.0\n         2\n  1.0 2.0 3.0\n    -1\n",
      "bad.uff:14: dataset 55: ", "record 9: expected 1 integers (node number), got 3 fields");
  expect_error(h55 + "         1         2         2         8         3         3\n    -1\n",
               "bad.uff:8: dataset 55: ", "record 6 field 5 (data type): expected 2 (real) or 5 (complex)");
  // 164: a non-positive factor; 15: a short node record; 2411: the coordinates missing.
  expect_error(
      "    -1\n   164\n         1SI                           2\n  1.0D+00  0.0D+00  1.0D+00\n  273.15\n    -1\n",
      "bad.uff:4: dataset 164: ", "the force factor must be positive");
  expect_error("    -1\n    15\n         1         0         0         1  1.0  2.0\n    -1\n",
               "bad.uff:3: dataset 15: ", "expected 7 fields");
  expect_error("    -1\n  2411\n         1         0         0        11\n    -1\n",
               "bad.uff:4: dataset 2411: ", "record 2 (coordinates of node 1) is missing");
  // 151: more than seven records.
  expect_error("    -1\n   151\n1\n2\n3\n4\n5\n6\n7\n8\n    -1\n",
               "bad.uff:10: dataset 151: ", "unexpected line after record 7");
}

// Found by fuzz/fuzz_uff: a count from the file was reserved as it stood (2^31 complex values with
// their abscissa: 51 GB) before the values were read.
TEST(UffMalformed, HugeValueCountIsAnErrorNotAnAllocation) {
  expect_error(
      k58Head + "         6 2147483647         0  0.0E+00  0.0E+00  0.0E+00\n" + k58Axes + "  1.0 2.0 3.0\n    -1\n",
      "bad.uff:15: dataset 58: ", "expected 6442450941 values, the dataset closes after 3");
}

TEST(UffRead, MissingFile) { EXPECT_THROW(uff::read("/nonexistent/file.uff"), uff::UffError); }

// A folder or an empty file is not a UFF file of no datasets (`taxi uff` printed "0 datasets").
TEST(UffRead, DirectoryAndEmptyFileAreRejected) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("taxi_uff_empty_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  std::ofstream(d / "empty.uff") << "\n  \n";
  for (const auto& [path, word] : {std::pair{d, "directory"}, std::pair{d / "empty.uff", "empty"}}) {
    try {
      (void)uff::read(path);
      ADD_FAILURE() << "accepted " << path;
    } catch (const uff::UffError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(d);
}

}  // namespace
