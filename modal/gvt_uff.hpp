#pragma once
// From UFF datasets to the modal part of a case and to FRF sets, and back:
//  - modal_data_from_uff: modes (55) and node coordinates (15/2411) at the case's points, with a
//    map of (node, direction) to point name; units to SI from dataset 164;
//  - modal_data_to_uff: a case's modal data as 151 + 164 + 2411 + 55 (what a GVT export holds);
//  - frf_set_from_uff: the FRFs (58) of a file as an FrfSet for the estimators.
// Conventions (docs/gvt-import.md): a mode shape is a displacement per unit modal coordinate and
// is taken as it is; the modal mass is a mass and converts with the 164 factors (kg = file mass
// unit × length factor / force factor), so φ_j φ_k / M, the FRF residue, is preserved in SI.
#include <string>
#include <vector>

#include "modal/frf_set.hpp"
#include "modal/modal_model.hpp"
#include "modal/uff.hpp"

namespace taxi::modal {

struct GvtPointMap {
  std::string point;
  int node = 0;
  int direction = 3;  // UFF code; the case's z (up) is this direction (sign included)
  PointRole role = PointRole::response;
  bool has_xyz = false;  // coordinates given here (m) instead of from the UFF nodes
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  std::string where;  // "<map file>:<line>: point[<k>]" for messages
};

struct GvtModeMap {
  int number = 0;  // UFF mode number (dataset 55 record 7 field 4)
  std::string name, description, symmetry;
  std::string where;
};

struct GvtImportSpec {
  std::vector<GvtPointMap> points;
  std::vector<GvtModeMap> modes;  // empty: every mode of the file, named "mode<N>"
  std::vector<std::pair<std::string, double>> suspension_N_per_m;
  // Where a mode's modal mass field is 0: the shapes are scaled to unit modal mass (1 in file
  // units), said in a note. Off: such a mode is an error. A negative or non-finite mass is an
  // error either way.
  bool unit_modal_mass = false;
  int load_case = 0;  // only datasets 55 of this load case (0: any)
};

// Throws std::runtime_error "<file>:<line>: dataset 55: mode <n>: ..." (a modal mass that is
// negative, not finite, or 0 without unit_modal_mass, with its value) or "<map>:<line>: point[k]:
// ...". `notes` receives the reader's notes (uff::File::notes) and what was assumed (hysteretic
// damping converted, complex modes realized, unit modal mass, ...).
ModalData modal_data_from_uff(const uff::File& file, const std::string& file_name, const GvtImportSpec& spec,
                              std::vector<std::string>& notes);

struct GvtExportOptions {
  bool wide_values = false;  // dataset 55 record 10 in 3E25.16 (lossless) instead of 6E13.5
  std::string model_name = "taxi";
};

// Point k becomes node k + 1 (its coordinates in dataset 2411), its shape the +Z value.
uff::File modal_data_to_uff(const ModalData& data, const GvtExportOptions& options = {});

// Every FRF (function type 4) of the file on one axis: outputs are the response DOFs, inputs the
// reference DOFs ("<node>:<direction>"), all combinations present. Lines at f <= 0 are dropped.
// Other datasets 58 (time histories, spectra, coherences) are skipped with a note; the reader's
// notes (uff::File::notes) come first.
FrfSet frf_set_from_uff(const uff::File& file, const std::string& file_name, std::vector<std::string>& notes);

std::string dof_name(int node, int direction);

}  // namespace taxi::modal
