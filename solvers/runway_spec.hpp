#pragma once
// A runway profile described in one line of text (the `taxi run --profile` option), e.g.
//   repair-mat:height=0.0381,ramp=1.2192,flat=21.336,start=5
//   one-minus-cosine:wavelength=20,height=0.03 + roughness:phi0=1e-6,seed=3
// Grammar (documented for users in profile_spec_help() and docs/results-format.md):
//   spec  := term ('+' term)*                 the terms are summed: z = Σ z_term(x)
//   term  := kind [':' args]
//   args  := key '=' number (',' key '=' number)*     (measured: args is a CSV file path)
// Lengths in m, runway distance x along the direction of travel; x = 0 is where the nose gear
// stands at t = 0 unless `taxi run --start` moves it. Every key has a default except
// roughness:phi0 (there is no typical runway worth assuming) and the measured file.
#include <string>
#include <vector>

#include "runway/profile.hpp"

namespace taxi::solvers {

struct ProfileSpec {
  runway::Profile profile;
  std::string text;  // the spec as given (trimmed)
  // Spacing at which the profile is sampled for output files so that linear interpolation of
  // the samples reproduces it: piecewise-linear terms are exact with their kinks added; curved
  // terms (1−cos, roughness) need sampling well below their shortest wavelength.
  double sample_spacing_m = 0.05;
  // Runway distance beyond which the profile no longer changes shape (the last kink of a finite
  // feature), or NaN when it goes on for ever (ramp, roughness).
  double end_m = 0.0;
  std::vector<std::string> files;  // the CSV files of its measured terms, as given
};

// Parses a spec; throws std::invalid_argument whose message names the term, the key and what was
// expected, listing the valid kinds or keys.
ProfileSpec parse_profile_spec(const std::string& text);

// The grammar, kinds, keys and defaults, for --help.
std::string profile_spec_help();

}  // namespace taxi::solvers
