// One [[gear]] table of a case file into a gear::Gear (format: cases/README.md, "[[gear]]").
//
// Two kinds of checks. The loader's own (types, signs, required and unknown keys, list lengths,
// exclusive alternatives) name the key as "gear[i].strut.gas.v0_m3" like every other section.
// The gear library's constructors validate what they need themselves and throw
// std::invalid_argument("<library key>: <what>"), the library key relative to the law
// ("gas.p0_pa", "orifice.pin.stroke_m", "tyre.segments[2].from_m"); those are rethrown as
// "<file>:<line>: gear[i] (<point>).<full case-file key>: <what>", at the line of that key.
#include "cases/gear_section.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include "gear/daniels_orifice.hpp"
#include "gear/friction.hpp"
#include "gear/gas_hardening.hpp"
#include "gear/gas_spring.hpp"
#include "gear/geometry.hpp"
#include "gear/linear_spring_damper.hpp"
#include "gear/orifice.hpp"
#include "gear/stops.hpp"
#include "gear/strut_law.hpp"
#include "gear/tabulated_strut.hpp"
#include "gear/tyre_law.hpp"
#include "gear/tyre_spring.hpp"

namespace taxi::cases::detail {

const std::vector<std::string>& gear_keys() {
  // strut_to_wheel_ratio_table last: the list is printed in "allowed keys" messages, whose
  // older part stays as it was.
  static const std::vector<std::string> keys = {
      "point", "same_as", "unsprung_mass_kg",          "strut_to_wheel_ratio", "reference_stroke_rate_m_per_s",
      "strut", "tyre",    "strut_to_wheel_ratio_table"};
  return keys;
}

namespace {

using Element = std::shared_ptr<const gear::StrutElement>;

// Where a key prefix of the gear library's messages lives in the case file.
struct LibKey {
  std::string prefix;      // as the library spells it: "gas", "orifice", "strut", "tyre", ...
  const toml::node* node;  // the TOML table (or value) it stands for
  std::string path;        // its full key path: "gear[1] (left).strut.gas_daniels"
  // Library sub-keys spelt differently in the case file (".pin.stroke_m" -> ".pin_stroke_m"),
  // most specific first.
  std::vector<std::pair<std::string, std::string>> aliases = {};
};

bool starts_key(const std::string& key, const std::string& prefix) {
  if (key == prefix) return true;
  if (key.size() <= prefix.size() || key.compare(0, prefix.size(), prefix) != 0) return false;
  return prefix.empty() || key[prefix.size()] == '.' || key[prefix.size()] == '[';
}

// The node a sub-key path (".a.b[2].c", array indices from 1) names below `n`, as deep as the
// path exists in the file.
const toml::node* locate(const toml::node* n, const std::string& rest) {
  size_t pos = 0;
  while (n && pos < rest.size()) {
    if (rest[pos] == '.') {
      const size_t end = rest.find_first_of(".[", pos + 1);
      const std::string key = rest.substr(pos + 1, end == std::string::npos ? std::string::npos : end - pos - 1);
      const toml::table* t = n->as_table();
      const toml::node* c = t ? t->get(key) : nullptr;
      if (!c) return n;
      n = c;
      pos = end == std::string::npos ? rest.size() : end;
    } else if (rest[pos] == '[') {
      const size_t end = rest.find(']', pos);
      if (end == std::string::npos) return n;
      size_t index = 0;
      const auto res = std::from_chars(rest.data() + pos + 1, rest.data() + end, index);
      const toml::array* a = n->as_array();
      if (res.ec != std::errc{} || !a || index == 0 || index > a->size()) return n;
      n = a->get(index - 1);
      pos = end + 1;
    } else {
      return n;
    }
  }
  return n;
}

const toml::node* later(const toml::node* a, const toml::node* b) {
  return b->source().begin.line > a->source().begin.line ? b : a;
}

class GearReader {
 public:
  GearReader(const TomlReader& r, const toml::table& g, const std::string& path, const std::string& point)
      : r_(r), g_(g), path_(path), named_(path + " (" + point + ")") {}

  gear::Gear read(const std::string& point) {
    gear::Gear out;
    out.point = point;
    out.unsprung_mass_kg = r_.number(g_, path_, "unsprung_mass_kg", Sign::positive);
    out.geometry = read_geometry();
    out.reference_stroke_rate_m_per_s = r_.number_or(g_, path_, "reference_stroke_rate_m_per_s", Sign::positive, 0.05);
    out.strut = read_strut();
    out.tyre = read_tyre();
    // Footprint length: a property of the contact patch, used by runway inputs only.
    out.footprint_length_m =
        r_.number_or(r_.table(g_, path_, "tyre"), child(path_, "tyre"), "footprint_length_m", Sign::non_negative, 0.0);
    return out;
  }

 private:
  // "gear[1].strut.gas" -> "gear[1] (left).strut.gas"
  [[nodiscard]] std::string named(const std::string& p) const { return named_ + p.substr(path_.size()); }

  // Runs a gear-library constructor, turning its std::invalid_argument into a CaseError.
  template <class F>
  auto build(const std::vector<LibKey>& keys, F&& f) const {
    try {
      return f();
    } catch (const std::invalid_argument& e) {
      rethrow(keys, e.what());
    }
  }

  [[noreturn]] void rethrow(const std::vector<LibKey>& keys, const std::string& msg) const {
    std::string key;
    std::string what = msg;
    const auto colon = msg.find(": ");
    if (colon != std::string::npos && msg.find(' ') >= colon) {  // "key.path: what"
      key = msg.substr(0, colon);
      what = msg.substr(colon + 2);
    }
    const LibKey* best = nullptr;
    std::string rest;
    for (const auto& k : keys)
      if (starts_key(key, k.prefix) && (!best || k.prefix.size() > best->prefix.size())) {
        best = &k;
        rest = key.substr(k.prefix.size());
      }
    if (!best) {  // a key this loader does not know: keep the library's whole message
      best = &keys.front();
      rest.clear();
      what = msg;
    }
    for (const auto& [from, to] : best->aliases)
      if (starts_key(rest, from)) {
        rest = to + rest.substr(from.size());
        break;
      }
    r_.fail_at(locate(best->node, rest), best->path + rest, what);
  }

  // At most one of two alternative keys.
  void exclusive(const toml::table& t, const std::string& p, const std::string& a, const std::string& b) const {
    const toml::node* na = t.get(a);
    const toml::node* nb = t.get(b);
    if (!na || !nb) return;
    const toml::node* at = later(na, nb);
    r_.fail_at(at, child(p, at == na ? a : b), "give either " + child(p, a) + " or " + child(p, b) + ", not both");
  }

  // Two lists of the same length.
  void same_length(const toml::table& t, const std::string& p, const std::string& key, size_t n,
                   const std::string& other, size_t m) const {
    if (n != m)
      r_.fail_at(t.get(key), child(p, key),
                 "expected as many values as " + other + " (" + std::to_string(m) + "), got " + std::to_string(n));
  }

  // --- geometry ------------------------------------------------------------------------------
  gear::GearGeometry read_geometry() const {
    const toml::node* constant = g_.get("strut_to_wheel_ratio");
    const toml::table* table = r_.opt_table(g_, path_, "strut_to_wheel_ratio_table");
    if (constant && table) exclusive(g_, path_, "strut_to_wheel_ratio", "strut_to_wheel_ratio_table");
    if (table) {
      const std::string p = child(path_, "strut_to_wheel_ratio_table");
      r_.allow_keys(*table, p, {"wheel_travel_m", "ratio"});
      const std::vector<double> u = r_.number_list(*table, p, "wheel_travel_m", Sign::non_negative);
      const std::vector<double> r = r_.number_list(*table, p, "ratio", Sign::positive);
      same_length(*table, p, "ratio", r.size(), "wheel_travel_m", u.size());
      return build({{"strut_to_wheel_ratio_table", table, named(p)}}, [&] { return gear::GearGeometry(u, r); });
    }
    const double r = r_.number_or(g_, path_, "strut_to_wheel_ratio", Sign::positive, 1.0);
    return build({{"strut_to_wheel_ratio", constant ? constant : &g_, named(child(path_, "strut_to_wheel_ratio"))}},
                 [&] { return gear::GearGeometry(r); });
  }

  // --- strut ---------------------------------------------------------------------------------
  gear::StrutLaw read_strut() const {
    const std::string sp = child(path_, "strut");
    const toml::table& s = r_.table(g_, path_, "strut");
    r_.allow_keys(s, sp,
                  {"stroke_max_m", "gas", "orifice", "linear", "gas_daniels", "orifice_daniels", "table",
                   "gas_hardening", "friction", "stops"});
    const double stroke_max = r_.number(s, sp, "stroke_max_m", Sign::positive);
    exclusive(s, sp, "gas", "gas_daniels");
    exclusive(s, sp, "orifice", "orifice_daniels");
    const LibKey strut_key{"strut", &s, named(sp)};

    // Element order: gas, orifice, linear, table, gas hardening, stops.
    std::vector<Element> elements;
    if (const toml::table* t = r_.opt_table(s, sp, "gas"))
      elements.push_back(read_gas(*t, child(sp, "gas"), strut_key, stroke_max));
    if (const toml::table* t = r_.opt_table(s, sp, "gas_daniels"))
      elements.push_back(read_gas_daniels(*t, child(sp, "gas_daniels"), strut_key, stroke_max));
    if (const toml::table* t = r_.opt_table(s, sp, "orifice"))
      elements.push_back(read_orifice(*t, child(sp, "orifice")));
    if (const toml::table* t = r_.opt_table(s, sp, "orifice_daniels"))
      elements.push_back(read_orifice_daniels(*t, child(sp, "orifice_daniels")));
    if (const toml::table* t = r_.opt_table(s, sp, "linear")) elements.push_back(read_linear(*t, child(sp, "linear")));
    if (const toml::table* t = r_.opt_table(s, sp, "table")) elements.push_back(read_table(*t, child(sp, "table")));
    // The hardening is an addition to a strut's spring, never a spring of its own: it holds no
    // static force, so it is not counted among the elements the check below asks for.
    const bool has_spring =
        s.contains("gas") || s.contains("gas_daniels") || s.contains("linear") || s.contains("table");
    if (const toml::table* t = r_.opt_table(s, sp, "gas_hardening")) {
      if (!has_spring)
        r_.fail_at(t, child(sp, "gas_hardening"),
                   "expected a strut spring beside it (gas, gas_daniels, linear or table): the hardening has no "
                   "force of its own at the static stroke");
      elements.push_back(read_gas_hardening(*t, child(sp, "gas_hardening"), strut_key, stroke_max));
    }
    if (elements.empty())
      r_.fail_at(&s, sp,
                 "expected at least one strut element: " + child(sp, "gas") + ", " + child(sp, "gas_daniels") + ", " +
                     child(sp, "orifice") + ", " + child(sp, "orifice_daniels") + ", " + child(sp, "linear") + " or " +
                     child(sp, "table") + " (friction and stops come in addition to them)");
    if (const toml::table* t = r_.opt_table(s, sp, "stops"))
      elements.push_back(read_stops(*t, child(sp, "stops"), strut_key, stroke_max));
    std::optional<gear::StrutFriction> friction;
    if (const toml::table* t = r_.opt_table(s, sp, "friction")) friction = read_friction(*t, child(sp, "friction"));
    return build({strut_key}, [&] { return gear::StrutLaw(std::move(elements), stroke_max, friction); });
  }

  Element read_gas(const toml::table& t, const std::string& p, const LibKey& strut_key, double stroke_max) const {
    r_.allow_keys(t, p, {"piston_area_m2", "p0_pa", "v0_m3", "polytropic_n", "polytropic_n_extension", "stage2"});
    const double area = r_.number(t, p, "piston_area_m2", Sign::positive);
    const gear::GasChamber stage1{r_.number(t, p, "p0_pa", Sign::positive), r_.number(t, p, "v0_m3", Sign::positive)};
    const double n = r_.number(t, p, "polytropic_n", Sign::positive);
    const double n_ext = r_.number_or(t, p, "polytropic_n_extension", Sign::positive, n);
    gear::GasChamber stage2{};
    const toml::table* st2 = r_.opt_table(t, p, "stage2");
    const std::string p2 = child(p, "stage2");
    if (st2) {
      r_.allow_keys(*st2, p2, {"p0_pa", "v0_m3"});
      stage2.p0_Pa = r_.number(*st2, p2, "p0_pa", Sign::positive);
      stage2.v0_m3 = r_.number(*st2, p2, "v0_m3", Sign::positive);
      if (!(stage2.p0_Pa > stage1.p0_Pa))
        r_.fail_at(st2->get("p0_pa"), child(p2, "p0_pa"),
                   "expected more than " + child(p, "p0_pa") + " = " + fmt(stage1.p0_Pa) +
                       " Pa (the second chamber joins when the first reaches its preload), got " + fmt(stage2.p0_Pa));
    }
    const double swept = area * stroke_max;
    if (!st2 && !(stage1.v0_m3 > swept))
      r_.fail_at(t.get("v0_m3"), child(p, "v0_m3"),
                 "expected more than piston_area_m2 * stroke_max_m = " + fmt(area) + " * " + fmt(stroke_max) + " = " +
                     fmt(swept) + " m^3 (the gas volume at full stroke must stay positive), got " + fmt(stage1.v0_m3));
    if (st2 && !(stage1.v0_m3 + stage2.v0_m3 > swept))
      r_.fail_at(st2->get("v0_m3"), child(p2, "v0_m3"),
                 "expected v0_m3 of both stages, " + fmt(stage1.v0_m3) + " + " + fmt(stage2.v0_m3) +
                     " m^3, to exceed piston_area_m2 * stroke_max_m = " + fmt(area) + " * " + fmt(stroke_max) + " = " +
                     fmt(swept) + " m^3 (the gas volume at full stroke must stay positive)");
    return build({{"gas", &t, named(p)}, strut_key}, [&]() -> Element {
      return std::make_shared<const gear::PolytropicGasSpring>(area, stage1, n, n_ext, stroke_max, st2 != nullptr,
                                                               stage2);
    });
  }

  Element read_gas_daniels(const toml::table& t, const std::string& p, const LibKey& strut_key,
                           double stroke_max) const {
    r_.allow_keys(t, p, {"piston_area_m2", "p_si_pa", "x_si_m", "gamma", "x_max_m"});
    const double area = r_.number(t, p, "piston_area_m2", Sign::positive);
    const double p_si = r_.number(t, p, "p_si_pa", Sign::positive);
    const double x_si = r_.number(t, p, "x_si_m", Sign::positive);
    const double gamma = r_.number(t, p, "gamma", Sign::positive);
    const double x_max = r_.number(t, p, "x_max_m", Sign::positive);
    if (!(x_max > stroke_max))
      r_.fail_at(t.get("x_max_m"), child(p, "x_max_m"),
                 "expected more than stroke_max_m = " + fmt(stroke_max) +
                     " m (the gas column x_max_m - s must stay positive up to full stroke), got " + fmt(x_max));
    // The library builds it as a polytropic spring with V0 = A x_max, p0 = P_si (X_si/X_max)^γ.
    const LibKey own{"gas",
                     &t,
                     named(p),
                     {{".v0_m3", ".x_max_m"},
                      {".p0_pa", ".p_si_pa"},
                      {".polytropic_n_extension", ".gamma"},
                      {".polytropic_n", ".gamma"}}};
    return build({own, strut_key}, [&]() -> Element {
      return std::make_shared<const gear::PolytropicGasSpring>(
          gear::PolytropicGasSpring::daniels(area, p_si, x_si, gamma, x_max, stroke_max));
    });
  }

  double discharge_coefficient(const toml::table& t, const std::string& p) const {
    const double cd = r_.number(t, p, "discharge_coefficient", Sign::positive);
    if (cd > 1.0)
      r_.fail_at(t.get("discharge_coefficient"), child(p, "discharge_coefficient"),
                 "expected a discharge coefficient in (0, 1], got " + fmt(cd));
    return cd;
  }

  Element read_orifice(const toml::table& t, const std::string& p) const {
    r_.allow_keys(t, p,
                  {"oil_density_kg_m3", "hydraulic_area_m2", "discharge_coefficient", "orifice_area_compression_m2",
                   "orifice_area_extension_m2"});
    const double rho = r_.number(t, p, "oil_density_kg_m3", Sign::positive);
    const double ah = r_.number(t, p, "hydraulic_area_m2", Sign::positive);
    const double cd = discharge_coefficient(t, p);
    const double ac = r_.number(t, p, "orifice_area_compression_m2", Sign::positive);
    const double ae = r_.number(t, p, "orifice_area_extension_m2", Sign::positive);
    return build({{"orifice", &t, named(p)}},
                 [&]() -> Element { return std::make_shared<const gear::OrificeDamper>(rho, ah, cd, ac, ae); });
  }

  Element read_orifice_daniels(const toml::table& t, const std::string& p) const {
    r_.allow_keys(
        t, p,
        {"oil_density_kg_m3", "lower_chamber_diameter_m", "piston_shaft_diameter_m", "orifice_plate_diameter_m",
         "pin_diameter_m", "pin_stroke_m", "pin_remaining_stroke_m", "full_stroke_m", "snubber_holes",
         "snubber_diameter_compression_m", "snubber_diameter_extension_m", "annulus_diameter_factor",
         "discharge_coefficient", "main_beta2_coefficient", "cd_multiplier_main_compression",
         "cd_multiplier_main_extension", "cd_multiplier_snubber_compression", "cd_multiplier_snubber_extension"});
    gear::DanielsOrificeGeometry geo;
    geo.oil_density_kg_m3 = r_.number(t, p, "oil_density_kg_m3", Sign::positive);
    geo.lower_chamber_diameter_m = r_.number(t, p, "lower_chamber_diameter_m", Sign::positive);
    geo.piston_shaft_diameter_m = r_.number(t, p, "piston_shaft_diameter_m", Sign::positive);
    if (!(geo.piston_shaft_diameter_m < geo.lower_chamber_diameter_m))
      r_.fail_at(t.get("piston_shaft_diameter_m"), child(p, "piston_shaft_diameter_m"),
                 "expected less than lower_chamber_diameter_m = " + fmt(geo.lower_chamber_diameter_m) +
                     " m (the rebound annulus between them must be open), got " + fmt(geo.piston_shaft_diameter_m));
    geo.orifice_plate_diameter_m = r_.number(t, p, "orifice_plate_diameter_m", Sign::positive);

    // Metering pin: diameters at strokes from full extension, or at Daniels' remaining strokes.
    const std::string dkey = child(p, "pin_diameter_m");
    std::vector<double> diameter = r_.number_list(t, p, "pin_diameter_m", Sign::non_negative);
    const toml::array& darr = *t.get("pin_diameter_m")->as_array();
    for (size_t i = 0; i < diameter.size(); ++i)
      if (!(diameter[i] < geo.orifice_plate_diameter_m))
        r_.fail_at(darr.get(i), indexed(dkey, i),
                   "expected less than orifice_plate_diameter_m = " + fmt(geo.orifice_plate_diameter_m) +
                       " m (the pin would close the main orifice), got " + fmt(diameter[i]));
    exclusive(t, p, "pin_stroke_m", "pin_remaining_stroke_m");
    std::string stroke_key = ".pin_stroke_m";
    if (t.contains("pin_stroke_m")) {
      geo.pin_stroke_m = r_.number_list(t, p, "pin_stroke_m", Sign::any);
      same_length(t, p, "pin_stroke_m", geo.pin_stroke_m.size(), "pin_diameter_m", diameter.size());
      if (const toml::node* f = t.get("full_stroke_m"))
        r_.fail_at(f, child(p, "full_stroke_m"),
                   "full_stroke_m goes with pin_remaining_stroke_m only (pin_stroke_m is already "
                   "measured from full extension)");
      geo.pin_diameter_m = std::move(diameter);
    } else if (t.contains("pin_remaining_stroke_m")) {
      stroke_key = ".pin_remaining_stroke_m";
      const std::string rkey = child(p, "pin_remaining_stroke_m");
      const std::vector<double> remaining = r_.number_list(t, p, "pin_remaining_stroke_m", Sign::any);
      same_length(t, p, "pin_remaining_stroke_m", remaining.size(), "pin_diameter_m", diameter.size());
      if (!t.contains("full_stroke_m"))
        r_.missing(t, p, "full_stroke_m",
                   "a positive number (the remaining stroke at full extension, which "
                   "pin_remaining_stroke_m needs)");
      const double full = r_.number(t, p, "full_stroke_m", Sign::positive);
      const toml::array& rarr = *t.get("pin_remaining_stroke_m")->as_array();
      for (size_t i = 1; i < remaining.size(); ++i)
        if (!(remaining[i] < remaining[i - 1]))
          r_.fail_at(rarr.get(i), indexed(rkey, i),
                     "expected strictly decreasing remaining strokes (the list is not monotonic "
                     "at entry " +
                         std::to_string(i + 1) + ": " + fmt(remaining[i]) + " after " + fmt(remaining[i - 1]) + ")");
      // s = full_stroke_m − LNG: decreasing remaining strokes are increasing strokes, in the
      // same order.
      for (double lng : remaining) geo.pin_stroke_m.push_back(full - lng);
      geo.pin_diameter_m = std::move(diameter);
    } else {
      r_.missing(t, p, "pin_stroke_m",
                 "an array of strokes from full extension, one per pin_diameter_m (or "
                 "pin_remaining_stroke_m with full_stroke_m)");
    }

    const toml::node* holes = t.get("snubber_holes");
    if (!holes) r_.missing(t, p, "snubber_holes", "a positive integer");
    const auto* count = holes->as_integer();
    if (!count || count->get() <= 0 || count->get() > 100000)
      r_.fail_at(holes, child(p, "snubber_holes"),
                 "expected a positive integer (the number of snubber holes), got " + TomlReader::describe(*holes));
    geo.snubber_holes = static_cast<int>(count->get());
    geo.snubber_diameter_compression_m = r_.number(t, p, "snubber_diameter_compression_m", Sign::positive);
    geo.snubber_diameter_extension_m = r_.number(t, p, "snubber_diameter_extension_m", Sign::positive);
    geo.annulus_diameter_factor = r_.number_or(t, p, "annulus_diameter_factor", Sign::positive, 1.0);

    gear::DischargeModel dm;
    if (t.contains("discharge_coefficient")) {
      dm.constant = true;
      dm.constant_value = discharge_coefficient(t, p);
      if (const toml::node* a = t.get("main_beta2_coefficient"))
        r_.fail_at(a, child(p, "main_beta2_coefficient"),
                   "main_beta2_coefficient belongs to the discharge-coefficient correlation, "
                   "which a constant discharge_coefficient replaces; give one or the other");
    } else {
      dm.main_beta2_coefficient = r_.number_or(t, p, "main_beta2_coefficient", Sign::positive, 0.8);
    }
    dm.multiplier_main_compression = r_.number_or(t, p, "cd_multiplier_main_compression", Sign::positive, 1.0);
    dm.multiplier_main_extension = r_.number_or(t, p, "cd_multiplier_main_extension", Sign::positive, 1.0);
    dm.multiplier_snubber_compression = r_.number_or(t, p, "cd_multiplier_snubber_compression", Sign::positive, 1.0);
    dm.multiplier_snubber_extension = r_.number_or(t, p, "cd_multiplier_snubber_extension", Sign::positive, 1.0);

    const LibKey own{"orifice",
                     &t,
                     named(p),
                     {{".pin.stroke_m", stroke_key},
                      {".pin.diameter_m", ".pin_diameter_m"},
                      {".pin", ".pin_diameter_m"},
                      {".discharge.multiplier", ""}}};
    return build({own}, [&]() -> Element { return std::make_shared<const gear::DanielsOrifice>(std::move(geo), dm); });
  }

  Element read_gas_hardening(const toml::table& t, const std::string& p, const LibKey& strut_key,
                             double stroke_max) const {
    r_.allow_keys(t, p, {"static_stroke_m", "static_force_n", "stiffness_n_per_m", "polytropic_n"});
    const double s0 = r_.number(t, p, "static_stroke_m", Sign::non_negative);
    const double f0 = r_.number(t, p, "static_force_n", Sign::positive);
    const double k = r_.number(t, p, "stiffness_n_per_m", Sign::positive);
    const double n = r_.number(t, p, "polytropic_n", Sign::positive);
    if (!(s0 < stroke_max))
      r_.fail_at(t.get("static_stroke_m"), child(p, "static_stroke_m"),
                 "expected less than stroke_max_m = " + fmt(stroke_max) + ", got " + fmt(s0));
    const double n_min = k * (stroke_max - s0) / f0;
    if (!(n > n_min))
      r_.fail_at(t.get("polytropic_n"), child(p, "polytropic_n"),
                 "expected more than stiffness_n_per_m * (stroke_max_m - static_stroke_m) / static_force_n = " +
                     fmt(k) + " * (" + fmt(stroke_max) + " - " + fmt(s0) + ") / " + fmt(f0) + " = " + fmt(n_min) +
                     " (the gas volume at full stroke must stay positive), got " + fmt(n));
    return build({{"gas_hardening", &t, named(p)}, strut_key},
                 [&]() -> Element { return std::make_shared<const gear::GasHardening>(s0, f0, k, n, stroke_max); });
  }

  Element read_linear(const toml::table& t, const std::string& p) const {
    r_.allow_keys(t, p, {"preload_n", "stiffness_n_per_m", "damping_n_s_per_m"});
    // Any sign: a negative preload is the tangent line of a stiffer-than-secant spring about
    // its static point (the linear baseline cases/yf16_linear), which crosses s = 0 below zero.
    const double f0 = r_.number_or(t, p, "preload_n", Sign::any, 0.0);
    const double k = r_.number_or(t, p, "stiffness_n_per_m", Sign::non_negative, 0.0);
    const double c = r_.number_or(t, p, "damping_n_s_per_m", Sign::non_negative, 0.0);
    if (k == 0.0 && c == 0.0) r_.fail_at(&t, p, "expected stiffness_n_per_m > 0 or damping_n_s_per_m > 0");
    return build({{"linear", &t, named(p)}},
                 [&]() -> Element { return std::make_shared<const gear::LinearSpringDamper>(f0, k, c); });
  }

  // stiffness/damping of the cycling table: nested [preload][frequency][amplitude] or flat with
  // amplitude fastest.
  std::vector<double> read_grid(const toml::table& t, const std::string& p, const std::string& key, size_t np,
                                size_t nf, size_t na) const {
    const toml::node* n = t.get(key);
    if (!n) r_.missing(t, p, key, "nested arrays [preload_n][frequency_hz][amplitude_m] of non-negative numbers");
    const std::string path = child(p, key);
    const toml::array* a = n->as_array();
    if (!a || a->empty() || !a->get(0)->is_array()) {
      std::vector<double> flat = r_.as_number_list(*n, path, Sign::non_negative);
      if (flat.size() != np * nf * na)
        r_.fail_at(n, path,
                   "expected preload_n x frequency_hz x amplitude_m = " + std::to_string(np) + " x " +
                       std::to_string(nf) + " x " + std::to_string(na) + " = " + std::to_string(np * nf * na) +
                       " values (nested [preload][frequency][amplitude], or flat with amplitude "
                       "fastest), got " +
                       std::to_string(flat.size()));
      return flat;
    }
    std::vector<double> out;
    out.reserve(np * nf * na);
    const auto level = [&](const toml::node& node, const std::string& at, size_t size,
                           const std::string& axis) -> const toml::array& {
      const toml::array* arr = node.as_array();
      if (!arr)
        r_.fail_at(&node, at,
                   "expected an array (one entry per " + axis + " value), got " + TomlReader::describe(node));
      if (arr->size() != size)
        r_.fail_at(&node, at,
                   "expected " + std::to_string(size) + " entries (one per " + axis + " value), got " +
                       std::to_string(arr->size()));
      return *arr;
    };
    const toml::array& outer = level(*n, path, np, "preload_n");
    for (size_t i = 0; i < np; ++i) {
      const std::string pi = indexed(path, i);
      const toml::array& mid = level(*outer.get(i), pi, nf, "frequency_hz");
      for (size_t j = 0; j < nf; ++j) {
        const std::string pj = indexed(pi, j);
        const toml::array& inner = level(*mid.get(j), pj, na, "amplitude_m");
        for (size_t k = 0; k < na; ++k) out.push_back(r_.as_number(*inner.get(k), indexed(pj, k), Sign::non_negative));
      }
    }
    return out;
  }

  Element read_table(const toml::table& t, const std::string& p) const {
    r_.allow_keys(t, p,
                  {"static_stroke_m", "static_force_n", "preload_n", "frequency_hz", "amplitude_m", "stiffness_n_per_m",
                   "damping_n_s_per_m"});
    gear::StrutCyclingTable tab;
    tab.static_stroke_m = r_.number_list(t, p, "static_stroke_m", Sign::any);
    tab.static_force_N = r_.number_list(t, p, "static_force_n", Sign::any);
    same_length(t, p, "static_force_n", tab.static_force_N.size(), "static_stroke_m", tab.static_stroke_m.size());
    tab.preload_N = r_.number_list(t, p, "preload_n", Sign::any);
    tab.frequency_hz = r_.number_list(t, p, "frequency_hz", Sign::non_negative);
    tab.amplitude_m = r_.number_list(t, p, "amplitude_m", Sign::positive);
    const size_t np = tab.preload_N.size(), nf = tab.frequency_hz.size(), na = tab.amplitude_m.size();
    tab.stiffness_N_per_m = read_grid(t, p, "stiffness_n_per_m", np, nf, na);
    tab.damping_N_s_per_m = read_grid(t, p, "damping_n_s_per_m", np, nf, na);
    return build({{"table", &t, named(p)}},
                 [&]() -> Element { return std::make_shared<const gear::TabulatedStrut>(std::move(tab)); });
  }

  Element read_stops(const toml::table& t, const std::string& p, const LibKey& strut_key, double stroke_max) const {
    r_.allow_keys(t, p, {"stiffness_n_per_m", "damping_n_s_per_m"});
    const double k = r_.number(t, p, "stiffness_n_per_m", Sign::positive);
    const double c = r_.number_or(t, p, "damping_n_s_per_m", Sign::non_negative, 0.0);
    return build({{"stops", &t, named(p)}, strut_key},
                 [&]() -> Element { return std::make_shared<const gear::StrutStops>(stroke_max, k, c); });
  }

  gear::StrutFriction read_friction(const toml::table& t, const std::string& p) const {
    r_.allow_keys(t, p,
                  {"breakaway_n", "sliding_n", "smoothing_velocity_m_per_s", "stick_velocity_m_per_s", "bearing_mu",
                   "moment_arm_m", "bearing_separation_m"});
    gear::FrictionParameters fp;
    fp.breakaway_N = r_.number(t, p, "breakaway_n", Sign::non_negative);
    fp.sliding_N = r_.number(t, p, "sliding_n", Sign::non_negative);
    fp.smoothing_velocity_m_per_s = r_.number_or(t, p, "smoothing_velocity_m_per_s", Sign::non_negative, 0.0);
    fp.stick_velocity_m_per_s = r_.number_or(t, p, "stick_velocity_m_per_s", Sign::positive, 1.0e-3);
    if (const toml::node* mu = t.get("bearing_mu")) {
      fp.bearing_mu = r_.as_number(*mu, child(p, "bearing_mu"), Sign::non_negative);
      for (const char* key : {"moment_arm_m", "bearing_separation_m"})
        if (fp.bearing_mu > 0.0 && !t.contains(key))
          r_.missing(t, p, key,
                     std::string("a positive number (") +
                         (std::string_view(key) == "moment_arm_m" ? "the offset-wheel moment arm"
                                                                  : "the bearing separation at full extension") +
                         ", which bearing_mu > 0 needs)");
      fp.moment_arm_m = r_.number_or(t, p, "moment_arm_m", Sign::positive, 0.0);
      fp.bearing_separation_m = r_.number_or(t, p, "bearing_separation_m", Sign::positive, 0.0);
    } else {
      for (const char* key : {"moment_arm_m", "bearing_separation_m"})
        if (const toml::node* n = t.get(key))
          r_.fail_at(n, child(p, key),
                     std::string(key) +
                         " belongs to the offset-wheel bearing friction; give bearing_mu too, or "
                         "remove it");
    }
    return build({{"friction", &t, named(p)}}, [&] { return gear::StrutFriction(fp); });
  }

  // --- tyre ----------------------------------------------------------------------------------
  gear::TyreLaw read_tyre() const {
    const std::string tp = child(path_, "tyre");
    const toml::table& t = r_.table(g_, path_, "tyre");
    r_.allow_keys(t, tp,
                  {"force_n_of_deflection_m", "stiffness_n_per_m", "segments", "power_law", "max_fit_deflection_m",
                   "damping_n_s_per_m", "tension", "footprint_length_m", "hardening"});
    static const std::vector<std::string> laws = {"force_n_of_deflection_m", "stiffness_n_per_m", "segments",
                                                  "power_law"};
    std::vector<std::string> given;
    const toml::node* last = nullptr;
    for (const auto& law : laws)
      if (const toml::node* n = t.get(law)) {
        given.push_back(law);
        last = last ? later(last, n) : n;
      }
    if (given.size() > 1)
      r_.fail_at(last, tp,
                 (given.size() == 2 ? "give either " + given[0] + " or " + given[1] + ", not both"
                                    : "give only one of " + join(given)) +
                     " (one tyre force law: force_n_of_deflection_m, stiffness_n_per_m, segments "
                     "or power_law)");
    if (given.empty())
      r_.fail_at(&t, tp,
                 "missing required key, expected force_n_of_deflection_m (a polynomial in d, "
                 "e.g. \"5.0e5*d + 3.0e6*d^2\"), stiffness_n_per_m (a positive number), segments "
                 "(an array of { from_m, slope_n_per_m, intercept_n }) or power_law "
                 "({ coefficient, exponent })");
    const std::string& law = given.front();
    const toml::node* dmax = t.get("max_fit_deflection_m");
    if (dmax && law != "force_n_of_deflection_m")
      r_.fail_at(dmax, child(tp, "max_fit_deflection_m"),
                 "max_fit_deflection_m goes with force_n_of_deflection_m only (the deflection up "
                 "to which the polynomial was fitted)");

    const std::vector<LibKey> keys = {{"tyre", &t, named(tp)}};
    std::shared_ptr<const gear::TyreSpring> spring;
    if (law == "force_n_of_deflection_m") {
      const toml::node* poly = t.get(law);
      const std::string key = child(tp, law);
      const std::string text = r_.as_string(*poly, key);
      const std::vector<double> coefficients =
          build({{"", poly, named(key)}}, [&] { return gear::parse_tyre_polynomial(text); });
      const double d_max = dmax ? r_.as_number(*dmax, child(tp, "max_fit_deflection_m"), Sign::positive)
                                : std::numeric_limits<double>::infinity();
      spring = build(keys, [&]() -> std::shared_ptr<const gear::TyreSpring> {
        return std::make_shared<const gear::PolynomialTyreSpring>(coefficients, d_max);
      });
    } else if (law == "stiffness_n_per_m") {
      const double k = r_.as_number(*t.get(law), child(tp, law), Sign::positive);
      spring = build(keys, [&]() -> std::shared_ptr<const gear::TyreSpring> {
        return std::make_shared<const gear::PolynomialTyreSpring>(std::vector<double>{0.0, k});
      });
    } else if (law == "segments") {
      spring = read_segments(t, tp, keys);
    } else {
      const std::string pp = child(tp, "power_law");
      const toml::table& pl = r_.table(t, tp, "power_law");
      r_.allow_keys(pl, pp, {"coefficient", "exponent"});
      const double a = r_.number(pl, pp, "coefficient", Sign::positive);
      const double b = r_.number(pl, pp, "exponent", Sign::positive);
      spring = build(keys, [&]() -> std::shared_ptr<const gear::TyreSpring> {
        return std::make_shared<const gear::PowerLawTyreSpring>(a, b);
      });
    }
    if (const toml::table* hd = r_.opt_table(t, tp, "hardening")) {
      const std::string hp = child(tp, "hardening");
      if (law != "segments" && law != "power_law")
        r_.fail_at(hd, hp,
                   "hardening goes with segments or power_law only (a polynomial tyre takes the "
                   "quadratic term in force_n_of_deflection_m)");
      r_.allow_keys(*hd, hp, {"deflection_m", "coefficient_n_per_m2"});
      const double d0 = r_.number(*hd, hp, "deflection_m", Sign::positive);
      const double h = r_.number(*hd, hp, "coefficient_n_per_m2", Sign::non_negative);
      const std::shared_ptr<const gear::TyreSpring> base = spring;
      spring = build({{"tyre", &t, named(tp)}}, [&]() -> std::shared_ptr<const gear::TyreSpring> {
        return std::make_shared<const gear::HardenedTyreSpring>(base, d0, h);
      });
    }
    const double damping = r_.number_or(t, tp, "damping_n_s_per_m", Sign::non_negative, 0.0);
    bool tension = false;
    if (const toml::node* n = t.get("tension")) {
      const auto* b = n->as_boolean();
      if (!b)
        r_.fail_at(n, child(tp, "tension"),
                   "expected true (a bilateral tyre, no lift-off) or false, got " + TomlReader::describe(*n));
      tension = b->get();
    }
    return build(keys, [&] { return gear::TyreLaw(spring, damping, tension); });
  }

  std::shared_ptr<const gear::TyreSpring> read_segments(const toml::table& t, const std::string& tp,
                                                        const std::vector<LibKey>& keys) const {
    const std::string sp = child(tp, "segments");
    const toml::node* n = t.get("segments");
    const toml::array* a = n->as_array();
    if (!a || a->empty() || !a->is_array_of_tables())
      r_.fail_at(n, sp,
                 "expected a non-empty array of inline tables { from_m, slope_n_per_m, "
                 "intercept_n }, got " +
                     TomlReader::describe(*n));
    std::vector<gear::TyreSegment> segments;
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::table& e = *a->get(i)->as_table();
      const std::string p = indexed(sp, i);
      r_.allow_keys(e, p, {"from_m", "slope_n_per_m", "intercept_n"});
      gear::TyreSegment s;
      s.from_m = r_.number(e, p, "from_m", Sign::non_negative);
      s.slope_N_per_m = r_.number(e, p, "slope_n_per_m", Sign::positive);
      s.intercept_N = r_.number_or(e, p, "intercept_n", Sign::any, 0.0);
      segments.push_back(s);
    }
    return build(keys, [&]() -> std::shared_ptr<const gear::TyreSpring> {
      return std::make_shared<const gear::PiecewiseLinearTyreSpring>(std::move(segments));
    });
  }

  const TomlReader& r_;
  const toml::table& g_;
  std::string path_;   // "gear[1]"
  std::string named_;  // "gear[1] (left)"
};

}  // namespace

gear::Gear read_gear(const TomlReader& reader, const toml::table& g, const std::string& path,
                     const std::string& point) {
  return GearReader(reader, g, path, point).read(point);
}

}  // namespace taxi::cases::detail
