#include "cases/csv_table.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "cases/case.hpp"

namespace taxi::cases {
namespace {

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n\f\v";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string::size_type start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string with_context(const std::string& msg, const std::string& context) {
  return context.empty() ? msg : msg + " (" + context + ")";
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

void csv_fail(const CsvTable& table, const CsvRow& row, int column, const std::string& what) {
  std::string msg = table.file + ":" + std::to_string(row.line) + ": ";
  if (column >= 0 && static_cast<size_t>(column) < table.header.size())
    msg += "column " + table.header[static_cast<size_t>(column)] + ": ";
  throw CaseError(msg + what);
}

double csv_number(const CsvTable& table, const CsvRow& row, int column) {
  const std::string& cell = row.cells.at(static_cast<size_t>(column));
  std::string_view text = cell;
  // from_chars takes an optional '-' only; allow one leading '+' as well (but not "+-1").
  if (text.size() > 1 && text.front() == '+' && text[1] != '-') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size())
    csv_fail(table, row, column, "expected a number, got '" + cell + "'");
  if (!std::isfinite(value)) csv_fail(table, row, column, "expected a finite number, got '" + cell + "'");
  return value;
}

CsvTable read_csv(const std::filesystem::path& path, const std::string& context) {
  CsvTable table;
  table.file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw CaseError(with_context(table.file + ": file not found", context));
  if (std::filesystem::is_directory(path, ec))
    throw CaseError(with_context(table.file + ": is a directory, expected a CSV file", context));
  std::ifstream in(path);
  if (!in) {
    throw CaseError(with_context(table.file + ": cannot open for reading: " + std::strerror(errno), context));
  }
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    if (trim(line).empty()) continue;
    auto cells = split(line);
    if (table.header.empty()) {
      table.header_line = line_no;
      for (size_t i = 0; i < cells.size(); ++i) {
        CsvRow hdr{line_no, {}};
        if (cells[i].empty()) csv_fail(table, hdr, -1, "header column " + std::to_string(i + 1) + " has an empty name");
        for (size_t j = 0; j < i; ++j)
          if (cells[j] == cells[i]) csv_fail(table, hdr, -1, "header names column '" + cells[i] + "' twice");
      }
      table.header = std::move(cells);
      continue;
    }
    if (cells.size() != table.header.size()) {
      std::ostringstream os;
      os << "expected " << table.header.size() << " comma-separated columns as in the header (line "
         << table.header_line << "), got " << cells.size();
      csv_fail(table, CsvRow{line_no, {}}, -1, os.str());
    }
    table.rows.push_back(CsvRow{line_no, std::move(cells)});
  }
  if (in.bad()) throw CaseError(with_context(table.file + ": read error: " + std::strerror(errno), context));
  if (table.header.empty()) throw CaseError(with_context(table.file + ": empty file, expected a header row", context));
  return table;
}

}  // namespace taxi::cases
