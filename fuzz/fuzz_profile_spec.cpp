// solvers::parse_profile_spec on the input as a --profile SPEC, then the profile it built is
// evaluated (elevation, slope, integral, kinks): a spec that parses must give a usable profile.
// The working directory is the scratch directory, which holds p.csv, so "measured:p.csv" works.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include "fuzz_support.hpp"
#include "solvers/runway_spec.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  taxi::fuzz::write_file(taxi::fuzz::scratch_dir() / "p.csv", "x_m,z_m\n0,0\n1,0.01\n2.5,-0.02\n4,0\n");
  if (chdir(taxi::fuzz::scratch_dir().c_str()) != 0) std::abort();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (taxi::fuzz::names_outside_files(text)) return -1;
  try {
    const taxi::solvers::ProfileSpec spec = taxi::solvers::parse_profile_spec(text);
    for (double x : {-10.0, 0.0, 0.5, 1.0, 5.0, 12.3, 100.0, 1e4}) {
      (void)spec.profile.elevation_m(x);
      (void)spec.profile.slope(x);
    }
    if (std::isfinite(spec.end_m)) (void)spec.profile.elevation_m(spec.end_m);
    (void)spec.profile.integral_m2(-1.0, 50.0);
    (void)spec.profile.kinks_m();
  } catch (const std::exception&) {
    // A bad spec is a clear std::invalid_argument; anything else is reported by libFuzzer.
  }
  return 0;
}
