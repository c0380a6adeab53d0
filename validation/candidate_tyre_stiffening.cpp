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
// scale; start 0.1 T/d0 (yf16 mains: 0.083) or the case's c₂. Segmented and power-law tyres are
// left alone (named in the note).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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
    std::vector<double> coefficients;  // the tyre law as it is (linear: {0, k})
    double d0, tangent;
  };
  std::vector<Group> groups;
  std::vector<std::string> notes;
  bool refit = false;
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
    } else {
      notes.push_back(label + ": segmented or power-law tyre left as it is");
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
  }
  if (groups.empty()) {
    m.applicable = false;
    m.note = notes.empty() ? "the case has no gear" : notes.front();
    return m;
  }
  m.note = refit ? "quadratic tyre coefficient refitted, tangent at the static deflection kept"
                 : "linear tyres made quadratic, tangent at the static deflection kept";
  for (const auto& n : notes) m.note += "; " + n;
  m.apply = [groups](cases::CaseDocument& doc, const std::vector<double>& v) {
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const Group& gr = groups[i];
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
