#pragma once
// How a result's gears were modelled: the `gear_model` setting of a taxi-result file
// (docs/results-format.md). `taxi frf` / `taxi run` and `taxi.frf` / `taxi.run` write the same
// words from here.
#include <string>

namespace taxi::io {

// An FRF's, named by its method (FrfResult settings.method).
[[nodiscard]] std::string frf_gear_model(const std::string& method);
// A time response's (taxi run).
[[nodiscard]] std::string time_gear_model();

}  // namespace taxi::io
