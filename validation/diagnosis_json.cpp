#include "validation/diagnosis_json.hpp"

#include <limits>
#include <stdexcept>

// The project's hand JSON writer (header-only, in solvers so that validation includes it from below).
#include "solvers/atomic_file.hpp"
#include "solvers/json_writer.hpp"

namespace taxi::validation {

namespace {

void range_or_null(solvers::Json& j, const std::string& key, const std::optional<std::pair<double, double>>& r) {
  j.key(key);
  if (r) {
    j.numbers({r->first, r->second});
  } else {
    j.value(std::numeric_limits<double>::quiet_NaN());  // null
  }
}

void labels(solvers::Json& j, const std::string& key, const std::vector<TestPart>& parts) {
  j.key(key).begin_array();
  for (const auto& p : parts) j.value(p.label);
  j.end_array();
}

}  // namespace

std::string diagnosis_json(const Diagnosis& d) {
  solvers::Json j;
  j.set_precision(10);
  j.begin_object();
  j.field("format", "taxi-diagnosis");
  j.field("version", 1);
  j.field("case", d.case_path.string());
  j.field("measured", d.measured_path.string());
  j.field("error_metric", d.error_metric);
  j.key("discrepancies").begin_array();
  for (const auto& x : d.discrepancies) {
    j.begin_object();
    j.field("test", x.test);
    j.field("channel", x.channel);
    j.field("error", x.error);
    range_or_null(j, "band_hz", x.band_hz);
    range_or_null(j, "window_s", x.window_s);
    j.field("note", x.note);
    j.field("noise_floor", x.noise_floor);
    j.end_object();
  }
  j.end_array();
  j.field("cause", d.cause);
  j.key("candidates").begin_array();
  for (const auto& c : d.candidates) {
    j.begin_object();
    j.field("cause", c.cause);
    j.key("parameters").begin_object();
    for (const auto& [name, value] : c.parameters) j.field(name, value);
    j.end_object();
    j.field("error_before", c.error_before);
    j.field("error_after", c.error_after);
    j.field("gain", c.gain);
    j.field("note", c.note);
    j.end_object();
  }
  j.end_array();
  j.field("extended_case", d.extended_case.string());
  j.key("gain").begin_object();
  j.field("before", d.gain.before);
  j.field("after", d.gain.after);
  j.field("ratio", d.gain.ratio);
  j.key("held_out_tests").begin_array();
  for (const auto& id : d.gain.held_out_tests) j.value(id);
  j.end_array();
  j.end_object();
  j.key("split").begin_object();
  j.field("kind", d.split.kind);
  j.field("rule", d.split.rule);
  j.field("description", d.split.description);
  labels(j, "fit", d.split.fit);
  labels(j, "held_out", d.split.held_out);
  j.end_object();
  j.key("tests").begin_array();
  for (std::size_t t = 0; t < d.test_errors.size(); ++t) {
    j.begin_object();
    j.field("id", d.test_errors[t].test_id);
    j.field("kind", d.test_errors[t].kind);
    j.field("error", d.test_errors[t].error);
    j.field("noise_floor", d.test_errors[t].noise_floor);
    j.field("method", t < d.replays.size() ? d.replays[t].method : std::string());
    j.end_object();
  }
  j.end_array();
  j.key("signatures").begin_array();
  for (const auto& s : d.signatures) {
    j.begin_object();
    j.field("name", s.name);
    j.key("causes").begin_array();
    for (const auto& c : s.causes) j.value(c);
    j.end_array();
    j.field("score", s.score);
    j.field("fired", s.fired);
    j.field("applicable", s.applicable);
    j.field("test", s.test);
    j.field("channel", s.channel);
    j.field("sentence", s.sentence);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  j.newline();
  return j.str();
}

void write_diagnosis_json(const std::filesystem::path& path, const Diagnosis& d) {
  const std::string text = diagnosis_json(d);
  solvers::write_text_atomically(path, text);
}

}  // namespace taxi::validation
