#pragma once
// Internal to taxi_cases: the loader's entry for a TOML document parsed (and edited) elsewhere,
// used by CaseDocument::load. Not for other targets (it exposes toml++).
#include <filesystem>

#include <toml++/toml.h>

#include "cases/case.hpp"

namespace taxi::cases::detail {

// load_case on an already parsed document: `path` names the file in messages and anchors the
// relative CSV paths; nodes keep the lines they were parsed at (edited ones have none).
Case load_parsed_case(const std::filesystem::path& path, toml::table root);

}  // namespace taxi::cases::detail
