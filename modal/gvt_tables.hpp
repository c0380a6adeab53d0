#pragma once
// Writes the modal part of a case as the CSV tables of cases/README.md (the layout of
// ../shared/data/yf16/): modes.csv, points.csv, mode_shapes.csv and, for a suspended GVT,
// suspension.csv. Reading them back is cases::load_case's job (cases/csv_table.*).
#include <filesystem>
#include <string>
#include <vector>

#include "modal/modal_model.hpp"

namespace taxi::modal {

struct GvtTableFiles {
  std::filesystem::path modes, points, mode_shapes, suspension;  // suspension empty: none written
};

// The text of each table. Numbers are written in the shortest form that reads back to the same
// double, so a table round-trips exactly. Names may not contain commas, line breaks or be empty
// (std::invalid_argument); commas in descriptions become ';' (CSV cells have no quoting).
std::string modes_csv(const ModalData& data);
std::string points_csv(const ModalData& data);
std::string mode_shapes_csv(const ModalData& data);
std::string suspension_csv(const ModalData& data);

// Writes the tables into `dir` (created if needed), each file replaced atomically (temporary +
// rename). suspension.csv only when the data have a suspension (an existing one is left alone).
GvtTableFiles write_gvt_tables(const ModalData& data, const std::filesystem::path& dir);

}  // namespace taxi::modal
