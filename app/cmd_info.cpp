// taxi info: what the case holds and what follows from it (static state, system frequencies).
#include <cmath>
#include <cstdio>
#include <string>

#include "app/case_analysis.hpp"
#include "app/commands.hpp"
#include "cases/case.hpp"

namespace taxi::app {
namespace {

int run_info(const std::string& case_arg) {
  const std::string path = resolve_case_path(case_arg);
  // Everything is computed before anything is printed (analyse_case: `taxi import-gvt` checks a
  // case with the same function).
  const CaseAnalysis analysis = analyse_case(path, print_case_notes);
  const solvers::Aircraft& aircraft = *analysis.aircraft;
  const auto& c = aircraft.source();
  const auto& modal = aircraft.modal();
  std::printf("case %s (%s)\n  %s\n\n", c.name.c_str(), path.c_str(), c.description.c_str());

  std::printf("GVT modes (%d):\n  %-6s %-30s %4s %9s %10s %8s\n", modal.num_modes(), "mode", "description", "sym",
              "f [Hz]", "M [kg]", "zeta [%]");
  for (const auto& m : modal.modes())
    std::printf("  %-6s %-30s %4s %9.3f %10.1f %8.2f\n", m.name.c_str(), m.description.c_str(), m.symmetry.c_str(),
                m.freq_hz, m.gen_mass_kg, 100.0 * m.damping_ratio);
  std::printf(
      "  rigid-body modes in K: %d (residual omega^2 up to %.2g rad^2/s^2, the data's round-off); mass implied by "
      "the modal model %.1f kg (case states %.1f kg)\n\n",
      aircraft.num_rigid_body_modes(), aircraft.rigid_residual_rad2_per_s2(), aircraft.modal_mass_kg(), c.mass.mass_kg);

  const auto& st = analysis.static_state;
  const auto& balance = analysis.rigid_body_loads_N;
  const auto& lin = analysis.linear_gears;
  std::printf("Gears and static state (flat runway, g = %.3f m/s^2, %d Newton iterations):\n",
              aircraft.gravity_m_per_s2(), st.newton_iterations);
  std::printf("  %-12s %8s %11s %11s %9s %9s %11s %11s %11s\n", "gear", "m_u[kg]", "load[N]", "3-pt[N]", "s[m]", "d[m]",
              "k_s,w[N/m]", "c_s,w[Ns/m]", "k_t[N/m]");
  for (size_t i = 0; i < st.gears.size(); ++i) {
    const auto& g = aircraft.gears()[i];
    const auto& gs = st.gears[i];
    std::printf("  %-12s %8.1f %11.1f %11.1f %9.4f %9.4f %11.4g %11.4g %11.4g\n", g.point.c_str(), g.unsprung_mass_kg,
                gs.tyre_force_N, balance[i], gs.stroke_m, gs.tyre_deflection_m, lin[i].strut_stiffness_N_per_m,
                lin[i].strut_damping_N_s_per_m, lin[i].tyre_stiffness_N_per_m);
  }
  std::printf(
      "  (k_s,w, c_s,w: strut referred to the wheel, linearized about the static stroke;\n"
      "   orifice as its equivalent damper at the gear's reference stroke rate)\n");
  // The static closure (static_equilibrium.hpp): shown when it exceeds 0.01 mm, the size of the
  // rounding of 6-digit shapes times the static sink.
  std::size_t worst = 0;
  for (std::size_t i = 1; i < st.gears.size(); ++i)
    if (std::abs(st.gears[i].closure_m) > std::abs(st.gears[worst].closure_m)) worst = i;
  if (std::abs(st.gears[worst].closure_m) > 1e-5)
    std::printf(
        "  (the rigid-body modes of the model cannot put every wheel at its static height: up to %.3g mm at %s,\n"
        "   closed in the static state, so the loads are the three-point balance and the modal coordinates\n"
        "   perturbations about it)\n",
        1e3 * st.gears[worst].closure_m, aircraft.gears()[worst].point.c_str());
  std::printf("\n");

  for (const auto& [config, modes] : analysis.modes) {
    std::printf("%s configuration: %zu oscillatory modes (overdamped and rigid roots not listed)\n  f [Hz]  ",
                solvers::to_string(config), modes.size());
    for (const auto& m : modes) std::printf(" %7.3f", m.freq_hz);
    std::printf("\n  zeta [%%]");
    // |ζ| below display resolution prints as 0.00, not -0.00.
    for (const auto& m : modes) std::printf(" %7.2f", std::abs(m.damping_ratio) < 5e-5 ? 0.0 : 100.0 * m.damping_ratio);
    std::printf("\n\n");
  }
  return 0;
}

}  // namespace

void add_info_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("info",
                                 "Modes, gears, static loads and the frequencies and damping "
                                 "of the GVT, locked and unlocked configurations");
  auto case_arg = std::make_shared<std::string>();
  cmd->add_option("case", *case_arg, "Case file or directory (default: the built-in YF-16)");
  cmd->footer("Examples:\n  taxi info\n  taxi info cases/oscillator_2dof");
  cmd->callback([&action, case_arg] { action = [case_arg] { return run_info(*case_arg); }; });
}

}  // namespace taxi::app
