#include "modal/modal_model.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

namespace taxi::modal {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

ModalModel::ModalModel(ModalData data) : data_(std::move(data)) {
  const auto n = static_cast<Eigen::Index>(data_.modes.size());
  const auto np = static_cast<Eigen::Index>(data_.points.size());
  require(n > 0, "modal model: no modes");
  require(np > 0, "modal model: no points");
  require(data_.shapes.rows() == np && data_.shapes.cols() == n,
          "modal model: mode-shape table is " + std::to_string(data_.shapes.rows()) + " x " +
              std::to_string(data_.shapes.cols()) + ", expected points x modes = " + std::to_string(np) + " x " +
              std::to_string(n));
  std::set<std::string> names;
  for (const auto& m : data_.modes) {
    require(names.insert(m.name).second, "mode " + m.name + ": duplicate name");
    require(std::isfinite(m.freq_hz) && m.freq_hz >= 0.0, "mode " + m.name + ": freq_hz must be finite and >= 0");
    require(std::isfinite(m.gen_mass_kg) && m.gen_mass_kg > 0.0, "mode " + m.name + ": gen_mass_kg must be positive");
    require(std::isfinite(m.damping_ratio) && m.damping_ratio >= 0.0 && m.damping_ratio < 1.0,
            "mode " + m.name + ": damping must be in [0, 100) % of critical");
  }
  names.clear();
  for (const auto& p : data_.points) {
    require(names.insert(p.name).second, "point " + p.name + ": duplicate name");
    require(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m),
            "point " + p.name + ": coordinates must be finite");
  }
  for (Eigen::Index i = 0; i < np; ++i)
    for (Eigen::Index r = 0; r < n; ++r)
      require(std::isfinite(data_.shapes(i, r)), "mode shape of " + data_.modes[static_cast<size_t>(r)].name +
                                                     " at point " + data_.points[static_cast<size_t>(i)].name +
                                                     " is not finite");

  suspension_ = Eigen::VectorXd::Zero(np);
  for (const auto& [point_name, k] : data_.suspension_N_per_m) {
    const int i = point_index(point_name);
    require(i >= 0, "suspension: unknown point " + point_name);
    require(std::isfinite(k) && k >= 0.0, "suspension at " + point_name + ": must be >= 0");
    suspension_(i) = k;
  }

  mass_.resize(n);
  damping_.resize(n);
  Eigen::VectorXd omega2_m(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const auto& m = data_.modes[static_cast<size_t>(r)];
    const double omega = 2.0 * std::numbers::pi * m.freq_hz;
    mass_(r) = m.gen_mass_kg;
    // D_rr = 2 ζ_r ω_r M_rr (Freymann §1.4; ζ = 0 for the rigid-body modes gives D_rr = 0).
    damping_(r) = 2.0 * m.damping_ratio * omega * m.gen_mass_kg;
    omega2_m(r) = omega * omega * m.gen_mass_kg;
  }
  // Freymann's eq. 8: the GVT measured K + Φ_Lᵀ c_S Φ_L, so the airframe's own stiffness is
  // K = diag(ω² M) − Φᵀ c_S Φ summed over the suspended points.
  stiffness_ = omega2_m.asDiagonal();
  stiffness_.noalias() -= data_.shapes.transpose() * suspension_.asDiagonal() * data_.shapes;
  // Symmetrize: the subtraction is symmetric in exact arithmetic.
  stiffness_ = 0.5 * (stiffness_ + stiffness_.transpose()).eval();
}

int ModalModel::point_index(const std::string& name) const {
  for (size_t i = 0; i < data_.points.size(); ++i)
    if (data_.points[i].name == name) return static_cast<int>(i);
  return -1;
}

ModalModel ModalModel::subset(const std::vector<std::string>& mode_names) const {
  ModalData d;
  d.points = data_.points;
  d.suspension_N_per_m = data_.suspension_N_per_m;
  d.shapes.resize(data_.shapes.rows(), static_cast<Eigen::Index>(mode_names.size()));
  Eigen::Index col = 0;
  for (const auto& name : mode_names) {
    Eigen::Index found = -1;
    for (size_t r = 0; r < data_.modes.size(); ++r)
      if (data_.modes[r].name == name) found = static_cast<Eigen::Index>(r);
    require(found >= 0, "mode subset: unknown mode " + name);
    d.modes.push_back(data_.modes[static_cast<size_t>(found)]);
    d.shapes.col(col++) = data_.shapes.col(found);
  }
  return ModalModel(std::move(d));
}

}  // namespace taxi::modal
