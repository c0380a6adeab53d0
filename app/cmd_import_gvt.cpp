// taxi import-gvt: the modal part of a case (modes, points, mode shapes, suspension) from a GVT's
// UFF export and a map of (node, direction) to point name.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/case_analysis.hpp"
#include "app/commands.hpp"
#include "app/output_guard.hpp"
#include "cases/case.hpp"
#include "cases/gvt_map.hpp"
#include "modal/gvt_tables.hpp"
#include "modal/gvt_uff.hpp"

namespace taxi::app {
namespace {

struct ImportGvtOptions {
  std::vector<std::string> uff;
  std::string map, output;
  bool overwrite = false;
};

// Tables already in the folder are replaced only when asked (--overwrite): they may be a case's
// (an import into the wrong folder must not break it). A suspension.csv that the import does not
// replace is kept, and said so: K needs the suspension of the GVT the modes come from.
void check_folder(const ImportGvtOptions& o) {
  namespace fs = std::filesystem;
  const fs::path dir(o.output);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::invalid_argument("-o " + o.output + ": is a file, expected a case folder");
  std::vector<NamedPath> outputs;
  std::string present;
  for (const char* t : {"modes.csv", "points.csv", "mode_shapes.csv", "suspension.csv"}) {
    outputs.push_back({std::string("the table ") + t + " of -o", dir / t});
    if (fs::exists(dir / t, ec)) present += (present.empty() ? "" : ", ") + std::string(t);
  }
  std::vector<NamedPath> inputs = {{"the --map file", o.map}};
  for (const auto& u : o.uff) inputs.push_back({"a --uff file", u});
  refuse_overwriting(outputs, inputs);
  if (!present.empty() && !o.overwrite)
    throw std::invalid_argument("-o " + o.output + ": holds " + present +
                                " already (an earlier import, or a case's tables); give --overwrite to replace them");
}

int run_import_gvt(const ImportGvtOptions& o) {
  check_folder(o);
  const cases::GvtMap map = cases::load_gvt_map(o.map);
  // Several files: datasets in order, each file's own units (SI where it has no 164).
  modal::uff::File all;
  std::string names;
  for (const auto& path : o.uff) {
    modal::uff::File f = modal::uff::read(path);
    if (!f.has_units()) all.datasets.push_back({164, 0, modal::uff::Units164{}});
    for (auto& d : f.datasets) all.datasets.push_back(std::move(d));
    names += (names.empty() ? "" : " + ") + path;
  }
  std::vector<std::string> notes;
  const modal::ModalData data = modal::modal_data_from_uff(all, names, map.modal, notes);
  (void)modal::ModalModel(data);  // validates (positive masses, finite shapes, suspension points)
  const modal::GvtTableFiles files = modal::write_gvt_tables(data, o.output);
  for (const auto& n : notes) std::cerr << "note: " << n << "\n";
  if (files.suspension.empty() && std::filesystem::exists(std::filesystem::path(o.output) / "suspension.csv"))
    std::cerr << "note: " << (std::filesystem::path(o.output) / "suspension.csv").string()
              << " kept as it was: the map gives no suspension (K = diag(w^2 M) - Phi_L^T c_S Phi_L needs the "
                 "suspension of the GVT these modes come from; remove it for free-free modes)\n";
  std::fprintf(stderr, "taxi import-gvt: %zu modes at %zu points -> %s, %s, %s%s%s\n", data.modes.size(),
               data.points.size(), files.modes.string().c_str(), files.points.string().c_str(),
               files.mode_shapes.string().c_str(), files.suspension.empty() ? "" : ", ",
               files.suspension.string().c_str());
  const std::filesystem::path case_file = std::filesystem::path(o.output) / "case.toml";
  if (std::filesystem::exists(case_file)) {
    // The case as `taxi info` loads it (analyse_case): the tables, the aircraft (K from the new
    // modes and the suspension), the static equilibrium, the system modes. A failure is the error
    // `taxi info` would report; the tables stay written.
    CaseAnalysis a;
    try {
      a = analyse_case(case_file.string(), print_case_notes);
    } catch (const std::exception&) {
      std::fprintf(stderr,
                   "taxi import-gvt: the tables are written, but %s does not load with them as `taxi info` loads "
                   "it (fix the map or the case, then import again with --overwrite):\n",
                   case_file.string().c_str());
      throw;
    }
    std::string counts;
    for (const auto& [config, modes] : a.modes)
      counts += (counts.empty() ? "" : ", ") + std::to_string(modes.size()) + " " + solvers::to_string(config);
    std::fprintf(stderr,
                 "taxi import-gvt: %s loads with the new tables (%d modes) as `taxi info` loads it: static "
                 "equilibrium in %d Newton iterations, oscillatory system modes %s\n",
                 case_file.string().c_str(), a.aircraft->num_modes(), a.static_state.newton_iterations, counts.c_str());
  } else {
    std::fprintf(stderr,
                 "taxi import-gvt: no case.toml in %s yet; its [modes], [points], [mode_shapes]%s sections "
                 "are file = \"modes.csv\", \"points.csv\", \"mode_shapes.csv\"%s (cases/README.md)\n",
                 o.output.c_str(), files.suspension.empty() ? "" : " and [suspension]",
                 files.suspension.empty() ? "" : ", \"suspension.csv\"");
  }
  return 0;
}

}  // namespace

void add_import_gvt_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<ImportGvtOptions>();
  auto* cmd = app.add_subcommand(
      "import-gvt", "Build the modal part of a case (modes, points, shapes, suspension) from GVT UFF files");
  cmd->add_option("--uff", o->uff, "UFF file(s) with datasets 55 (modes) and 15/2411 (nodes); repeat for several")
      ->required();
  cmd->add_option("--map", o->map,
                  "Map (TOML): [[point]] node/direction -> point name, [[mode]] names, "
                  "[suspension] (docs/gvt-import.md)")
      ->required();
  cmd->add_option("-o,--output", o->output,
                  "Case folder to write modes.csv, points.csv, mode_shapes.csv, "
                  "suspension.csv into (created if needed)")
      ->required();
  cmd->add_flag("--overwrite", o->overwrite, "Replace tables the folder already holds");
  cmd->footer(
      "Examples:\n  taxi import-gvt --uff gvt_modes.uff --map gvt_map.toml -o cases/my_aircraft\n"
      "  taxi import-gvt --uff nodes.uff --uff modes.uff --map gvt_map.toml -o my_case");
  cmd->callback([&action, o] { action = [o] { return run_import_gvt(*o); }; });
}

}  // namespace taxi::app
