#pragma once
// Internal to taxi_cases: one [[gear]] table of a case file (format: cases/README.md) into a
// gear::Gear.
#include <string>
#include <vector>

#include "cases/toml_reader.hpp"
#include "gear/gear.hpp"

namespace taxi::cases::detail {

// The keys a [[gear]] table may hold (without same_as copies).
const std::vector<std::string>& gear_keys();

// Reads the [[gear]] table `g` (key path `path`, e.g. "gear[2]") of the gear at `point`.
// Errors of the loader's own checks name `path`; errors raised by the gear library's
// constructors are rethrown naming "gear[i] (<point>)" and the full key of the case file.
gear::Gear read_gear(const TomlReader& reader, const toml::table& g, const std::string& path, const std::string& point);

}  // namespace taxi::cases::detail
