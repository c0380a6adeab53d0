#pragma once
// A candidate extension of the diagnosis as a parametric edit of the case file: the cause name,
// its parameters (name as written in diagnosis.json, starting value, bounds, log or linear
// scaling, all derived from the case and the data) and apply(), which writes the extension with
// given parameter values into a CaseDocument. The fit (fit_candidate.hpp) moves the values; the
// candidate never simulates anything itself.
//
// The builders below read the case (through its CaseDocument and its static state) and the
// measured file to choose what to add or refit; each returns applicable = false with a note when
// the extension makes no sense for this case or file (e.g. tyre_liftoff on a case whose tyres
// already have no tension, tyre_footprint without a runway test).
#include <functional>
#include <string>
#include <vector>

#include "cases/case.hpp"
#include "cases/case_document.hpp"
#include "solvers/measured_data.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::validation {

struct FitParameter {
  std::string name;  // "<where>.<what>_<unit>", e.g. "right_main.strut_stiffness_scale"
  double start = 0.0;
  double lower = 0.0, upper = 0.0;  // lower <= start <= upper; lower > 0 when log_scale
  bool log_scale = false;           // fitted in ln(value): for scales and coefficients over decades
};

struct CandidateModel {
  std::string cause;
  bool applicable = true;
  std::string note;  // what is added or refitted (or why not applicable)
  std::vector<FitParameter> parameters;  // may be empty: the extension is only scored
  // Writes the extension with values[i] for parameters[i] into doc (a copy of the base case).
  std::function<void(cases::CaseDocument& doc, const std::vector<double>& values)> apply;
};

// What the builders read: the case as a document and as loaded, its static state, the measured
// file, and for missing_mode the frequency of the largest unexplained residual peak (0: none
// known; the middle of the measured band is used then).
struct CandidateInputs {
  const cases::CaseDocument* doc = nullptr;
  const cases::Case* base = nullptr;
  const solvers::StaticState* static_state = nullptr;
  const solvers::MeasuredFile* measured = nullptr;
  double residual_peak_hz = 0.0;
};

// The gears grouped as the candidates parameterize them: the nose gear(s) (on the centre line)
// and the main gears (off it, in mirrored pairs), each group sharing one parameter.
struct GearGroups {
  std::vector<std::string> nose, mains;
  // The mirrored main pair (left: y < 0, right: y > 0), empty when there is none.
  std::string left, right;
};
GearGroups gear_groups(const cases::Case& c);

CandidateModel gear_asymmetry_candidate(const CandidateInputs& in);
CandidateModel strut_friction_candidate(const CandidateInputs& in);
CandidateModel orifice_damping_candidate(const CandidateInputs& in);
CandidateModel gas_spring_candidate(const CandidateInputs& in);
CandidateModel tyre_liftoff_candidate(const CandidateInputs& in);
CandidateModel tyre_stiffening_candidate(const CandidateInputs& in);
CandidateModel missing_mode_candidate(const CandidateInputs& in);
CandidateModel tyre_footprint_candidate(const CandidateInputs& in);

// Every builder, in the order of the spec's vocabulary.
using CandidateBuilder = CandidateModel (*)(const CandidateInputs&);
const std::vector<std::pair<std::string, CandidateBuilder>>& candidate_builders();

// The starting values of a model's parameters.
std::vector<double> start_values(const CandidateModel& m);

// Convenience for tests and tools: a copy of doc with the model applied at values.
cases::CaseDocument applied(const cases::CaseDocument& doc, const CandidateModel& m, const std::vector<double>& values);

}  // namespace taxi::validation
