#pragma once
// A sweep specification (TOML, docs/sweep.md): a Cartesian product of case-parameter overrides,
// strut configuration, runway profile kind and parameters, and taxi speed, plus the time
// settings shared by every case. Cases are numbered by their index in the product: the first
// axis varies slowest, the last (speed) fastest,
//   index = Σ_a i_a Π_{b>a} n_b,
// so the parameters of a case follow from its index alone (any thread or rank can run any case).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ride/iso2631_weighting.hpp"
#include "runway/profile.hpp"
#include "solvers/frf_result.hpp"

namespace taxi::studies {

enum class SweepProfileKind { agard_bump, repair_mat, repair_mats, one_minus_cosine, step };
const char* to_string(SweepProfileKind k);

// One axis of the product. values: the numbers (for a label axis, the label index 0, 1, ...).
struct SweepAxis {
  std::string name;  // "case:<key>", "configuration", "profile.kind", "profile.<p>", "speed_m_per_s"
  std::vector<double> values;
  std::vector<std::string> labels;         // label axes (kind, configuration, non-numeric overrides)
  std::vector<std::string> override_text;  // case axes: the TOML text of each value
  [[nodiscard]] bool is_case_parameter() const { return name.rfind("case:", 0) == 0; }
  [[nodiscard]] std::size_t size() const { return values.size(); }
};

// One case of the product, resolved.
struct SweepPoint {
  std::int64_t index = 0;
  std::vector<double> values;          // one per axis
  std::vector<std::string> overrides;  // "key = value", for load_case
  std::int64_t case_variant = 0;       // index of the combination of case-parameter values
  SweepProfileKind kind = SweepProfileKind::repair_mat;
  double start_m = 0, height_m = 0, ramp_length_m = 0, flat_length_m = 0, spacing_m = 0, wavelength_m = 0;
  int count = 1;
  double speed_m_per_s = 0;
  solvers::Configuration configuration = solvers::Configuration::unlocked;
};

struct SweepSpec {
  std::filesystem::path source;     // the spec file
  std::filesystem::path case_path;  // the case file, resolved
  std::string text;                 // the spec file as read
  std::vector<SweepAxis> axes;      // product order, slowest first
  // Time settings shared by every case.
  std::optional<double> duration_s;  // fixed duration; else the last gear's passage + settle_s
  double settle_s = 1.0;
  double output_rate_hz = 1000.0;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  std::string friction = "karnopp";
  std::vector<double> contact_length_m;  // per gear (empty: point contact)
  std::vector<std::string> channels;     // empty: the case's [outputs] or default channels
  bool histories = false;                // store the full time history of every case
  // [ride]: the ride and loads summary columns of every case (docs/sweep.md).
  ride::Weighting ride_weighting = ride::Weighting::Wk;
  std::string ride_pilot_point;  // empty: the case's pilot, pilot_station or cockpit point
  std::string hash;              // 16 hex digits: FNV-1a of the canonical spec + case file

  [[nodiscard]] std::int64_t case_count() const;
  [[nodiscard]] SweepPoint point(std::int64_t index) const;  // 0 <= index < case_count()
  [[nodiscard]] std::vector<std::string> parameter_names() const;
};

// Reads and checks a spec; throws cases::CaseError "<file>:<line>: <key>: <what was expected>".
SweepSpec load_sweep_spec(const std::filesystem::path& path);

// The runway of one case (throws std::invalid_argument from the profile factories).
runway::Profile sweep_profile(const SweepPoint& p);

// Canonical text of a double that reads back bit for bit (shortest round trip).
std::string sweep_number_text(double v);

}  // namespace taxi::studies
