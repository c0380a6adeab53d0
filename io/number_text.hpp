#pragma once
// A number as it goes into messages and file settings: printf's %.<digits>g (%g's six
// significant digits by default), so every writer says the same value the same way.
#include <string>

namespace taxi::io {

[[nodiscard]] std::string number_text(double v, int significant_digits = 6);

}  // namespace taxi::io
