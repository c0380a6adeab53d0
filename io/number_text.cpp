#include "io/number_text.hpp"

#include <cstdio>

namespace taxi::io {

std::string number_text(double v, int significant_digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant_digits, v);
  return buf;
}

}  // namespace taxi::io
