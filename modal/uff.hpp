#pragma once
// Universal File Format, the exchange format of modal-test software (I-DEAS, Siemens Test.Lab,
// ME'scope, pyuff, ...): read and write datasets 151 (header), 164 (units), 15 and 2411 (nodes),
// 55 (data at nodes: mode shapes) and 58 (function data: FRFs, time histories); read the binary
// variant 58b (ASCII records 1-11, record 12 as IEEE 754 bytes), with the deviations Simcenter
// Test.Lab writes (line ends between the bytes and the closing -1, a byte count that disagrees
// with record 7). A 58b is written back as ASCII 58. Other datasets are kept verbatim (listed as
// unsupported, written back as they were read). Field layouts follow the published dataset
// definitions; see docs/gvt-import.md for what is read how.
//
// Errors are UffError "<file>:<line>: dataset <n>: <what>" ("<file>:<line>: <what>" outside any
// dataset); line numbers count the line ends inside binary data, as an editor does. Values are
// kept in the file's units; si_factor() converts with dataset 164.
#include <array>
#include <complex>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace taxi::modal::uff {

class UffError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Dataset 151: header. The seven records as text (right-trimmed); a file may hold fewer.
struct Header151 {
  std::vector<std::string> records;  // model name, description, program (DB), date/time created,
                                     // date/time saved, program (file), date/time written
};

// Dataset 164: units. A value in file units divided by the factor gives SI (factor = file units
// per SI unit: 1000 for mm, 39.37 for inch).
struct Units164 {
  int code = 1;  // 1 SI, 2 BG, 3 MG, 4 BA, 5 MM, 6 CM, 7 IN, 8 GM, 9 user, 10 MN
  std::string description = "SI";
  int temperature_mode = 2;  // 1 absolute, 2 relative; 0 = field absent in the file
  double length = 1.0, force = 1.0, temperature = 1.0;
  double temperature_offset = 273.15;
};

struct Node {
  int label = 0;
  int definition_cs = 0, displacement_cs = 0, color = 0;
  double x = 0.0, y = 0.0, z = 0.0;  // in the definition coordinate system, file length units
};

// Dataset 15 (single precision) or 2411 (double precision): nodes.
struct Nodes {
  int type = 2411;  // 15 or 2411: the layout it is written in
  std::vector<Node> nodes;
};

// Dataset 55: data at nodes (here: normal or complex mode shapes, or other nodal results).
struct NodalData55 {
  std::array<std::string, 5> id{"NONE", "NONE", "NONE", "NONE", "NONE"};
  int model_type = 1;               // 1 structural
  int analysis_type = 2;            // 2 normal mode, 3 complex eigenvalue (1st order), 7 (2nd order),
                                    // 5 frequency response, 4 transient, 1 static, 6 buckling
  int data_characteristic = 2;      // 1 scalar, 2 3-DOF translation, 3 6-DOF translation+rotation
  int specific_data_type = 8;       // 8 displacement, 11 velocity, 12 acceleration, ...
  int data_type = 2;                // 2 real, 5 complex
  int values_per_node = 3;          // NDV
  std::vector<int> int_params;      // record 7 after NINT, NREAL: load case, mode number, ...
  std::vector<double> real_params;  // record 8: normal mode: frequency (Hz), modal mass, viscous
                                    // damping ratio, hysteretic damping ratio; complex: Re/Im of
                                    // the eigenvalue (rad/s), of modal A and of modal B
  std::vector<int> nodes;
  std::vector<std::complex<double>> values;  // [node * NDV + k]; real data: imaginary part 0
  // Writer option (not part of the format): record 10 in 3E25.16 instead of 6E13.5, lossless.
  // Readers that split on blanks (pyuff, this one) read it; strict fixed-width ones may not.
  bool wide_values = false;

  [[nodiscard]] bool is_complex() const { return data_type == 5; }
  [[nodiscard]] bool is_normal_mode() const { return analysis_type == 2; }
  [[nodiscard]] bool is_complex_mode() const { return analysis_type == 3 || analysis_type == 7; }
  [[nodiscard]] int load_case() const { return int_param(0); }
  [[nodiscard]] int mode_number() const { return int_param(1); }
  [[nodiscard]] double real_param(size_t i) const { return i < real_params.size() ? real_params[i] : 0.0; }
  [[nodiscard]] int int_param(size_t i) const { return i < int_params.size() ? int_params[i] : 0; }
  // Normal mode (analysis type 2): record 8 fields 1-4.
  [[nodiscard]] double frequency_hz() const;  // complex modes: |λ| / 2π
  [[nodiscard]] double modal_mass() const { return is_normal_mode() ? real_param(1) : 0.0; }
  [[nodiscard]] double viscous_damping_ratio() const;  // complex modes: −Re λ / |λ|
  [[nodiscard]] double hysteretic_damping_ratio() const { return is_normal_mode() ? real_param(3) : 0.0; }
  // Complex modes (analysis type 3 or 7).
  [[nodiscard]] std::complex<double> eigenvalue() const { return {real_param(0), real_param(1)}; }
  [[nodiscard]] std::complex<double> modal_a() const { return {real_param(2), real_param(3)}; }
  [[nodiscard]] std::complex<double> modal_b() const { return {real_param(4), real_param(5)}; }
};

// Records 8-11 of dataset 58: what an axis holds and in which units.
struct AxisUnits {
  int specific_data_type = 0;  // 0 unknown, 1 general, 8 displacement, 9 reaction force,
                               // 11 velocity, 12 acceleration, 13 excitation force, 17 time,
                               // 18 frequency, ...
  int length_exp = 0, force_exp = 0, temperature_exp = 0;
  std::string label = "NONE", units_label = "NONE";
};

// Dataset 58: function at a nodal DOF.
struct Function58 {
  std::array<std::string, 5> id{"NONE", "NONE", "NONE", "NONE", "NONE"};
  int function_type = 4;  // 0 general, 1 time response, 2 auto spectrum, 3 cross spectrum, 4 FRF,
                          // 5 transmissibility, 6 coherence, ... 9 PSD, 12 spectrum
  int function_id = 0, version = 0, load_case = 0;
  std::string response_entity = "NONE";
  int response_node = 0, response_direction = 0;  // direction 0 scalar, ±1..±3 X/Y/Z, ±4..±6 rot
  std::string reference_entity = "NONE";
  int reference_node = 0, reference_direction = 0;
  int ordinate_data_type = 6;  // 2 real single, 4 real double, 5 complex single, 6 complex double
  bool even = true;            // even abscissa: x = abscissa_min + k * abscissa_increment
  double abscissa_min = 0.0, abscissa_increment = 0.0, z_axis_value = 0.0;
  AxisUnits abscissa, ordinate, denominator, z_axis;
  std::vector<double> x;                // abscissa of every value (computed when even)
  std::vector<std::complex<double>> y;  // ordinate; real data: imaginary part 0
  // Read from a binary 58b (record 12 as bytes; the writer writes ASCII 58): byte order of the
  // file, 1 little-endian, 2 big-endian; 0 = ASCII.
  int binary_byte_order = 0;

  [[nodiscard]] bool is_complex() const { return ordinate_data_type == 5 || ordinate_data_type == 6; }
  [[nodiscard]] bool is_double() const { return ordinate_data_type == 4 || ordinate_data_type == 6; }
};

// Any other dataset: its lines after the dataset-number line, kept to be written back.
struct Unsupported {
  std::string header;  // the dataset-number line as read
  std::vector<std::string> lines;
};

using Content = std::variant<Header151, Units164, Nodes, NodalData55, Function58, Unsupported>;

struct Dataset {
  int type = 0;  // dataset number
  int line = 0;  // line of its opening -1 in the file it was read from (0 = not read)
  Content content;
};

struct File {
  std::vector<Dataset> datasets;
  // What the reader tolerated and the user may want to know ("<file>:<line>: dataset 58: ..."):
  // a 58b byte count that disagrees with record 7, ... Not written.
  std::vector<std::string> notes;

  // The units in force for dataset i: the last 164 before it (SI when there is none).
  [[nodiscard]] Units164 units_for(size_t i) const;
  [[nodiscard]] bool has_units() const;
};

// Reads a file (bytes as they are: non-ASCII text is kept). file_name is used in messages.
File read(const std::filesystem::path& path);
File parse(std::string_view text, const std::string& file_name);

// Writes the datasets in the layouts of the definitions (see docs/gvt-import.md).
std::string format(const File& file);
void write(const std::filesystem::path& path, const File& file);

// ---- helpers ---------------------------------------------------------------------------------
// "+X", "-Z", "+RX", "scalar" for a direction code; "?<n>" for anything else.
std::string direction_name(int direction);
// Parses "+X", "X", "-Z", "+RZ", "Z-" ... or "3"; throws std::invalid_argument.
int parse_direction(const std::string& text);
// "FRF", "time response", ... for a function type code.
std::string function_type_name(int type);
// "displacement", "acceleration", ... for a specific data type code.
std::string data_type_name(int type);
// SI value = file value * factor, for a quantity of the given length / force / temperature
// exponents (temperature: factor only, no offset).
double si_factor(const Units164& units, int length_exp, int force_exp, int temperature_exp);
// The exponents of an axis, or, when the file gives all three as 0 for a dimensional data type
// (displacement, velocity, acceleration, force, pressure, mass), the dimension of that type.
std::array<int, 3> axis_exponents(const AxisUnits& axis);
// Factor converting an ordinate (numerator over denominator) of dataset 58 to SI.
double ordinate_si_factor(const Function58& f, const Units164& units);
// Text as valid UTF-8: kept when it is, otherwise read as Latin-1 (as old tools write it).
std::string to_utf8(std::string_view text);

}  // namespace taxi::modal::uff
