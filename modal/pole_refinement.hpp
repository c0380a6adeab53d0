#pragma once
// Refinement of the selected poles by nonlinear least squares on the FRFs (the last step of
// commercial PolyMAX chains, "maximum-likelihood-like" updating). pLSCF minimizes a linearized
// equation error, B − H A, whose weight |A(ω)|² is smallest at the resonances; its poles carry
// that bias (lightly damped modes, few lines per half-power band, noise). Here the poles are
// moved to minimize the LSFD output error itself,
//   J(λ) = min_X ‖A(λ) X − B‖²_F = ‖P⊥_A(λ) B‖²_F,
// with A, B the weighted design and data of lsfd() (lsfd.hpp: residues, lower and upper residual
// terms, lines weighted by 1 / rms of all FRFs there, every FRF scaled to unit rms), the residues
// eliminated (variable projection, Golub & Pereyra 1973) and Kaufman's Jacobian
//   ∂(P⊥ B)/∂θ ≈ −P⊥ (∂A/∂θ) X,  X = A⁺ B,
// in which ∂A/∂θ has only the two columns of the pole θ belongs to. Levenberg-Marquardt (Eigen's)
// over θ = (Re λ_r, Im λ_r) / |λ_r⁰|.
//
// Large sets: B is first projected on the row space of the starting residues X⁰ (at most
// 2 modes + 2 "virtual FRFs", B V with V orthonormal): what the model can fit of B lies there;
// the rest is noise, whose projected part changes J by a negligible amount. The refined poles
// are accepted only when J decreased and every pole stayed near its start (relative change of
// |λ| within `max_freq_change`, ζ within the physical bounds); otherwise the start is kept.
#include <complex>
#include <vector>

#include "modal/frf_set.hpp"
#include "modal/lsfd.hpp"
#include "modal/polymax.hpp"

namespace taxi::modal {

struct PoleRefinementSettings {
  int max_function_evaluations = 60;
  double max_freq_change = 0.01;  // refined |λ| within this share of the start
  double max_damping = 0.20;
  double undamped_floor = 5e-4;  // ζ >= −this (polymax.hpp)
};

struct PoleRefinement {
  std::vector<Pole> poles;  // refined (or the start when not accepted)
  double cost_start = 0.0, cost = 0.0;
  int evaluations = 0;
  bool accepted = false;
};

PoleRefinement refine_poles(const FrfSet& frfs, const std::vector<Pole>& poles, const LsfdSettings& lsfd = {},
                            const PoleRefinementSettings& settings = {});

}  // namespace taxi::modal
