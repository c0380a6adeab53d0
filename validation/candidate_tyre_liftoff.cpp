// tyre_liftoff: the tyre cannot pull (force clipped at zero, free flight, impacts at touch-down).
// A case whose tyres are bilateral (tension = true, a linear baseline) gets one-sided contact on
// every such tyre; no parameter: the extension is only scored. A case whose tyres already have no
// tension has nothing to add.
#include "validation/candidate_support.hpp"

namespace taxi::validation {

CandidateModel tyre_liftoff_candidate(const CandidateInputs& in) {
  detail::check_inputs(in);
  CandidateModel m;
  m.cause = "tyre_liftoff";
  std::vector<std::string> points;
  for (const auto& g : in.base->gears)
    if (g.tyre.tension() && !in.doc->has(detail::gear_key(g.point, "same_as"))) points.push_back(g.point);
  if (points.empty()) {
    m.applicable = false;
    m.note = "the case's tyres already have no tension (one-sided contact)";
    return m;
  }
  m.note = "no-tension tyre contact at";
  for (const auto& p : points) m.note += " " + p;
  m.note += " (gears that copy one of them with same_as follow it)";
  m.apply = [points](cases::CaseDocument& doc, const std::vector<double>&) {
    for (const auto& p : points) doc.set(detail::gear_key(p, "tyre.tension"), false, true);
  };
  return m;
}

}  // namespace taxi::validation
