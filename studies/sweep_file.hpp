#pragma once
// The sweep results file (`taxi-sweep` v3, HDF5; layout in docs/sweep.md) and its CSV export.
//
// While a sweep runs, its cases go to its journal (`<file>.journal`, sweep_journal.hpp): an
// append-only file of checksummed records, each batch synced to disk, which no interruption can
// leave unreadable (a record cut short ends it). The HDF5 file is written from the journal when
// the sweep ends or is interrupted (SIGINT/SIGTERM, --stop-after: "complete" = 0), like every
// other result file through a temporary renamed over the old one; a rerun of the same command
// resumes from the journal, which is deleted once the file of the complete sweep is written. A
// kill (SIGKILL, power loss) loses no journaled case and leaves the old file untouched.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "studies/sweep_record.hpp"
#include "studies/sweep_shard.hpp"
#include "studies/sweep_spec.hpp"

namespace taxi::studies {

struct SweepFileInfo {
  std::string command_line, taxi_version;
  std::vector<std::string> channels, units;
  SweepShard shard;                         // the cases this file holds: shard K/N of the product (1/1: all)
  std::vector<std::string> ride_columns{};  // the ride and loads columns (SweepChannels::ride_columns)
};

class SweepFileWriter {
 public:
  // Resumes from the journal of `path` when there is one (of the same spec hash; a torn tail is
  // cut off), else from `path` when it is a sweep file of the same spec hash and channels (its
  // cases become the journal), else starts a sweep. Throws std::runtime_error naming the file
  // when the file or the journal is not a sweep's, or is of another spec or other channels;
  // overwrite = true starts again instead (the journal is dropped, the file replaced at finish).
  SweepFileWriter(const std::filesystem::path& path, const SweepSpec& spec, const SweepFileInfo& info, bool overwrite);
  ~SweepFileWriter();
  SweepFileWriter(const SweepFileWriter&) = delete;
  SweepFileWriter& operator=(const SweepFileWriter&) = delete;

  // Case indices already done (from an earlier, interrupted run), in completion order.
  [[nodiscard]] const std::vector<std::int64_t>& done() const;
  [[nodiscard]] bool resumed() const;
  // Appends the records to the journal, synced to disk before returning.
  void append(const std::vector<SweepRecord>& batch);
  // Cases journaled so far (the rows the file will have).
  [[nodiscard]] std::int64_t rows() const;
  // Writes the file from the journal with "complete" set as given (call with true when every
  // case has a row: the journal is then deleted).
  void finish(bool complete);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The cases a sweep has journaled so far (it may be running: the journal is only read), written
// as a sweep file at `snapshot` ("complete" = 0) to look at. Throws std::runtime_error naming
// the file when there is no journal of this spec beside `sweep_file`, or when `snapshot` is the
// sweep's own output.
void write_sweep_snapshot(const std::filesystem::path& sweep_file, const std::filesystem::path& snapshot,
                          const SweepSpec& spec, const SweepFileInfo& info);

// A whole sweep file in memory, rows sorted by case index (for tests, plotting and CSV).
struct SweepTable {
  std::string spec_hash, spec_text;
  std::int64_t case_count = 0;                             // cases in the product
  SweepShard shard;                                        // the file's shard (1/1: the whole product)
  SweepRange range;                                        // its cases: [range.begin, range.end)
  bool complete = false;                                   // every case of the range has a row
  std::vector<std::string> parameter_names;                // one per axis
  std::vector<std::vector<std::string>> parameter_labels;  // per axis (empty: numeric)
  std::vector<std::string> channels, units;
  std::vector<std::string> ride_columns;  // v3; none in v1 and v2 files (their records: no ride values)
  std::vector<SweepRecord> records;       // histories not loaded
};
SweepTable read_sweep_file(const std::filesystem::path& path);
// Every row of a sweep file in case-index order, `block` rows read at a time, with its history
// when `histories` (else none loaded): memory is 16 bytes per row plus the block, whatever the
// number of cases. Returns the file's header (a SweepTable without records).
SweepTable for_each_sweep_record(const std::filesystem::path& path, const std::function<void(SweepRecord&&)>& each,
                                 std::size_t block = 4096, bool histories = false);
// Full history of one case (t_s, history [channel][sample] flattened); empty when not stored.
void read_sweep_history(const std::filesystem::path& path, std::int64_t index, std::vector<double>& t_s,
                        std::vector<double>& history);

// Joins the shard files of one sweep (`taxi sweep-merge`): the same spec (hash), product and
// channels, disjoint case ranges. The output holds their rows in case order, histories included,
// as shard 1/1; it is complete when the shards tile the product and each is complete, else it is
// written with complete = 0 (a rerun of `taxi sweep` on it resumes) and `missing` lists the case
// ranges no shard covered. Throws std::runtime_error naming the file and what differs.
struct SweepMergeSummary {
  std::int64_t case_count = 0, rows = 0;
  bool complete = false;
  std::vector<SweepRange> missing;      // cases of no given shard
  std::vector<std::string> incomplete;  // shard files that are not complete
};
SweepMergeSummary merge_sweep_files(const std::filesystem::path& output,
                                    const std::vector<std::filesystem::path>& shards, const std::string& command_line,
                                    const std::string& taxi_version);

// CSV of a sweep file: one row per case in index order: case_index, the parameters (labels as
// text), status, error, tyre_left_ground, duration_s, solver statistics, wall_time_s, then per
// channel <ch>.peak, <ch>.peak_time_s, <ch>.peak_position_m, <ch>.rms, then the ride columns.
// Numbers in shortest round-trip form (a failed case's channel and ride cells are empty; a
// missing ride figure of an ok case is "nan"). Streamed (for_each_sweep_record,
// `block` rows at a time); written atomically.
void write_sweep_csv(const std::filesystem::path& sweep_file, const std::filesystem::path& csv_path,
                     std::size_t block = 4096);

}  // namespace taxi::studies
