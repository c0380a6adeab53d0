// cases::load_case on a case file and its CSV tables. The input is case.toml, optionally followed
// by CSV files, each after a line "--- <name>" (fuzz_support.hpp); they are written into the
// scratch directory, so the case refers to them by their plain names.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string_view>

#include "cases/case.hpp"
#include "fuzz_support.hpp"
#include "toml_paths.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto files = taxi::fuzz::split_files(input, "case.toml");
  if (taxi::fuzz::toml_names_outside_files(files.front().text)) return -1;  // not added to the corpus
  taxi::fuzz::clear_scratch_dir();
  for (const auto& f : files) taxi::fuzz::write_file(taxi::fuzz::scratch_dir() / f.name, f.text);
  try {
    const taxi::cases::Case c = taxi::cases::load_case(taxi::fuzz::scratch_dir() / "case.toml");
    (void)c;
  } catch (const std::exception&) {
    // The contract: a bad case is a clear error. Anything that is not an std::exception escapes
    // and is reported by libFuzzer (std::terminate), as are crashes and sanitizer reports.
  }
  return 0;
}
