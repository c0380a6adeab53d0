#include "app/output_guard.hpp"

#include <algorithm>
#include <stdexcept>
#include <system_error>

namespace taxi::app {

namespace fs = std::filesystem;

namespace {

// Same file: an existing output is compared with an existing input by identity; two outputs
// (that may not exist yet) by their normalized absolute paths.
bool same_existing_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

fs::path normalized(const fs::path& p) {
  std::error_code ec;
  const fs::path w = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? p.lexically_normal() : w;
}

}  // namespace

void refuse_overwriting(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& out = outputs[i];
    if (out.path.empty()) continue;
    std::error_code ec;
    const fs::file_type type = fs::status(out.path, ec).type();
    if (!ec && type != fs::file_type::not_found && type != fs::file_type::regular)
      throw std::invalid_argument(out.role + " " + out.path.string() +
                                  ": exists and is not a regular file (a device, folder, pipe or socket); choose a "
                                  "file name for the output");
    for (const NamedPath& in : inputs)
      if (!in.path.empty() && same_existing_file(out.path, in.path))
        throw std::invalid_argument(out.role + " " + out.path.string() + " is " + in.role + " (" + in.path.string() +
                                    "): it would be overwritten; choose another output file");
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].path.empty() &&
          (normalized(outputs[j].path) == normalized(out.path) || same_existing_file(outputs[j].path, out.path)))
        throw std::invalid_argument(outputs[j].role + " and " + out.role + " name the same file (" + out.path.string() +
                                    "): one would overwrite the other");
  }
}

void refuse_inputs_inside(const std::vector<NamedPath>& written_folders, const std::vector<NamedPath>& inputs) {
  for (const NamedPath& folder : written_folders) {
    if (folder.path.empty()) continue;
    const fs::path f = normalized(folder.path);
    for (const NamedPath& in : inputs) {
      if (in.path.empty()) continue;
      const fs::path p = normalized(in.path);
      // p inside f: f is a prefix of p, element by element.
      const auto [fi, pi] = std::mismatch(f.begin(), f.end(), p.begin(), p.end());
      if (fi == f.end() && pi != p.end())
        throw std::invalid_argument(in.role + " " + in.path.string() + " lies inside " + folder.role + " " +
                                    folder.path.string() +
                                    ", which this command writes: it would be overwritten; copy it elsewhere or "
                                    "choose another output folder");
    }
  }
}

std::string default_output_name(const std::string& case_name, const std::string& suffix) {
  std::string stem;
  for (const char c : case_name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                       c == '_' || (c == '.' && !stem.empty());
    stem += plain ? c : '_';
  }
  if (stem.find_first_not_of('_') == std::string::npos) stem = "case";
  return stem + suffix;
}

std::vector<NamedPath> case_inputs(const std::vector<fs::path>& files) {
  std::vector<NamedPath> in;
  for (std::size_t i = 0; i < files.size(); ++i)
    in.push_back({i == 0 ? "the case file" : "a file of the case", files[i]});
  return in;
}

std::vector<NamedPath> case_and_profile_inputs(const std::vector<fs::path>& case_files,
                                               const std::vector<std::string>& profile_files) {
  std::vector<NamedPath> in = case_inputs(case_files);
  for (const auto& f : profile_files) in.push_back({"the --profile measured file", f});
  return in;
}

}  // namespace taxi::app
