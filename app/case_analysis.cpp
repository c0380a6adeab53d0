#include "app/case_analysis.hpp"

#include "cases/case.hpp"

namespace taxi::app {

CaseAnalysis analyse_case(const std::string& path, const std::function<void(const solvers::Aircraft&)>& on_aircraft) {
  CaseAnalysis a;
  a.aircraft = std::make_unique<const solvers::Aircraft>(cases::load_case(path));
  const solvers::Aircraft& aircraft = *a.aircraft;
  if (on_aircraft) on_aircraft(aircraft);
  a.static_state = solvers::solve_static_equilibrium(aircraft);
  a.rigid_body_loads_N = solvers::rigid_body_gear_loads(aircraft);
  a.linear_gears = solvers::linearize_gears(aircraft, a.static_state);
  for (auto config : {solvers::Configuration::gvt, solvers::Configuration::locked, solvers::Configuration::unlocked})
    a.modes.emplace_back(config,
                         solvers::system_modes(solvers::assemble_linear_system(aircraft, a.linear_gears, config)));
  return a;
}

}  // namespace taxi::app
