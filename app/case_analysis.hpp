#pragma once
// What `taxi info` computes from a case, as one function, so that other commands check a case the
// way `taxi info` loads it (`taxi import-gvt` on the case.toml of its output folder): the case
// file and its tables (cases::load_case), the coupled aircraft (solvers::Aircraft: refuses a
// suspension stiffer than the GVT allows), the static equilibrium on the ground, the gears
// linearized about it and the system modes of the GVT, locked and unlocked configurations. Throws
// what they throw, with their messages.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solvers/aircraft.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::app {

struct CaseAnalysis {
  std::unique_ptr<const solvers::Aircraft> aircraft;
  solvers::StaticState static_state;
  std::vector<double> rigid_body_loads_N;  // three-point balance, per gear
  std::vector<gear::LinearGear> linear_gears;
  std::vector<std::pair<solvers::Configuration, std::vector<solvers::SystemMode>>> modes;  // gvt, locked, unlocked
};

// `path`: a case file (a folder: resolve_case_path first). `on_aircraft` runs once the aircraft
// is built, before the static equilibrium (taxi info prints the case's notes there, so they show
// when the equilibrium then fails).
CaseAnalysis analyse_case(const std::string& path,
                          const std::function<void(const solvers::Aircraft&)>& on_aircraft = {});

}  // namespace taxi::app
