// taxi plot: Bode plots of results and measurements, drawn by tools/taxi_plot.py with Debian's
// Python (matplotlib, h5py).

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/output_guard.hpp"
#include "app/plot_script.hpp"
#include "studies/compare_file.hpp"
#include "studies/sweep_record.hpp"

namespace taxi::app {
namespace {

struct PlotOptions {
  std::string input, measured, test, channels, output, map;
};

int run_plot(const PlotOptions& o) {
  // A modal fit (taxi fit-modes' <stem>.fit.json) goes to its own script.
  const bool modal_fit = o.input.size() > 9 && o.input.compare(o.input.size() - 9, 9, ".fit.json") == 0;
  // A locked/unlocked comparison (taxi compare) also has its own script.
  const bool comparison = !modal_fit && studies::is_comparison_file(o.input);
  const std::filesystem::path script = plot_script(modal_fit    ? "taxi_plot_modes.py"
                                                   : comparison ? "taxi_plot_compare.py"
                                                                : "taxi_plot.py");
  if (!std::filesystem::exists(o.input)) throw std::runtime_error("no such file: " + o.input);
  refuse_overwriting({{"-o", o.output}}, {{"the input", o.input}, {"the --measured file", o.measured}});
  std::vector<std::string> args = {o.input, "-o", o.output};
  if (modal_fit && (!o.measured.empty() || !o.test.empty()))
    throw std::runtime_error("--measured and --test do not apply to a modal fit (.fit.json)");
  if (comparison && (!o.measured.empty() || !o.test.empty()))
    throw std::runtime_error("--measured and --test do not apply to a locked/unlocked comparison");
  if (!o.measured.empty()) args.insert(args.end(), {"--measured", o.measured});
  if (!o.test.empty()) args.insert(args.end(), {"--test", o.test});
  if (!o.channels.empty()) args.insert(args.end(), {"--channels", o.channels});
  if (!o.map.empty()) {
    // (The script checks that the input is a sweep and names the columns it has.)
    if (modal_fit || comparison) throw std::runtime_error("--map applies to a sweep file (taxi sweep) only");
    args.insert(args.end(), {"--map", o.map});
  }
  run_plot_script(script, args);
  return 0;
}

// The columns --map takes (the gear ones per gear of the case).
std::string map_help() {
  std::string s =
      "A sweep file only: colour map of COLUMN over speed (x) and profile height (y), one panel per value of the "
      "other swept parameters. COLUMN: a ride and loads column (";
  for (const char* p : {"pilot_", "cg_"})
    for (const char* c : studies::kSweepRidePointColumns) s += std::string(p) + c + ", ";
  for (const char* c : studies::kSweepRideGearColumns) s += std::string("<gear>_") + c + ", ";
  return s + "NaN cells blank) or <channel>.peak (largest |value|), <channel>.rms";
}

}  // namespace

int plot_result_file(const std::string& input, const std::string& output) {
  PlotOptions o;
  o.input = input;
  o.output = output;
  return run_plot(o);
}

void add_plot_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand("plot", "Bode plots or time histories of a result or measured file (PNG)");
  cmd->add_option("input", o->input,
                  "taxi-result or taxi-measured HDF5 file, or a modal fit <stem>.fit.json of taxi fit-modes "
                  "(stabilization diagram and measured against synthesized FRFs)")
      ->required();
  cmd->add_option("--measured", o->measured, "Measured file to overlay (taxi-measured)");
  cmd->add_option("--test", o->test,
                  "Test id to draw (default: with --measured, every FRF test of the result's configuration; "
                  "a taxi-measured input alone: every test)");
  cmd->add_option("--channels", o->channels, "Channels to draw, comma-separated (default: all)");
  cmd->add_option("--map", o->map, map_help())->option_text("COLUMN");
  cmd->add_option("-o,--output", o->output, "PNG file to write")->required();
  cmd->footer(
      "Examples:\n  taxi plot yf16.h5 -o yf16.png\n"
      "  taxi plot sim.h5 --measured agile.h5 --test run3 --channels left_wingtip.acc_z -o cmp.png\n"
      "  taxi plot modes.fit.json -o stabilization.png\n"
      "  taxi plot sweep.h5 --map pilot_peak_g -o pilot.png   (a sweep's ride column over speed and height)");
  cmd->callback([&action, o] { action = [o] { return run_plot(*o); }; });
}

}  // namespace taxi::app
