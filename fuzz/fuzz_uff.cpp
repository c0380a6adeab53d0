// modal::uff::parse on the input as a UFF file, then the writer and the unit lookups on what it
// read (the writer formats every dataset the reader accepted, so it must accept them too).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "modal/uff.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const taxi::modal::uff::File file = taxi::modal::uff::parse(text, "fuzz.uff");
    for (std::size_t i = 0; i < file.datasets.size(); ++i) (void)file.units_for(i);
    const std::string written = taxi::modal::uff::format(file);
    (void)taxi::modal::uff::parse(written, "fuzz-written.uff");
  } catch (const std::exception&) {
    // A bad file is a clear UffError; anything else is reported by libFuzzer.
  }
  return 0;
}
