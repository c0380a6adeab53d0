#pragma once
// The shaker-FRF options that `taxi frf` and `taxi compare` share (shaker drive, frequency grid,
// channels, method), the FrfSettings they make, and the run metadata every result-writing
// command records.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "io/run_metadata.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf_result.hpp"

namespace taxi::app {

struct FrfOptions {
  std::vector<std::string> drive;  // driven gear points (empty: every gear)
  std::vector<double> phase_deg;   // one per driven gear (empty: all 0)
  double amplitude_m = 0.01;       // shaker displacement amplitude
  double fmin_hz = 0.5, fmax_hz = 20.0, df_hz = 0.05;
  std::vector<std::string> channels;  // empty: the case's output channels
  std::string method = "auto";
};

// Registers --drive, --phase, --amplitude, --fmin, --fmax, --df, --channels and --method (in this
// order) on cmd, filling o. methods: the --method values this command accepts; method_help: its
// description.
void add_frf_options(CLI::App& cmd, FrfOptions& o, const std::vector<std::string>& methods,
                     const std::string& method_help);

// The FrfSettings of the options in the given configuration. Throws std::invalid_argument naming
// the option for an amplitude that is not a positive length, a bad frequency grid, unknown gears
// or a phase count that does not match them (all checked before any solver work).
solvers::FrfSettings frf_settings(const FrfOptions& o, const solvers::Aircraft& aircraft,
                                  solvers::Configuration configuration);

// The frequency_grid setting recorded in the result files: "fmin:df:fmax Hz".
std::string frequency_grid_setting(const FrfOptions& o);

}  // namespace taxi::app
