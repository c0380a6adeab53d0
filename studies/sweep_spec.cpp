// Reads a sweep specification (format: docs/sweep.md) with the case files' TOML reader, so its
// messages have the same "<file>:<line>: <key>: ..." form.
#include "studies/sweep_spec.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "cases/case.hpp"
#include "cases/toml_reader.hpp"
#include "studies/fnv1a.hpp"

namespace taxi::studies {
namespace {

namespace fs = std::filesystem;
using cases::CaseError;
using cases::detail::Sign;
using cases::detail::TomlReader;

// Profile parameters in axis order, and which kinds need them.
struct ProfileParameter {
  const char* name;
  Sign sign;
  bool integer;
};
constexpr std::array<ProfileParameter, 7> kProfileParameters{{
    {"start_m", Sign::any, false},
    {"height_m", Sign::any, false},
    {"ramp_length_m", Sign::positive, false},
    {"flat_length_m", Sign::non_negative, false},
    {"spacing_m", Sign::positive, false},
    {"count", Sign::positive, true},
    {"wavelength_m", Sign::positive, false},
}};

constexpr std::array<const char*, 5> kKindNames{"agard_bump", "repair_mat", "repair_mats", "one_minus_cosine", "step"};

// The parameters a kind needs (start_m and count have defaults).
std::vector<std::string> needed(SweepProfileKind k) {
  switch (k) {
    case SweepProfileKind::agard_bump:
      return {"start_m", "ramp_length_m", "height_m"};
    case SweepProfileKind::repair_mat:
      return {"start_m", "ramp_length_m", "flat_length_m", "height_m"};
    case SweepProfileKind::repair_mats:
      return {"start_m", "ramp_length_m", "flat_length_m", "height_m", "spacing_m", "count"};
    case SweepProfileKind::one_minus_cosine:
      return {"start_m", "wavelength_m", "height_m", "count"};
    case SweepProfileKind::step:
      return {"start_m", "height_m"};
  }
  return {};
}

std::string read_text(const fs::path& p, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) throw CaseError(p.string() + ": " + what + " not found");
  std::ifstream in(p, std::ios::binary);
  if (!in) throw CaseError(p.string() + ": cannot open " + what + ": " + std::strerror(errno));
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// The spec's fingerprint as 16 hex digits.
std::string fnv1a_hex(const std::string& s) {
  std::uint64_t h = fnv1a64(s.data(), s.size());
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<size_t>(i)] = digits[h & 0xF];
  return out;
}

class SpecReader {
 public:
  explicit SpecReader(const fs::path& path) : path_(path), r_(path.string()) {}

  SweepSpec read() {
    SweepSpec spec;
    spec.source = path_;
    spec.text = read_text(path_, "sweep spec");
    toml::table root;
    try {
      root = toml::parse(spec.text, path_.string());
    } catch (const toml::parse_error& e) {
      const auto& b = e.source().begin;
      throw CaseError(path_.string() + (b.line > 0 ? ":" + std::to_string(b.line) : "") +
                      ": TOML syntax error: " + std::string(e.description()));
    }
    r_.allow_keys(root, "", {"case", "profile", "run", "ride"});

    // [case]
    const toml::table& c = r_.table(root, "", "case");
    r_.allow_keys(c, "case", {"file", "builtin", "parameters"});
    const toml::node* file = c.get("file");
    const toml::node* builtin = c.get("builtin");
    if ((file != nullptr) == (builtin != nullptr))
      r_.fail_at(
          &c, "case",
          "give exactly one of case.file (a case file, relative to the spec) and case.builtin (a shipped case name)");
    if (file) {
      const fs::path rel(r_.as_string(*file, "case.file"));
      spec.case_path = rel.is_absolute() ? rel : path_.parent_path() / rel;
    } else {
      try {
        spec.case_path = cases::builtin_case_path(r_.as_string(*builtin, "case.builtin"));
      } catch (const CaseError& e) {
        r_.fail_at(builtin, "case.builtin", e.what());
      }
    }
    std::vector<SweepAxis> case_axes;
    if (const toml::table* p = r_.opt_table(c, "case", "parameters"))
      for (auto&& [k, v] : *p) case_axes.push_back(case_axis(std::string(k.str()), v));

    // [run]
    const toml::table& run = r_.table(root, "", "run");
    r_.allow_keys(run, "run",
                  {"speed_m_per_s", "configuration", "duration_s", "settle_s", "output_rate_hz", "relative_tolerance",
                   "absolute_tolerance", "friction", "contact_length_m", "channels", "histories"});
    const toml::node* speed = run.get("speed_m_per_s");
    if (!speed) r_.missing(run, "run", "speed_m_per_s", "a speed, a list of speeds or {from, to, count} (m/s)");
    SweepAxis speed_axis = numeric_axis("speed_m_per_s", *speed, "run.speed_m_per_s", Sign::positive, false);
    SweepAxis config_axis{"configuration", {}, {}, {}};
    for (const auto& [label, node] : labels(run.get("configuration"), "run.configuration", {"unlocked"})) {
      if (label != "locked" && label != "unlocked")
        r_.fail_at(node, "run.configuration", "expected \"locked\" or \"unlocked\", got \"" + label + "\"");
      add_label(config_axis, label, node, "run.configuration");
    }
    if (run.get("duration_s")) spec.duration_s = r_.number(run, "run", "duration_s", Sign::positive);
    spec.settle_s = r_.number_or(run, "run", "settle_s", Sign::non_negative, spec.settle_s);
    if (spec.duration_s && run.get("settle_s"))
      r_.fail_at(run.get("settle_s"), "run.settle_s", "give either run.duration_s or run.settle_s, not both");
    spec.output_rate_hz = r_.number_or(run, "run", "output_rate_hz", Sign::positive, spec.output_rate_hz);
    spec.relative_tolerance = r_.number_or(run, "run", "relative_tolerance", Sign::positive, spec.relative_tolerance);
    spec.absolute_tolerance = r_.number_or(run, "run", "absolute_tolerance", Sign::positive, spec.absolute_tolerance);
    if (auto f = r_.opt_string(run, "run", "friction")) {
      if (*f != "karnopp" && *f != "smoothed")
        r_.fail_at(run.get("friction"), "run.friction", "expected \"karnopp\" or \"smoothed\", got \"" + *f + "\"");
      spec.friction = *f;
    }
    if (const toml::node* cl = run.get("contact_length_m")) {
      if (cl->is_array())
        spec.contact_length_m = r_.as_number_list(*cl, "run.contact_length_m", Sign::non_negative);
      else
        spec.contact_length_m = {r_.as_number(*cl, "run.contact_length_m", Sign::non_negative)};
    }
    if (const toml::node* ch = run.get("channels"))
      for (const auto& [name, node] : r_.string_list(*ch, "run.channels")) spec.channels.push_back(name);
    if (const toml::node* h = run.get("histories")) {
      const auto* b = h->as_boolean();
      if (!b) r_.fail_at(h, "run.histories", "expected true or false, got " + TomlReader::describe(*h));
      spec.histories = b->get();
    }

    // [ride] (optional): the weighting and pilot station of the ride columns. The point is
    // checked against the case by sweep_channels (the case is not loaded here).
    if (const toml::table* rt = r_.opt_table(root, "", "ride")) {
      r_.allow_keys(*rt, "ride", {"weighting", "pilot_point"});
      if (auto w = r_.opt_string(*rt, "ride", "weighting")) {
        try {
          spec.ride_weighting = ride::weighting_from_string(*w);
        } catch (const std::invalid_argument&) {
          r_.fail_at(rt->get("weighting"), "ride.weighting",
                     "expected \"Wk\" (vertical), \"Wd\" (horizontal) or \"Wb\" (rail), got \"" + *w + "\"");
        }
      }
      if (auto p = r_.opt_string(*rt, "ride", "pilot_point")) {
        if (p->empty()) r_.fail_at(rt->get("pilot_point"), "ride.pilot_point", "expected a point name of the case");
        spec.ride_pilot_point = *p;
      }
    }

    // [profile]
    const toml::table& prof = r_.table(root, "", "profile");
    std::vector<std::string> allowed{"kind"};
    for (const auto& p : kProfileParameters) allowed.emplace_back(p.name);
    r_.allow_keys(prof, "profile", allowed);
    if (!prof.get("kind"))
      r_.missing(prof, "profile", "kind",
                 "a profile kind or a list of them: " + cases::detail::join({kKindNames.begin(), kKindNames.end()}));
    SweepAxis kind_axis{"profile.kind", {}, {}, {}};
    std::vector<SweepProfileKind> kinds;
    for (const auto& [label, node] : labels(prof.get("kind"), "profile.kind", {})) {
      const auto it = std::find(kKindNames.begin(), kKindNames.end(), label);
      if (it == kKindNames.end()) {
        std::string what = "unknown profile kind \"" + label + "\"";
        if (auto s = cases::detail::suggestion(label, {kKindNames.begin(), kKindNames.end()}))
          what += " (did you mean \"" + *s + "\"?)";
        r_.fail_at(node, "profile.kind",
                   what + "; expected one of " + cases::detail::join({kKindNames.begin(), kKindNames.end()}));
      }
      kinds.push_back(static_cast<SweepProfileKind>(it - kKindNames.begin()));
      add_label(kind_axis, label, node, "profile.kind");
    }
    std::vector<SweepAxis> profile_axes;
    for (const auto& p : kProfileParameters) {
      bool used = false;
      for (auto k : kinds) {
        const auto n = needed(k);
        used = used || std::find(n.begin(), n.end(), p.name) != n.end();
      }
      const toml::node* n = prof.get(p.name);
      const std::string key = std::string("profile.") + p.name;
      if (n && !used)
        r_.fail_at(n, key, "not a parameter of the profile kind(s) " + cases::detail::join(kind_axis.labels));
      if (!used) continue;
      if (!n) {
        const std::string name(p.name);
        if (name == "start_m" || name == "count") {
          // The defaults of docs/sweep.md: the first feature at 1 m, one mat (both 1).
          profile_axes.push_back(SweepAxis{key, {1.0}, {}, {}});
          continue;
        }
        for (auto k : kinds) {
          const auto nk = needed(k);
          if (std::find(nk.begin(), nk.end(), name) != nk.end())
            r_.missing(prof, "profile", p.name, std::string("a value for ") + to_string(k));
        }
      }
      profile_axes.push_back(numeric_axis(key, *n, key, p.sign, p.integer));
    }

    // Product order: case parameters slowest (consecutive cases share an aircraft), speed fastest.
    for (auto& a : case_axes) spec.axes.push_back(std::move(a));
    spec.axes.push_back(std::move(config_axis));
    spec.axes.push_back(std::move(kind_axis));
    for (auto& a : profile_axes) spec.axes.push_back(std::move(a));
    spec.axes.push_back(std::move(speed_axis));
    // A product that does not fit in 2^53 cases is a typo, not a sweep.
    double total = 1.0;
    for (const auto& a : spec.axes) total *= static_cast<double>(a.size());
    if (total > 1e12) r_.fail_at(&root, "", "the product has " + cases::detail::fmt(total) + " cases; at most 1e12");

    spec.hash = fnv1a_hex(canonical(spec) + "\ncase file:\n" + read_text(spec.case_path, "case file"));
    return spec;
  }

 private:
  // {from, to, count}: count equally spaced values, ends included.
  SweepAxis numeric_axis(const std::string& name, const toml::node& n, const std::string& key, Sign sign,
                         bool integer) {
    SweepAxis a{name, {}, {}, {}};
    if (const toml::table* t = n.as_table()) {
      r_.allow_keys(*t, key, {"from", "to", "count"});
      const double from = r_.number(*t, key, "from", Sign::any);
      const double to = r_.number(*t, key, "to", Sign::any);
      const double count = r_.number(*t, key, "count", Sign::positive);
      if (count != std::floor(count) || count > 1e7)
        r_.fail_at(t->get("count"), key + ".count",
                   "expected a whole number of values (1 to 1e7), got " + cases::detail::fmt(count));
      const auto m = static_cast<int>(count);
      for (int i = 0; i < m; ++i)
        a.values.push_back(m == 1 ? from : from + (to - from) * static_cast<double>(i) / static_cast<double>(m - 1));
      if (m > 1) a.values.back() = to;  // exactly the stated end
    } else if (n.is_array()) {
      a.values = r_.as_number_list(n, key, Sign::any);
      if (a.values.empty()) r_.fail_at(&n, key, "expected at least one value");
    } else {
      a.values = {r_.as_number(n, key, Sign::any)};
    }
    for (double v : a.values) {
      TomlReader::check_number(r_.at(&n, key), v, sign);
      if (integer && v != std::floor(v)) r_.fail_at(&n, key, "expected whole numbers, got " + cases::detail::fmt(v));
    }
    for (size_t i = 0; i < a.values.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (a.values[i] == a.values[j])
          r_.fail_at(&n, key, "value " + cases::detail::fmt(a.values[i]) + " given twice");
    return a;
  }

  // A case parameter: numbers as a numeric axis (override text the shortest round-trip
  // decimal, integers kept integral), any other TOML values as labels.
  SweepAxis case_axis(const std::string& key, const toml::node& n) {
    const std::string where = "case.parameters.\"" + key + "\"";
    if (key.empty()) r_.fail_at(&n, where, "expected a case key such as \"mass.mass_kg\"");
    const auto is_number = [](const toml::node& x) { return x.is_integer() || x.is_floating_point(); };
    const toml::array* arr = n.as_array();
    bool numeric = n.is_table() || is_number(n);
    if (arr) {
      if (arr->empty()) r_.fail_at(&n, where, "expected at least one value");
      numeric = std::all_of(arr->begin(), arr->end(), is_number);
    }
    SweepAxis a{"case:" + key, {}, {}, {}};
    if (numeric) {
      a = numeric_axis("case:" + key, n, where, Sign::any, false);
      const bool all_int =
          arr && std::all_of(arr->begin(), arr->end(), [](const toml::node& x) { return x.is_integer(); });
      for (double v : a.values)
        a.override_text.push_back(all_int || n.is_integer() ? std::to_string(static_cast<long long>(v))
                                                            : float_text(v));
      return a;
    }
    const auto add = [&](const toml::node& x) {
      std::ostringstream os;
      if (x.is_table())
        os << *x.as_table();
      else if (x.is_array())
        os << *x.as_array();
      else if (const auto* s = x.as_string())
        os << toml::value<std::string>(s->get());
      else if (const auto* b = x.as_boolean())
        os << (b->get() ? "true" : "false");
      else
        os << TomlReader::describe(x);
      a.values.push_back(static_cast<double>(a.labels.size()));
      a.labels.push_back(os.str());
      a.override_text.push_back(os.str());
    };
    if (arr)
      for (const auto& x : *arr) add(x);
    else
      add(n);
    return a;
  }

  // A TOML float that reads back to the same double (with a decimal point or exponent).
  static std::string float_text(double v) {
    std::string s = sweep_number_text(v);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
  }

  std::vector<std::pair<std::string, const toml::node*>> labels(const toml::node* n, const std::string& key,
                                                                const std::vector<std::string>& fallback) {
    std::vector<std::pair<std::string, const toml::node*>> out;
    if (!n) {
      for (const auto& f : fallback) out.emplace_back(f, nullptr);
      return out;
    }
    if (n->is_array()) {
      out = r_.string_list(*n, key);
      if (out.empty()) r_.fail_at(n, key, "expected at least one value");
      return out;
    }
    out.emplace_back(r_.as_string(*n, key), n);
    return out;
  }

  void add_label(SweepAxis& a, const std::string& label, const toml::node* n, const std::string& key) {
    if (std::find(a.labels.begin(), a.labels.end(), label) != a.labels.end())
      r_.fail_at(n, key, "\"" + label + "\" given twice");
    a.values.push_back(static_cast<double>(a.labels.size()));
    a.labels.push_back(label);
  }

  static std::string canonical(const SweepSpec& s) {
    std::ostringstream os;
    os << "taxi-sweep 1\n";
    for (const auto& a : s.axes) {
      os << "axis " << a.name << ":";
      for (size_t i = 0; i < a.size(); ++i)
        os << " " << sweep_number_text(a.values[i]) << (a.labels.empty() ? "" : "=" + a.labels[i])
           << (a.override_text.empty() ? "" : "=" + a.override_text[i]);
      os << "\n";
    }
    os << "duration_s " << (s.duration_s ? sweep_number_text(*s.duration_s) : "auto") << "\nsettle_s "
       << sweep_number_text(s.settle_s) << "\noutput_rate_hz " << sweep_number_text(s.output_rate_hz) << "\nrtol "
       << sweep_number_text(s.relative_tolerance) << "\natol " << sweep_number_text(s.absolute_tolerance)
       << "\nfriction " << s.friction << "\ncontact";
    for (double c : s.contact_length_m) os << " " << sweep_number_text(c);
    os << "\nchannels";
    for (const auto& c : s.channels) os << " " << c;
    // The ride settings are always part of the hash (a journal or file of another weighting or
    // pilot station holds other ride columns), which also refuses files of a taxi before them.
    os << "\nhistories " << s.histories << "\ncase " << s.case_path.filename().string() << "\nride "
       << ride::to_string(s.ride_weighting) << " pilot " << s.ride_pilot_point << "\n";
    return os.str();
  }

  fs::path path_;
  TomlReader r_;
};

}  // namespace

const char* to_string(SweepProfileKind k) { return kKindNames[static_cast<size_t>(k)]; }

std::string sweep_number_text(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

std::int64_t SweepSpec::case_count() const {
  std::int64_t n = 1;
  for (const auto& a : axes) n *= static_cast<std::int64_t>(a.size());
  return n;
}

std::vector<std::string> SweepSpec::parameter_names() const {
  std::vector<std::string> out;
  for (const auto& a : axes) out.push_back(a.is_case_parameter() ? a.name.substr(5) : a.name);
  return out;
}

SweepPoint SweepSpec::point(std::int64_t index) const {
  if (index < 0 || index >= case_count())
    throw std::out_of_range("sweep case index " + std::to_string(index) + " outside 0.." +
                            std::to_string(case_count() - 1));
  SweepPoint p;
  p.index = index;
  p.values.resize(axes.size());
  std::vector<std::size_t> digit(axes.size());
  std::int64_t rest = index;
  for (std::size_t a = axes.size(); a-- > 0;) {
    const auto n = static_cast<std::int64_t>(axes[a].size());
    digit[a] = static_cast<std::size_t>(rest % n);
    rest /= n;
  }
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const SweepAxis& ax = axes[a];
    const double v = ax.values[digit[a]];
    p.values[a] = v;
    if (ax.is_case_parameter()) {
      p.case_variant = p.case_variant * static_cast<std::int64_t>(ax.size()) + static_cast<std::int64_t>(digit[a]);
      p.overrides.push_back(ax.name.substr(5) + " = " + ax.override_text[digit[a]]);
    } else if (ax.name == "configuration") {
      p.configuration =
          ax.labels[digit[a]] == "locked" ? solvers::Configuration::locked : solvers::Configuration::unlocked;
    } else if (ax.name == "profile.kind") {
      const auto it = std::find(kKindNames.begin(), kKindNames.end(), ax.labels[digit[a]]);
      p.kind = static_cast<SweepProfileKind>(it - kKindNames.begin());
    } else if (ax.name == "speed_m_per_s") {
      p.speed_m_per_s = v;
    } else if (ax.name == "profile.start_m") {
      p.start_m = v;
    } else if (ax.name == "profile.height_m") {
      p.height_m = v;
    } else if (ax.name == "profile.ramp_length_m") {
      p.ramp_length_m = v;
    } else if (ax.name == "profile.flat_length_m") {
      p.flat_length_m = v;
    } else if (ax.name == "profile.spacing_m") {
      p.spacing_m = v;
    } else if (ax.name == "profile.count") {
      p.count = static_cast<int>(v);
    } else if (ax.name == "profile.wavelength_m") {
      p.wavelength_m = v;
    }
  }
  return p;
}

runway::Profile sweep_profile(const SweepPoint& p) {
  switch (p.kind) {
    case SweepProfileKind::agard_bump:
      return runway::agard_bump(p.start_m, p.ramp_length_m, p.height_m);
    case SweepProfileKind::repair_mat:
      return runway::repair_mat(p.start_m, p.ramp_length_m, p.flat_length_m, p.height_m);
    case SweepProfileKind::repair_mats:
      return runway::repair_mats(p.start_m, p.ramp_length_m, p.flat_length_m, p.height_m, p.spacing_m, p.count);
    case SweepProfileKind::one_minus_cosine:
      return runway::one_minus_cosine(p.start_m, p.wavelength_m, p.height_m, p.count);
    case SweepProfileKind::step:
      return runway::step(p.start_m, p.height_m);
  }
  throw std::invalid_argument("unknown profile kind");
}

SweepSpec load_sweep_spec(const std::filesystem::path& path) { return SpecReader(path).read(); }

}  // namespace taxi::studies
