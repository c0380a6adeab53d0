#pragma once
// For the TOML targets: whether a document names a file outside the scratch directory. The
// loaders take file names from TOML strings (escapes decoded), so every string value of the
// parsed document is checked; comments such as "m/s" do not matter.
#include <toml++/toml.h>

#include <string_view>

#include "fuzz_support.hpp"

namespace taxi::fuzz {

inline bool any_string_names_outside(const toml::node& node) {
  if (const auto* s = node.as_string()) return names_outside_files(s->get());
  if (const auto* t = node.as_table()) {
    for (const auto& [key, value] : *t) {
      if (any_string_names_outside(value)) return true;
    }
  }
  if (const auto* a = node.as_array()) {
    for (const auto& value : *a) {
      if (any_string_names_outside(value)) return true;
    }
  }
  return false;
}

// True when the text parses as TOML and one of its strings could name an outside file. Text that
// does not parse is handed to the loader as it is: it fails before it opens anything.
inline bool toml_names_outside_files(std::string_view text) {
  try {
    const toml::table doc = toml::parse(text);
    return any_string_names_outside(doc);
  } catch (const toml::parse_error&) {
    return false;
  }
}

}  // namespace taxi::fuzz
