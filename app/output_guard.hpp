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
// std::filesystem::equivalent: links and other spellings included) or two outputs are one path,
// and naming the output when it exists and is not a regular file (a device node, folder, pipe:
// `-o /dev/null` would be replaced by a file). Empty paths are skipped.
void refuse_overwriting(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

// For a command that writes whole folders (taxi diagnose: DIR/extended_case/, DIR/plots/, ...):
// throws std::invalid_argument when an input lies inside one of them (diagnosing
// DIR/extended_case/case.toml again with --out DIR would rewrite the user's case).
void refuse_inputs_inside(const std::vector<NamedPath>& written_folders, const std::vector<NamedPath>& inputs);

// A default output file name from the case's `[case] name` and a suffix ("_locked_frf.h5"), in
// the current folder: the name is text, not a path ("../../x" or "/etc/x" must not decide where
// results land), so everything but letters, digits, '-', '_' and inner '.' becomes '_'.
std::string default_output_name(const std::string& case_name, const std::string& suffix);

// The case's files (Case::files) as inputs: "case file X" and "case table X".
std::vector<NamedPath> case_inputs(const std::vector<std::filesystem::path>& files);
// The same, followed by the measured profile CSVs of a --profile SPEC (ProfileSpec::files).
std::vector<NamedPath> case_and_profile_inputs(const std::vector<std::filesystem::path>& case_files,
                                               const std::vector<std::string>& profile_files);

}  // namespace taxi::app
