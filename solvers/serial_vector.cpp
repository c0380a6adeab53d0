#include "solvers/serial_vector.hpp"

#include <Eigen/Core>

#include <cmath>

namespace taxi::solvers {
namespace {

using Vec = Eigen::Map<Eigen::VectorXd>;

Vec map(N_Vector v) { return {NV_DATA_S(v), NV_LENGTH_S(v)}; }
sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }

// Element-wise operations: each element is computed from the same elements with the same
// operations whatever Eigen's packet width, so aliasing (z = x) is safe and rounding is the
// library's.

// z = a x + b y. The library's special cases are all exact rewrites of a x + b y except two,
// a = b -> a (x + y) and a = -b -> a (x - y), which round differently: kept.
void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  if (a == b)
    map(z) = a * (map(x) + map(y));
  else if (a == -b)
    map(z) = a * (map(x) - map(y));
  else
    map(z) = a * map(x) + b * map(y);
}
void constant(double c, N_Vector z) { map(z).setConstant(c); }
void prod(N_Vector x, N_Vector y, N_Vector z) { map(z) = map(x).cwiseProduct(map(y)); }
void div(N_Vector x, N_Vector y, N_Vector z) { map(z) = map(x).cwiseQuotient(map(y)); }
void scale(double c, N_Vector x, N_Vector z) { map(z) = c * map(x); }
void abs(N_Vector x, N_Vector z) { map(z) = map(x).cwiseAbs(); }
void inv(N_Vector x, N_Vector z) { map(z) = map(x).cwiseInverse(); }
void add_const(N_Vector x, double b, N_Vector z) { map(z) = map(x).array() + b; }
void compare(double c, N_Vector x, N_Vector z) { map(z) = (map(x).array().abs() >= c).cast<double>(); }

// Reductions: sequential sums in index order, as the library's (a vectorized sum reorders the
// additions and would change step-size decisions in the last bit).
double wsqrsum(N_Vector x, N_Vector w) {
  const double *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
  double sum = 0.0;
  for (sunindextype i = 0; i < length(x); ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}
double wsqrsum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const double *xd = NV_DATA_S(x), *wd = NV_DATA_S(w), *idd = NV_DATA_S(id);
  double sum = 0.0;
  for (sunindextype i = 0; i < length(x); ++i)
    if (idd[i] > 0.0) {
      const double p = xd[i] * wd[i];
      sum += p * p;
    }
  return sum;
}
double wrms_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqrsum(x, w) / static_cast<double>(length(x))); }
double wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(wsqrsum_mask(x, w, id) / static_cast<double>(length(x)));
}
double wl2_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqrsum(x, w)); }
double dot(N_Vector x, N_Vector y) {
  const double *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
  double sum = 0.0;
  for (sunindextype i = 0; i < length(x); ++i) sum += xd[i] * yd[i];
  return sum;
}
double l1_norm(N_Vector x) {
  const double* xd = NV_DATA_S(x);
  double sum = 0.0;
  for (sunindextype i = 0; i < length(x); ++i) sum += std::abs(xd[i]);
  return sum;
}
// As the library's loops (a NaN element is passed over, not returned).
double max_norm(N_Vector x) {
  const double* xd = NV_DATA_S(x);
  double m = 0.0;
  for (sunindextype i = 0; i < length(x); ++i)
    if (std::abs(xd[i]) > m) m = std::abs(xd[i]);
  return m;
}
double min_value(N_Vector x) {
  const double* xd = NV_DATA_S(x);
  double m = length(x) > 0 ? xd[0] : 0.0;
  for (sunindextype i = 1; i < length(x); ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

// z = Σ c_i X_i, one vector at a time as the library's fallback does (z may be X[0]).
int linear_combination(int nvec, double* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  scale(c[0], X[0], z);
  for (int i = 1; i < nvec; ++i) map(z) += c[i] * map(X[i]);
  return 0;
}
// Z_i = a_i x + Y_i.
int scale_add_multi(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) map(Z[i]) = a[i] * map(x) + map(Y[i]);
  return 0;
}

}  // namespace

N_Vector new_serial_vector(sunindextype length, SUNContext ctx) {
  N_Vector v = N_VNew_Serial(length, ctx);
  if (v == nullptr) return nullptr;
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = prod;
  ops->nvdiv = div;
  ops->nvscale = scale;
  ops->nvabs = abs;
  ops->nvinv = inv;
  ops->nvaddconst = add_const;
  ops->nvcompare = compare;
  ops->nvdotprod = dot;
  ops->nvdotprodlocal = dot;
  ops->nvmaxnorm = max_norm;
  ops->nvmaxnormlocal = max_norm;
  ops->nvmin = min_value;
  ops->nvminlocal = min_value;
  ops->nvl1norm = l1_norm;
  ops->nvl1normlocal = l1_norm;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvwrmsnormmask = wrms_norm_mask;
  ops->nvwl2norm = wl2_norm;
  ops->nvwsqrsumlocal = wsqrsum;
  ops->nvwsqrsummasklocal = wsqrsum_mask;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
  return v;
}

}  // namespace taxi::solvers
