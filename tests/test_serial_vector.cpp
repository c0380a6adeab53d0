// solvers/serial_vector.hpp: every operation replaced in the N_Vector's ops table must give, bit
// for bit, what SUNDIALS' own NVECTOR_SERIAL gives on the same data (the oracle is the library:
// N_VNew_Serial vectors through the same generic N_V* calls, which is what CVODE and KINSOL
// make), for the scalar special cases the library treats apart and with the output aliasing an
// input. Exact equality, not a tolerance: the replacements promise the library's operations in
// the library's order, so that no integration result changes.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "solvers/serial_vector.hpp"
#include "solvers/sundials_context.hpp"

using namespace taxi;

namespace {

constexpr sunindextype kLength = 26;  // the YF-16 state

// The same data in a library vector and in one of ours; k sets of them.
struct Pair {
  std::vector<N_Vector> lib, ours;
  Pair(int k, SUNContext ctx, std::mt19937& rng) {
    std::uniform_real_distribution<double> uni(-2.0, 2.0);
    for (int i = 0; i < k; ++i) {
      lib.push_back(N_VNew_Serial(kLength, ctx));
      ours.push_back(solvers::new_serial_vector(kLength, ctx));
      for (sunindextype j = 0; j < kLength; ++j) {
        // Some exact zeros, ones and small values: the comparisons, masks and inverses see them.
        const double r = uni(rng);
        const double v = j % 7 == 3 ? 0.0 : (j % 11 == 5 ? 1.0 : (j % 5 == 1 ? r * 1e-9 : r));
        NV_Ith_S(lib.back(), j) = v;
        NV_Ith_S(ours.back(), j) = v;
      }
    }
  }
  ~Pair() {
    for (auto v : lib) N_VDestroy(v);
    for (auto v : ours) N_VDestroy(v);
  }
  Pair(const Pair&) = delete;
  Pair& operator=(const Pair&) = delete;
};

void expect_same(N_Vector lib, N_Vector ours, const char* what) {
  for (sunindextype j = 0; j < kLength; ++j) {
    const double a = NV_Ith_S(lib, j), b = NV_Ith_S(ours, j);
    // Bitwise (NaN == NaN here): std::memcmp would say the same; EXPECT_EQ names the element.
    if (std::isnan(a) && std::isnan(b)) continue;
    ASSERT_EQ(a, b) << what << ", element " << j;
  }
}

// The scalars N_VLinearSum treats as special cases, and generic ones.
const std::vector<std::array<double, 2>> kScalarPairs = {
    {1.0, 1.0},   {1.0, -1.0},   {-1.0, 1.0}, {-1.0, -1.0}, {1.0, 0.37}, {0.37, 1.0}, {-1.0, 0.37},    {0.37, -1.0},
    {0.37, 0.37}, {0.37, -0.37}, {0.0, 0.0},  {0.0, 2.5},   {2.5, 0.0},  {1.7, -0.3}, {-3.1e-4, 2.2e5}};

}  // namespace

TEST(SerialVector, LinearSumEqualsTheLibrarysForEverySpecialCaseAndAliasing) {
  solvers::SundialsContext ctx;
  std::mt19937 rng(3);
  for (const auto& [a, b] : kScalarPairs)
    for (int alias = 0; alias < 3; ++alias) {  // z separate, z = x, z = y
      Pair p(3, ctx, rng);
      const int z = alias == 0 ? 2 : alias - 1;
      N_VLinearSum(a, p.lib[0], b, p.lib[1], p.lib[static_cast<size_t>(z)]);
      N_VLinearSum(a, p.ours[0], b, p.ours[1], p.ours[static_cast<size_t>(z)]);
      expect_same(p.lib[static_cast<size_t>(z)], p.ours[static_cast<size_t>(z)], "N_VLinearSum");
    }
}

TEST(SerialVector, ElementwiseOperationsEqualTheLibrarys) {
  solvers::SundialsContext ctx;
  std::mt19937 rng(5);
  for (int alias = 0; alias < 2; ++alias) {  // z separate, z = x
    const auto out = [&](const Pair& p, bool lib) { return (lib ? p.lib : p.ours)[alias == 0 ? 2 : 0]; };
    {
      Pair p(3, ctx, rng);
      for (bool lib : {true, false}) N_VProd((lib ? p.lib : p.ours)[0], (lib ? p.lib : p.ours)[1], out(p, lib));
      expect_same(out(p, true), out(p, false), "N_VProd");
    }
    {
      Pair p(3, ctx, rng);
      for (bool lib : {true, false}) N_VDiv((lib ? p.lib : p.ours)[0], (lib ? p.lib : p.ours)[1], out(p, lib));
      expect_same(out(p, true), out(p, false), "N_VDiv");
    }
    for (double c : {1.0, -1.0, 0.0, 0.37, -2.5e3}) {
      Pair p(3, ctx, rng);
      for (bool lib : {true, false}) N_VScale(c, (lib ? p.lib : p.ours)[0], out(p, lib));
      expect_same(out(p, true), out(p, false), "N_VScale");
    }
    {
      Pair p(3, ctx, rng);
      for (bool lib : {true, false}) N_VAbs((lib ? p.lib : p.ours)[0], out(p, lib));
      expect_same(out(p, true), out(p, false), "N_VAbs");
    }
    {
      Pair p(3, ctx, rng);
      for (bool lib : {true, false}) N_VInv((lib ? p.lib : p.ours)[0], out(p, lib));
      expect_same(out(p, true), out(p, false), "N_VInv");
    }
    for (double c : {0.0, 1e-7, -0.5}) {
      Pair p(3, ctx, rng);
      for (bool lib : {true, false}) N_VAddConst((lib ? p.lib : p.ours)[0], c, out(p, lib));
      expect_same(out(p, true), out(p, false), "N_VAddConst");
    }
    for (double c : {0.0, 1.0, 0.5, 1e-9}) {
      Pair p(3, ctx, rng);
      for (bool lib : {true, false}) N_VCompare(c, (lib ? p.lib : p.ours)[0], out(p, lib));
      expect_same(out(p, true), out(p, false), "N_VCompare");
    }
  }
  for (double c : {0.0, -1.5, 3e-12}) {
    Pair p(1, ctx, rng);
    N_VConst(c, p.lib[0]);
    N_VConst(c, p.ours[0]);
    expect_same(p.lib[0], p.ours[0], "N_VConst");
  }
}

TEST(SerialVector, ReductionsEqualTheLibrarysExactly) {
  solvers::SundialsContext ctx;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Pair p(3, ctx, rng);
    // A mask with zeros and negatives, as N_VWrmsNormMask sees (only > 0 counts).
    for (sunindextype j = 0; j < kLength; ++j)
      NV_Ith_S(p.lib[2], j) = NV_Ith_S(p.ours[2], j) = static_cast<double>(j % 3) - 1.0;
    EXPECT_EQ(N_VWrmsNorm(p.lib[0], p.lib[1]), N_VWrmsNorm(p.ours[0], p.ours[1]));
    EXPECT_EQ(N_VWrmsNormMask(p.lib[0], p.lib[1], p.lib[2]), N_VWrmsNormMask(p.ours[0], p.ours[1], p.ours[2]));
    EXPECT_EQ(N_VWL2Norm(p.lib[0], p.lib[1]), N_VWL2Norm(p.ours[0], p.ours[1]));
    EXPECT_EQ(N_VWSqrSumLocal(p.lib[0], p.lib[1]), N_VWSqrSumLocal(p.ours[0], p.ours[1]));
    EXPECT_EQ(N_VWSqrSumMaskLocal(p.lib[0], p.lib[1], p.lib[2]), N_VWSqrSumMaskLocal(p.ours[0], p.ours[1], p.ours[2]));
    EXPECT_EQ(N_VDotProd(p.lib[0], p.lib[1]), N_VDotProd(p.ours[0], p.ours[1]));
    EXPECT_EQ(N_VDotProdLocal(p.lib[0], p.lib[1]), N_VDotProdLocal(p.ours[0], p.ours[1]));
    EXPECT_EQ(N_VL1Norm(p.lib[0]), N_VL1Norm(p.ours[0]));
    EXPECT_EQ(N_VL1NormLocal(p.lib[0]), N_VL1NormLocal(p.ours[0]));
    EXPECT_EQ(N_VMaxNorm(p.lib[0]), N_VMaxNorm(p.ours[0]));
    EXPECT_EQ(N_VMaxNormLocal(p.lib[0]), N_VMaxNormLocal(p.ours[0]));
    EXPECT_EQ(N_VMin(p.lib[0]), N_VMin(p.ours[0]));
    EXPECT_EQ(N_VMinLocal(p.lib[0]), N_VMinLocal(p.ours[0]));
  }
}

TEST(SerialVector, FusedOperationsEqualTheLibrarysFallback) {
  solvers::SundialsContext ctx;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  for (int nvec : {1, 2, 3, 6}) {
    for (bool in_place : {false, true}) {  // z = X[0], as CVODE's Nordsieck updates do
      for (bool unit : {false, true}) {    // coefficients of ±1 (special cases of the fallback)
        Pair p(nvec + 1, ctx, rng);
        std::vector<double> c(static_cast<size_t>(nvec));
        for (int i = 0; i < nvec; ++i) c[static_cast<size_t>(i)] = unit ? (i % 2 == 0 ? 1.0 : -1.0) : uni(rng);
        const size_t z = in_place ? 0 : static_cast<size_t>(nvec);
        ASSERT_EQ(N_VLinearCombination(nvec, c.data(), p.lib.data(), p.lib[z]), 0);
        ASSERT_EQ(N_VLinearCombination(nvec, c.data(), p.ours.data(), p.ours[z]), 0);
        expect_same(p.lib[z], p.ours[z], "N_VLinearCombination");
      }
    }
    for (bool in_place : {false, true}) {  // Z[i] = Y[i]
      Pair x(1, ctx, rng), y(nvec, ctx, rng), z(nvec, ctx, rng);
      std::vector<double> a(static_cast<size_t>(nvec));
      for (int i = 0; i < nvec; ++i) a[static_cast<size_t>(i)] = i == 0 ? 1.0 : (i == 1 ? -1.0 : uni(rng));
      ASSERT_EQ(N_VScaleAddMulti(nvec, a.data(), x.lib[0], y.lib.data(), (in_place ? y : z).lib.data()), 0);
      ASSERT_EQ(N_VScaleAddMulti(nvec, a.data(), x.ours[0], y.ours.data(), (in_place ? y : z).ours.data()), 0);
      for (int i = 0; i < nvec; ++i)
        expect_same((in_place ? y : z).lib[static_cast<size_t>(i)], (in_place ? y : z).ours[static_cast<size_t>(i)],
                    "N_VScaleAddMulti");
    }
  }
}

TEST(SerialVector, IsASerialVectorAndItsClonesKeepTheOperations) {
  solvers::SundialsContext ctx;
  N_Vector v = solvers::new_serial_vector(kLength, ctx);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(N_VGetVectorID(v), SUNDIALS_NVEC_SERIAL);
  EXPECT_EQ(N_VGetLength(v), kLength);
  ASSERT_NE(N_VGetArrayPointer(v), nullptr);
  N_Vector w = N_VClone(v);
  EXPECT_EQ(w->ops->nvlinearsum, v->ops->nvlinearsum);
  EXPECT_EQ(w->ops->nvwrmsnorm, v->ops->nvwrmsnorm);
  // ... and they are not the library's (else this file would test the library against itself).
  N_Vector lib = N_VNew_Serial(kLength, ctx);
  EXPECT_NE(v->ops->nvlinearsum, lib->ops->nvlinearsum);
  EXPECT_NE(v->ops->nvwrmsnorm, lib->ops->nvwrmsnorm);
  EXPECT_NE(v->ops->nvlinearcombination, lib->ops->nvlinearcombination);
  N_VDestroy(lib);
  N_VDestroy(w);
  N_VDestroy(v);
}
