#pragma once
// The sweep results file (`taxi-sweep` v1, HDF5; layout in docs/sweep.md) and its CSV export.
//
// Unlike the other result files this one is NOT written through a temporary and a rename: a
// sweep must survive an interruption with its completed cases, and a rerun resumes from the
// partial file. So the file is written in place, rows are appended in batches, the count of
// committed rows (/cases attribute "rows") is updated after each batch's data and the file is
// flushed (H5Fflush); a reader trusts only the first `rows` rows. The root attribute
// "complete" = 1 is set once every case of the product has a row.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "solvers/sweep_record.hpp"
#include "solvers/sweep_spec.hpp"

namespace taxi::solvers {

struct SweepFileInfo {
  std::string command_line, taxi_version;
  std::vector<std::string> channels, units;
};

class SweepFileWriter {
 public:
  // Creates `path`, or opens it to resume when it is a sweep file of the same spec hash (its
  // uncommitted rows are dropped). Throws std::runtime_error naming the file when it exists but
  // is not a sweep file, is of another spec (different hash) or other channels; overwrite = true
  // removes it first instead.
  SweepFileWriter(const std::filesystem::path& path, const SweepSpec& spec, const SweepFileInfo& info,
                  bool overwrite);
  ~SweepFileWriter();
  SweepFileWriter(const SweepFileWriter&) = delete;
  SweepFileWriter& operator=(const SweepFileWriter&) = delete;

  // Case indices already in the file (from an earlier, interrupted run), in row order.
  [[nodiscard]] const std::vector<std::int64_t>& done() const;
  [[nodiscard]] bool resumed() const;
  // Appends the records as rows (and their histories), commits and flushes.
  void append(const std::vector<SweepRecord>& batch);
  [[nodiscard]] std::int64_t rows() const;
  // Sets the "complete" attribute (call when every case has a row), then closes.
  void finish(bool complete);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A whole sweep file in memory, rows sorted by case index (for tests, plotting and CSV).
struct SweepTable {
  std::string spec_hash, spec_text;
  std::int64_t case_count = 0;
  bool complete = false;
  std::vector<std::string> parameter_names;          // one per axis
  std::vector<std::vector<std::string>> parameter_labels;  // per axis (empty: numeric)
  std::vector<std::string> channels, units;
  std::vector<SweepRecord> records;                   // histories not loaded
};
SweepTable read_sweep_file(const std::filesystem::path& path);
// Full history of one case (t_s, history [channel][sample] flattened); empty when not stored.
void read_sweep_history(const std::filesystem::path& path, std::int64_t index, std::vector<double>& t_s,
                        std::vector<double>& history);

// CSV: one row per case in index order: case_index, the parameters (labels as text), status,
// error, tyre_left_ground, duration_s, solver statistics, wall_time_s, then per channel
// <ch>.peak, <ch>.peak_time_s, <ch>.peak_position_m, <ch>.rms. Numbers in shortest round-trip
// form (a failed case's channel cells are empty). Written atomically.
void write_sweep_csv(const SweepTable& table, const std::filesystem::path& csv_path);

}  // namespace taxi::solvers
