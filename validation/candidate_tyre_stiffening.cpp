// tyre_stiffening: a tyre force that grows faster than linearly with deflection, the polynomial
// tyre P(d) = Σ c_j d^j with a quadratic coefficient q = c₂ fitted per gear group (nose, mains).
// The tangent at the static deflection d0 is kept,
//   T = P'(d0) = Σ_j j c_j d0^(j−1)   ⇒   c₁ = T − Σ_{j≥2} j c_j d0^(j−1)   (with c₂ = q),
// so that a linearized baseline (yf16_linear: k = the tangent of the true tyre at its static
// deflection) keeps its small-amplitude dynamics and only gains the curvature. The d0 used is the
// case's own static deflection (F/k for a linear tyre, 0.0211 m at the yf16_linear mains, where
// the true 9e5 d + 4e6 d² tyre sits at 0.0229 m), so q = 4e6 gives back c₁ ≈ 9.1e5 (1 % off).
// A linear tyre (stiffness_n_per_m) becomes the polynomial; a polynomial has its c₂ refitted.
// Bounds: 0 ≤ q ≤ 0.45 T/d0 (c₁ ≥ 0.1 T stays positive, as the case format requires), linear
// scale; start 0.1 T/d0 (yf16 mains: 0.083) or the case's c₂.
// A segmented or power-law tyre (a tyre maker's load-deflection table, Batill's exponential law)
// gets the same curvature as a hardening term about its static deflection d0 (tyre.hardening,
// gear::HardenedTyreSpring): P(d) = P_law(d) + h (d − d0)², which keeps the force and the tangent
// at d0, so the aircraft stands exactly as before; h is the polynomial's q in the same form
// (P_poly = T d + q (d − d0)² − q d0²: the same curvature term, there with the static force moved
// by −q d0²), so the same data give the same coefficient whatever the baseline's law. Bounds and
// start as above with T = P_law'(d0); a tyre that already has a hardening term has its h refitted
// about its own d0. The parameter is "<group>.tyre_hardening_n_per_m2".
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "gear/tyre_spring.hpp"
#include "validation/candidate_support.hpp"

namespace taxi::validation {

namespace detail {

std::vector<double> parse_tyre_polynomial(const std::string& text) {
  // Terms c, c*d, c*d^k joined by + or −; the sign between terms is read as the number's sign.
  std::vector<double> c;
  const char* s = text.c_str();
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("tyre polynomial '" + text + "': " + why);
  };
  const auto skip = [&] {
    while (*s && std::isspace(static_cast<unsigned char>(*s))) ++s;
  };
  bool first = true;
  skip();
  while (*s) {
    double sign = 1.0;
    if (!first) {
      if (*s == '+')
        sign = 1.0;
      else if (*s == '-')
        sign = -1.0;
      else
        fail("expected + or - between terms");
      ++s;
      skip();
    }
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end == s) fail("expected a number");
    s = end;
    skip();
    int power = 0;
    if (*s == '*') {
      ++s;
      skip();
      if (*s != 'd') fail("expected d after *");
      ++s;
      power = 1;
      skip();
      if (*s == '^') {
        ++s;
        const long p = std::strtol(s, &end, 10);
        if (end == s || p < 0 || p > 9) fail("expected a power 0-9 after ^");
        s = end;
        power = static_cast<int>(p);
      }
    }
    if (c.size() <= static_cast<std::size_t>(power)) c.resize(static_cast<std::size_t>(power) + 1, 0.0);
    c[static_cast<std::size_t>(power)] += sign * v;
    first = false;
    skip();
  }
  if (c.empty()) fail("no term");
  return c;
}

std::string format_tyre_polynomial(const std::vector<double>& c) {
  std::string out;
  char buf[64];
  for (std::size_t j = 0; j < c.size(); ++j) {
    // The linear term is always written: the case format requires a positive one.
    if (c[j] == 0.0 && j != 1) continue;
    const double a = std::abs(c[j]);
    if (j == 0)
      std::snprintf(buf, sizeof buf, "%.17g", a);
    else if (j == 1)
      std::snprintf(buf, sizeof buf, "%.17g*d", a);
    else
      std::snprintf(buf, sizeof buf, "%.17g*d^%zu", a, j);
    if (!out.empty())
      out.append(c[j] < 0.0 ? " - " : " + ");
    else if (c[j] < 0.0)
      out.push_back('-');
    out.append(buf);
  }
  return out;
}

}  // namespace detail

using detail::gear_key;

CandidateModel tyre_stiffening_candidate(const CandidateInputs& in) {
  detail::check_inputs(in);
  CandidateModel m;
  m.cause = "tyre_stiffening";
  const GearGroups g = gear_groups(*in.base);
  struct Group {
    std::vector<std::string> points;
    std::vector<double> coefficients;  // the tyre law as it is (linear: {0, k}); empty: hardening
    double d0, tangent;
  };
  std::vector<Group> groups;
  std::vector<std::string> notes;
  bool refit = false;
  std::string hardened;
  std::size_t polynomial_groups = 0;
  for (const auto* pts : {&g.nose, &g.mains}) {
    if (pts->empty()) continue;
    const std::string& p = pts->front();
    const std::string label = detail::group_label(*pts, pts == &g.nose ? "nose" : "mains");
    const cases::CaseDocument& doc = *in.doc;
    std::vector<double> c;
    if (doc.has(gear_key(p, "tyre.stiffness_n_per_m"))) {
      c = {0.0, doc.get_number(gear_key(p, "tyre.stiffness_n_per_m"))};
    } else if (doc.has(gear_key(p, "tyre.force_n_of_deflection_m"))) {
      c = detail::parse_tyre_polynomial(doc.get_string(gear_key(p, "tyre.force_n_of_deflection_m")));
      if (c.size() < 3) c.resize(3, 0.0);
      refit = true;
    } else if (doc.has(gear_key(p, "tyre.segments")) || doc.has(gear_key(p, "tyre.power_law"))) {
      const char* law = doc.has(gear_key(p, "tyre.segments")) ? "segmented" : "power-law";
      const bool has_h = doc.has(gear_key(p, "tyre.hardening"));
      const double d0 = has_h ? doc.get_number(gear_key(p, "tyre.hardening.deflection_m"))
                              : detail::static_of(in, p).tyre_deflection_m;
      if (!(d0 > 0.0)) {
        notes.push_back(label + ": " + law + " tyre without a static deflection, no hardening term (skipped)");
        continue;
      }
      const gear::TyreSpring& spring = in.base->gears[detail::gear_index(*in.base, p)].tyre.spring();
      double tangent = spring.slope_N_per_m(d0);
      double h0 = 0.0;
      // The term's own slope at its d0 is zero: the tangent is the law's, hardened or not.
      if (has_h) h0 = doc.get_number(gear_key(p, "tyre.hardening.coefficient_n_per_m2"));
      if (!(tangent > 0.0)) {
        notes.push_back(label + ": " + law + " tyre with no positive tangent at the static deflection (skipped)");
        continue;
      }
      const double hi = 0.45 * tangent / d0;
      const double start = h0 > 0.0 ? std::min(h0, hi) : 0.1 * tangent / d0;
      m.parameters.push_back({label + ".tyre_hardening_n_per_m2", start, 0.0, hi, false});
      groups.push_back({*pts, {}, d0, tangent});
      hardened += (hardened.empty() ? "" : ", ") + label + " (" + law + (has_h ? ", refitted)" : ")");
      continue;
    } else {
      notes.push_back(label + ": tyre law not recognized, left as it is");
      continue;
    }
    if (c.size() < 3) c.resize(3, 0.0);
    const double d0 = detail::static_of(in, p).tyre_deflection_m;
    if (!(d0 > 0.0)) {
      notes.push_back(label + ": no static tyre deflection (skipped)");
      continue;
    }
    double tangent = 0.0;
    for (std::size_t j = 1; j < c.size(); ++j)
      tangent += static_cast<double>(j) * c[j] * std::pow(d0, static_cast<double>(j) - 1.0);
    const double hi = 0.45 * tangent / d0;
    const double start = c[2] > 0.0 ? std::min(c[2], hi) : 0.1 * tangent / d0;
    m.parameters.push_back({label + ".tyre_quadratic_n_per_m2", start, 0.0, hi, false});
    groups.push_back({*pts, c, d0, tangent});
    ++polynomial_groups;
  }
  if (groups.empty()) {
    m.applicable = false;
    m.note = notes.empty() ? "the case has no gear" : notes.front();
    return m;
  }
  if (polynomial_groups > 0)
    m.note = refit ? "quadratic tyre coefficient refitted, tangent at the static deflection kept"
                   : "linear tyres made quadratic, tangent at the static deflection kept";
  if (!hardened.empty())
    m.note += (m.note.empty() ? "" : "; ") + ("hardening term h (d - d0)^2 added at " + hardened +
                                              ", force and tangent at the static deflection kept");
  for (const auto& n : notes) m.note += "; " + n;
  m.apply = [groups](cases::CaseDocument& doc, const std::vector<double>& v) {
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const Group& gr = groups[i];
      if (gr.coefficients.empty()) {
        for (const auto& p : gr.points) {
          (void)doc.unshare_gear(p);
          doc.set(gear_key(p, "tyre.hardening.deflection_m"), gr.d0, true);
          doc.set(gear_key(p, "tyre.hardening.coefficient_n_per_m2"), v[i], true);
        }
        continue;
      }
      std::vector<double> c = gr.coefficients;
      c[2] = v[i];
      double rest = 0.0;
      for (std::size_t j = 2; j < c.size(); ++j)
        rest += static_cast<double>(j) * c[j] * std::pow(gr.d0, static_cast<double>(j) - 1.0);
      c[1] = gr.tangent - rest;
      const std::string law = detail::format_tyre_polynomial(c);
      for (const auto& p : gr.points) {
        (void)doc.unshare_gear(p);
        doc.remove(gear_key(p, "tyre.stiffness_n_per_m"));
        doc.set(gear_key(p, "tyre.force_n_of_deflection_m"), law, true);
      }
    }
  };
  return m;
}

}  // namespace taxi::validation
