#pragma once
// Airframe modal model from a ground vibration test (GVT): modes measured with the gear struts
// locked and the aircraft on a soft suspension under its tyres (Freymann, AGARD; notes
// seed_003 §1.4). Immutable once built; every algorithm reads it through const reference.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace taxi::modal {

struct Mode {
  std::string name;            // e.g. "RB1", "S1"; channel and table key
  std::string description;     // free text
  std::string symmetry;        // "S", "A" or "" (used to select subsets)
  double freq_hz = 0.0;        // GVT (suspended) natural frequency
  double gen_mass_kg = 0.0;    // generalized mass M_rr for the shapes as given
  double damping_ratio = 0.0;  // fraction of critical (0.016 for 1.6 %); 0 for rigid-body modes
};

enum class PointRole { gear, response };

struct Point {
  std::string name;                        // kept verbatim from the GVT point list: channels are addressed by it
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;  // x aft, y right, z up
  PointRole role = PointRole::response;
};

// The modal data as measured, before any derived quantity: what case files and GVT imports give.
struct ModalData {
  std::vector<Mode> modes;
  std::vector<Point> points;
  Eigen::MatrixXd shapes;  // [points x modes], vertical displacement per unit modal coordinate
  // GVT suspension stiffness under each gear point (N/m), by point name; empty = free-free GVT.
  std::vector<std::pair<std::string, double>> suspension_N_per_m;
};

class ModalModel {
 public:
  // Validates (positive masses, finite values, shape table size, suspension points exist) and
  // builds D and K. Throws std::invalid_argument naming the offending mode or point.
  explicit ModalModel(ModalData data);

  [[nodiscard]] int num_modes() const { return static_cast<int>(data_.modes.size()); }
  [[nodiscard]] int num_points() const { return static_cast<int>(data_.points.size()); }
  [[nodiscard]] const std::vector<Mode>& modes() const { return data_.modes; }
  [[nodiscard]] const std::vector<Point>& points() const { return data_.points; }
  [[nodiscard]] const ModalData& data() const { return data_; }
  // Index of a point by name, or -1.
  [[nodiscard]] int point_index(const std::string& name) const;
  [[nodiscard]] const Point& point(int i) const { return data_.points[static_cast<size_t>(i)]; }
  // Row of the mode-shape table at a point: Φ_P (1 x n).
  [[nodiscard]] Eigen::RowVectorXd shape_at(int point) const { return data_.shapes.row(point); }

  // Diagonal generalized mass M_rr (kg).
  [[nodiscard]] const Eigen::VectorXd& generalized_mass() const { return mass_; }
  // Diagonal modal damping D_rr = 2 ζ_r ω_r M_rr (N s/m per unit coordinate); zero for ζ_r = 0.
  [[nodiscard]] const Eigen::VectorXd& modal_damping() const { return damping_; }
  // Freymann's eq. 8: K = diag(ω_r² M_rr) − Φ_Lᵀ c_S Φ_L, the free-free generalized stiffness.
  [[nodiscard]] const Eigen::MatrixXd& stiffness() const { return stiffness_; }
  // Suspension stiffness per point (zero where the GVT had none), length num_points().
  [[nodiscard]] const Eigen::VectorXd& suspension_at_points() const { return suspension_; }

  // A new model with only the named modes (in the order given). Throws on an unknown name.
  [[nodiscard]] ModalModel subset(const std::vector<std::string>& mode_names) const;

 private:
  ModalData data_;
  Eigen::VectorXd mass_, damping_, suspension_;
  Eigen::MatrixXd stiffness_;
};

}  // namespace taxi::modal
