#pragma once
// Daniels' orifice hydraulics (NASA CR-201601 §2.3-2.5; notes seed_000 §2.3-2.5, code COEFF):
// a main orifice between the orifice-plate hole and a metering pin whose diameter follows a
// table along the stroke, and N snubber (rebound) holes with different diameters in
// compression and extension. Flow by Bernoulli with the discharge coefficient
//   C_d = a β² − 0.4813 β + 0.8448  (Miller; a = 0.8, Daniels' code used a = 1.0 for the main
//   orifice), or a constant, each times a per-direction multiplier.
// The upper-mass force is C_{1/3}(s) ṡ² (C_1 < 0 in compression, C_3 > 0 in extension), the
// lower-mass one C_{2/4}(s) ṡ²; they differ by ~2 % because fluid inertia is neglected. The
// strut force here is the one the airframe feels: F = −C_1 ṡ² (ṡ ≥ 0), −C_3 ṡ² (ṡ < 0), and the
// wheel gets its reaction.
#include <vector>

#include "gear/strut_element.hpp"

namespace taxi::gear {

struct DanielsOrificeGeometry {
  double oil_density_kg_m3 = 0.0;
  double lower_chamber_diameter_m = 0.0;  // D_L
  double piston_shaft_diameter_m = 0.0;   // D_pis (gas-spring area π/4 D_pis²)
  double orifice_plate_diameter_m = 0.0;  // D_op
  // Metering pin: diameter at strokes (m from full extension), increasing strokes; linear in
  // between, held at the end values outside (Daniels' code fell to the last diameter exactly at a
  // breakpoint, a one-point spike this port does not copy).
  std::vector<double> pin_stroke_m, pin_diameter_m;
  int snubber_holes = 0;
  double snubber_diameter_compression_m = 0.0;  // d_sC
  double snubber_diameter_extension_m = 0.0;    // d_sE
  double annulus_diameter_factor = 1.0;         // Daniels' C1 on the main-orifice diameter
};

struct DischargeModel {
  bool constant = false;  // true: C_d = constant_value; false: the β correlation
  double constant_value = 0.8;
  double main_beta2_coefficient = 0.8;  // a of the correlation for the main orifice
  double multiplier_main_compression = 1.0, multiplier_main_extension = 1.0;
  double multiplier_snubber_compression = 1.0, multiplier_snubber_extension = 1.0;
};

class DanielsOrifice final : public StrutElement {
 public:
  DanielsOrifice(DanielsOrificeGeometry geometry, DischargeModel discharge);
  [[nodiscard]] double force_N(double s, double v) const override;
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  // Rate-squared with stroke-dependent coefficients: numerical first harmonic.
  [[nodiscard]] std::string describe() const override;

  struct Coefficients {
    double c1, c2;  // compression: upper-mass and lower-mass coefficient, N s²/m²
    double c3, c4;  // extension
  };
  // Daniels' C1..C4 at a stroke (for checks against the report and the code).
  [[nodiscard]] Coefficients coefficients(double s) const;
  [[nodiscard]] double pin_diameter_m(double s) const;
  [[nodiscard]] double main_orifice_area_m2(double s) const;

 private:
  DanielsOrificeGeometry g_;
  DischargeModel d_;
};

}  // namespace taxi::gear
