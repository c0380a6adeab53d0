// taxi: dynamic response of a flexible aircraft on its landing gear (GVT modal model with
// separate gear degrees of freedom, Freymann's formulation).
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "app/commands.hpp"

// NOLINTNEXTLINE(bugprone-exception-escape): only the set-up of the commands can throw past the
// handlers below (CLI11 ConstructionError, bad_alloc): a programming error that should abort loudly.
int main(int argc, char** argv) {
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);

  CLI::App app{
      "taxi: dynamic response of a flexible aircraft on its landing gear\n"
      "(GVT modal model + separate gear degrees of freedom, Freymann's formulation)"};
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  taxi info                          modes, gears, static loads of the built-in YF-16\n"
      "  taxi frf -o yf16.h5                unlocked-gear FRF, every tyre driven in phase\n"
      "  taxi plot yf16.h5 -o yf16.png      Bode plot of the result\n"
      "  taxi run -o mat.h5 --plot          taxi over a repair mat at 25 m/s, time histories\n"
      "  taxi uff gvt.uff                   datasets of a UFF file\n"
      "  taxi import-gvt --uff gvt.uff --map map.toml -o my_case   modal part of a case from a GVT\n"
      "  taxi fit-modes frfs.uff -o modes.uff                     modes from measured FRFs (PolyMAX)\n"
      "Run 'taxi COMMAND --help' for the options of a command.");
  taxi::app::Action action;
  taxi::app::add_info_command(app, action);
  taxi::app::add_frf_command(app, action, command_line);
  taxi::app::add_plot_command(app, action);
  taxi::app::add_run_command(app, action, command_line);
  taxi::app::add_uff_command(app, action);
  taxi::app::add_import_gvt_command(app, action);
  taxi::app::add_import_frf_command(app, action);
  taxi::app::add_fit_modes_command(app, action);
  taxi::app::add_diagnose_command(app, action);
  taxi::app::add_sweep_command(app, action, command_line);
  taxi::app::add_critical_speeds_command(app, action);
  taxi::app::add_compare_command(app, action, command_line);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return action();
  } catch (const std::exception& e) {
    std::cerr << "taxi: error: " << e.what() << "\n";
    return 2;
  }
}
