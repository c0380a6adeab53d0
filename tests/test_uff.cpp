// UFF reader and writer: real files written by other tools load (tests/data/uff, values
// read from the files by eye), every supported dataset round-trips, each class of malformed file
// is rejected with its line and dataset; binary 58b files, as the definition and as Test.Lab
// write them, read to the numbers of their ASCII 58 equivalent.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>

#include "modal/gvt_uff.hpp"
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
               "bad.uff:3: dataset 58: ", "record 1 is missing: the file ends before it");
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

// ---- record 6: an entity name longer than its 10 columns ----------------------------------------

TEST(UffMalformed, EntityNameOverflowingItsColumnsIsNamedAsSuch) {
  const std::string r7 = "         2         2         1  1.0E+00  1.0E+00  0.0E+00\n";
  // "LEFT_WINGTIP" (12 characters) written with %-10s: the rest of the record moves 2 columns.
  expect_error(
      "    -1\n    58\nid1\nid2\nid3\nid4\nid5\n"
      "    4         0    0         0 LEFT_WINGTIP         5   3 NONE               1   3\n" +
          r7 + k58Axes + "  1.0 2.0\n    -1\n",
      "bad.uff:8: dataset 58: ",
      "record 6 field 5 (response entity name, columns 32-41): 'LEFT_WINGTIP' overflows its 10 columns "
      "into field 6 (response node, columns 42-51)");
  expect_error(
      "    -1\n    58\nid1\nid2\nid3\nid4\nid5\n"
      "    4         0    0         0 NONE               5   3 SHAKER_NOSE1         1   3\n" +
          r7 + k58Axes + "  1.0 2.0\n    -1\n",
      "bad.uff:8: dataset 58: ",
      "record 6 field 8 (reference entity name, columns 57-66): 'SHAKER_NOSE1' overflows its 10 columns "
      "into field 9 (reference node, columns 67-76)");
  // Exactly 10 characters fill the field and read.
  const uff::File f = uff::parse(
      "    -1\n    58\nid1\nid2\nid3\nid4\nid5\n"
      "    4         0    0         0 LEFT_WING1         5   3 SHAKER_NOS         1   3\n" +
          r7 + k58Axes + "  1.0 2.0\n    -1\n",
      "ok.uff");
  EXPECT_EQ(get<uff::Function58>(f, 0).response_entity, "LEFT_WING1");
  EXPECT_EQ(get<uff::Function58>(f, 0).response_node, 5);
  EXPECT_EQ(get<uff::Function58>(f, 0).reference_entity, "SHAKER_NOS");
}

// ---- dataset 58b --------------------------------------------------------------------------------
// The files are made here byte by byte: the values' IEEE bytes by memcpy (reversed for the other
// byte order), the ASCII records with printf; nothing of the reader's is used.

struct Spec58 {
  int type = 2;  // ordinate data type
  bool even = true;
  std::vector<double> x, re, im;  // x only when uneven; im only when complex
};

// Dyadic values of at most 6 significant digits: exact in float, in double and in E13.5.
Spec58 dyadic(int type, bool even, size_t n) {
  Spec58 s;
  s.type = type;
  s.even = even;
  for (size_t k = 0; k < n; ++k) {
    const double kk = static_cast<double>(k);
    if (!even) s.x.push_back(1.5 + 0.25 * kk * kk);
    s.re.push_back((k % 2 ? -1.0 : 1.0) * 0.0625 * (kk + 1.0) * (k == 3 ? 16384.0 : 1.0));
    if (type == 5 || type == 6) s.im.push_back(3.90625e-3 * (kk - 2.0));
  }
  return s;
}

bool is_double(int type) { return type == 4 || type == 6; }
bool is_complex(int type) { return type == 5 || type == 6; }
size_t count_values(const Spec58& s) { return s.re.size() * ((s.even ? 1 : 2) + (is_complex(s.type) ? 1 : 0)); }

// Record 12's values in the order of the ASCII record.
std::vector<double> interleaved(const Spec58& s) {
  std::vector<double> v;
  for (size_t k = 0; k < s.re.size(); ++k) {
    if (!s.even) v.push_back(s.x[k]);
    v.push_back(s.re[k]);
    if (is_complex(s.type)) v.push_back(s.im[k]);
  }
  return v;
}

std::string ieee_bytes(double v, bool dbl, bool big_endian) {
  unsigned char b[8];
  const size_t w = dbl ? 8 : 4;
  if (dbl) {
    std::memcpy(b, &v, 8);
  } else {
    const auto f = static_cast<float>(v);
    std::memcpy(b, &f, 4);
  }
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + w);
  return {reinterpret_cast<const char*>(b), w};
}

std::string printf_line(const char* format, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

// Records 1-11 (each followed by eol).
std::string records_1_to_11(const Spec58& s, const std::string& eol) {
  std::string t;
  for (const char* id : {"FRF wing tip", "NONE", "01-Jan-24 12:00:00", "NONE", "NONE"}) t += std::string(id) + eol;
  t += "    4         0    0         0 NONE              11   3 NONE               1   3" + eol;
  t += printf_line("%10d%10d%10d%13.5E%13.5E%13.5E", s.type, static_cast<int>(s.re.size()), s.even ? 1 : 0,
                   s.even ? 0.5 : 0.0, s.even ? 0.25 : 0.0, 0.0) +
       eol;
  for (const char* a :
       {"        18    0    0    0 Frequency            Hz", "        12    0    0    0 Acceleration         m/s^2",
        "        13    0    0    0 Force                N", "         0    0    0    0 NONE                 NONE"})
    t += a + eol;
  return t;
}

std::string ascii_58(const Spec58& s) {
  std::string t = "    -1\n    58\n" + records_1_to_11(s, "\n");
  const auto v = interleaved(s);
  for (size_t k = 0; k < v.size(); ++k) t += printf_line("%20.12E", v[k]) + ((k + 1) % 4 == 0 ? "\n" : "");
  if (v.size() % 4) t += "\n";
  return t + "    -1\n";
}

struct Layout58b {
  std::string eol = "\n";          // of the ASCII lines
  std::string before_close;        // between the bytes and the closing "    -1"
  std::string after_close = "\n";  // after it ("" at the end of the file)
  bool big_endian = false;
  long long stated_bytes = -1;  // the 58b line's count (-1: the right one)
};

std::string binary_58b(const Spec58& s, const Layout58b& l) {
  const bool dbl = is_double(s.type);
  const long long bytes = static_cast<long long>(count_values(s) * (dbl ? 8 : 4));
  std::string t = "    -1" + l.eol;
  t += printf_line("%6d%1s%6d%6d%12d%12lld%6d%6d%12d%12d", 58, "b", l.big_endian ? 2 : 1, 2, 11,
                   l.stated_bytes < 0 ? bytes : l.stated_bytes, 0, 0, 0, 0) +
       l.eol;
  t += records_1_to_11(s, l.eol);
  for (double v : interleaved(s)) t += ieee_bytes(v, dbl, l.big_endian);
  return t + l.before_close + "    -1" + l.after_close;
}

void expect_same_function(const uff::Function58& b, const uff::Function58& a) {
  EXPECT_EQ(b.ordinate_data_type, a.ordinate_data_type);
  EXPECT_EQ(b.even, a.even);
  EXPECT_EQ(b.response_node, a.response_node);
  EXPECT_EQ(b.reference_direction, a.reference_direction);
  EXPECT_EQ(b.id, a.id);
  ASSERT_EQ(b.x.size(), a.x.size());
  for (size_t k = 0; k < a.x.size(); ++k) {
    EXPECT_EQ(b.x[k], a.x[k]) << k;
    EXPECT_EQ(b.y[k], a.y[k]) << k;
  }
}

TEST(Uff58b, EveryTypeAndSpacingReadsToTheNumbersOfItsAsciiEquivalent) {
  for (int type : {2, 4, 5, 6})
    for (bool even : {true, false})
      for (bool big : {false, true}) {
        SCOPED_TRACE("type " + std::to_string(type) + (even ? " even" : " uneven") + (big ? " big" : " little"));
        const Spec58 s = dyadic(type, even, 7);
        Layout58b l;
        l.big_endian = big;
        const uff::File b = uff::parse(binary_58b(s, l), "b.uff");
        const uff::File a = uff::parse(ascii_58(s), "a.uff");
        ASSERT_EQ(b.datasets.size(), 1u);
        EXPECT_TRUE(b.notes.empty());
        const auto& fb = get<uff::Function58>(b, 0);
        EXPECT_EQ(fb.binary_byte_order, big ? 2 : 1);
        expect_same_function(fb, get<uff::Function58>(a, 0));
      }
}

// The layouts that Simcenter Test.Lab and others write (pyuff issues #38, #61, #88, PRs #92,
// #103): line ends between the bytes and the closing -1, CR LF line ends, a closing -1 at the end
// of the file without a line end, a byte count that disagrees with record 7.
TEST(Uff58b, TestLabLayoutsRead) {
  const Spec58 s = dyadic(5, true, 9);
  const uff::File a = uff::parse(ascii_58(s), "a.uff");
  struct Case {
    const char* name;
    Layout58b l;
    bool note;
  };
  const long long right = static_cast<long long>(count_values(s) * 4);
  const std::vector<Case> cases = {
      {"definition: the -1 right after the bytes", {}, false},
      {"CR LF after the bytes (Test.Lab 2021, pyuff #61/#88)", {"\r\n", "\r\n", "\r\n", false, -1}, false},
      {"LF after the bytes (pyuff #38)", {"\n", "\n", "\n", false, -1}, false},
      {"two line ends after the bytes", {"\r\n", "\r\n\r\n", "\r\n", false, -1}, false},
      {"closing -1 at the end of the file, no line end", {"\n", "", "", false, -1}, false},
      {"CR LF, then a closing -1 without a line end", {"\r\n", "\r\n", "", false, -1}, false},
      {"byte count counts the CR LF", {"\r\n", "\r\n", "\r\n", false, right + 2}, true},
      {"byte count of single precision for double (old pyuff)", {"\n", "", "\n", false, right / 2}, true},
      {"byte count 0", {"\n", "", "\n", true, 0}, true},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string text = binary_58b(s, c.l);
    const uff::File b = uff::parse(text, "b.uff");
    ASSERT_EQ(b.datasets.size(), 1u);
    expect_same_function(get<uff::Function58>(b, 0), get<uff::Function58>(a, 0));
    ASSERT_EQ(b.notes.size(), c.note ? 1u : 0u);
    if (c.note) {
      EXPECT_NE(b.notes[0].find("b.uff:2: dataset 58: the 58b line says " + std::to_string(c.l.stated_bytes) +
                                " bytes of binary data, record 7 18 values of 4 bytes"),
                std::string::npos)
          << b.notes[0];
    }
  }
}

// Datasets before and after binary ones: the bytes may hold '\n' and even "    -1\n"; the line
// numbers after them count the line ends in the bytes, as an editor does.
TEST(Uff58b, BytesThatLookLikeDelimitersAndTheLineNumbersAfterThem) {
  Spec58 s = dyadic(4, true, 3);
  // "    -1\n\n" as the bytes of a little-endian double.
  char tricky[8] = {' ', ' ', ' ', ' ', '-', '1', '\n', '\n'};
  // The double whose little-endian bytes these are, on either host.
  if (std::endian::native == std::endian::big) std::reverse(tricky, tricky + 8);
  double v = 0.0;
  std::memcpy(&v, tricky, 8);
  ASSERT_TRUE(std::isfinite(v));
  s.re[1] = v;
  const std::string head = "    -1\n   151\nmodel\n    -1\n";
  const std::string b1 = binary_58b(s, {"\r\n", "\r\n", "\r\n", false, -1});
  const std::string b2 = binary_58b(s, {});
  const std::string tail = "    -1\n   164\n         1SI                           2\n  1.0  1.0  1.0\n  273.15\n";
  const std::string text = head + b1 + b2 + tail + "    -1\n";
  const uff::File f = uff::parse(text, "mixed.uff");
  ASSERT_EQ(f.datasets.size(), 4u);
  EXPECT_EQ(get<uff::Function58>(f, 1).y[1].real(), v);
  EXPECT_EQ(get<uff::Function58>(f, 2).y[1].real(), v);
  const auto line_of = [&](size_t offset) { return 1 + std::count(text.begin(), text.begin() + offset, '\n'); };
  EXPECT_EQ(f.datasets[1].line, line_of(head.size()));
  EXPECT_EQ(f.datasets[2].line, line_of(head.size() + b1.size()));
  EXPECT_EQ(f.datasets[3].line, line_of(head.size() + b1.size() + b2.size()));
  // An error after the binary datasets names the line an editor shows.
  const std::string bad = head + b1 + b2 + "    -1\n   164\n         x\n    -1\n";
  const long long bad_line = line_of(head.size() + b1.size() + b2.size()) + 2;
  expect_error(bad, "bad.uff:" + std::to_string(bad_line) + ": dataset 164: ", "record 1 field 1 (units code)");
}

// Noisy single-precision data (not dyadic): the binary values are the floats nearest to the
// numbers; an ASCII export of them (E13.5) is within half a unit of its 6th digit.
TEST(Uff58b, NoisySinglePrecisionAgreesWithItsSixDigitAsciiExport) {
  std::mt19937 rng(58);
  std::normal_distribution<double> noise(0.0, 1.0);
  Spec58 s;
  s.type = 5;
  for (int k = 0; k < 400; ++k) {
    const double f = 0.5 + 0.25 * k;
    const std::complex<double> h = 1.0 / std::complex<double>(40.0 * 40.0 - f * f, 2.0 * 0.02 * 40.0 * f);
    s.re.push_back(h.real() * (1.0 + 0.01 * noise(rng)));
    s.im.push_back(h.imag() * (1.0 + 0.01 * noise(rng)));
  }
  const uff::File b = uff::parse(binary_58b(s, {"\r\n", "\r\n", "\r\n", false, -1}), "b.uff");
  std::string ascii = "    -1\n    58\n" + records_1_to_11(s, "\n");
  const auto v = interleaved(s);
  for (size_t k = 0; k < v.size(); ++k)
    ascii += printf_line("%13.5E", static_cast<double>(static_cast<float>(v[k]))) + ((k + 1) % 6 == 0 ? "\n" : "");
  const uff::File a = uff::parse(ascii + "\n    -1\n", "a.uff");
  const auto& fb = get<uff::Function58>(b, 0);
  const auto& fa = get<uff::Function58>(a, 0);
  ASSERT_EQ(fb.y.size(), fa.y.size());
  double worst = 0.0;
  for (size_t k = 0; k < fb.y.size(); ++k) {
    EXPECT_EQ(fb.y[k].real(), static_cast<double>(static_cast<float>(s.re[k])));
    for (const auto& [x, y] : {std::pair{fb.y[k].real(), fa.y[k].real()}, std::pair{fb.y[k].imag(), fa.y[k].imag()}})
      worst = std::max(worst, std::abs(x - y) / std::abs(x));
  }
  EXPECT_LE(worst, 5.0000001e-6);
  EXPECT_GT(worst, 1e-6);  // the ASCII export is rounded, the binary data are not
  // Through the FRF import: the same set as from the ASCII file, to the same rounding.
  std::vector<std::string> notes;
  const auto hb = taxi::modal::frf_set_from_uff(b, "b.uff", notes);
  const auto ha = taxi::modal::frf_set_from_uff(a, "a.uff", notes);
  ASSERT_EQ(hb.h.rows(), ha.h.rows());
  EXPECT_LE(((hb.h - ha.h).cwiseAbs().array() / hb.h.cwiseAbs().array()).maxCoeff(), 7.1e-6);
}

// Truncated and garbled 58b files: an error naming the file, the line, the dataset and what was
// expected; never a crash, a hang or an allocation the file's counts ask for.
TEST(Uff58b, TruncatedAndGarbledFilesAreRefusedWithWhatWasExpected) {
  const Spec58 s = dyadic(6, false, 4);  // 12 doubles, 96 bytes
  const std::string good = binary_58b(s, {});
  const size_t data = good.find("NONE                 NONE\n") + 26;  // first byte of record 12
  ASSERT_EQ(good.size(), data + 96 + 7);
  // The file ends inside the bytes.
  expect_error(good.substr(0, data + 50), "bad.uff:14: dataset 58: ",
               "record 12 (binary data): expected 12 values of 8 bytes (4 points, ordinate data type 6 in record "
               "7) = 96 bytes, the file ends after 50");
  // ... or right after them, or the closing -1 is missing before the next dataset.
  expect_error(good.substr(0, data + 96),
               "bad.uff:14: dataset 58: ", "then the closing '    -1', got the end of the file");
  expect_error(good.substr(0, data + 96) + "   151\n", "dataset 58: ", "then the closing '    -1', got '   151\\x0A'");
  // Record 7 says 5 points, the bytes hold 4 (the 58b line says 96): the closing -1 is not where
  // record 7 puts it.
  {
    std::string t = good;
    const size_t r7 = t.find("         6         4         0");
    t.replace(r7, 30, "         6         5         0");
    expect_error(t, "dataset 58: ",
                 "expected 15 values of 8 bytes (5 points, ordinate data type 6 in record 7) = 120 bytes (the 58b "
                 "line says 96), the file ends after 103");
    expect_error(t + "    -1\n   151\nx\n    -1\n", "dataset 58: ",
                 "the 58b line says 96 bytes, and the closing '-1' follows that many: record 7 and the byte count "
                 "disagree");
  }
  // The 58b line: fields missing, not numbers, out of range.
  const std::string rest = good.substr(good.find("FRF wing tip") - 0);
  const auto with_id = [&](const std::string& id) { return "    -1\n" + id + "\n" + rest; };
  expect_error(with_id("    58b"), "bad.uff:2: dataset 58: ", "the 58b line: field 3 (byte ordering) is missing");
  expect_error(with_id("    58b     1     x          11          96"),
               "bad.uff:2: dataset 58: ", "field 4 (floating-point format): expected a non-negative integer, got 'x'");
  expect_error(with_id("    58b     3     2          11          96"), "bad.uff:2: dataset 58: ",
               "field 3 (byte ordering): expected 1 (little-endian) or 2 (big-endian), got 3");
  expect_error(with_id("    58b     1     3          11          96"),
               "bad.uff:2: dataset 58: ", "field 4 (floating-point format): expected 2 (IEEE 754), got 3 (IBM 370)");
  expect_error(with_id("    58b     1     2          12          96"),
               "bad.uff:2: dataset 58: ", "field 5 (number of ASCII lines): expected 11");
  expect_error(with_id("    55b     1     2          11          96"),
               "bad.uff:2: dataset 55: ", "binary dataset 55b is not supported");
  // The header cut short by the end of the file or by a -1; a bad record 7.
  expect_error(good.substr(0, good.find("    4         0")),
               "bad.uff:8: dataset 58: ", "record 6 is missing: the file ends before it");
  expect_error(good.substr(0, good.find("    4         0")) + "    -1\n",
               "bad.uff:8: dataset 58: ", "record 6 is missing: the dataset closes before it");
  {
    std::string t = good;
    t.replace(t.find("         6         4"), 20, "         6         y");
    expect_error(t, "bad.uff:9: dataset 58: ", "record 7 field 2 (number of values): expected an integer, got 'y'");
  }
  // A count of 2^31 - 1 points: an error, not 51 GB.
  {
    std::string t = good;
    t.replace(t.find("         6         4"), 20, "         6 2147483647");
    expect_error(t, "bad.uff:14: dataset 58: ", "= 51539607528 bytes (the 58b line says 96), the file ends after 103");
  }
  // A NaN among the values; an abscissa that does not increase.
  {
    std::string t = good;
    t.replace(data + 8, 8, ieee_bytes(std::nan(""), true, false));
    expect_error(t, "bad.uff:14: dataset 58: ", "value 2 (bytes 9-16) is not a finite number (NaN)");
    t = good;
    t.replace(data + 24, 8, ieee_bytes(-1.0, true, false));
    expect_error(t, "bad.uff:14: dataset 58: ", "record 12: the abscissa must increase, value 2 (-1) follows 1.5");
  }
}

// What the fuzz target starts from (tests/data/uff/ is its seed corpus) also reads here.
TEST(Uff58b, RealFileFromPyuffReads) {
  const uff::File f = uff::read(kSamples / "binary8byte.uff");
  ASSERT_EQ(f.datasets.size(), 1u);
  const auto& d = get<uff::Function58>(f, 0);
  EXPECT_EQ(d.binary_byte_order, 1);
  EXPECT_EQ(d.ordinate_data_type, 4);
  ASSERT_EQ(d.y.size(), 250u);
  EXPECT_DOUBLE_EQ(d.x[249], 2.49);
  EXPECT_EQ(d.response_entity, "sine 5 Hz");
  // A 5 Hz sine sampled at 100 Hz: sample 5 is its peak.
  EXPECT_NEAR(d.y[5].real(), 1.0, 1e-7);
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
