// The candidate extensions of the diagnosis (spec: cause vocabulary). None is registered yet:
// with no candidate the diagnosis names the cause "none". A candidate is a Candidate{cause, run}
// whose runner fits its parameters on context.split().fit and scores them on
// context.split().held_out (validation/diagnose.hpp).
#include "validation/diagnose.hpp"

namespace taxi::validation {

std::vector<Candidate> default_candidates() { return {}; }

}  // namespace taxi::validation
