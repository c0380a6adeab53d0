#include "solvers/runway_spec.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cases/case.hpp"
#include "cases/csv_table.hpp"

namespace taxi::solvers {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One key of a kind: its name, default (NaN: required) and meaning (for --help).
struct Key {
  const char* name;
  double fallback;
  const char* meaning;
};

struct Kind {
  const char* name;
  std::vector<Key> keys;
  const char* meaning;
};

// The defaults of the mat kinds are the AM-2-like repair mat of the default `taxi run`:
// 1.5 in high, 4 ft ramps, 70 ft flat, starting 5 m ahead of the nose gear.
const std::vector<Kind>& kinds() {
  static const std::vector<Kind> k = {
      {"repair-mat",
       {{"height", 0.0381, "mat height [m]"},
        {"ramp", 1.2192, "length of each ramp [m]"},
        {"flat", 21.336, "length of the flat top [m]"},
        {"start", 5.0, "runway distance where the up-ramp starts [m]"}},
       "ramp up, flat, ramp down"},
      {"mats",
       {{"height", 0.0381, "mat height [m]"},
        {"ramp", 1.2192, "ramp length [m]"},
        {"flat", 21.336, "flat length [m]"},
        {"start", 5.0, "start of the first mat [m]"},
        {"spacing", 50.0, "start-to-start pitch [m], >= 2 ramp + flat"},
        {"count", 2.0, "number of mats (integer >= 1)"}},
       "a row of equal repair mats"},
      {"agard-bump",
       {{"height", 0.0381, "plateau height [m]"},
        {"ramp", 1.2192, "ramp length [m]"},
        {"start", 5.0, "start of the ramp [m]"}},
       "ramp up to a plateau held for ever (Olsen)"},
      {"one-minus-cosine",
       {{"height", 0.03, "peak-to-valley height [m]"},
        {"wavelength", 10.0, "wavelength [m]"},
        {"start", 5.0, "start [m]"},
        {"count", 1.0, "number of wavelengths (integer >= 1)"}},
       "z = h/2 (1 - cos 2 pi (x - start)/wavelength)"},
      {"step",
       {{"height", 0.02, "step height [m] (negative: step down)"}, {"at", 5.0, "position [m]"}},
       "z = height for x >= at"},
      {"ramp",
       {{"slope", 0.01, "dz/dx"}, {"start", 5.0, "start [m]"}},
       "z = slope (x - start) for x >= start, rising for ever"},
      {"roughness",
       {{"phi0", kNaN, "PSD at omega0 [m^3/rad] (required)"},
        {"omega0", 1.0, "reference wavenumber [rad/m]"},
        {"waviness", 2.0, "PSD exponent w: phi0 (omega/omega0)^-w"},
        {"omega_min", 0.1, "lowest wavenumber [rad/m]"},
        {"omega_max", 30.0, "highest wavenumber [rad/m]"},
        {"components", 256.0, "number of cosines (integer >= 1)"},
        {"seed", 0.0, "random seed (integer >= 0)"}},
       "random roughness of a power-law PSD (sum of cosines)"},
  };
  return k;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::string kind_list() {
  std::string out;
  for (const auto& k : kinds()) out += std::string(out.empty() ? "" : ", ") + k.name;
  return out + ", measured";
}

std::string key_list(const Kind& k) {
  std::string out;
  for (const auto& key : k.keys) out += std::string(out.empty() ? "" : ", ") + key.name;
  return out;
}

[[noreturn]] void fail(const std::string& term, const std::string& what) {
  throw std::invalid_argument("--profile '" + term + "': " + what);
}

// key=value pairs of one term, with the defaults filled in.
std::map<std::string, double> read_args(const Kind& kind, const std::string& term, const std::string& args) {
  std::map<std::string, double> given;
  if (!trim(args).empty()) {
    std::size_t pos = 0;
    while (pos <= args.size()) {
      const auto comma = std::min(args.find(',', pos), args.size());
      const std::string item = trim(args.substr(pos, comma - pos));
      pos = comma + 1;
      const auto eq = item.find('=');
      if (eq == std::string::npos)
        fail(term, "expected key=value, got '" + item + "' (keys of " + kind.name + ": " + key_list(kind) + ")");
      const std::string key = trim(item.substr(0, eq)), value = trim(item.substr(eq + 1));
      const auto known = std::find_if(kind.keys.begin(), kind.keys.end(), [&](const Key& k) { return key == k.name; });
      if (known == kind.keys.end())
        fail(term, "unknown key '" + key + "' for " + kind.name + " (valid keys: " + key_list(kind) + ")");
      if (given.count(key)) fail(term, "key '" + key + "' given twice");
      double v = 0.0;
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (value.empty() || ec != std::errc() || end != value.data() + value.size() || !std::isfinite(v))
        fail(term, "key '" + key + "': expected a finite number, got '" + value + "'");
      given[key] = v;
    }
  }
  for (const auto& k : kind.keys) {
    if (given.count(k.name)) continue;
    if (std::isnan(k.fallback)) fail(term, "key '" + std::string(k.name) + "' is required for " + kind.name);
    given[k.name] = k.fallback;
  }
  return given;
}

// Counts have an upper limit so that a slip (count=1e9) is an error, not minutes of building a
// profile that does not fit in memory: 10,000 mats or bumps are hundreds of km of runway;
// 100,000 roughness components resolve any band a taxi run can see.
int as_count(const std::string& term, const std::string& key, double v, int minimum, int maximum) {
  if (v != std::floor(v) || v < minimum || v > maximum)
    fail(term, "key '" + key + "': expected an integer from " + std::to_string(minimum) + " to " +
                   std::to_string(maximum) + ", got " + std::to_string(v));
  return static_cast<int>(v);
}

struct Term {
  runway::Profile profile;
  double spacing_m;
  double end_m;  // NaN: endless
  std::string file = {};  // measured: the CSV read
};

Term measured_term(const std::string& term, const std::string& file) {
  if (trim(file).empty()) fail(term, "measured needs a CSV file: measured:FILE.csv (columns x_m, z_m)");
  try {
    const cases::CsvTable t = cases::read_csv(trim(file), "given by --profile measured:");
    const int cx = t.column("x_m"), cz = t.column("z_m");
    if (cx < 0 || cz < 0)
      fail(
          term, t.file + ": needs columns x_m and z_m (has " + [&] {
            std::string h;
            for (const auto& c : t.header) h += (h.empty() ? "" : ", ") + c;
            return h;
          }() + ")");
    std::vector<double> x, z;
    for (const auto& row : t.rows) {
      x.push_back(cases::csv_number(t, row, cx));
      z.push_back(cases::csv_number(t, row, cz));
      if (x.size() > 1 && !(x.back() > x[x.size() - 2])) cases::csv_fail(t, row, cx, "x_m must increase");
    }
    if (x.size() < 2) fail(term, t.file + ": needs at least two rows");
    // The samples themselves are the profile's kinks, so any spacing reproduces it.
    const double end = x.back();
    return {runway::measured(std::move(x), std::move(z)), 0.05, end, trim(file)};
  } catch (const cases::CaseError& e) {
    fail(term, e.what());
  }
}

Term make_term(const std::string& term) {
  const auto colon = term.find(':');
  const std::string name = trim(term.substr(0, colon));
  const std::string args = colon == std::string::npos ? std::string() : term.substr(colon + 1);
  if (name == "measured") return measured_term(term, args);
  const auto kind = std::find_if(kinds().begin(), kinds().end(), [&](const Kind& k) { return name == k.name; });
  if (kind == kinds().end()) fail(term, "unknown profile kind '" + name + "' (valid kinds: " + kind_list() + ")");
  auto a = read_args(*kind, term, args);
  try {
    if (name == "repair-mat") {
      return {runway::repair_mat(a["start"], a["ramp"], a["flat"], a["height"]), 0.05,
              a["start"] + 2 * a["ramp"] + a["flat"]};
    }
    if (name == "mats") {
      const int n = as_count(term, "count", a["count"], 1, 10000);
      return {runway::repair_mats(a["start"], a["ramp"], a["flat"], a["height"], a["spacing"], n), 0.05,
              a["start"] + (n - 1) * a["spacing"] + 2 * a["ramp"] + a["flat"]};
    }
    if (name == "agard-bump") {
      return {runway::agard_bump(a["start"], a["ramp"], a["height"]), 0.05, a["start"] + a["ramp"]};
    }
    if (name == "one-minus-cosine") {
      const int n = as_count(term, "count", a["count"], 1, 10000);
      // Chord error of linear interpolation, h/2 (2π/λ)² Δx²/8, stays below 1e-5 h at λ/500.
      return {runway::one_minus_cosine(a["start"], a["wavelength"], a["height"], n), a["wavelength"] / 500.0,
              a["start"] + n * a["wavelength"]};
    }
    if (name == "step") return {runway::step(a["at"], a["height"]), 0.05, a["at"]};
    if (name == "ramp") return {runway::ramp(a["start"], a["slope"]), 0.05, kNaN};
    // roughness
    runway::RoughnessSpec r;
    r.phi0_m3_per_rad = a["phi0"];
    r.omega0_rad_per_m = a["omega0"];
    r.waviness = a["waviness"];
    r.omega_min_rad_per_m = a["omega_min"];
    r.omega_max_rad_per_m = a["omega_max"];
    r.components = as_count(term, "components", a["components"], 1, 100000);
    const double seed = a["seed"];
    if (seed != std::floor(seed) || seed < 0 || seed > 9.0e15)
      fail(term, "key 'seed': expected an integer >= 0, got " + std::to_string(seed));
    r.seed = static_cast<std::uint64_t>(seed);
    r.validate();
    // Shortest wavelength 2π/Ω_max sampled 40 times: chord error a Ω² Δx²/8 ≈ 3e-3 a.
    return {runway::random_roughness(r), 2.0 * std::numbers::pi / r.omega_max_rad_per_m / 40.0, kNaN};
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    if (msg.rfind("--profile", 0) == 0) throw;
    fail(term, msg);
  }
}

// Splits at the '+' signs that join terms; a '+' of a number's exponent (1e+3) is kept.
std::vector<std::string> split_terms(const std::string& text) {
  std::vector<std::string> terms;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size()) {
      if (text[i] != '+') continue;
      const bool exponent = i >= 2 && (text[i - 1] == 'e' || text[i - 1] == 'E') &&
                            (std::isdigit(static_cast<unsigned char>(text[i - 2])) || text[i - 2] == '.');
      if (exponent) continue;
    }
    terms.push_back(trim(text.substr(start, i - start)));
    start = i + 1;
  }
  return terms;
}

}  // namespace

ProfileSpec parse_profile_spec(const std::string& text) {
  ProfileSpec out;
  out.text = trim(text);
  if (out.text.empty()) throw std::invalid_argument("--profile: empty profile (valid kinds: " + kind_list() + ")");
  bool first = true;
  for (const std::string& term : split_terms(out.text)) {
    if (term.empty()) throw std::invalid_argument("--profile '" + out.text + "': empty term around '+'");
    const Term t = make_term(term);
    out.profile = first ? t.profile : runway::sum(out.profile, t.profile);
    out.sample_spacing_m = first ? t.spacing_m : std::min(out.sample_spacing_m, t.spacing_m);
    if (!t.file.empty()) out.files.push_back(t.file);
    out.end_m = first ? t.end_m : (std::isnan(t.end_m) || std::isnan(out.end_m) ? kNaN : std::max(out.end_m, t.end_m));
    first = false;
  }
  out.sample_spacing_m = std::clamp(out.sample_spacing_m, 1e-3, 0.05);
  return out;
}

std::string profile_spec_help() {
  std::string h =
      "Profile SPEC: TERM[+TERM...] (terms are summed), TERM = KIND[:key=value,...].\n"
      "Runway distance x in m along the direction of travel; the nose gear is at x = --start at t = 0.\n"
      "Kinds (keys with defaults):\n";
  // Appended piecewise: "literal" + std::string&& trips GCC 12's -Wrestrict.
  for (const auto& k : kinds()) {
    h += "  ";
    h += k.name;
    h += ": ";
    h += k.meaning;
    h += '\n';
    for (const auto& key : k.keys) {
      h += "      ";
      h += key.name;
      if (std::isnan(key.fallback)) {
        h += " (required)";
      } else {
        char buf[32];
        std::snprintf(buf, sizeof buf, "=%g", key.fallback);
        h += buf;
      }
      h += "  ";
      h += key.meaning;
      h += '\n';
    }
  }
  h += "  measured:FILE.csv: linear interpolation of the columns x_m, z_m (held at the end values)\n"
       "Examples: repair-mat:height=0.0381,ramp=1.2192,flat=21.336,start=5\n"
       "          mats:count=3,spacing=40   step:height=0.02,at=8\n"
       "          one-minus-cosine:wavelength=20,height=0.05 + roughness:phi0=1e-6,seed=7\n";
  return h;
}

}  // namespace taxi::solvers
