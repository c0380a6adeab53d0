// Reads a GVT map (docs/gvt-import.md) with toml++.
#include "cases/gvt_map.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "cases/case.hpp"
#include "modal/point_name.hpp"

namespace taxi::cases {
namespace {

class MapReader {
 public:
  explicit MapReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
    std::string s = file_;
    if (n && n->source().begin.line > 0) {
      s += ':';
      s += std::to_string(n->source().begin.line);
    }
    throw CaseError(s + ": " + (key.empty() ? "" : key + ": ") + what);
  }
  std::string where(const toml::node* n, const std::string& key) const {
    std::string s = file_;
    if (n && n->source().begin.line > 0) {
      s += ':';
      s += std::to_string(n->source().begin.line);
    }
    return s + ": " + key;
  }

  static std::string describe(const toml::node& n) {
    if (const auto* s = n.as_string()) return "the string \"" + s->get() + "\"";
    if (const auto* i = n.as_integer()) return std::to_string(i->get());
    if (const auto* f = n.as_floating_point()) {
      std::ostringstream os;
      os << f->get();
      return os.str();
    }
    if (n.is_boolean()) return n.as_boolean()->get() ? "true" : "false";
    if (n.is_table()) return "a table";
    if (n.is_array()) return "an array";
    return "a value";
  }

  void allow(const toml::table& t, const std::string& path, const std::vector<std::string>& keys) const {
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
      std::string list;
      for (const auto& a : keys) list += (list.empty() ? "" : ", ") + a;
      fail(&v, path.empty() ? key : path + "." + key,
           "unknown key; allowed keys" + (path.empty() ? std::string(" at the top level") : " in " + path) + ": " +
               list);
    }
  }

  std::string string(const toml::table& t, const std::string& path, const std::string& key, bool required) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(&t, path + "." + key, "missing required key, expected a string");
      return {};
    }
    if (!n->is_string()) fail(n, path + "." + key, "expected a string, got " + describe(*n));
    return n->as_string()->get();
  }
  double number(const toml::node& n, const std::string& key) const {
    double v = 0.0;
    if (const auto* i = n.as_integer())
      v = static_cast<double>(i->get());
    else if (const auto* f = n.as_floating_point())
      v = f->get();
    else
      fail(&n, key, "expected a number, got " + describe(n));
    if (!std::isfinite(v)) fail(&n, key, "expected a finite number, got " + describe(n));
    return v;
  }
  int integer(const toml::table& t, const std::string& path, const std::string& key, bool required,
              int fallback) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(&t, path + "." + key, "missing required key, expected an integer");
      return fallback;
    }
    const auto* i = n->as_integer();
    if (!i || i->get() < -2147483647 || i->get() > 2147483647)
      fail(n, path + "." + key, "expected an integer, got " + describe(*n));
    return static_cast<int>(i->get());
  }
  int direction(const toml::table& t, const std::string& path, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) fail(&t, path + "." + key, "missing required key, expected a direction such as \"+Z\"");
    try {
      if (const auto* i = n->as_integer()) return modal::uff::parse_direction(std::to_string(i->get()));
      if (const auto* s = n->as_string()) return modal::uff::parse_direction(s->get());
    } catch (const std::invalid_argument& e) {
      fail(n, path + "." + key, e.what());
    }
    fail(n, path + "." + key, "expected a direction such as \"+Z\" or a UFF code -6..6, got " + describe(*n));
  }
  bool boolean(const toml::table& t, const std::string& path, const std::string& key, bool fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(n, path + "." + key, "expected true or false, got " + describe(*n));
    return n->as_boolean()->get();
  }
  const toml::array* tables(const toml::table& root, const std::string& key) const {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables())
      fail(n, key, "expected an array of tables [[" + key + "]], got " + describe(*n));
    return a;
  }

 private:
  std::string file_;
};

std::string indexed(const std::string& k, size_t i) { return k + "[" + std::to_string(i + 1) + "]"; }

// What a map that is not TOML looks like, from its extension or its first line ("" when it looks
// like TOML with a syntax error).
std::string other_format(const std::filesystem::path& path, const std::string& text) {
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".json") return "JSON (extension .json)";
  if (ext == ".csv") return "CSV (extension .csv)";
  if (ext == ".yaml" || ext == ".yml") return "YAML (extension " + ext + ")";
  if (ext == ".xml") return "XML (extension .xml)";
  if (ext == ".uff" || ext == ".unv") return "a UFF file (extension " + ext + "); give it with --uff";
  const auto b = text.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = text.find('\n', b);
  const std::string first = text.substr(b, e == std::string::npos ? std::string::npos : e - b);
  const auto next = first.find_first_not_of(" \t[", 1);
  if (first[0] == '{' || (first[0] == '[' && next != std::string::npos && (first[next] == '{' || first[next] == '"')))
    return "JSON";
  if (first[0] == '<') return "XML";
  if (first.rfind("-1", 0) == 0) return "a UFF file; give it with --uff";
  if (first.find('=') == std::string::npos && first[0] != '[' && first[0] != '#') {
    if (first.find(',') != std::string::npos || first.find(';') != std::string::npos) return "CSV";
    if (first.find(':') != std::string::npos || first.rfind("---", 0) == 0) return "YAML";
  }
  return {};
}

}  // namespace

GvtMap load_gvt_map(const std::filesystem::path& path) {
  GvtMap m;
  m.file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(m.file + ": map file not found or unreadable");
  std::ostringstream text;
  text << in.rdbuf();
  toml::table root;
  try {
    root = toml::parse(text.str(), m.file);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    const std::string where = m.file + (b.line > 0 ? ":" + std::to_string(b.line) : "");
    const std::string other = other_format(path, text.str());
    if (!other.empty())
      throw CaseError(where + ": the GVT map must be TOML (docs/gvt-import.md); this looks like " + other +
                      " (TOML reads: " + std::string(e.description()) + ")");
    throw CaseError(where + ": TOML syntax error: " + std::string(e.description()));
  }
  const MapReader r(m.file);
  r.allow(root, "", {"point", "mode", "suspension", "options", "channel", "test", "measured"});

  if (const toml::array* a = r.tables(root, "point"))
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::table& t = *a->get(i)->as_table();
      const std::string p = indexed("point", i);
      r.allow(t, p, {"name", "node", "direction", "role", "x_m", "y_m", "z_m"});
      modal::GvtPointMap pm;
      pm.point = r.string(t, p, "name", true);
      if (!modal::is_valid_point_name(pm.point))
        r.fail(t.get("name"), p + ".name",
               "expected " + std::string(modal::kPointNameRule) + ", got \"" + pm.point + "\"");
      pm.node = r.integer(t, p, "node", true, 0);
      pm.direction = r.direction(t, p, "direction");
      const std::string role = r.string(t, p, "role", false);
      if (role == "gear")
        pm.role = modal::PointRole::gear;
      else if (role.empty() || role == "response")
        pm.role = modal::PointRole::response;
      else
        r.fail(t.get("role"), p + ".role", "expected \"gear\" or \"response\", got \"" + role + "\"");
      const int nxyz = (t.contains("x_m") ? 1 : 0) + (t.contains("y_m") ? 1 : 0) + (t.contains("z_m") ? 1 : 0);
      if (nxyz != 0 && nxyz != 3) r.fail(&t, p, "give all of x_m, y_m, z_m or none");
      if (nxyz == 3) {
        pm.has_xyz = true;
        pm.x_m = r.number(*t.get("x_m"), p + ".x_m");
        pm.y_m = r.number(*t.get("y_m"), p + ".y_m");
        pm.z_m = r.number(*t.get("z_m"), p + ".z_m");
      }
      pm.where = r.where(&t, p);
      for (const auto& q : m.modal.points) {
        if (q.point == pm.point) r.fail(t.get("name"), p + ".name", "point \"" + pm.point + "\" listed twice");
        if (q.node == pm.node && q.direction == pm.direction)
          r.fail(t.get("node"), p + ".node",
                 "node " + std::to_string(pm.node) + " " + modal::uff::direction_name(pm.direction) +
                     " is already point \"" + q.point + "\"");
      }
      m.modal.points.push_back(std::move(pm));
    }

  if (const toml::array* a = r.tables(root, "mode"))
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::table& t = *a->get(i)->as_table();
      const std::string p = indexed("mode", i);
      r.allow(t, p, {"number", "name", "description", "symmetry"});
      modal::GvtModeMap mm;
      mm.number = r.integer(t, p, "number", true, 0);
      mm.name = r.string(t, p, "name", true);
      if (mm.name.empty() || mm.name.find(',') != std::string::npos)
        r.fail(t.get("name"), p + ".name", "expected a mode name without ',', got \"" + mm.name + "\"");
      mm.description = r.string(t, p, "description", false);
      mm.symmetry = r.string(t, p, "symmetry", false);
      if (mm.symmetry != "" && mm.symmetry != "S" && mm.symmetry != "A")
        r.fail(t.get("symmetry"), p + ".symmetry", "expected \"S\", \"A\" or empty, got \"" + mm.symmetry + "\"");
      mm.where = r.where(&t, p);
      for (const auto& q : m.modal.modes)
        if (q.number == mm.number || q.name == mm.name)
          r.fail(&t, p, "mode " + std::to_string(mm.number) + " / \"" + mm.name + "\" listed twice");
      m.modal.modes.push_back(std::move(mm));
    }

  if (const toml::node* n = root.get("suspension")) {
    const toml::table* t = n->as_table();
    if (!t) r.fail(n, "suspension", "expected a table");
    r.allow(*t, "suspension", {"stiffness_n_per_m"});
    const toml::node* k = t->get("stiffness_n_per_m");
    if (!k || !k->is_table())
      r.fail(k ? k : n, "suspension.stiffness_n_per_m", "expected an inline table { point = N/m, ... }");
    for (auto&& [key, v] : *k->as_table()) {
      const std::string name(key.str());
      const double s = r.number(v, "suspension.stiffness_n_per_m." + name);
      if (!(s > 0.0)) r.fail(&v, "suspension.stiffness_n_per_m." + name, "expected a positive stiffness in N/m");
      if (std::none_of(m.modal.points.begin(), m.modal.points.end(),
                       [&](const modal::GvtPointMap& q) { return q.point == name; }))
        r.fail(&v, "suspension.stiffness_n_per_m." + name, "no [[point]] named \"" + name + "\"");
      m.modal.suspension_N_per_m.emplace_back(name, s);
    }
    // In point order, as the case loader keeps them.
    std::vector<std::pair<std::string, double>> sorted;
    for (const auto& q : m.modal.points)
      for (const auto& e : m.modal.suspension_N_per_m)
        if (e.first == q.point) sorted.push_back(e);
    m.modal.suspension_N_per_m = std::move(sorted);
  }

  if (const toml::node* n = root.get("options")) {
    const toml::table* t = n->as_table();
    if (!t) r.fail(n, "options", "expected a table");
    r.allow(*t, "options", {"unit_modal_mass", "load_case"});
    m.modal.unit_modal_mass = r.boolean(*t, "options", "unit_modal_mass", false);
    m.modal.load_case = r.integer(*t, "options", "load_case", false, 0);
  }

  if (const toml::node* n = root.get("measured")) {
    const toml::table* t = n->as_table();
    if (!t) r.fail(n, "measured", "expected a table");
    r.allow(*t, "measured", {"aircraft", "description"});
    m.aircraft = r.string(*t, "measured", "aircraft", false);
    m.description = r.string(*t, "measured", "description", false);
  }

  if (const toml::array* a = r.tables(root, "channel"))
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::table& t = *a->get(i)->as_table();
      const std::string p = indexed("channel", i);
      r.allow(t, p, {"node", "direction", "channel"});
      GvtChannelMap c;
      c.node = r.integer(t, p, "node", true, 0);
      c.direction = r.direction(t, p, "direction");
      c.channel = r.string(t, p, "channel", true);
      const auto dot = c.channel.rfind('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == c.channel.size())
        r.fail(t.get("channel"), p + ".channel", "expected \"<point>.<quantity>\", got \"" + c.channel + "\"");
      c.where = r.where(&t, p);
      for (const auto& q : m.channels)
        if ((q.node == c.node && q.direction == c.direction) || q.channel == c.channel)
          r.fail(&t, p,
                 "node " + std::to_string(c.node) + " " + modal::uff::direction_name(c.direction) + " or channel \"" +
                     c.channel + "\" mapped twice");
      m.channels.push_back(std::move(c));
    }

  if (const toml::array* a = r.tables(root, "test"))
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::table& t = *a->get(i)->as_table();
      const std::string p = indexed("test", i);
      r.allow(t, p,
              {"id", "configuration", "description", "driven_gears", "shaker_phase_deg", "shaker_amplitude_m",
               "reference", "load_case"});
      GvtTestMap tm;
      tm.id = r.string(t, p, "id", true);
      tm.configuration = t.contains("configuration") ? r.string(t, p, "configuration", true) : "unlocked";
      if (tm.configuration != "locked" && tm.configuration != "unlocked")
        r.fail(t.get("configuration"), p + ".configuration",
               "expected \"locked\" or \"unlocked\", got \"" + tm.configuration + "\"");
      tm.description = r.string(t, p, "description", false);
      const toml::node* g = t.get("driven_gears");
      if (!g || !g->is_array() || g->as_array()->empty())
        r.fail(g ? g : &t, p + ".driven_gears", "expected a non-empty array of gear point names");
      for (const auto& e : *g->as_array()) {
        if (!e.is_string()) r.fail(&e, p + ".driven_gears", "expected a string, got " + MapReader::describe(e));
        tm.driven_gears.push_back(e.as_string()->get());
      }
      if (const toml::node* ph = t.get("shaker_phase_deg")) {
        if (!ph->is_array()) r.fail(ph, p + ".shaker_phase_deg", "expected an array of numbers");
        for (const auto& e : *ph->as_array()) tm.shaker_phase_deg.push_back(r.number(e, p + ".shaker_phase_deg"));
        if (tm.shaker_phase_deg.size() != tm.driven_gears.size())
          r.fail(ph, p + ".shaker_phase_deg",
                 "expected one phase per driven gear (" + std::to_string(tm.driven_gears.size()) + ")");
      } else {
        tm.shaker_phase_deg.assign(tm.driven_gears.size(), 0.0);
      }
      const toml::node* amp = t.get("shaker_amplitude_m");
      if (!amp) r.fail(&t, p + ".shaker_amplitude_m", "missing required key, expected a positive length in m");
      tm.shaker_amplitude_m = r.number(*amp, p + ".shaker_amplitude_m");
      if (!(tm.shaker_amplitude_m > 0.0)) r.fail(amp, p + ".shaker_amplitude_m", "expected a positive length in m");
      if (const toml::node* ref = t.get("reference")) {
        const toml::table* rt = ref->as_table();
        if (!rt) r.fail(ref, p + ".reference", "expected { node = N, direction = \"+Z\" }");
        r.allow(*rt, p + ".reference", {"node", "direction"});
        tm.has_reference = true;
        tm.reference_node = r.integer(*rt, p + ".reference", "node", true, 0);
        tm.reference_direction = r.direction(*rt, p + ".reference", "direction");
      }
      tm.load_case = r.integer(t, p, "load_case", false, 0);
      tm.where = r.where(&t, p);
      for (const auto& q : m.tests)
        if (q.id == tm.id) r.fail(t.get("id"), p + ".id", "test id \"" + tm.id + "\" used twice");
      m.tests.push_back(std::move(tm));
    }
  return m;
}

}  // namespace taxi::cases
