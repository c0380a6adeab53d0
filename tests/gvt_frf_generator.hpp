#pragma once
// Synthetic GVT FRFs of a case's modal model, the independent truth of the modal-extraction tests
// (test_polymax.cpp, test_fit_modes.cpp). The model is the GVT configuration itself,
//   M q'' + D q' + diag(ω_r² M_r) q = Φᵀ f,  D = diag(2 ζ_r ω_r M_r),
// so the receptance of output o to a force at input i is
//   H_oi(ω) = Σ_r φ_or φ_ir / (M_r (ω_r² − ω² + 2iζ_r ω_r ω)),
// the mobility iω H and the accelerance (iω)² H = −ω² H. The rigid-body-on-suspension modes of
// the YF-16 (RB1-RB3) have ζ = 0 in modes.csv, an infinite peak that no estimator can fit as
// such; the generator gives every mode of zero damping `rigid_damping` (1 % of critical, the
// order of a GVT suspension's damping), and that value is the truth the tests compare with.
// Noise: complex normal, rms `noise` × |H| at every line (H1 estimates at good coherence), a
// fixed seed per test.
#include <Eigen/Core>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "cases/case.hpp"
#include "modal/frf_set.hpp"
#include "modal/uff.hpp"

namespace taxi::testing_gvt {

struct GvtTruth {
  std::vector<std::string> mode_names, points;
  std::vector<double> f_hz, zeta, mass_kg;
  Eigen::MatrixXd phi;  // [points x modes]
};

inline GvtTruth gvt_truth(const std::string& case_name, double rigid_damping = 0.01) {
  const auto c = cases::load_case(cases::builtin_case_path(case_name));
  GvtTruth t;
  for (const auto& m : c.modal.modes()) {
    t.mode_names.push_back(m.name);
    t.f_hz.push_back(m.freq_hz);
    t.zeta.push_back(m.damping_ratio > 0.0 ? m.damping_ratio : rigid_damping);
    t.mass_kg.push_back(m.gen_mass_kg);
  }
  for (const auto& p : c.modal.points()) t.points.push_back(p.name);
  t.phi = c.modal.data().shapes;
  return t;
}

struct GvtFrfOptions {
  std::vector<std::string> references;  // point names (forces there)
  int derivative = 2;                   // 0 receptance, 1 mobility, 2 accelerance
  double f_first_hz = 0.2, df_hz = 0.005;
  int lines = 3961;            // 0.2-20 Hz
  double noise = 0.0;          // rms relative to |H|
  unsigned seed = 1u;          // of the noise
  int significant_digits = 0;  // > 0: real and imaginary parts rounded so (6: UFF E13.5)
};

inline int point_index(const GvtTruth& t, const std::string& name) {
  for (size_t k = 0; k < t.points.size(); ++k)
    if (t.points[k] == name) return static_cast<int>(k);
  return -1;
}

// The FRF of output o to input i alone, noise-free, in the requested form.
inline std::complex<double> gvt_frf(const GvtTruth& t, Eigen::Index o, Eigen::Index i, double f_hz, int derivative,
                                    int only_mode = -1) {
  using cd = std::complex<double>;
  const double w = 2.0 * std::numbers::pi * f_hz;
  cd h = 0.0;
  for (size_t r = 0; r < t.f_hz.size(); ++r) {
    if (only_mode >= 0 && static_cast<int>(r) != only_mode) continue;
    const double wr = 2.0 * std::numbers::pi * t.f_hz[r];
    const auto rr = static_cast<Eigen::Index>(r);
    h += t.phi(o, rr) * t.phi(i, rr) / (t.mass_kg[r] * cd(wr * wr - w * w, 2.0 * t.zeta[r] * wr * w));
  }
  return h * std::pow(cd(0.0, w), derivative);
}

inline double round_to_digits(double v, int digits) {
  if (digits <= 0 || v == 0.0 || !std::isfinite(v)) return v;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  return std::stod(buf);
}

// Every point of the case is an output (node k + 1, +Z); the references are inputs.
inline modal::FrfSet gvt_frf_set(const GvtTruth& t, const GvtFrfOptions& o) {
  using cd = std::complex<double>;
  modal::FrfSet s;
  for (int k = 0; k < o.lines; ++k) s.freq_hz.push_back(o.f_first_hz + o.df_hz * k);
  for (size_t p = 0; p < t.points.size(); ++p) s.outputs.push_back({t.points[p], static_cast<int>(p + 1), 3});
  std::vector<int> ref;
  for (const auto& r : o.references) {
    ref.push_back(point_index(t, r));
    s.inputs.push_back({r, ref.back() + 1, 3});
  }
  const auto l = static_cast<Eigen::Index>(s.outputs.size()), m = static_cast<Eigen::Index>(s.inputs.size());
  s.h.resize(o.lines, l * m);
  s.output_derivative.assign(static_cast<size_t>(l), o.derivative);
  s.units = o.derivative == 2 ? "(m/s^2)/N" : o.derivative == 1 ? "(m/s)/N" : "m/N";
  std::mt19937 gen(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < o.lines; ++k)
    for (Eigen::Index p = 0; p < l; ++p)
      for (Eigen::Index i = 0; i < m; ++i) {
        const cd h = gvt_frf(t, p, ref[static_cast<size_t>(i)], s.freq_hz[static_cast<size_t>(k)], o.derivative);
        const cd e(normal(gen), normal(gen));
        const cd v = h + o.noise * std::abs(h) * e / std::sqrt(2.0);
        s.h(k, p * m + i) = {round_to_digits(v.real(), o.significant_digits),
                             round_to_digits(v.imag(), o.significant_digits)};
      }
  return s;
}

// The set as UFF datasets 164 (SI) + 58 (FRFs, complex single: E13.5, 6 significant digits).
inline modal::uff::File gvt_frf_uff(const modal::FrfSet& s) {
  namespace uff = modal::uff;
  uff::File f;
  f.datasets.push_back({164, 0, uff::Units164{}});
  for (size_t o = 0; o < s.outputs.size(); ++o)
    for (size_t i = 0; i < s.inputs.size(); ++i) {
      uff::Function58 x;
      x.ordinate_data_type = 5;
      x.response_node = s.outputs[o].node;
      x.response_direction = s.outputs[o].direction;
      x.reference_node = s.inputs[i].node;
      x.reference_direction = s.inputs[i].direction;
      x.abscissa = {18, 0, 0, 0, "Frequency", "Hz"};
      const int d = s.output_derivative[o];
      x.ordinate = d == 2   ? uff::AxisUnits{12, 1, 0, 0, "Acceleration", "m/s^2"}
                   : d == 1 ? uff::AxisUnits{11, 1, 0, 0, "Velocity", "m/s"}
                            : uff::AxisUnits{8, 1, 0, 0, "Displacement", "m"};
      x.denominator = {13, 0, 1, 0, "Force", "N"};
      x.abscissa_min = s.freq_hz.front();
      x.abscissa_increment = s.freq_hz[1] - s.freq_hz[0];
      x.x = s.freq_hz;
      for (Eigen::Index k = 0; k < s.h.rows(); ++k)
        x.y.push_back(s.h(k, s.column(static_cast<int>(o), static_cast<int>(i))));
      f.datasets.push_back({58, 0, x});
    }
  return f;
}

}  // namespace taxi::testing_gvt
