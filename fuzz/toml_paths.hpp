#pragma once
// For the TOML targets: whether a document names a file outside the scratch directory. The
// loaders take file names from the values of the keys `file` (case tables, shaker history, the
// sweep's case) and `builtin` (a shipped case), escapes decoded; only those are checked, so a
// description such as "250 kg/m" keeps its seed.
#include <toml++/toml.h>

#include <string_view>

#include "fuzz_support.hpp"

namespace taxi::fuzz {

inline bool any_path_names_outside(const toml::node& node, bool is_path) {
  if (const auto* s = node.as_string()) return is_path && names_outside_files(s->get());
  if (const auto* t = node.as_table()) {
    for (const auto& [key, value] : *t) {
      if (any_path_names_outside(value, key.str() == "file" || key.str() == "builtin")) return true;
    }
  }
  if (const auto* a = node.as_array()) {
    for (const auto& value : *a) {
      if (any_path_names_outside(value, is_path)) return true;
    }
  }
  return false;
}

// True when the text parses as TOML and one of its file names could name an outside file. Text that
// does not parse is handed to the loader as it is: it fails before it opens anything.
inline bool toml_names_outside_files(std::string_view text) {
  try {
    const toml::table doc = toml::parse(text);
    return any_path_names_outside(doc, false);
  } catch (const toml::parse_error&) {
    return false;
  }
}

}  // namespace taxi::fuzz
