// Runway profiles against their closed forms, composition, tyre footprints, random roughness
// statistics and how each gear meets the profile.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "runway/encounter.hpp"
#include "runway/profile.hpp"

using namespace taxi::runway;
constexpr double pi = std::numbers::pi;

namespace {
// Central difference of a profile's elevation (h² error ~1e-10 relative for smooth profiles).
double central_slope(const Profile& p, double x, double h = 1e-5) {
  return (p.elevation_m(x + h) - p.elevation_m(x - h)) / (2 * h);
}
template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}
bool mentions(const std::string& text, const std::string& word) { return text.find(word) != std::string::npos; }
}  // namespace

TEST(RunwayProfile, FlatByDefault) {
  const Profile p;
  EXPECT_EQ(p.elevation_m(-3.0), 0.0);
  EXPECT_EQ(p.slope(12.0), 0.0);
  EXPECT_EQ(p.integral_m2(0.0, 5.0), 0.0);
}

TEST(RunwayProfile, AgardBumpRampsUpToAPlateau) {
  const double x0 = 10.0, l = 4.0, h = 0.05;
  const auto p = agard_bump(x0, l, h);
  EXPECT_EQ(p.elevation_m(x0 - 1.0), 0.0);
  EXPECT_EQ(p.elevation_m(x0), 0.0);
  EXPECT_DOUBLE_EQ(p.elevation_m(x0 + 0.5 * l), 0.5 * h);
  EXPECT_DOUBLE_EQ(p.elevation_m(x0 + l), h);  // plateau
  EXPECT_DOUBLE_EQ(p.elevation_m(1e4), h);     // held for ever
  EXPECT_EQ(p.slope(x0 - 1.0), 0.0);
  EXPECT_DOUBLE_EQ(p.slope(x0), h / l);  // right-hand value at the foot
  EXPECT_DOUBLE_EQ(p.slope(x0 + 1.0), h / l);
  EXPECT_EQ(p.slope(x0 + l), 0.0);  // right-hand value at the top
  // ∫ over [x0, x0 + 2l] = triangle h l / 2 + plateau h l.
  EXPECT_NEAR(p.integral_m2(x0 - 1.0, x0 + 2 * l), 1.5 * h * l, 1e-15);
  EXPECT_TRUE(mentions(message_of([] { (void)agard_bump(0.0, 0.0, 0.1); }), "ramp_length_m"));
  EXPECT_TRUE(mentions(message_of([] { (void)agard_bump(0.0, 1.0, NAN); }), "height_m"));
}

TEST(RunwayProfile, RepairMatIsATrapezoidOfLengthTwoL1PlusL2) {
  // Batill's patch: 3.5 ft ramps, 70 ft flat, 0.25 ft high (SI).
  const double ft = 0.3048, x0 = 5.0, l1 = 3.5 * ft, l2 = 70 * ft, h = 0.25 * ft;
  const auto p = repair_mat(x0, l1, l2, h);
  const double end = x0 + (2 * l1 + l2);  // as the mat builds it
  EXPECT_NEAR(end - x0, 77 * ft, 1e-12);
  EXPECT_GT(p.elevation_m(end - 1e-6), 0.0);
  EXPECT_EQ(p.elevation_m(end), 0.0);  // total length 2 l1 + l2
  EXPECT_EQ(p.elevation_m(x0), 0.0);
  EXPECT_DOUBLE_EQ(p.elevation_m(x0 + l1), h);
  EXPECT_DOUBLE_EQ(p.elevation_m(x0 + l1 + 0.5 * l2), h);
  EXPECT_NEAR(p.elevation_m(end - 0.5 * l1), 0.5 * h, 1e-15);
  EXPECT_DOUBLE_EQ(p.slope(x0 + 0.5 * l1), h / l1);
  EXPECT_EQ(p.slope(x0 + l1 + 1.0), 0.0);
  EXPECT_DOUBLE_EQ(p.slope(end - 0.5 * l1), -h / l1);
  EXPECT_EQ(p.slope(end), 0.0);
  EXPECT_NEAR(p.integral_m2(0.0, 100.0), h * (l1 + l2), 1e-14);  // trapezoid area
}

TEST(RunwayProfile, RepairMatsRepeatAtTheSpacing) {
  const double x0 = 0.0, l1 = 1.2, l2 = 20.0, h = 0.038, spacing = 40.0;
  const auto p = repair_mats(x0, l1, l2, h, spacing, 3);
  const auto one = repair_mat(0.0, l1, l2, h);
  for (int k = 0; k < 3; ++k)
    for (double u : {0.0, 0.3, 1.2, 5.0, 21.5, 22.0, 30.0}) {
      EXPECT_NEAR(p.elevation_m(x0 + k * spacing + u), one.elevation_m(u), 1e-15) << k << " " << u;
      EXPECT_NEAR(p.slope(x0 + k * spacing + u), one.slope(u), 1e-15) << k << " " << u;
    }
  EXPECT_EQ(p.elevation_m(3 * spacing + 1.0), 0.0);  // only three mats
  // Abutting mats (spacing = length) are allowed; overlapping ones are not.
  const auto abut = repair_mats(0.0, 1.0, 2.0, 0.1, 4.0, 2);
  EXPECT_DOUBLE_EQ(abut.elevation_m(4.5), 0.05);
  EXPECT_DOUBLE_EQ(abut.slope(4.0), 0.1);
  EXPECT_TRUE(mentions(message_of([] { (void)repair_mats(0.0, 1.0, 2.0, 0.1, 3.9, 2); }), "spacing_m"));
  EXPECT_TRUE(mentions(message_of([] { (void)repair_mats(0.0, 1.0, 2.0, 0.1, 5.0, 0); }), "count"));
  EXPECT_TRUE(mentions(message_of([] { (void)repair_mat(0.0, 1.0, -2.0, 0.1); }), "flat_m"));
}

TEST(RunwayProfile, OneMinusCosineTrainHasFullHeightPeaks) {
  const double x0 = 2.0, lambda = 6.0, h = 0.3 * 0.3048;  // h0 peak-to-valley (Batill)
  const auto p = one_minus_cosine(x0, lambda, h, 3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(p.elevation_m(x0 + (k + 0.5) * lambda), h, 1e-15) << k;  // peak h at half wavelength
    EXPECT_NEAR(p.elevation_m(x0 + k * lambda), 0.0, 1e-15) << k;        // valleys at 0
    EXPECT_NEAR(p.elevation_m(x0 + (k + 0.25) * lambda), 0.5 * h, 1e-15) << k;
  }
  EXPECT_EQ(p.elevation_m(x0 - 0.1), 0.0);
  EXPECT_EQ(p.elevation_m(x0 + 3 * lambda + 0.1), 0.0);  // count wavelengths only
  for (double x : {2.3, 3.0, 4.7, 6.1, 10.0, 15.9, 19.5}) {
    EXPECT_NEAR(p.slope(x), central_slope(p, x), 1e-9) << x;
  }
  EXPECT_NEAR(p.slope(x0 + 0.25 * lambda), pi * h / lambda, 1e-15);  // maximum slope π h / λ
  // ∫ over whole wavelengths = h/2 per unit length.
  EXPECT_NEAR(p.integral_m2(0.0, 100.0), 0.5 * h * 3 * lambda, 1e-14);
  EXPECT_TRUE(mentions(message_of([] { (void)one_minus_cosine(0.0, -1.0, 0.1); }), "wavelength_m"));
}

TEST(RunwayProfile, StepAndRamp) {
  const auto s = step(3.0, -0.02);
  EXPECT_EQ(s.elevation_m(2.999), 0.0);
  EXPECT_EQ(s.elevation_m(3.0), -0.02);  // right-hand value at the step
  EXPECT_EQ(s.slope(3.0), 0.0);
  EXPECT_NEAR(s.integral_m2(0.0, 5.0), -0.04, 1e-16);
  const auto r = ramp(1.0, 0.01);
  EXPECT_EQ(r.elevation_m(0.5), 0.0);
  EXPECT_DOUBLE_EQ(r.elevation_m(11.0), 0.1);
  EXPECT_EQ(r.slope(0.5), 0.0);
  EXPECT_EQ(r.slope(1.0), 0.01);
  EXPECT_NEAR(r.integral_m2(0.0, 3.0), 0.02, 1e-16);
  EXPECT_TRUE(mentions(message_of([] { (void)ramp(0.0, INFINITY); }), "slope"));
}

TEST(RunwayProfile, MeasuredInterpolatesLinearlyAndHoldsTheEnds) {
  const auto p = measured({0.0, 1.0, 3.0, 4.0}, {0.01, 0.03, -0.01, 0.0});
  EXPECT_DOUBLE_EQ(p.elevation_m(-5.0), 0.01);
  EXPECT_DOUBLE_EQ(p.elevation_m(0.5), 0.02);
  EXPECT_DOUBLE_EQ(p.elevation_m(2.0), 0.01);
  EXPECT_DOUBLE_EQ(p.elevation_m(3.5), -0.005);
  EXPECT_DOUBLE_EQ(p.elevation_m(9.0), 0.0);
  EXPECT_EQ(p.slope(-5.0), 0.0);
  EXPECT_DOUBLE_EQ(p.slope(0.0), 0.02);
  EXPECT_DOUBLE_EQ(p.slope(1.0), -0.02);  // right-hand at the knot
  EXPECT_DOUBLE_EQ(p.slope(3.5), 0.01);
  EXPECT_EQ(p.slope(4.0), 0.0);  // held beyond the last point
  // Trapezoids by hand: [−1,0] 0.01; [0,1] 0.02; [1,3] 0.02; [3,4] −0.005; [4,5] 0.
  EXPECT_NEAR(p.integral_m2(-1.0, 5.0), 0.01 + 0.02 + 0.02 - 0.005, 1e-16);

  const auto unsorted = message_of([] { (void)measured({0.0, 2.0, 1.0}, {0.0, 0.0, 0.0}); });
  EXPECT_TRUE(mentions(unsorted, "x_m") && mentions(unsorted, "increasing") && mentions(unsorted, "point 2"))
      << unsorted;
  const auto repeated = message_of([] { (void)measured({0.0, 1.0, 1.0}, {0.0, 0.0, 0.0}); });
  EXPECT_TRUE(mentions(repeated, "x_m") && mentions(repeated, "increasing")) << repeated;
  const auto nan_x = message_of([] { (void)measured({0.0, NAN}, {0.0, 0.0}); });
  EXPECT_TRUE(mentions(nan_x, "x_m") && mentions(nan_x, "finite")) << nan_x;
  const auto inf_z = message_of([] { (void)measured({0.0, 1.0}, {0.0, INFINITY}); });
  EXPECT_TRUE(mentions(inf_z, "z_m") && mentions(inf_z, "finite")) << inf_z;
  const auto short_ = message_of([] { (void)measured({0.0}, {0.0}); });
  EXPECT_TRUE(mentions(short_, "x_m") && mentions(short_, "at least 2")) << short_;
  const auto mismatch = message_of([] { (void)measured({0.0, 1.0}, {0.0}); });
  EXPECT_TRUE(mentions(mismatch, "z_m") && mentions(mismatch, "length")) << mismatch;
}

TEST(RunwayProfile, SumAndSequenceCompose) {
  // Olsen: two opposite AGARD bumps make a repair mat.
  const double l1 = 1.5, l2 = 10.0, h = 0.04, x0 = 7.0;
  const auto mat = sequence(agard_bump(x0, l1, h), agard_bump(0.0, l1, -h), x0 + l1 + l2);
  const auto ref = repair_mat(x0, l1, l2, h);
  for (double x = 0.0; x < 30.0; x += 0.37) {
    EXPECT_NEAR(mat.elevation_m(x), ref.elevation_m(x), 1e-16) << x;
    EXPECT_NEAR(mat.slope(x), ref.slope(x), 1e-15) << x;
  }
  EXPECT_NEAR(mat.integral_m2(0.0, 30.0), ref.integral_m2(0.0, 30.0), 1e-15);
  // A bump on a ramp: values, slopes and integrals add.
  const auto b = one_minus_cosine(2.0, 4.0, 0.1);
  const auto r = ramp(0.0, 0.01);
  const auto s = sum(b, r);
  for (double x : {1.0, 3.0, 4.5, 8.0}) {
    EXPECT_DOUBLE_EQ(s.elevation_m(x), b.elevation_m(x) + r.elevation_m(x));
    EXPECT_DOUBLE_EQ(s.slope(x), b.slope(x) + r.slope(x));
  }
  EXPECT_NEAR(s.integral_m2(0.0, 10.0), 0.2 + 0.5, 1e-15);
  // shifted moves the start: b shifted by 5 peaks at 2 + 2 + 5.
  EXPECT_NEAR(shifted(b, 5.0).elevation_m(9.0), 0.1, 1e-15);
  EXPECT_NEAR(shifted(b, 5.0).integral_m2(0.0, 20.0), 0.2, 1e-15);
}

TEST(RunwayFootprint, StepBecomesARampOfTheContactLength) {
  const double at = 4.0, h = 0.03, L = 0.4;
  const auto f = footprint(step(at, h), L);
  const auto ref = agard_bump(at - 0.5 * L, L, h);
  for (double x = 3.0; x < 5.0; x += 0.01) {
    EXPECT_NEAR(f.elevation_m(x), ref.elevation_m(x), 1e-15) << x;
    EXPECT_NEAR(f.slope(x), ref.slope(x), 1e-13) << x;
  }
}

TEST(RunwayFootprint, RampAverageIsTheRampAndZeroLengthIsPointContact) {
  const auto r = ramp(0.0, 0.02);
  const auto f = footprint(r, 0.6);
  for (double x : {0.3, 1.0, 7.5}) {  // footprint wholly on the ramp
    EXPECT_NEAR(f.elevation_m(x), r.elevation_m(x), 1e-15) << x;
    EXPECT_NEAR(f.slope(x), 0.02, 1e-14) << x;
  }
  // Straddling the foot at x = 0.1: (1/L) ∫_0^0.4 θ u du = θ 0.4² / (2 · 0.6).
  EXPECT_NEAR(f.elevation_m(0.1), 0.02 * 0.16 / 1.2, 1e-16);
  const auto b = one_minus_cosine(0.0, 3.0, 0.1);
  EXPECT_EQ(footprint(b, 0.0).node(), b.node());  // L = 0 returns the profile itself
  EXPECT_TRUE(mentions(message_of([&] { (void)footprint(b, -0.1); }), "contact_length_m"));
}

TEST(RunwayFootprint, MatchesHandIntegrationOnMatAndCosine) {
  // Repair mat, footprint straddling the top of the up-ramp at x0 + l1: split the integral.
  const double x0 = 0.0, l1 = 1.0, l2 = 5.0, h = 0.05, L = 0.5;
  const auto f = footprint(repair_mat(x0, l1, l2, h), L);
  const double x = 0.9;  // [0.65, 1.15]: ramp on [0.65, 1], plateau on [1, 1.15]
  const double ramp_part = h / l1 * (1.0 * 1.0 - 0.65 * 0.65) / 2;
  EXPECT_NEAR(f.elevation_m(x), (ramp_part + h * 0.15) / L, 1e-16);
  // (1−cos) inside the bump: the average of cos k u over [x − L/2, x + L/2] is cos kx · sin(kL/2)/(kL/2).
  const double lambda = 4.0, hb = 0.1, k = 2 * pi / lambda;
  const auto fc = footprint(one_minus_cosine(0.0, lambda, hb, 2), L);
  for (double xc : {0.5, 1.3, 2.0, 5.1}) {
    const double expect = 0.5 * hb * (1.0 - std::cos(k * xc) * std::sin(k * L / 2) / (k * L / 2));
    EXPECT_NEAR(fc.elevation_m(xc), expect, 1e-15) << xc;
    EXPECT_NEAR(fc.slope(xc), central_slope(fc, xc), 1e-9) << xc;
  }
}

TEST(RunwayFootprint, FootprintOfAFootprintUsesGaussLegendre) {
  // Two boxes of length L convolve to a triangle of half-width L, so a unit step seen twice
  // is the triangular CDF: at +L/2, 1 − (L/2)²/(2L²) = 7/8; at 0, 1/2; at ±L, 1 and 0.
  const double L = 0.2;
  // Composite 8-point Gauss–Legendre on panels of L/16 across the kinks of the first average:
  // ~1e-8 of the step height.
  const auto ff = footprint(footprint(step(0.0, 1.0), L), L);
  EXPECT_NEAR(ff.elevation_m(0.0), 0.5, 5e-8);
  EXPECT_NEAR(ff.elevation_m(0.5 * L), 7.0 / 8.0, 5e-8);
  EXPECT_NEAR(ff.elevation_m(-0.5 * L), 1.0 / 8.0, 5e-8);
  EXPECT_NEAR(ff.elevation_m(L), 1.0, 5e-8);
  EXPECT_NEAR(ff.elevation_m(-L), 0.0, 5e-8);
  EXPECT_NEAR(ff.slope(0.0), 1.0 / L, 1e-12);  // exact: (z(x+L/2) − z(x−L/2))/L  // triangular density peak
}

namespace {
RoughnessSpec example_spec(std::uint64_t seed) {
  RoughnessSpec s;
  s.phi0_m3_per_rad = 4e-6;  // Φ(1 rad/m) = 4e-6 m³/rad, w = 2
  s.omega0_rad_per_m = 1.0;
  s.waviness = 2.0;
  s.omega_min_rad_per_m = 0.5;
  s.omega_max_rad_per_m = 20.0;
  s.components = 256;
  s.seed = seed;
  return s;
}
}  // namespace

TEST(RunwayRoughness, DeterministicForASeed) {
  const auto a = random_roughness(example_spec(7)), b = random_roughness(example_spec(7));
  const auto c = random_roughness(example_spec(8));
  double diff = 0.0;
  for (double x = 0.0; x < 50.0; x += 0.7) {
    EXPECT_EQ(a.elevation_m(x), b.elevation_m(x)) << x;
    EXPECT_EQ(a.slope(x), b.slope(x)) << x;
    diff = std::max(diff, std::abs(a.elevation_m(x) - c.elevation_m(x)));
  }
  EXPECT_GT(diff, 1e-4);  // σ ≈ 2.8 mm, so different phases differ by millimetres
  for (double x : {0.3, 11.0, 47.2}) EXPECT_NEAR(a.slope(x), central_slope(a, x, 1e-6), 1e-7) << x;
  // Exact integral of the cosine sum against Gauss–Legendre-free Simpson on a fine grid.
  double simpson = 0.0;
  const int n = 2000;
  const double h = 10.0 / n;
  for (int i = 0; i <= n; ++i) simpson += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * a.elevation_m(i * h);
  EXPECT_NEAR(a.integral_m2(0.0, 10.0), simpson * h / 3, 1e-9);
}

TEST(RunwayRoughness, SampleVarianceMatchesTheIntegralOfThePsd) {
  // ∫_{Ω1}^{Ω2} Φ0 Ω^(−2) dΩ = Φ0 (1/Ω1 − 1/Ω2) = 4e-6 · 1.95 = 7.8e-6 m² (σ ≈ 2.8 mm).
  const double expected = 4e-6 * (1.0 / 0.5 - 1.0 / 20.0);
  EXPECT_NEAR(example_spec(0).variance_m2(), expected, 1e-18);
  // Statistical argument. Seen as a stationary Gaussian process with one-sided PSD Φ, the
  // sample mean square over a length X has variance ≈ (1/X) ∫ 2R(ξ)² dξ = 2π ∫Φ² dΩ / X
  // (Isserlis: cov(z²(x), z²(x+ξ)) = 2R(ξ)²; Parseval: ∫R² dξ = π ∫Φ² dΩ). Here
  // ∫Φ² dΩ = Φ0² (Ω1⁻³ − Ω2⁻³)/3 = 2.667 Φ0², so the relative standard deviation is
  // √(2π · 2.667 / X) / 1.95 = 1.48 % at X = 20 km; 4σ = 6 % bounds a false failure at ~1e-4
  // per seed. (The N-cosine sum scatters less: its cross terms average out over X ≫ 2π/ΔΩ
  // = 64 m.) The midpoint sampling of Φ adds a deterministic bias ΔΩ²/24 [Φ']/∫Φ ≈ 0.3 %.
  // Sampling at Δx = 0.1 m (Nyquist 31 rad/m > Ω2) resolves every component.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto p = random_roughness(example_spec(seed));
    const double X = 20000.0, dx = 0.1;
    const auto n = static_cast<long>(X / dx);
    double s1 = 0.0, s2 = 0.0;
    for (long i = 0; i < n; ++i) {
      const double z = p.elevation_m(static_cast<double>(i) * dx);
      s1 += z;
      s2 += z * z;
    }
    const double mean = s1 / static_cast<double>(n);
    const double var = s2 / static_cast<double>(n) - mean * mean;
    EXPECT_NEAR(var / expected, 1.0, 0.06) << "seed " << seed;
  }
}

TEST(RunwayRoughness, RejectsBadSpecsNamingTheField) {
  auto s = example_spec(0);
  s.phi0_m3_per_rad = -1.0;
  EXPECT_TRUE(mentions(message_of([&] { (void)random_roughness(s); }), "phi0_m3_per_rad"));
  s = example_spec(0);
  s.omega_max_rad_per_m = 0.4;
  EXPECT_TRUE(mentions(message_of([&] { (void)random_roughness(s); }), "omega_max_rad_per_m"));
  s = example_spec(0);
  s.omega_min_rad_per_m = 0.0;
  EXPECT_TRUE(mentions(message_of([&] { (void)random_roughness(s); }), "omega_min_rad_per_m"));
  s = example_spec(0);
  s.components = 0;
  EXPECT_TRUE(mentions(message_of([&] { (void)random_roughness(s); }), "components"));
  // w = 1: logarithmic variance.
  s = example_spec(0);
  s.waviness = 1.0;
  EXPECT_NEAR(s.variance_m2(), 4e-6 * std::log(40.0), 1e-18);
}

TEST(RunwayEncounter, MainsMeetTheBumpLaterByWheelbaseOverSpeed) {
  // Nose gear at aircraft x = 2 m, mains 9 m aft; 20 m/s; bump at runway 30 m.
  const double v = 20.0, wheelbase = 9.0, x0 = 0.0;
  const auto bump = one_minus_cosine(30.0, 5.0, 0.05);
  const Encounter e(bump, Motion::constant_speed(x0, v, 10.0), 2.0, {{2.0}, {2.0 + wheelbase}, {2.0 + wheelbase}});
  ASSERT_EQ(e.gear_count(), 3u);
  EXPECT_DOUBLE_EQ(e.offset_m(1), wheelbase);
  EXPECT_DOUBLE_EQ(e.time_at_m(0, 30.0), 1.5);
  EXPECT_DOUBLE_EQ(e.time_at_m(1, 30.0) - e.time_at_m(0, 30.0), wheelbase / v);
  for (double t = 1.4; t < 2.0; t += 0.01) {
    EXPECT_NEAR(e.elevation_m(1, t + wheelbase / v), e.elevation_m(0, t), 1e-15) << t;
    EXPECT_NEAR(e.rate_m_per_s(2, t + wheelbase / v), e.rate_m_per_s(0, t), 1e-13) << t;
  }
  EXPECT_NEAR(e.elevation_m(0, 1.5 + 2.5 / v), 0.05, 1e-15);  // nose on the crest
  EXPECT_EQ(e.elevation_m(1, 1.5 + 2.5 / v), 0.0);            // mains still short of it
}

TEST(RunwayEncounter, ConstantAccelerationPositionsAndRates) {
  const double x0 = -5.0, v0 = 30.0, a = -2.0, T = 12.0;  // braking to 6 m/s
  const auto m = Motion::constant_acceleration(x0, v0, a, T);
  for (double t : {0.0, 1.0, 5.5, 12.0}) {
    EXPECT_DOUBLE_EQ(m.position_m(t), x0 + v0 * t + 0.5 * a * t * t) << t;
    EXPECT_DOUBLE_EQ(m.speed_m_per_s(t), v0 + a * t) << t;
    EXPECT_NEAR(m.time_at_m(m.position_m(t)), t, 1e-12) << t;
  }
  // Beyond T: constant speed v(T); before 0: v0.
  EXPECT_DOUBLE_EQ(m.position_m(13.0), m.position_m(T) + 6.0);
  EXPECT_DOUBLE_EQ(m.position_m(-1.0), x0 - v0);
  EXPECT_NEAR(m.time_at_m(m.position_m(T) + 12.0), T + 2.0, 1e-12);

  const auto profile = sum(repair_mats(100.0, 1.2, 20.0, 0.038, 40.0, 3), one_minus_cosine(60.0, 8.0, 0.02, 4));
  const Encounter e(profile, m, 3.0, {{3.0, 0.0}, {15.0, 0.3}});
  for (double t : {2.0, 2.7, 4.1, 5.0, 6.3, 8.8}) {
    const double x1 = m.position_m(t) - 12.0;
    EXPECT_DOUBLE_EQ(e.position_m(1, t), x1);
    // ż = slope · ẋ against the numerical time derivative.
    for (size_t g = 0; g < 2; ++g) {
      const double h = 1e-6;
      const double numeric = (e.elevation_m(g, t + h) - e.elevation_m(g, t - h)) / (2 * h);
      EXPECT_NEAR(e.rate_m_per_s(g, t), numeric, 1e-6) << g << " " << t;
    }
  }
  EXPECT_TRUE(
      mentions(message_of([] { (void)Motion::constant_acceleration(0.0, 10.0, -2.0, 6.0); }), "acceleration_m_per_s2"));
  EXPECT_TRUE(mentions(message_of([] { (void)Motion::constant_speed(0.0, -1.0, 6.0); }), "initial_speed_m_per_s"));
  EXPECT_TRUE(mentions(message_of([] { (void)Motion::constant_speed(0.0, 1.0, 0.0); }), "duration_s"));
  EXPECT_TRUE(mentions(message_of([&] { (void)Encounter(profile, m, 0.0, {{1.0, -0.1}}); }), "contact_length_m"));
}
