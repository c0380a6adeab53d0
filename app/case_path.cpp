#include <filesystem>

#include "app/commands.hpp"
#include "cases/case.hpp"

namespace taxi::app {

std::string resolve_case_path(const std::string& given) {
  if (given.empty()) return cases::builtin_case_path("yf16").string();
  // A case directory stands for its case.toml.
  if (std::filesystem::is_directory(given)) return (std::filesystem::path(given) / "case.toml").string();
  return given;
}

}  // namespace taxi::app
