#pragma once
// Outputs must not overwrite the inputs of the same command (a result written over its case
// file, `-o` and `--as-measured` naming one file): refused before anything is computed.
#include <filesystem>
#include <string>
#include <vector>

namespace taxi::app {

struct NamedPath {
  std::string role;  // how the user gave it: "-o", "--csv", "the case's modes table", ...
  std::filesystem::path path;
};

// Throws std::invalid_argument naming both when an output is an input (the same file, by
// std::filesystem::equivalent: links and other spellings included) or two outputs are one path.
// Empty paths are skipped.
void refuse_overwriting(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

// The case's files (Case::files) as inputs: "case file X" and "case table X".
std::vector<NamedPath> case_inputs(const std::vector<std::filesystem::path>& files);
// The same, followed by the measured profile CSVs of a --profile SPEC (ProfileSpec::files).
std::vector<NamedPath> case_and_profile_inputs(const std::vector<std::filesystem::path>& case_files,
                                               const std::vector<std::string>& profile_files);

}  // namespace taxi::app
