#pragma once
// A small strict CSV reader for the tables of a case (modes, points, mode shapes, suspension):
// comma-separated, one header row, no quoting, whitespace around cells trimmed, blank lines
// skipped, every row exactly as many cells as the header. Errors throw CaseError naming the file
// and the line (1-based, counted in the file as written, blank lines included).
#include <filesystem>
#include <string>
#include <vector>

namespace taxi::cases {

struct CsvRow {
  int line = 0;                    // line number in the file
  std::vector<std::string> cells;  // trimmed, one per header column
};

struct CsvTable {
  std::string file;  // the path as shown in messages
  int header_line = 0;
  std::vector<std::string> header;  // trimmed column names, unique and non-empty
  std::vector<CsvRow> rows;

  // Index of a column by name, or -1.
  [[nodiscard]] int column(const std::string& name) const;
};

// Reads a CSV file. `context` (e.g. "given by modes.file in case.toml:6") is appended to the
// file-level errors (cannot open, empty) so the reader knows where the path came from.
CsvTable read_csv(const std::filesystem::path& path, const std::string& context = {});

// Parses a whole cell as a finite number (decimal or exponent notation, optional leading sign).
// On failure throws CaseError "<file>:<line>: column <name>: expected a number, got '<cell>'";
// nan and inf are rejected as "expected a finite number".
double csv_number(const CsvTable& table, const CsvRow& row, int column);

// "<file>:<line>: column <name>: <what>" as a CaseError.
[[noreturn]] void csv_fail(const CsvTable& table, const CsvRow& row, int column, const std::string& what);

}  // namespace taxi::cases
