#include "modal/modal_fit.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace taxi::modal {
namespace {

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

ModalFit fit_modes(const FrfSet& frfs, const ModalFitSettings& s) {
  ModalFit out;
  out.polymax = polymax(frfs, s.polymax);
  out.poles = out.polymax.selected;
  out.stable_orders = out.polymax.cluster_sizes;
  if (out.poles.empty()) throw std::runtime_error("no stable physical pole");
  LsfdSettings ls;
  ls.f_min_hz = out.polymax.diagram.f_min_hz;
  ls.f_max_hz = out.polymax.diagram.f_max_hz;
  ls.weighting = s.lsfd_weighting;
  // One weighted problem (B is the largest array of the chain) for every LSFD solve and the
  // refinement; x: the residues of the last solve, the refinement's start.
  const detail::LsfdProblem problem = detail::lsfd_problem(frfs, ls);
  Eigen::MatrixXd x;
  out.lsfd = detail::lsfd_fit(frfs, problem, out.poles, &x);
  out.modes = mode_estimates(frfs, out.lsfd);
  // Physical screening of the shapes.
  std::vector<Pole> kept;
  std::vector<int> kept_orders;
  for (size_t r = 0; r < out.poles.size(); ++r) {
    const auto& e = out.modes[r];
    if (e.mpc < s.min_mpc || e.mpd_deg > s.max_mpd_deg) {
      out.notes.push_back("pole at " + g(e.freq_hz) + " Hz dropped: its shape is not a normal mode (MPC " + g(e.mpc) +
                          ", MPD " + g(e.mpd_deg) + " deg)");
      continue;
    }
    kept.push_back(out.poles[r]);
    kept_orders.push_back(out.stable_orders[r]);
  }
  if (kept.empty()) throw std::runtime_error("no selected pole has the shape of a normal mode");
  if (kept.size() != out.poles.size()) {
    out.poles = std::move(kept);
    out.stable_orders = std::move(kept_orders);
    out.lsfd = detail::lsfd_fit(frfs, problem, out.poles, &x);
    out.modes = mode_estimates(frfs, out.lsfd);
  }
  if (s.refine) {
    PoleRefinementSettings rs = s.refinement;
    rs.max_damping = s.polymax.max_damping;
    rs.undamped_floor = s.polymax.undamped_floor;
    out.refinement = detail::refine_poles(problem, out.poles, x, rs);
    if (out.refinement.accepted) {
      out.poles = out.refinement.poles;
      out.lsfd = detail::lsfd_fit(frfs, problem, out.poles);
      out.modes = mode_estimates(frfs, out.lsfd);
    } else {
      out.notes.push_back("pole refinement not kept (output error " + g(out.refinement.cost_start) + " -> " +
                          g(out.refinement.cost) + "); pLSCF poles used");
    }
  }
  for (auto& e : out.modes) {
    const bool undamped = std::abs(e.damping) <= s.polymax.undamped_floor;
    out.undamped.push_back(undamped);
    e.damping = std::max(e.damping, 0.0);
  }
  return out;
}

}  // namespace taxi::modal
