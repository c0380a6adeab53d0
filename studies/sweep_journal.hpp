#pragma once
// The journal of a sweep (`<file>.journal`): where a running sweep keeps its
// cases (see sweep_file.hpp). Append-only: a batch's records are written after
// what is on disk and synced (fsync) before the batch counts as done, and
// nothing written is rewritten, so a kill at any instant leaves every earlier
// record intact; each record carries its length and checksum, so one cut short
// or damaged is recognised and ends the journal there (a resume cuts it off and
// reruns its case).
//
// Format (native byte order: the same machine or a homogeneous cluster, as the
// MPI records):
//   "taxi-sweep-journal 2\n" <spec hash> "\n"
//   then per record: uint64 size, uint64 FNV-1a of the bytes, the bytes
//   (studies::pack).
// Format 2 records end with the ride columns; format 1 journals (before them) are still read,
// their records without ride values, but a sweep does not resume one (sweep_file.cpp): its
// cases would have no ride columns. An older taxi refuses a format 2 journal by its first line
// rather than taking its longer records for damage and cutting them off.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "studies/sweep_record.hpp"

namespace taxi::studies {

std::filesystem::path sweep_journal_path(const std::filesystem::path& sweep_file);

struct SweepJournalHeader {
  std::string spec_hash;
  int version = 2;  // of the format (header comment); read: 1 or 2
};

// Reads a journal: its header, then each intact record in order, handed to
// `each` (null: only counted). Returns nullopt when there is no journal at
// `path`; throws std::runtime_error naming the file when it is not a sweep
// journal. `intact_bytes` receives the length of the header and the intact
// records (what follows it is a torn or damaged tail), `records` their count.
std::optional<SweepJournalHeader> read_sweep_journal(const std::filesystem::path& path,
                                                     const std::function<void(SweepRecord&&)>& each,
                                                     std::uint64_t& intact_bytes, std::int64_t& records);

// Where each intact record of a journal is (one pass; the records are not kept), so that a file
// can be written from it in case order.
struct SweepJournalEntry {
  std::int64_t index = 0;
  std::uint64_t offset = 0, size = 0;  // its frame: place and length in bytes
};
std::optional<SweepJournalHeader> index_sweep_journal(const std::filesystem::path& path,
                                                      std::vector<SweepJournalEntry>& entries);
// Reads records at their places (throws std::runtime_error when the journal changed meanwhile).
class SweepJournalEntryReader {
 public:
  explicit SweepJournalEntryReader(const std::filesystem::path& path);
  SweepRecord read(const SweepJournalEntry& e);

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::vector<char> buffer_;
};

class SweepJournalWriter {
 public:
  // Starts a journal (replacing any file at `path`) with its header.
  SweepJournalWriter(const std::filesystem::path& path, const SweepJournalHeader& header);
  // Continues a journal after its intact part (a torn tail is cut off).
  SweepJournalWriter(const std::filesystem::path& path, std::uint64_t intact_bytes);
  ~SweepJournalWriter();
  SweepJournalWriter(const SweepJournalWriter&) = delete;
  SweepJournalWriter& operator=(const SweepJournalWriter&) = delete;

  // Appends the records and syncs them to disk (fsync) before returning.
  void append(const std::vector<SweepRecord>& batch);
  // Closes and deletes the journal (the sweep is complete).
  void remove();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace taxi::studies
