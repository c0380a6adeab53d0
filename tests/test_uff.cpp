// UFF reader and writer: real files written by other tools load (../shared/data/uff-samples, values
// read from the files by eye), every supported dataset round-trips, each class of malformed file
// is rejected with its line and dataset.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "modal/uff.hpp"

namespace {

namespace uff = taxi::modal::uff;
namespace fs = std::filesystem;

const fs::path kSamples = fs::path(TAXI_SHARED_DIR) / "data" / "uff-samples";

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
  expect_error("    -1\n   abc\n    -1\n", "bad.uff:2: ", "expected a dataset number");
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
