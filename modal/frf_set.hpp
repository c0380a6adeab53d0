#pragma once
// Measured frequency response functions on one frequency axis, every output (response DOF) for
// every input (reference DOF): the input of the modal-parameter estimators (polymax.hpp,
// lsfd.hpp). SI units.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace taxi::modal {

struct FrfDof {
  std::string name;   // "12:+Z" for a UFF node and direction, or a taxi-measured channel name
  int node = 0;       // UFF node label (0 when not from a UFF file)
  int direction = 0;  // UFF direction code: ±1..±3 translations, ±4..±6 rotations, 0 scalar
};

struct FrfSet {
  std::vector<double> freq_hz;  // increasing, > 0
  std::vector<FrfDof> outputs, inputs;
  // [frequencies x (outputs * inputs)]: column o * inputs + i holds H_oi.
  Eigen::MatrixXcd h;
  // Per output: what the numerator is the time derivative of (0 displacement or any other
  // quantity, 1 velocity, 2 acceleration). The estimators fit H / (iω)^k, a receptance when the
  // inputs are forces, so that residual terms keep their usual form.
  std::vector<int> output_derivative;
  bool force_input = true;  // the inputs are forces: modal masses can be scaled from driving points
  std::string units;        // of h, e.g. "m/N", "(m/s^2)/N", "(m/s^2)/m"

  [[nodiscard]] int num_outputs() const { return static_cast<int>(outputs.size()); }
  [[nodiscard]] int num_inputs() const { return static_cast<int>(inputs.size()); }
  [[nodiscard]] Eigen::Index column(int output, int input) const {
    return static_cast<Eigen::Index>(output) * static_cast<Eigen::Index>(inputs.size()) + input;
  }
  // Throws std::invalid_argument when sizes disagree, the axis is not increasing and positive or
  // a value is not finite.
  void validate() const;
};

}  // namespace taxi::modal
