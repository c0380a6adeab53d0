// cases::read_csv and csv_number on every cell of what it read (the strict CSV reader of the case
// tables).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string_view>

#include "cases/csv_table.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = taxi::fuzz::scratch_dir() / "table.csv";
  taxi::fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const taxi::cases::CsvTable table = taxi::cases::read_csv(path, "fuzz input");
    for (const std::string& name : table.header) (void)table.column(name);
    for (const auto& row : table.rows) {
      for (std::size_t c = 0; c < row.cells.size(); ++c) {
        try {
          (void)taxi::cases::csv_number(table, row, static_cast<int>(c));
        } catch (const std::exception&) {
          // A cell that is not a number: the error names file, line and column.
        }
      }
    }
  } catch (const std::exception&) {
    // A bad table is a clear error; anything else is reported by libFuzzer.
  }
  return 0;
}
