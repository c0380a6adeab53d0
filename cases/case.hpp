#pragma once
// A case: everything the solvers need about one aircraft, read from a TOML case file
// (format documented in cases/README.md).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <optional>

#include "gear/gear.hpp"
#include "modal/modal_model.hpp"
#include "runway/shaker_input.hpp"

namespace taxi::cases {

// Rigid-body mass properties as stated by the case author: used to check the modal model's own
// static equilibrium (three-point balance), never to replace it.
struct MassProperties {
  double mass_kg = 0.0;
  double x_cg_m = 0.0;
  double y_cg_m = 0.0;
  double gravity_m_per_s2 = 9.81;
};

// A shaker test of the case ([shaker]): what drives the tyres in a rig run (time domain).
struct ShakerSpec {
  std::string kind;                              // "swept_sine" or "time_file"
  runway::SweptSine sweep;                       // kind == "swept_sine"
  std::optional<runway::ShakerHistory> history;  // kind == "time_file"
  std::string file;                              // the CSV path as resolved
  std::vector<std::string> driven_gears;         // empty: every gear
};

struct Case {
  std::filesystem::path source;  // the case file it was read from
  std::string name;              // [case] name
  std::string description;
  modal::ModalModel modal;        // already reduced to the selected mode subset
  std::vector<gear::Gear> gears;  // one per gear point, in the order of the case file
  MassProperties mass;
  std::vector<std::string> output_channels;  // default channel list ("point.quantity"); may be empty
  std::optional<ShakerSpec> shaker;          // [shaker], optional
  // Every file the loader read: the case file, then its CSV tables (so that a command can refuse
  // an output that would overwrite one of them). Empty for a case built in memory.
  std::vector<std::filesystem::path> files;
};

// Reads and validates a case file. Throws CaseError with file, key and (where known) line.
Case load_case(const std::filesystem::path& path);

// As load_case(path), with overrides "key = value" applied to the parsed TOML before it is
// validated (so an overridden value is checked like one of the file). key: dotted path of a key
// the file has, array elements by 1-based index as in the loader's messages
// ("mass.mass_kg = 6000", "gear[2].strut.gas.p0_pa = 4.5e6", "modes.table[1].gen_mass_kg = 900");
// value: a TOML value. A key the file does not have, or a value that is not TOML, is a CaseError
// naming the override. Values in CSV tables cannot be overridden.
Case load_case(const std::filesystem::path& path, const std::vector<std::string>& overrides);

// The built-in YF-16 case shipped in cases/yf16/.
std::filesystem::path builtin_case_path(const std::string& name = "yf16");

class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace taxi::cases
