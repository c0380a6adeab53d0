// taxi sweep: a Cartesian product of runs (docs/sweep.md) over threads, or over MPI ranks in a
// build with -DTAXI_MPI=ON started by mpirun; results stream to one taxi-sweep HDF5 file.
#include <csignal>
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/output_guard.hpp"
#include "cases/case.hpp"
#include "studies/sweep_file.hpp"
#include "studies/sweep_runner.hpp"
#include "studies/sweep_shard.hpp"

#ifdef TAXI_HAVE_MPI
#include <mpi.h>
#endif

namespace taxi::app {
namespace {

struct SweepCliOptions {
  std::string spec, output, csv, snapshot, shard;
  int threads = 1;
  long long stop_after = -1;
  bool overwrite = false, quiet = false;
};

extern "C" void on_stop_signal(int) { studies::request_sweep_stop(); }

void install_stop_handlers() {
  // First SIGINT/SIGTERM: stop taking cases, write what is done, exit. SA_RESETHAND: a second
  // one kills at once (the file keeps every committed batch).
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int run_sweep_command(const SweepCliOptions& o, const std::string& command_line) {
  int rank = 0, size = 1;
#ifdef TAXI_HAVE_MPI
  int initialized = 0;
  MPI_Initialized(&initialized);
  int provided = 0;
  if (!initialized) MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  struct Finalize {
    ~Finalize() { MPI_Finalize(); }
  } finalize;
#endif
  if (o.threads < 1) throw std::runtime_error("--threads: expected at least 1, got " + std::to_string(o.threads));
  const studies::SweepSpec spec = studies::load_sweep_spec(o.spec);
  const studies::SweepShard shard = o.shard.empty() ? studies::SweepShard{} : studies::parse_sweep_shard(o.shard);
  {
    std::vector<NamedPath> inputs = case_inputs(cases::load_case(spec.case_path).files);
    inputs.insert(inputs.begin(), {"the sweep spec", spec.source});
    const std::string out = o.output;
    refuse_overwriting({{"-o", out},
                        {"--csv", o.csv},
                        {"--snapshot", o.snapshot},
                        {"the sweep's journal", o.output.empty() ? std::string() : out + ".journal"}},
                       inputs);
  }
  if (!o.snapshot.empty()) {
    // Reads the journal only: safe beside the running sweep.
    if (rank != 0) return 0;
    const studies::SweepChannels channels = studies::sweep_channels(spec);
    studies::write_sweep_snapshot(o.output, o.snapshot, spec,
                                  studies::SweepFileInfo{command_line, TAXI_VERSION, channels.names, channels.units,
                                                         shard, channels.ride_columns});
    std::cerr << "sweep: wrote " << o.snapshot << " (" << studies::read_sweep_file(o.snapshot).records.size() << " of "
              << spec.case_count() << " cases, from " << o.output << ".journal)\n";
    return 0;
  }
  studies::SweepOptions opt;
  opt.threads = o.threads;
  opt.stop_after = o.stop_after;
  opt.overwrite = o.overwrite;
  opt.shard = shard;
  opt.progress = !o.quiet && rank == 0;
  opt.command_line = command_line;
  opt.taxi_version = TAXI_VERSION;
  install_stop_handlers();
  studies::SweepSummary s;
#ifdef TAXI_HAVE_MPI
  if (size > 1)
    s = studies::run_sweep_mpi(spec, o.output, opt);
  else
    s = studies::run_sweep(spec, o.output, opt);
#else
  s = studies::run_sweep(spec, o.output, opt);
#endif
  if (rank != 0) return 0;
  std::cerr << "sweep: " << s.case_count << " cases";
  if (!shard.whole())
    std::cerr << " (shard " << shard.text() << ": cases " << s.range.begin << " to " << s.range.end - 1 << " of "
              << spec.case_count() << ")";
  if (size > 1) std::cerr << " over " << size << " ranks";
  std::cerr << ": " << s.already_done << " done before, " << s.run_now << " run now (" << s.failed_now << " failed) in "
            << s.wall_s << " s; " << s.rows << " rows in " << o.output << "\n";
  if (!s.complete) {
    std::cerr << "sweep: incomplete (" << (s.case_count - s.rows) << " cases left); rerun the same command to resume\n";
    if (!o.csv.empty()) std::cerr << "sweep: CSV not written (the sweep is incomplete)\n";
    return studies::sweep_stop_requested() ? 130 : 0;
  }
  if (!o.csv.empty()) {
    studies::write_sweep_csv(o.output, o.csv);
    std::cerr << "sweep: wrote " << o.csv << "\n";
  }
  return 0;
}

struct MergeCliOptions {
  std::string output, csv;
  std::vector<std::string> shards;
};

int run_merge_command(const MergeCliOptions& o, const std::string& command_line) {
  std::vector<NamedPath> inputs;
  for (const auto& s : o.shards) inputs.push_back({"a shard", s});
  refuse_overwriting({{"OUTPUT", o.output}, {"--csv", o.csv}}, inputs);
  const std::vector<std::filesystem::path> shards(o.shards.begin(), o.shards.end());
  const studies::SweepMergeSummary s = studies::merge_sweep_files(o.output, shards, command_line, TAXI_VERSION);
  std::cerr << "sweep-merge: " << s.rows << " of " << s.case_count << " cases from " << o.shards.size() << " files in "
            << o.output << "\n";
  for (const auto& r : s.missing)
    std::cerr << "sweep-merge: no shard holds cases " << r.begin << " to " << r.end - 1 << "\n";
  for (const auto& f : s.incomplete)
    std::cerr << "sweep-merge: " << f << " is incomplete (its sweep was interrupted)\n";
  if (!s.complete) {
    std::cerr << "sweep-merge: the merged file is incomplete (complete = 0); `taxi sweep SPEC -o " << o.output
              << "` runs the rest\n";
    if (!o.csv.empty()) std::cerr << "sweep-merge: CSV not written (incomplete)\n";
    return 0;
  }
  if (!o.csv.empty()) {
    studies::write_sweep_csv(o.output, o.csv);
    std::cerr << "sweep-merge: wrote " << o.csv << "\n";
  }
  return 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto o = std::make_shared<SweepCliOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run a Cartesian product of taxi runs (docs/sweep.md)");
  cmd->add_option("spec", o->spec, "Sweep spec (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output,
                  "taxi-sweep HDF5 file, written at the end; while running, the cases go to OUTPUT.journal (a rerun "
                  "resumes from it)")
      ->required();
  cmd->add_option("--threads", o->threads, "Worker threads (per MPI rank), default 1");
  cmd->add_option("--csv", o->csv, "Also export the per-case table as CSV (when complete)");
  cmd->add_flag("--overwrite", o->overwrite, "Start again even if a journal or the output holds part of this sweep");
  cmd->add_option("--stop-after", o->stop_after,
                  "Stop after this many new cases: the file is left partial (complete = 0) and the exit status is 0")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--snapshot", o->snapshot,
                  "Run nothing: write the cases journaled so far to this file (beside a running sweep, to look at)");
  cmd->add_option("--shard", o->shard,
                  "Run only shard K of N (K/N): the K-th of N contiguous case ranges, for a sweep spread by a "
                  "scheduler (Slurm array, GNU parallel); join the files with `taxi sweep-merge`");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress bar");
  cmd->footer(
      "Examples:\n  taxi sweep mats.toml -o mats.h5 --threads 2 --csv mats.csv\n"
      "  mpirun -n 4 taxi sweep mats.toml -o mats.h5     (build with -DTAXI_MPI=ON)\n"
      "  taxi plot mats.h5 -o mats.png --channels nose_gear.tyre_force\n"
      "  taxi plot mats.h5 -o pilot.png --map pilot_peak_g   (a ride column over speed and height)\n"
      "  taxi sweep mats.toml -o mats.h5 --snapshot now.h5   (beside the running sweep: the cases so far)\n"
      "  taxi sweep mats.toml --shard 3/8 -o part3.h5        (one of 8 jobs; then taxi sweep-merge)");
  cmd->callback(
      [&action, o, command_line] { action = [o, command_line] { return run_sweep_command(*o, command_line); }; });

  auto m = std::make_shared<MergeCliOptions>();
  CLI::App* merge = app.add_subcommand("sweep-merge", "Join the shard files of a sweep (taxi sweep --shard K/N)");
  merge->add_option("output", m->output, "taxi-sweep HDF5 file to write")->required();
  merge->add_option("shards", m->shards, "Shard files (any order)")->required()->check(CLI::ExistingFile);
  merge->add_option("--csv", m->csv, "Also export the per-case table as CSV (when complete)");
  merge->footer(
      "Example:\n  for k in 1 2 3 4; do taxi sweep mats.toml --shard $k/4 -o part$k.h5 & done; wait\n"
      "  taxi sweep-merge mats.h5 part1.h5 part2.h5 part3.h5 part4.h5 --csv mats.csv\n"
      "The shards must be of the same spec; the merged file holds their cases in case order, histories\n"
      "included, and equals the one-process sweep's case by case.");
  merge->callback(
      [&action, m, command_line] { action = [m, command_line] { return run_merge_command(*m, command_line); }; });
}

}  // namespace taxi::app
