// CaseDocument: a parsed case file that can be edited and written back (see the header).
//
// The document keeps the original text and the list of edits. Its own table (the text with the
// edits applied) answers get/has and is what write() formats; load() parses the original text
// again and replays the edits, so every node that came from the file keeps its line for the
// loader's messages (toml++ drops source positions when a node is copied).
#include "cases/case_document.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <system_error>

#include <toml++/toml.h>

#include "cases/case_document_internal.hpp"
#include "cases/toml_reader.hpp"

namespace taxi::cases {
namespace {

namespace fs = std::filesystem;
using detail::child;
using detail::indexed;
using detail::join;
using detail::suggestion;
using detail::TomlReader;

using Edit = std::function<void(toml::table&)>;

// Changing a key of a same_as gear: an error even where a missing key is not (remove).
class SameAsError : public CaseError {
 public:
  using CaseError::CaseError;
};

// Parses case-file text as the loader does, with the loader's messages.
toml::table parse_text(const std::string& text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    std::string msg = file;
    if (b.line > 0) msg += ":" + std::to_string(b.line);
    msg += ": TOML syntax error";
    if (b.column > 0) msg += " at column " + std::to_string(b.column);
    throw CaseError(msg + ": " + std::string(e.description()));
  }
}

struct Segment {
  std::string name;
  std::optional<size_t> index;  // 1-based, as in the loader's messages
};

// Resolves one key path in one table tree, failing with "<file>: <op> '<key>': <what>".
class KeyPath {
 public:
  KeyPath(std::string file, std::string op, std::string key)
      : file_(std::move(file)), op_(std::move(op)), key_(std::move(key)) {
    segments_ = split();
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw CaseError(file_ + ": " + op_ + " '" + key_ + "': " + what);
  }
  [[noreturn]] void fail_same_as(const std::string& what) const {
    throw SameAsError(file_ + ": " + op_ + " '" + key_ + "': " + what);
  }

  // The table that holds the last segment, and where it is (for messages).
  struct Place {
    toml::table* table;
    Segment leaf;
    std::string where;
  };

  // write: the key is to be changed (a same_as gear refuses); create: make missing tables.
  Place parent(toml::table& root, bool write, bool create) const {
    toml::table* t = &root;
    std::string where;
    size_t i = 0;
    while (i + 1 < segments_.size()) {
      const Segment& s = segments_[i];
      const bool top = t == &root;
      if (top && !s.index && (s.name == "gear" || s.name == "extra_mode")) {
        const bool gear = s.name == "gear";
        if (i + 2 >= segments_.size()) fail("expected " + s.name + (gear ? ".<point>" : ".<name>") + ".<key>");
        const Segment& sel = segments_[i + 1];
        if (sel.index) fail("'" + sel.name + "[...]': select the " + s.name + " by name only");
        toml::table* e = element(root, s.name, gear ? "point" : "name", sel.name);
        where = s.name + "." + sel.name;
        i += 2;
        t = gear ? gear_table(root, e, where, i, write) : e;
        continue;
      }
      toml::node* n = t->get(s.name);
      if (!n) {
        if (!create || s.index) fail(missing(*t, s.name, where) + (s.index ? "" : "; pass create = true to add it"));
        t->insert_or_assign(s.name, toml::table{});
        n = t->get(s.name);
      }
      where = child(where, s.name);
      if (s.index) {
        n = element_at(n, *s.index, where);
        where = indexed(where, *s.index - 1);
      } else if (n->is_array_of_tables()) {
        fail(where + " is an array of tables; select an element, e.g. " + where + "[1]" +
             (top && s.name == "gear" ? " or gear.<point>" : ""));
      }
      t = n->as_table();
      if (!t) fail(where + " is not a table (it holds " + TomlReader::describe(*n) + ")");
      ++i;
      if (top && s.name == "gear" && s.index) t = gear_table(root, t, where, i, write);
    }
    return {t, segments_.back(), where};
  }

  // The node at the key, or nullptr where any part of it is missing.
  const toml::node* find(toml::table& root) const {
    try {
      const Place p = parent(root, false, false);
      toml::node* n = p.table->get(p.leaf.name);
      if (!n || !p.leaf.index) return n;
      const toml::array* a = n->as_array();
      if (!a || *p.leaf.index > a->size()) return nullptr;
      return a->get(*p.leaf.index - 1);
    } catch (const CaseError&) {
      return nullptr;
    }
  }

  // The node at the key; fails naming the missing part.
  const toml::node& at(toml::table& root) const {
    const Place p = parent(root, false, false);
    toml::node* n = p.table->get(p.leaf.name);
    if (!n) fail(missing(*p.table, p.leaf.name, p.where));
    if (p.leaf.index) return *element_at(n, *p.leaf.index, child(p.where, p.leaf.name));
    return *n;
  }

  template <class V>
  void set(toml::table& root, V&& value, bool create) const {
    const Place p = parent(root, true, create);
    const std::string leaf = child(p.where, p.leaf.name);
    toml::node* existing = p.table->get(p.leaf.name);
    if (p.leaf.index) {
      if (!existing) fail(missing(*p.table, p.leaf.name, p.where));
      toml::node* e = element_at(existing, *p.leaf.index, leaf);
      if (e->is_table()) fail(indexed(leaf, *p.leaf.index - 1) + " is a table; set one of its keys");
      toml::array& a = *existing->as_array();
      a.replace(a.cbegin() + static_cast<std::ptrdiff_t>(*p.leaf.index - 1), std::forward<V>(value));
      return;
    }
    if (existing && (existing->is_table() || existing->is_array_of_tables()))
      fail(leaf + " is a table; set one of its keys (or remove it first)");
    p.table->insert_or_assign(p.leaf.name, std::forward<V>(value));
  }

  bool remove(toml::table& root) const {
    Place p{nullptr, {}, {}};
    try {
      p = parent(root, true, false);
    } catch (const SameAsError&) {
      throw;  // a same_as gear must fail loudly
    } catch (const CaseError&) {
      return false;  // a missing table: nothing to remove
    }
    toml::node* n = p.table->get(p.leaf.name);
    if (!n) return false;
    if (p.leaf.index) {
      toml::array* a = n->as_array();
      if (!a || *p.leaf.index > a->size()) return false;
      a->erase(a->cbegin() + static_cast<std::ptrdiff_t>(*p.leaf.index - 1));
      return true;
    }
    p.table->erase(p.leaf.name);
    return true;
  }

 private:
  std::vector<Segment> split() const {
    if (key_.empty()) fail("empty key");
    std::vector<Segment> out;
    size_t pos = 0;
    while (true) {
      const size_t dot = key_.find('.', pos);
      std::string seg = key_.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
      Segment s;
      if (const size_t br = seg.find('['); br != std::string::npos) {
        const std::string inner = seg.substr(br + 1, seg.size() > br + 2 ? seg.size() - br - 2 : 0);
        size_t i = 0;
        const auto res = std::from_chars(inner.data(), inner.data() + inner.size(), i);
        if (seg.back() != ']' || inner.empty() || res.ec != std::errc() || res.ptr != inner.data() + inner.size() ||
            i == 0)
          fail("bad element '" + seg + "'; expected name[i] with a 1-based index i");
        s.index = i;
        seg = seg.substr(0, br);
      }
      if (seg.empty()) fail("empty name in the key");
      s.name = seg;
      out.push_back(std::move(s));
      if (dot == std::string::npos) break;
      pos = dot + 1;
    }
    return out;
  }

  std::string missing(const toml::table& t, const std::string& name, const std::string& where) const {
    std::vector<std::string> keys;
    for (auto&& [k, v] : t) keys.emplace_back(k.str());
    std::string what = "no key '" + name + "' in " + (where.empty() ? std::string("the top level") : where);
    if (auto s = suggestion(name, keys)) what += " (did you mean '" + *s + "'?)";
    return what + "; keys there: " + (keys.empty() ? std::string("(none)") : join(keys));
  }

  toml::node* element_at(toml::node* n, size_t index, const std::string& where) const {
    toml::array* a = n->as_array();
    if (!a) fail(where + " is not an array, so it has no element [" + std::to_string(index) + "]");
    if (index > a->size())
      fail(where + " has " + std::to_string(a->size()) + " element(s), got [" + std::to_string(index) + "]");
    return a->get(index - 1);
  }

  // The [[array]] element whose `field` is `value` ("gear", "point", "left_main").
  toml::table* element(toml::table& root, const std::string& array, const std::string& field,
                       const std::string& value) const {
    std::vector<std::string> names;
    if (toml::array* a = root.get(array) ? root.get(array)->as_array() : nullptr)
      for (auto& e : *a)
        if (toml::table* t = e.as_table())
          if (const toml::node* f = t->get(field); f && f->is_string()) {
            if (f->as_string()->get() == value) return t;
            names.push_back(f->as_string()->get());
          }
    std::string what = "no [[" + array + "]] with " + field + " = \"" + value + "\"";
    if (auto s = suggestion(value, names)) what += " (did you mean '" + *s + "'?)";
    fail(what + "; " + array + " entries: " + (names.empty() ? std::string("(none)") : join(names)));
  }

  // A gear table to read or change through: a same_as gear reads the gear it copies and refuses
  // changes (except to its own point and same_as keys).
  toml::table* gear_table(toml::table& root, toml::table* g, const std::string& where, size_t next, bool write) const {
    const toml::node* same = g->get("same_as");
    if (!same) return g;
    const bool own_key =
        next + 1 == segments_.size() && (segments_[next].name == "same_as" || segments_[next].name == "point");
    if (own_key) return g;
    const std::string other = same->is_string() ? same->as_string()->get() : std::string("?");
    if (write)
      fail_same_as(where + " is a copy of the gear at '" + other + "' (same_as); call unshare_gear(\"" + point_of(*g) +
                   "\") first so that it can differ, or change gear." + other);
    // Follow the chain (at most one step per gear, so a cycle cannot loop).
    toml::table* t = g;
    const toml::array* gears = root.get("gear")->as_array();
    for (size_t step = 0; step <= gears->size(); ++step) {
      const toml::node* s = t->get("same_as");
      if (!s) return t;
      if (!s->is_string()) fail(where + ".same_as is not a string");
      t = element(root, "gear", "point", s->as_string()->get());
    }
    fail(where + ": the same_as references form a cycle");
  }

  static std::string point_of(const toml::table& g) {
    const toml::node* p = g.get("point");
    return p && p->is_string() ? p->as_string()->get() : std::string("?");
  }

  std::string file_, op_, key_;
  std::vector<Segment> segments_;
};

// Rewrites every relative `file` value (the CSV tables) for a file written at `target`.
void rewrite_files(toml::node& n, const fs::path& from_dir, const fs::path& to_dir, CsvPaths paths) {
  if (toml::table* t = n.as_table()) {
    for (auto&& [k, v] : *t) {
      if (k.str() == "file" && v.is_string()) {
        const fs::path p(v.as_string()->get());
        if (p.is_absolute()) continue;
        const fs::path abs = fs::weakly_canonical(from_dir / p);
        fs::path out = abs;
        if (paths == CsvPaths::relative) {
          const fs::path rel = abs.lexically_relative(fs::weakly_canonical(to_dir));
          if (!rel.empty()) out = rel;
        }
        *v.as_string() = out.generic_string();
      } else {
        rewrite_files(v, from_dir, to_dir, paths);
      }
    }
  } else if (toml::array* a = n.as_array()) {
    for (auto& e : *a) rewrite_files(e, from_dir, to_dir, paths);
  }
}

// toml++ prints floats with max_digits10 (9.81 -> 9.8100000000000005) where std::to_chars has
// no shortest form on this platform's configuration; both round-trip exactly. For a file people
// read, every float outside strings is reprinted in its shortest round-trip form (still a TOML
// float: a '.' or an exponent is kept).
std::string shortest_floats(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  const auto boundary_before = [&](size_t i) {
    if (i == 0) return true;
    const char c = text[i - 1];
    return c == ' ' || c == '=' || c == '[' || c == ',' || c == '{' || c == '\t' || c == '\n';
  };
  const auto is_num = [](char c) {
    return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
  };
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '#') {  // a comment runs to the end of the line
      const size_t e = text.find('\n', i);
      const size_t end = e == std::string::npos ? text.size() : e;
      out.append(text, i, end - i);
      i = end;
      continue;
    }
    if (c == '"' || c == '\'') {  // a string: copied verbatim (basic strings may escape quotes)
      size_t j = i + 1;
      while (j < text.size() && text[j] != c) j += (c == '"' && text[j] == '\\') ? 2 : 1;
      j = std::min(j + 1, text.size());
      out.append(text, i, j - i);
      i = j;
      continue;
    }
    if (boundary_before(i) &&
        (std::isdigit(static_cast<unsigned char>(c)) ||
         ((c == '-' || c == '+') && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1]))))) {
      size_t j = i;
      while (j < text.size() && is_num(text[j])) ++j;
      const std::string token = text.substr(i, j - i);
      size_t after = j;
      while (after < text.size() && (text[after] == ' ' || text[after] == '\t')) ++after;
      const bool is_key = after < text.size() && (text[after] == '=' || text[after] == '.');
      double v = 0.0;
      const char* first = token.data() + (token[0] == '+' ? 1 : 0);
      const auto res = std::from_chars(first, token.data() + token.size(), v);
      if (!is_key && token.find_first_of(".eE") != std::string::npos && res.ec == std::errc() &&
          res.ptr == token.data() + token.size() && std::isfinite(v)) {
        std::array<char, 64> buf{};
        const auto w = std::to_chars(buf.data(), buf.data() + buf.size(), v);
        std::string shortest(buf.data(), w.ptr);
        if (shortest.find_first_of(".e") == std::string::npos) shortest += ".0";
        out += shortest;
      } else {
        out += token;
      }
      i = j;
      continue;
    }
    out += c;
    ++i;
  }
  return out;
}

}  // namespace

struct CaseDocument::Impl {
  fs::path source;
  std::string text;  // the original file
  toml::table root;  // text with edits applied
  std::vector<Edit> edits;

  // Runs the edit on a copy, so that a failing edit leaves the document as it was.
  void apply(const Edit& e) {
    toml::table next = root;
    e(next);
    root = std::move(next);
    edits.push_back(e);
  }
  [[nodiscard]] std::string file() const { return source.string(); }
};

CaseDocument::CaseDocument(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CaseDocument::CaseDocument(const CaseDocument& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
CaseDocument& CaseDocument::operator=(const CaseDocument& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
CaseDocument::CaseDocument(CaseDocument&&) noexcept = default;
CaseDocument& CaseDocument::operator=(CaseDocument&&) noexcept = default;
CaseDocument::~CaseDocument() = default;

CaseDocument CaseDocument::read(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw CaseError(file + ": case file not found");
  if (fs::is_directory(path, ec)) throw CaseError(file + ": is a directory, expected a TOML case file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(file + ": cannot open case file for reading: " + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw CaseError(file + ": read error: " + std::strerror(errno));
  auto impl = std::make_unique<Impl>();
  impl->source = path;
  impl->text = content.str();
  impl->root = parse_text(impl->text, file);
  return CaseDocument(std::move(impl));
}

const std::filesystem::path& CaseDocument::source() const { return impl_->source; }

namespace {
template <class V>
Edit set_edit(const std::string& file, const std::string& key, V value, bool create) {
  return [file, key, value, create](toml::table& root) { KeyPath(file, "set", key).set(root, value, create); };
}
void check_finite(const std::string& file, const std::string& key, double v) {
  if (!std::isfinite(v)) throw CaseError(file + ": set '" + key + "': expected a finite number, got " + detail::fmt(v));
}
}  // namespace

void CaseDocument::set(const std::string& key, double value, bool create) {
  check_finite(impl_->file(), key, value);
  impl_->apply(set_edit(impl_->file(), key, value, create));
}
void CaseDocument::set(const std::string& key, int value, bool create) {
  impl_->apply(set_edit(impl_->file(), key, static_cast<int64_t>(value), create));
}
void CaseDocument::set(const std::string& key, bool value, bool create) {
  impl_->apply(set_edit(impl_->file(), key, value, create));
}
void CaseDocument::set(const std::string& key, const std::string& value, bool create) {
  impl_->apply(set_edit(impl_->file(), key, value, create));
}
void CaseDocument::set(const std::string& key, const char* value, bool create) { set(key, std::string(value), create); }
void CaseDocument::set(const std::string& key, const std::vector<double>& values, bool create) {
  toml::array a;
  for (double v : values) {
    check_finite(impl_->file(), key, v);
    a.push_back(v);
  }
  impl_->apply(set_edit(impl_->file(), key, a, create));
}

void CaseDocument::set(const std::string& key, const std::vector<std::string>& values, bool create) {
  toml::array a;
  for (const auto& v : values) a.push_back(v);
  impl_->apply(set_edit(impl_->file(), key, a, create));
}

bool CaseDocument::has(const std::string& key) const {
  return KeyPath(impl_->file(), "has", key).find(impl_->root) != nullptr;
}

double CaseDocument::get_number(const std::string& key) const {
  const KeyPath k(impl_->file(), "get", key);
  const toml::node& n = k.at(impl_->root);
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  k.fail("expected a number, got " + TomlReader::describe(n));
}

std::string CaseDocument::get_string(const std::string& key) const {
  const KeyPath k(impl_->file(), "get", key);
  const toml::node& n = k.at(impl_->root);
  if (const auto* s = n.as_string()) return s->get();
  k.fail("expected a string, got " + TomlReader::describe(n));
}

bool CaseDocument::remove(const std::string& key) {
  const std::string file = impl_->file();
  bool removed = false;
  impl_->apply([file, key, &removed](toml::table& root) { removed = KeyPath(file, "remove", key).remove(root); });
  // The recorded edit must not write through the reference above when replayed.
  impl_->edits.back() = [file, key](toml::table& root) { (void)KeyPath(file, "remove", key).remove(root); };
  return removed;
}

bool CaseDocument::unshare_gear(const std::string& point) {
  const std::string file = impl_->file();
  const std::string key = "gear." + point + ".same_as";
  // Reading the point's own same_as (or failing: no such gear) through the key resolver.
  if (!has(key)) {
    (void)KeyPath(file, "unshare_gear", "gear." + point + ".point").at(impl_->root);  // no such gear
    return false;
  }
  impl_->apply([file, point](toml::table& root) {
    const KeyPath probe(file, "unshare_gear", "gear." + point + ".unsprung_mass_kg");
    // The gear the chain ends at (the table a read of any gear key resolves to).
    toml::table* source = probe.parent(root, false, false).table;
    toml::table copy = *source;
    copy.insert_or_assign("point", point);
    toml::array& gears = *root.get("gear")->as_array();
    for (size_t i = 0; i < gears.size(); ++i) {
      toml::table* g = gears.get(i)->as_table();
      const toml::node* p = g ? g->get("point") : nullptr;
      if (p && p->is_string() && p->as_string()->get() == point) {
        gears.replace(gears.cbegin() + static_cast<std::ptrdiff_t>(i), std::move(copy));
        return;
      }
    }
  });
  return true;
}

void CaseDocument::add_extra_mode(const ExtraMode& mode) {
  const std::string file = impl_->file();
  const auto fail = [&](const std::string& what) -> void {
    throw CaseError(file + ": add_extra_mode '" + mode.name + "': " + what);
  };
  if (mode.name.empty()) fail("expected a mode name, got an empty one");
  if (mode.name.find('.') != std::string::npos) fail("a mode name cannot contain '.'");
  if (mode.shape.empty()) fail("expected a shape at one or more points");
  for (double v : {mode.freq_hz, mode.gen_mass_kg, mode.damping_pct_crit})
    if (!std::isfinite(v)) fail("frequency, generalized mass and damping must be finite");
  toml::table shape;
  for (const auto& [p, v] : mode.shape) {
    if (!std::isfinite(v)) fail("shape at '" + p + "' must be finite");
    if (shape.contains(p)) fail("point '" + p + "' given twice in the shape");
    shape.insert_or_assign(p, v);
  }
  shape.is_inline(true);
  toml::table m;
  m.insert_or_assign("name", mode.name);
  if (!mode.description.empty()) m.insert_or_assign("description", mode.description);
  if (!mode.symmetry.empty()) m.insert_or_assign("symmetry", mode.symmetry);
  m.insert_or_assign("freq_hz", mode.freq_hz);
  m.insert_or_assign("gen_mass_kg", mode.gen_mass_kg);
  m.insert_or_assign("damping_pct_crit", mode.damping_pct_crit);
  m.insert_or_assign("shape", std::move(shape));
  impl_->apply([file, m, name = mode.name](toml::table& root) {
    toml::node* x = root.get("extra_mode");
    if (!x) {
      root.insert_or_assign("extra_mode", toml::array{});
      x = root.get("extra_mode");
    }
    toml::array* a = x->as_array();
    if (!a || (!a->empty() && !a->is_array_of_tables()))
      throw CaseError(file + ": add_extra_mode '" + name + "': extra_mode is not an array of tables");
    for (auto& e : *a)
      if (const toml::node* n = e.as_table()->get("name"); n && n->is_string() && n->as_string()->get() == name)
        throw CaseError(file + ": add_extra_mode '" + name + "': an extra mode of that name exists");
    a->push_back(m);
  });
}

std::string CaseDocument::text(const std::filesystem::path& target, CsvPaths paths) const {
  toml::table out = impl_->root;
  const fs::path from_dir = fs::absolute(impl_->source).parent_path();
  const fs::path to_dir = fs::absolute(target).parent_path();
  rewrite_files(out, from_dir, to_dir, paths);
  std::ostringstream os;
  os << "# Case file written by taxi (cases::CaseDocument) from " << impl_->source.generic_string()
     << "\n# with edits; CSV paths " << (paths == CsvPaths::absolute ? "absolute" : "relative to this file")
     << ". Format: cases/README.md in the taxi sources.\n\n";
  os << toml::toml_formatter{out} << "\n";
  return shortest_floats(os.str());
}

void CaseDocument::write(const std::filesystem::path& path, CsvPaths paths) const {
  const std::string content = text(path, paths);
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw CaseError(path.string() + ": cannot write the case file: " + std::strerror(errno));
    f << content;
    f.close();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw CaseError(path.string() + ": write error: " + std::strerror(errno));
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw CaseError(path.string() + ": cannot rename the written case into place: " + ec.message());
  }
}

Case CaseDocument::load() const {
  toml::table root = parse_text(impl_->text, impl_->file());
  for (const auto& e : impl_->edits) e(root);
  return detail::load_parsed_case(impl_->source, std::move(root));
}

}  // namespace taxi::cases
