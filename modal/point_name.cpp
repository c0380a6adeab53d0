#include "modal/point_name.hpp"

#include <algorithm>

namespace taxi::modal {

bool is_valid_point_name(std::string_view name) {
  // Bytes of 0x80 and above pass: UTF-8 names are fine in every place a name goes.
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return c != '.' && c != '/' && c != ',' && u > ' ' && u != 0x7f;
  });
}

}  // namespace taxi::modal
