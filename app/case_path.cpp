#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "cases/case.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::app {

std::string resolve_case_path(const std::string& given) {
  if (given.empty()) return cases::builtin_case_path("yf16").string();
  // A case directory stands for its case.toml.
  if (std::filesystem::is_directory(given)) return (std::filesystem::path(given) / "case.toml").string();
  return given;
}

void print_case_notes(const solvers::Aircraft& aircraft) {
  for (const auto& n : solvers::mass_property_notes(aircraft)) std::cerr << "note: " << n << "\n";
}

}  // namespace taxi::app
