#pragma once
// The map of a GVT import (TOML, format in docs/gvt-import.md): which UFF node and direction is
// which case point (import-gvt) or which taxi-measured channel (import-frf), mode names, the GVT
// suspension, and the tests that FRFs of dataset 58 become. Errors are CaseError
// "<file>:<line>: <key>: expected ..., got ...", as for case files.
#include <filesystem>
#include <string>
#include <vector>

#include "modal/gvt_uff.hpp"

namespace taxi::cases {

struct GvtChannelMap {
  int node = 0;
  int direction = 3;
  std::string channel;  // "<point>.<quantity>"
  std::string where;    // "<file>:<line>: channel[k]"
};

struct GvtTestMap {
  std::string id, configuration = "unlocked", description;
  std::vector<std::string> driven_gears;
  std::vector<double> shaker_phase_deg;  // one per driven gear (default 0)
  double shaker_amplitude_m = 0.0;
  bool has_reference = false;  // FRFs of this reference DOF only (else: every FRF)
  int reference_node = 0, reference_direction = 3;
  int load_case = 0;  // FRFs of this load case only (0: any)
  std::string where;
};

struct GvtMap {
  std::string file;
  modal::GvtImportSpec modal;  // [[point]], [[mode]], [suspension], [options]
  std::vector<GvtChannelMap> channels;
  std::vector<GvtTestMap> tests;
  std::string aircraft, description;  // [measured]
};

GvtMap load_gvt_map(const std::filesystem::path& path);

}  // namespace taxi::cases
