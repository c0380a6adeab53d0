#include "cases/shaker_history_csv.hpp"

#include "cases/case.hpp"
#include "cases/csv_table.hpp"

namespace taxi::cases {

runway::ShakerHistory read_shaker_history(const std::filesystem::path& path) {
  const CsvTable table = read_csv(path);
  const int col_t = table.column("t_s"), col_z = table.column("z_m");
  if (col_t < 0 || col_z < 0)
    throw CaseError(table.file + ":" + std::to_string(table.header_line) +
                    ": header must name the columns t_s and z_m");
  std::vector<double> t, z;
  for (const CsvRow& row : table.rows) {
    t.push_back(csv_number(table, row, col_t));
    z.push_back(csv_number(table, row, col_z));
    if (t.size() > 1 && !(t.back() > t[t.size() - 2]))
      csv_fail(table, row, col_t,
               "times must increase (" + std::to_string(t.back()) + " after " + std::to_string(t[t.size() - 2]) + ")");
  }
  if (t.size() < 2) throw CaseError(table.file + ": needs at least two samples");
  return runway::ShakerHistory(std::move(t), std::move(z));
}

}  // namespace taxi::cases
