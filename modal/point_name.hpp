#pragma once
// What a point name may hold. A point name is part of channel names ("<point>.<quantity>", split
// at their one dot), of case-document keys ("gear.<point>.<...>"), of HDF5 paths
// ("inputs/<point>") and of comma-separated lists (driven_gears), so the case loader, the GVT map
// and the measured-data reader refuse the same names.
#include <string_view>

namespace taxi::modal {

[[nodiscard]] bool is_valid_point_name(std::string_view name);

// Non-empty and none of those characters. For messages: "expected <kPointNameRule>, got ...".
inline constexpr std::string_view kPointNameRule = "a point name without '.', '/', ',', blanks or control characters";

}  // namespace taxi::modal
