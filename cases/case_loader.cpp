// Reads a TOML case file (format: cases/README.md) into a Case. Every problem becomes a
// CaseError "<file>:<line>: <key path>: <what was expected, what was found>".
#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include <toml++/toml.h>

#include "cases/case.hpp"
#include "cases/case_document_internal.hpp"
#include "cases/csv_table.hpp"
#include "cases/gear_section.hpp"
#include "cases/shaker_history_csv.hpp"
#include "cases/toml_reader.hpp"
#include "modal/point_name.hpp"

namespace taxi::cases {
namespace {

namespace fs = std::filesystem;

using namespace detail;  // NOLINT: the reader helpers are this file's vocabulary

// ---------------------------------------------------------------------------------------------
// CSV helpers.

// Checks that the header of a CSV table holds exactly the required columns (any order).
void require_columns(const CsvTable& csv, const std::vector<std::string>& required) {
  const CsvRow header_row{csv.header_line, {}};
  for (const auto& h : csv.header)
    if (std::find(required.begin(), required.end(), h) == required.end()) {
      std::string what = "unknown column '" + h + "'";
      if (auto s = suggestion(h, required)) what += " (did you mean '" + *s + "'?)";
      csv_fail(csv, header_row, -1, what + "; expected the columns " + join(required));
    }
  for (const auto& r : required)
    if (csv.column(r) < 0)
      csv_fail(csv, header_row, -1, "missing column '" + r + "'; expected the columns " + join(required));
}

Where csv_where(const CsvTable& csv, const CsvRow& row, const std::string& column) {
  return Where{csv.file, static_cast<std::uint32_t>(row.line), "column " + column};
}

double csv_checked(const CsvTable& csv, const CsvRow& row, const std::string& column, Sign sign) {
  const int c = csv.column(column);
  const double v = csv_number(csv, row, c);
  TomlReader::check_number(csv_where(csv, row, column), v, sign);
  return v;
}

// ---------------------------------------------------------------------------------------------
// The sections.

template <class T>
struct Sourced {
  T value;
  Where where;  // of the record's name
};

class CaseLoader {
 public:
  explicit CaseLoader(const fs::path& path, std::vector<std::string> overrides = {})
      : path_(path), r_(path.string()), overrides_(std::move(overrides)) {}

  Case load() {
    toml::table root = parse();
    for (const auto& o : overrides_) apply_override(root, o);
    r_.allow_keys(
        root, "",
        {"case", "modes", "points", "mode_shapes", "suspension", "mass", "gear", "outputs", "shaker", "extra_mode"});

    const toml::table& case_tbl = r_.table(root, "", "case");
    r_.allow_keys(case_tbl, "case", {"name", "description"});
    std::string name = r_.string(case_tbl, "case", "name");
    std::string description = r_.opt_string(case_tbl, "case", "description").value_or("");

    read_modes(r_.table(root, "", "modes"));
    read_points(r_.table(root, "", "points"));
    read_mode_shapes(r_.table(root, "", "mode_shapes"));
    if (const toml::node* x = root.get("extra_mode")) read_extra_modes(*x);
    if (const toml::table* s = r_.opt_table(root, "", "suspension")) read_suspension(*s);
    const MassProperties mass = read_mass(r_.table(root, "", "mass"));
    std::vector<gear::Gear> gears = read_gears(root);
    std::vector<std::string> channels;
    if (const toml::table* o = r_.opt_table(root, "", "outputs")) channels = read_outputs(*o);

    std::optional<ShakerSpec> shaker;
    if (const toml::table* sh = r_.opt_table(root, "", "shaker")) shaker = read_shaker(*sh, gears);

    modal::ModalModel model = build_model();
    std::vector<fs::path> files = {path_};
    files.insert(files.end(), files_.begin(), files_.end());
    return Case{path_, std::move(name),     std::move(description), std::move(model), std::move(gears),
                mass,  std::move(channels), std::move(shaker),      std::move(files)};
  }

 private:
  // --- file and syntax --------------------------------------------------------------------------
  toml::table parse() {
    if (given_root_) return std::move(*given_root_);  // CaseDocument::load: parsed and edited
    const std::string file = path_.string();
    std::error_code ec;
    if (!fs::exists(path_, ec)) throw CaseError(file + ": case file not found");
    if (fs::is_directory(path_, ec)) throw CaseError(file + ": is a directory, expected a TOML case file");
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw CaseError(file + ": cannot open case file for reading: " + std::strerror(errno));
    std::ostringstream content;
    content << in.rdbuf();
    if (in.bad()) throw CaseError(file + ": read error: " + std::strerror(errno));
    try {
      return toml::parse(content.str(), file);
    } catch (const toml::parse_error& e) {
      const auto& b = e.source().begin;
      std::string msg = file;
      if (b.line > 0) msg += ":" + std::to_string(b.line);
      msg += ": TOML syntax error";
      if (b.column > 0) msg += " at column " + std::to_string(b.column);
      throw CaseError(msg + ": " + std::string(e.description()));
    }
  }

  // --- overrides ("key = value", applied to the parsed file before validation) ----------------
  // key: dotted path of an existing key; an array element is selected by a 1-based index in
  // brackets, as in the loader's messages (gear[2].strut.gas.p0_pa). value: a TOML value. The
  // override replaces the node, so the loader then checks it like any value of the file.
  [[noreturn]] void override_fail(const std::string& text, const std::string& what) const {
    throw CaseError(r_.file() + ": override '" + text + "': " + what);
  }

  void apply_override(toml::table& root, const std::string& text) {
    const auto eq = text.find('=');
    if (eq == std::string::npos) override_fail(text, "expected \"key = value\"");
    const auto trim = [](const std::string& s) {
      const auto b = s.find_first_not_of(" \t");
      const auto e = s.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    };
    const std::string key = trim(text.substr(0, eq)), value_text = trim(text.substr(eq + 1));
    if (key.empty()) override_fail(text, "empty key before '='");
    if (value_text.empty()) override_fail(text, "empty value after '='");
    toml::table parsed;
    try {
      parsed = toml::parse(std::string_view("value = " + value_text), std::string_view("override"));
    } catch (const toml::parse_error& e) {
      override_fail(text, "the value is not a TOML value: " + std::string(e.description()));
    }

    // Walk the path: segments "name" or "name[i]".
    toml::node* node = &root;
    std::string where;  // the path walked so far, for messages
    size_t pos = 0;
    toml::table* parent_table = nullptr;
    std::string parent_key;
    toml::array* parent_array = nullptr;
    size_t parent_index = 0;
    while (pos <= key.size()) {
      const auto dot = key.find('.', pos);
      std::string seg = key.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
      pos = dot == std::string::npos ? key.size() + 1 : dot + 1;
      std::optional<size_t> index;
      if (const auto br = seg.find('['); br != std::string::npos) {
        const std::string inner = seg.substr(br + 1, seg.size() - br - 2);
        size_t i = 0;
        const auto res = std::from_chars(inner.data(), inner.data() + inner.size(), i);
        if (seg.back() != ']' || inner.empty() || res.ec != std::errc() || res.ptr != inner.data() + inner.size() ||
            i == 0)
          override_fail(text, "bad element '" + seg + "'; expected name[i] with a 1-based index i");
        index = i;
        seg = seg.substr(0, br);
      }
      if (seg.empty()) override_fail(text, "empty name in the key '" + key + "'");
      toml::table* t = node->as_table();
      if (!t)
        override_fail(text, (where.empty() ? std::string("the top level") : where) +
                                " is not a table, so it has no key '" + seg + "'");
      toml::node* next = t->get(seg);
      if (!next) {
        std::vector<std::string> keys;
        for (auto&& [k, v] : *t) keys.emplace_back(k.str());
        std::string what = "no key '" + seg + "' in " + (where.empty() ? std::string("the top level") : where);
        if (auto s = suggestion(seg, keys)) what += " (did you mean '" + *s + "'?)";
        override_fail(text, what + "; keys there: " + (keys.empty() ? "(none)" : join(keys)) +
                                ". An override can only change a key the case file has");
      }
      where = child(where, seg);
      parent_table = t;
      parent_key = seg;
      parent_array = nullptr;
      node = next;
      if (index) {
        toml::array* a = next->as_array();
        if (!a) override_fail(text, where + " is not an array, so it has no element [" + std::to_string(*index) + "]");
        if (*index > a->size())
          override_fail(
              text, where + " has " + std::to_string(a->size()) + " element(s), got [" + std::to_string(*index) + "]");
        parent_array = a;
        parent_index = *index - 1;
        node = a->get(parent_index);
        where = indexed(where, parent_index);
      } else if (next->is_array_of_tables() && pos <= key.size()) {
        override_fail(text, where + " is an array of tables; select an element, e.g. " + where + "[1]");
      }
    }
    const toml::node* value = parsed.get("value");
    if (parent_array) {
      parent_array->replace(parent_array->cbegin() + static_cast<std::ptrdiff_t>(parent_index), *value);
    } else if (parent_table) {
      parent_table->insert_or_assign(parent_key, *value);
    }
    (void)node;
  }

  fs::path resolve(const std::string& rel) const {
    const fs::path p(rel);
    return p.is_absolute() ? p : path_.parent_path() / p;
  }

  // Reads <section>.file as a CSV table, naming the key in file-level errors.
  CsvTable read_section_csv(const toml::table& t, const std::string& section) {
    const std::string key = child(section, "file");
    const std::string rel = r_.string(t, section, "file");
    const Where w = r_.at(t.get("file"), key);
    files_.push_back(resolve(rel));
    CsvTable csv =
        read_csv(files_.back(), "given by " + key + " at " + w.file + (w.line > 0 ? ":" + std::to_string(w.line) : ""));
    if (csv.rows.empty())
      fail(Where{csv.file, static_cast<std::uint32_t>(csv.header_line), ""}, "no data rows after the header");
    return csv;
  }

  // Array of inline tables (<section>.table).
  const toml::array& inline_rows(const toml::table& t, const std::string& section) {
    const std::string key = child(section, "table");
    const toml::node* n = t.get("table");
    const toml::array* a = n->as_array();
    if (a && a->empty()) r_.fail_at(n, key, "expected at least one entry");
    if (!a || !a->is_array_of_tables())
      r_.fail_at(n, key, "expected an array of inline tables, got " + TomlReader::describe(*n));
    return *a;
  }

  // --- [modes] -------------------------------------------------------------------------------
  void read_modes(const toml::table& t) {
    r_.allow_keys(t, "modes", {"file", "table", "use", "symmetry"});
    if (r_.file_or_inline(t, "modes", "table")) {
      const CsvTable csv = read_section_csv(t, "modes");
      require_columns(csv, {"mode", "description", "symmetry", "freq_hz", "gen_mass_kg", "damping_pct_crit"});
      for (const auto& row : csv.rows) {
        modal::Mode m;
        m.name = row.cells[static_cast<size_t>(csv.column("mode"))];
        m.description = row.cells[static_cast<size_t>(csv.column("description"))];
        m.symmetry = row.cells[static_cast<size_t>(csv.column("symmetry"))];
        m.freq_hz = csv_checked(csv, row, "freq_hz", Sign::non_negative);
        m.gen_mass_kg = csv_checked(csv, row, "gen_mass_kg", Sign::positive);
        m.damping_ratio = percent(csv_checked(csv, row, "damping_pct_crit", Sign::non_negative),
                                  csv_where(csv, row, "damping_pct_crit"));
        add_mode(std::move(m), csv_where(csv, row, "mode"), csv_where(csv, row, "symmetry"));
      }
    } else {
      const toml::array& a = inline_rows(t, "modes");
      for (size_t i = 0; i < a.size(); ++i) {
        const toml::table& e = *a.get(i)->as_table();
        const std::string p = indexed("modes.table", i);
        r_.allow_keys(e, p, {"name", "description", "symmetry", "freq_hz", "gen_mass_kg", "damping_pct_crit"});
        modal::Mode m;
        m.name = r_.string(e, p, "name");
        m.description = r_.opt_string(e, p, "description").value_or("");
        m.symmetry = r_.opt_string(e, p, "symmetry").value_or("");
        m.freq_hz = r_.number(e, p, "freq_hz", Sign::non_negative);
        m.gen_mass_kg = r_.number(e, p, "gen_mass_kg", Sign::positive);
        m.damping_ratio = percent(r_.number(e, p, "damping_pct_crit", Sign::non_negative),
                                  r_.at(e.get("damping_pct_crit"), child(p, "damping_pct_crit")));
        const toml::node* sym = e.get("symmetry");
        add_mode(std::move(m), r_.at(e.get("name"), child(p, "name")), r_.at(sym ? sym : &e, child(p, "symmetry")));
      }
    }
    read_mode_selection(t);
  }

  // Percent of critical damping as a fraction; 100 % or more is not a modal damping.
  static double percent(double pct, const Where& where) {
    if (!(pct < 100.0)) fail(where, "expected a damping in percent of critical, 0 <= value < 100, got " + fmt(pct));
    return pct / 100.0;
  }

  void add_mode(modal::Mode m, const Where& where, const Where& sym_where) {
    if (m.name.empty()) fail(where, "expected a mode name, got an empty one");
    if (m.symmetry != "S" && m.symmetry != "A" && !m.symmetry.empty())
      fail(sym_where, "expected \"S\", \"A\" or empty, got \"" + m.symmetry + "\"");
    for (const auto& prev : modes_)
      if (prev.value.name == m.name)
        fail(where, "duplicate mode name '" + m.name + "' (first at " + short_where(prev.where) + ")");
    modes_.push_back({std::move(m), where});
  }

  [[nodiscard]] std::vector<std::string> mode_names() const {
    std::vector<std::string> names;
    for (const auto& m : modes_) names.push_back(m.value.name);
    return names;
  }
  [[nodiscard]] int mode_index(const std::string& name) const {
    for (size_t i = 0; i < modes_.size(); ++i)
      if (modes_[i].value.name == name) return static_cast<int>(i);
    return -1;
  }

  void read_mode_selection(const toml::table& t) {
    const toml::node* use = t.get("use");
    const toml::node* sym = t.get("symmetry");
    if (use && sym) r_.fail_at(sym, "modes.symmetry", "give either modes.use or modes.symmetry, not both");
    if (use) {
      std::vector<bool> keep(modes_.size(), false);
      for (const auto& [nm, node] : r_.string_list(*use, "modes.use")) {
        const int i = mode_index(nm);
        if (i < 0)
          r_.fail_at(node, "modes.use", "unknown mode '" + nm + "'; modes of the mode table: " + join(mode_names()));
        if (keep[static_cast<size_t>(i)]) r_.fail_at(node, "modes.use", "mode '" + nm + "' listed twice");
        keep[static_cast<size_t>(i)] = true;
      }
      selection_.emplace();
      for (size_t i = 0; i < modes_.size(); ++i)
        if (keep[i]) selection_->push_back(modes_[i].value.name);
      selection_where_ = r_.at(use, "modes.use");
    } else if (sym) {
      const std::string s = r_.as_string(*sym, "modes.symmetry");
      if (s != "S" && s != "A") r_.fail_at(sym, "modes.symmetry", "expected \"S\" or \"A\", got \"" + s + "\"");
      selection_.emplace();
      for (const auto& m : modes_)
        if (m.value.symmetry == s) selection_->push_back(m.value.name);
      if (selection_->empty())
        r_.fail_at(sym, "modes.symmetry", "no mode of the mode table has symmetry \"" + s + "\"");
      selection_where_ = r_.at(sym, "modes.symmetry");
    }
  }

  // --- [points] ------------------------------------------------------------------------------
  void read_points(const toml::table& t) {
    r_.allow_keys(t, "points", {"file", "table"});
    if (r_.file_or_inline(t, "points", "table")) {
      const CsvTable csv = read_section_csv(t, "points");
      require_columns(csv, {"point", "x_m", "y_m", "z_m", "role"});
      for (const auto& row : csv.rows) {
        modal::Point p;
        p.name = row.cells[static_cast<size_t>(csv.column("point"))];
        p.x_m = csv_checked(csv, row, "x_m", Sign::any);
        p.y_m = csv_checked(csv, row, "y_m", Sign::any);
        p.z_m = csv_checked(csv, row, "z_m", Sign::any);
        add_point(std::move(p), row.cells[static_cast<size_t>(csv.column("role"))], csv_where(csv, row, "point"),
                  csv_where(csv, row, "role"));
      }
    } else {
      const toml::array& a = inline_rows(t, "points");
      for (size_t i = 0; i < a.size(); ++i) {
        const toml::table& e = *a.get(i)->as_table();
        const std::string p = indexed("points.table", i);
        r_.allow_keys(e, p, {"name", "x_m", "y_m", "z_m", "role"});
        modal::Point pt;
        pt.name = r_.string(e, p, "name");
        pt.x_m = r_.number(e, p, "x_m", Sign::any);
        pt.y_m = r_.number(e, p, "y_m", Sign::any);
        pt.z_m = r_.number(e, p, "z_m", Sign::any);
        const std::string role = r_.string(e, p, "role");
        add_point(std::move(pt), role, r_.at(e.get("name"), child(p, "name")), r_.at(e.get("role"), child(p, "role")));
      }
    }
  }

  void add_point(modal::Point p, const std::string& role, const Where& where, const Where& role_where) {
    if (p.name.empty()) fail(where, "expected a point name, got an empty one");
    if (!modal::is_valid_point_name(p.name))
      fail(where, "expected " + std::string(modal::kPointNameRule) + ", got \"" + p.name +
                      "\" (channels are \"<point>.<quantity>\", gear keys \"gear.<point>.<key>\")");
    if (role == "gear") {
      p.role = modal::PointRole::gear;
    } else if (role == "response") {
      p.role = modal::PointRole::response;
    } else {
      fail(role_where, "expected \"gear\" or \"response\", got \"" + role + "\"");
    }
    if (const int i = point_index(p.name); i >= 0)
      fail(where, "duplicate point name '" + p.name + "' (first at " +
                      short_where(points_[static_cast<size_t>(i)].where) + ")");
    points_.push_back({std::move(p), where});
  }

  static std::string short_where(const Where& w) { return w.file + (w.line > 0 ? ":" + std::to_string(w.line) : ""); }

  [[nodiscard]] int point_index(const std::string& name) const {
    for (size_t i = 0; i < points_.size(); ++i)
      if (points_[i].value.name == name) return static_cast<int>(i);
    return -1;
  }
  [[nodiscard]] std::vector<std::string> point_names() const {
    std::vector<std::string> names;
    for (const auto& p : points_) names.push_back(p.value.name);
    return names;
  }

  // --- [mode_shapes] -------------------------------------------------------------------------
  void read_mode_shapes(const toml::table& t) {
    r_.allow_keys(t, "mode_shapes", {"file", "rows"});
    const auto np = static_cast<Eigen::Index>(points_.size());
    const auto nm = static_cast<Eigen::Index>(modes_.size());
    shapes_ = Eigen::MatrixXd::Zero(np, nm);
    std::vector<bool> seen(points_.size(), false);
    Where table_where;
    if (r_.file_or_inline(t, "mode_shapes", "rows")) {
      const CsvTable csv = read_section_csv(t, "mode_shapes");
      table_where = Where{csv.file, 0, ""};
      const CsvRow header_row{csv.header_line, {}};
      if (csv.header.front() != "point")
        csv_fail(csv, header_row, -1, "the first column must be 'point', got '" + csv.header.front() + "'");
      std::vector<int> mode_of_column(csv.header.size(), -1);
      for (size_t c = 1; c < csv.header.size(); ++c) {
        const int m = mode_index(csv.header[c]);
        if (m < 0)
          csv_fail(csv, header_row, -1,
                   "column '" + csv.header[c] + "' is not a mode of the mode table (" + join(mode_names()) + ")");
        mode_of_column[c] = m;
      }
      for (const auto& m : modes_)
        if (csv.column(m.value.name) < 0) csv_fail(csv, header_row, -1, "no column for mode '" + m.value.name + "'");
      for (const auto& row : csv.rows) {
        const int p = shape_point(row.cells.front(), csv_where(csv, row, "point"), seen);
        for (size_t c = 1; c < csv.header.size(); ++c)
          shapes_(p, mode_of_column[c]) = csv_checked(csv, row, csv.header[c], Sign::any);
      }
    } else {
      const toml::node* rows_node = t.get("rows");
      const toml::table* rows = rows_node->as_table();
      if (!rows)
        r_.fail_at(rows_node, "mode_shapes.rows",
                   "expected a table { point = [values], ... }, got " + TomlReader::describe(*rows_node));
      table_where = r_.at(rows_node, "mode_shapes.rows");
      for (auto&& [k, v] : *rows) {
        const std::string key = child("mode_shapes.rows", k.str());
        const int p = shape_point(std::string(k.str()), r_.at(&v, key), seen);
        const toml::array* a = v.as_array();
        if (!a)
          r_.fail_at(&v, key,
                     "expected an array of " + std::to_string(nm) + " numbers (one per mode: " + join(mode_names()) +
                         "), got " + TomlReader::describe(v));
        if (static_cast<Eigen::Index>(a->size()) != nm)
          r_.fail_at(&v, key,
                     "expected " + std::to_string(nm) + " values (one per mode: " + join(mode_names()) + "), got " +
                         std::to_string(a->size()));
        for (size_t m = 0; m < a->size(); ++m)
          shapes_(p, static_cast<Eigen::Index>(m)) =
              r_.as_number(*a->get(m), indexed(key, m) + " (mode " + modes_[m].value.name + ")", Sign::any);
      }
    }
    for (size_t i = 0; i < points_.size(); ++i)
      if (!seen[i]) fail(table_where, "mode-shape table has no row for point '" + points_[i].value.name + "'");
  }

  int shape_point(const std::string& name, const Where& where, std::vector<bool>& seen) const {
    const int p = point_index(name);
    if (p < 0) fail(where, "unknown point '" + name + "'; points of the point table: " + join(point_names()));
    if (seen[static_cast<size_t>(p)]) fail(where, "second row for point '" + name + "'");
    seen[static_cast<size_t>(p)] = true;
    return p;
  }

  // --- [suspension] --------------------------------------------------------------------------
  void read_suspension(const toml::table& t) {
    r_.allow_keys(t, "suspension", {"file", "stiffness_n_per_m"});
    std::vector<std::optional<double>> k(points_.size());
    if (r_.file_or_inline(t, "suspension", "stiffness_n_per_m")) {
      const CsvTable csv = read_section_csv(t, "suspension");
      require_columns(csv, {"point", "stiffness_n_per_m"});
      for (const auto& row : csv.rows) {
        const std::string& name = row.cells[static_cast<size_t>(csv.column("point"))];
        set_suspension(k, name, csv_where(csv, row, "point"),
                       csv_checked(csv, row, "stiffness_n_per_m", Sign::positive));
      }
    } else {
      const toml::node* n = t.get("stiffness_n_per_m");
      const toml::table* tbl = n->as_table();
      if (!tbl)
        r_.fail_at(n, "suspension.stiffness_n_per_m",
                   "expected a table { point = stiffness, ... }, got " + TomlReader::describe(*n));
      if (tbl->empty())
        r_.fail_at(n, "suspension.stiffness_n_per_m",
                   "expected at least one point (omit [suspension] for a free-free GVT)");
      for (auto&& [key, v] : *tbl) {
        const std::string path = child("suspension.stiffness_n_per_m", key.str());
        set_suspension(k, std::string(key.str()), r_.at(&v, path), r_.as_number(v, path, Sign::positive));
      }
    }
    // In point-table order, whichever way it was given.
    for (size_t i = 0; i < points_.size(); ++i)
      if (k[i]) suspension_.emplace_back(points_[i].value.name, *k[i]);
  }

  void set_suspension(std::vector<std::optional<double>>& k, const std::string& name, const Where& where,
                      double value) const {
    const int p = point_index(name);
    if (p < 0) fail(where, "unknown point '" + name + "'; points of the point table: " + join(point_names()));
    if (k[static_cast<size_t>(p)]) fail(where, "point '" + name + "' given twice");
    k[static_cast<size_t>(p)] = value;
  }

  // --- [mass] --------------------------------------------------------------------------------
  MassProperties read_mass(const toml::table& t) {
    r_.allow_keys(t, "mass", {"mass_kg", "x_cg_m", "y_cg_m", "g_m_per_s2"});
    MassProperties m;
    m.mass_kg = r_.number(t, "mass", "mass_kg", Sign::positive);
    m.x_cg_m = r_.number(t, "mass", "x_cg_m", Sign::any);
    m.y_cg_m = r_.number_or(t, "mass", "y_cg_m", Sign::any, 0.0);
    m.gravity_m_per_s2 = r_.number_or(t, "mass", "g_m_per_s2", Sign::positive, 9.81);
    return m;
  }

  // --- [[gear]] ------------------------------------------------------------------------------
  std::vector<gear::Gear> read_gears(const toml::table& root) {
    const toml::node* n = root.get("gear");
    if (!n) r_.missing(root, "", "gear", "one [[gear]] table per gear point");
    const toml::array* a = n->as_array();
    if (a && a->empty()) r_.fail_at(n, "gear", "expected at least one [[gear]] table");
    if (!a || !a->is_array_of_tables())
      r_.fail_at(n, "gear", "expected an array of tables [[gear]], got " + TomlReader::describe(*n));

    std::vector<gear::Gear> gears;
    std::vector<std::uint32_t> lines;
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::table& g = *a->get(i)->as_table();
      const std::string path = indexed("gear", i);
      const toml::node* same = g.get("same_as");
      if (same) {
        for (auto&& [k, v] : g)
          if (k.str() != "point" && k.str() != "same_as")
            fail(Where{r_.file(), k.source().begin.line, child(path, k.str())},
                 "no other key is allowed with same_as (it copies every parameter of the named "
                 "gear); allowed keys with same_as: point, same_as");
      } else {
        r_.allow_keys(g, path, gear_keys());
      }
      const std::string point = r_.string(g, path, "point");
      const int p = point_index(point);
      if (p < 0)
        r_.fail_at(g.get("point"), child(path, "point"),
                   "unknown point '" + point + "'; points of the point table: " + join(point_names()));
      if (points_[static_cast<size_t>(p)].value.role != modal::PointRole::gear)
        r_.fail_at(g.get("point"), child(path, "point"),
                   "point '" + point + "' has role response, expected a point of role gear");
      for (size_t j = 0; j < gears.size(); ++j)
        if (gears[j].point == point)
          r_.fail_at(g.get("point"), child(path, "point"),
                     "a second gear at point '" + point + "' (the first is " + indexed("gear", j) + " at line " +
                         std::to_string(lines[j]) + ")");

      if (same) {
        const std::string other = r_.as_string(*same, child(path, "same_as"));
        auto it = std::find_if(gears.begin(), gears.end(), [&](const gear::Gear& x) { return x.point == other; });
        if (it == gears.end()) {
          std::string what = "same_as '" + other + "' names no earlier gear";
          for (size_t j = i + 1; j < a->size(); ++j) {
            const toml::node* pj = a->get(j)->as_table()->get("point");
            if (pj && pj->is_string() && pj->as_string()->get() == other)
              what = "same_as '" + other + "' names a later gear (" + indexed("gear", j) +
                     "); it must name a gear defined above";
          }
          if (point == other) what = "same_as names the gear itself";
          r_.fail_at(same, child(path, "same_as"), what + "; earlier gears: " + join(earlier_points(gears)));
        }
        gear::Gear copy = *it;
        copy.point = point;
        gears.push_back(std::move(copy));
      } else {
        gears.push_back(read_gear(r_, g, path, point));
      }
      lines.push_back(g.source().begin.line);
    }
    for (const auto& pt : points_)
      if (pt.value.role == modal::PointRole::gear &&
          std::none_of(gears.begin(), gears.end(), [&](const gear::Gear& x) { return x.point == pt.value.name; }))
        fail(pt.where, "point '" + pt.value.name + "' has role gear but no [[gear]] entry in " + r_.file());
    return gears;
  }

  static std::vector<std::string> earlier_points(const std::vector<gear::Gear>& gears) {
    std::vector<std::string> names;
    for (const auto& g : gears) names.push_back(g.point);
    if (names.empty()) names.emplace_back("(none)");
    return names;
  }

  // --- [shaker] ------------------------------------------------------------------------------
  ShakerSpec read_shaker(const toml::table& t, const std::vector<gear::Gear>& gears) {
    ShakerSpec spec;
    spec.kind = r_.string(t, "shaker", "kind");
    if (spec.kind == "swept_sine") {
      r_.allow_keys(t, "shaker", {"kind", "amplitude_m", "f_start_hz", "f_end_hz", "duration_s", "driven_gears"});
      spec.sweep.amplitude_m = r_.number(t, "shaker", "amplitude_m", Sign::positive);
      spec.sweep.f_start_hz = r_.number(t, "shaker", "f_start_hz", Sign::positive);
      spec.sweep.f_end_hz = r_.number(t, "shaker", "f_end_hz", Sign::positive);
      spec.sweep.duration_s = r_.number(t, "shaker", "duration_s", Sign::positive);
    } else if (spec.kind == "time_file") {
      r_.allow_keys(t, "shaker", {"kind", "file", "driven_gears"});
      spec.file = (path_.parent_path() / r_.string(t, "shaker", "file")).string();
      files_.push_back(spec.file);
      try {
        spec.history = read_shaker_history(spec.file);
      } catch (const CaseError& e) {
        r_.fail_at(t.get("file"), "shaker.file", e.what());
      }
    } else {
      r_.fail_at(t.get("kind"), "shaker.kind", "expected \"swept_sine\" or \"time_file\", got \"" + spec.kind + "\"");
    }
    if (const toml::node* n = t.get("driven_gears")) {
      for (const auto& [g, node] : r_.string_list(*n, "shaker.driven_gears")) {
        const bool known =
            std::any_of(gears.begin(), gears.end(), [&point = g](const gear::Gear& x) { return x.point == point; });
        if (!known) r_.fail_at(node, "shaker.driven_gears", "\"" + g + "\" is not a gear of the case");
        spec.driven_gears.push_back(g);
      }
    }
    return spec;
  }

  // --- [outputs] -----------------------------------------------------------------------------
  std::vector<std::string> read_outputs(const toml::table& t) {
    r_.allow_keys(t, "outputs", {"channels"});
    std::vector<std::string> out;
    const toml::node* n = t.get("channels");
    if (!n) return out;
    static const std::vector<std::string> any_point = {"acc_z", "disp_z"};
    static const std::vector<std::string> gear_only = {"axle_acc_z", "strut_stroke", "tyre_force", "strut_force"};
    std::vector<std::string> all = any_point;
    all.insert(all.end(), gear_only.begin(), gear_only.end());
    for (const auto& [ch, node] : r_.string_list(*n, "outputs.channels")) {
      const auto dot = ch.rfind('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == ch.size())
        r_.fail_at(node, "outputs.channels", "expected \"point.quantity\", got \"" + ch + "\"");
      const std::string point = ch.substr(0, dot);
      const std::string quantity = ch.substr(dot + 1);
      const int p = point_index(point);
      if (p < 0)
        r_.fail_at(
            node, "outputs.channels",
            "channel \"" + ch + "\": unknown point '" + point + "'; points of the point table: " + join(point_names()));
      if (std::find(all.begin(), all.end(), quantity) == all.end()) {
        std::string what = "channel \"" + ch + "\": unknown quantity '" + quantity + "'";
        if (auto s = suggestion(quantity, all)) what += " (did you mean '" + *s + "'?)";
        r_.fail_at(node, "outputs.channels", what + "; quantities: " + join(all));
      }
      if (std::find(gear_only.begin(), gear_only.end(), quantity) != gear_only.end() &&
          points_[static_cast<size_t>(p)].value.role != modal::PointRole::gear)
        r_.fail_at(node, "outputs.channels",
                   "channel \"" + ch + "\": quantity '" + quantity + "' exists at gear points only, and '" + point +
                       "' has role response");
      if (std::find(out.begin(), out.end(), ch) != out.end())
        r_.fail_at(node, "outputs.channels", "channel \"" + ch + "\" listed twice");
      out.push_back(ch);
    }
    return out;
  }

  // --- the model -----------------------------------------------------------------------------
  modal::ModalModel build_model() {
    modal::ModalData data;
    for (const auto& m : modes_) data.modes.push_back(m.value);
    for (const auto& p : points_) data.points.push_back(p.value);
    data.shapes = shapes_;
    data.suspension_N_per_m = suspension_;
    std::optional<modal::ModalModel> full;
    try {
      full.emplace(std::move(data));
    } catch (const std::invalid_argument& e) {
      throw CaseError(r_.file() + ": modal model: " + e.what());
    }
    if (!selection_) return with_extra_modes(std::move(*full));
    try {
      return with_extra_modes(full->subset(*selection_));
    } catch (const std::invalid_argument& e) {
      fail(selection_where_, std::string("mode subset: ") + e.what());
    }
  }

  fs::path path_;
  std::vector<fs::path> files_;  // the CSV files read, in order (Case::files)
  TomlReader r_;
  std::vector<Sourced<modal::Mode>> modes_;
  std::vector<Sourced<modal::Point>> points_;
  Eigen::MatrixXd shapes_;
  std::vector<std::pair<std::string, double>> suspension_;
  std::optional<std::vector<std::string>> selection_;
  Where selection_where_;
  std::optional<toml::table> given_root_;  // set by load_parsed_case
  std::vector<Sourced<modal::Mode>> extra_modes_;
  std::vector<Eigen::VectorXd> extra_shapes_;  // per extra mode, one value per point

 public:
  // A document parsed (and possibly edited) elsewhere, reported as the file at `path`.
  CaseLoader(const fs::path& path, toml::table root) : CaseLoader(path) { given_root_.emplace(std::move(root)); }

 private:
  // --- [[extra_mode]] (a mode the GVT table lacks, appended after the [modes] subset) -----------
  void read_extra_modes(const toml::node& n) {
    const toml::array* a = n.as_array();
    if (!a || a->empty() || !a->is_array_of_tables())
      r_.fail_at(&n, "extra_mode", "expected one or more [[extra_mode]] tables, got " + TomlReader::describe(n));
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::table& e = *a->get(i)->as_table();
      const std::string p = indexed("extra_mode", i);
      r_.allow_keys(e, p, {"name", "description", "symmetry", "freq_hz", "gen_mass_kg", "damping_pct_crit", "shape"});
      modal::Mode m;
      m.name = r_.string(e, p, "name");
      m.description = r_.opt_string(e, p, "description").value_or("");
      m.symmetry = r_.opt_string(e, p, "symmetry").value_or("");
      m.freq_hz = r_.number(e, p, "freq_hz", Sign::non_negative);
      m.gen_mass_kg = r_.number(e, p, "gen_mass_kg", Sign::positive);
      m.damping_ratio = percent(r_.number(e, p, "damping_pct_crit", Sign::non_negative),
                                r_.at(e.get("damping_pct_crit"), child(p, "damping_pct_crit")));
      const Where where = r_.at(e.get("name"), child(p, "name"));
      if (m.symmetry != "S" && m.symmetry != "A" && !m.symmetry.empty())
        r_.fail_at(e.get("symmetry"), child(p, "symmetry"),
                   "expected \"S\", \"A\" or empty, got \"" + m.symmetry + "\"");
      for (const auto* list : {&modes_, &extra_modes_})
        for (const auto& prev : *list)
          if (prev.value.name == m.name)
            fail(where, "mode name '" + m.name + "' is already used (at " + short_where(prev.where) +
                            "); an extra mode needs a new name");
      // Shape: { point = value, ... }; points not listed do not move in this mode.
      const std::string sp = child(p, "shape");
      const toml::node* sn = e.get("shape");
      if (!sn) r_.missing(e, p, "shape", "a table { point = displacement, ... } (points not listed: 0)");
      const toml::table* st = sn->as_table();
      if (!st || st->empty())
        r_.fail_at(sn, sp,
                   "expected a non-empty table { point = displacement, ... }, got " + TomlReader::describe(*sn));
      Eigen::VectorXd shape = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(points_.size()));
      for (auto&& [k, v] : *st) {
        const std::string key = child(sp, k.str());
        const int pt = point_index(std::string(k.str()));
        if (pt < 0)
          r_.fail_at(&v, key,
                     "unknown point '" + std::string(k.str()) + "'; points of the point table: " + join(point_names()));
        shape(pt) = r_.as_number(v, key, Sign::any);
      }
      extra_modes_.push_back({std::move(m), where});
      extra_shapes_.push_back(std::move(shape));
    }
  }

  // The model with the extra modes appended: same points and suspension, one more column of
  // shapes each, so eq. 8 (K = diag(ω² M) − Φ_Lᵀ c_S Φ_L) treats them like the GVT's modes.
  modal::ModalModel with_extra_modes(modal::ModalModel model) const {
    if (extra_modes_.empty()) return model;
    modal::ModalData data = model.data();
    const Eigen::Index n = data.shapes.cols();
    data.shapes.conservativeResize(Eigen::NoChange, n + static_cast<Eigen::Index>(extra_modes_.size()));
    for (size_t i = 0; i < extra_modes_.size(); ++i) {
      data.modes.push_back(extra_modes_[i].value);
      data.shapes.col(n + static_cast<Eigen::Index>(i)) = extra_shapes_[i];
    }
    try {
      return modal::ModalModel(std::move(data));
    } catch (const std::invalid_argument& e) {
      fail(extra_modes_.front().where, std::string("modal model with the extra modes: ") + e.what());
    }
  }
  std::vector<std::string> overrides_;
};

}  // namespace

Case load_case(const std::filesystem::path& path) { return CaseLoader(path).load(); }

namespace detail {
Case load_parsed_case(const std::filesystem::path& path, toml::table root) {
  return CaseLoader(path, std::move(root)).load();
}
}  // namespace detail

Case load_case(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  return CaseLoader(path, overrides).load();
}

std::filesystem::path builtin_case_path(const std::string& name) {
  namespace fs = std::filesystem;
  fs::path p = fs::path(TAXI_CASES_DIR) / name / "case.toml";
  std::error_code ec;
  if (name.empty() || name.find('/') != std::string::npos || !fs::is_regular_file(p, ec)) {
    std::vector<std::string> available;
    for (fs::directory_iterator it(TAXI_CASES_DIR, ec), end; !ec && it != end; it.increment(ec))
      if (fs::is_regular_file(it->path() / "case.toml", ec)) available.push_back(it->path().filename().string());
    std::sort(available.begin(), available.end());
    throw CaseError(p.string() + ": no built-in case '" + name +
                    "'; built-in cases: " + (available.empty() ? std::string("(none)") : join(available)));
  }
  return p;
}

}  // namespace taxi::cases
