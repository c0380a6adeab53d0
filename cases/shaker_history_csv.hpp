#pragma once
// A recorded shaker displacement from a CSV table (columns t_s and z_m, any order, other columns
// ignored), read with the case tables' strict CSV reader.
#include <filesystem>

#include "runway/shaker_input.hpp"

namespace taxi::cases {

// Errors (CaseError) name the file, the line and the column: unreadable file, missing column,
// non-numeric or non-finite cell, times that do not increase, fewer than two samples.
runway::ShakerHistory read_shaker_history(const std::filesystem::path& path);

}  // namespace taxi::cases
