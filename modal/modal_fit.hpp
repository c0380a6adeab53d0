#pragma once
// The modal-parameter extraction chain of `taxi fit-modes`, in one place so that the command, the
// tests and the benchmark run the same steps:
//  1. pLSCF stabilization diagram and automatic selection (polymax.hpp);
//  2. LSFD residues for the selected poles (lsfd.hpp);
//  3. physical screening of the shapes: a selected pole whose LSFD shape has MPC < min_mpc or
//     MPD > max_mpd_deg is not a normal mode of a lightly (proportionally) damped structure but
//     a pole that fits noise or leakage; it is dropped (noted) and LSFD rerun;
//  4. pole refinement on the LSFD output error (pole_refinement.hpp), then LSFD again;
//  5. modal parameters (mode_estimates) and the flags of each mode: undamped (|ζ| within the
//     pLSCF undamped floor: reported with ζ = max(ζ, 0)), non-physical modal mass.
#include <string>
#include <vector>

#include "modal/frf_set.hpp"
#include "modal/lsfd.hpp"
#include "modal/pole_refinement.hpp"
#include "modal/polymax.hpp"

namespace taxi::modal {

struct ModalFitSettings {
  PolymaxSettings polymax;
  LsfdWeighting lsfd_weighting = LsfdWeighting::line_rms;
  double min_mpc = 0.5;
  double max_mpd_deg = 30.0;
  bool refine = true;
  PoleRefinementSettings refinement;
};

struct ModalFit {
  PolymaxResult polymax;
  std::vector<Pole> poles;         // the modes' poles (refined), by increasing frequency
  std::vector<int> stable_orders;  // per mode: the cluster size behind it
  LsfdResult lsfd;
  std::vector<ModeEstimate> modes;
  std::vector<bool> undamped;  // per mode
  PoleRefinement refinement;
  std::vector<std::string> notes;  // what was dropped, whether the refinement was kept
};

// Throws std::invalid_argument as polymax() does; std::runtime_error when no mode is left.
ModalFit fit_modes(const FrfSet& frfs, const ModalFitSettings& settings = {});

}  // namespace taxi::modal
