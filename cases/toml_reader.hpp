#pragma once
// Internal to taxi_cases: reading values out of a parsed TOML case file, with every error a
// CaseError "<file>:<line>: <key path>: <what was expected>, got <what was found>".
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "cases/case.hpp"

namespace taxi::cases::detail {

// Where a value came from: file, line (0 = unknown) and key path.
struct Where {
  std::string file;
  std::uint32_t line = 0;
  std::string key;

  [[nodiscard]] std::string prefix() const {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!key.empty()) s += key + ": ";
    return s;
  }
};

[[noreturn]] inline void fail(const Where& w, const std::string& what) { throw CaseError(w.prefix() + what); }

inline std::string fmt(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::general);
  return std::string(buf.data(), res.ptr);
}

inline std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& it : items) s += (s.empty() ? "" : ", ") + it;
  return s;
}

inline std::string child(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

inline std::string indexed(const std::string& path, size_t zero_based) {
  return path + "[" + std::to_string(zero_based + 1) + "]";
}

inline size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The closest allowed name, if it is close enough to be a plausible typo.
inline std::optional<std::string> suggestion(std::string_view given, const std::vector<std::string>& allowed) {
  std::optional<std::string> best;
  size_t best_d = 0;
  for (const auto& a : allowed) {
    size_t d = edit_distance(given, a);
    if (given.size() >= 2 && a.rfind(given, 0) == 0) d = std::min<size_t>(d, 1);  // a prefix
    if (!best || d < best_d) {
      best = a;
      best_d = d;
    }
  }
  if (best && best_d <= std::max<size_t>(2, given.size() / 3)) return best;
  return std::nullopt;
}

enum class Sign { any, non_negative, positive };

inline std::string expected(Sign sign) {
  switch (sign) {
    case Sign::any:
      return "a finite number";
    case Sign::non_negative:
      return "a non-negative number";
    case Sign::positive:
      return "a positive number";
  }
  return "a number";
}

// Reads values out of one parsed TOML document, naming the file, line and key in every error.
class TomlReader {
 public:
  explicit TomlReader(std::string file) : file_(std::move(file)) {}

  [[nodiscard]] const std::string& file() const { return file_; }

  [[nodiscard]] Where at(const toml::node* n, const std::string& key) const {
    return Where{file_, n ? n->source().begin.line : 0u, key};
  }
  [[noreturn]] void fail_at(const toml::node* n, const std::string& key, const std::string& what) const {
    fail(at(n, key), what);
  }

  static std::string describe(const toml::node& n) {
    if (const auto* s = n.as_string()) return "the string \"" + s->get() + "\"";
    if (const auto* b = n.as_boolean()) return std::string("the boolean ") + (b->get() ? "true" : "false");
    if (n.is_table()) return "a table";
    if (n.is_array()) return "an array";
    if (const auto* i = n.as_integer()) return std::to_string(i->get());
    if (const auto* f = n.as_floating_point()) return fmt(f->get());
    std::ostringstream os;
    os << "a " << n.type();
    return os.str();
  }

  // Rejects every key of `t` not in `allowed`, listing the allowed ones.
  void allow_keys(const toml::table& t, const std::string& path, const std::vector<std::string>& allowed) const {
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string what = "unknown key '" + key + "'";
      if (auto s = suggestion(key, allowed)) what += " (did you mean '" + *s + "'?)";
      what +=
          "; allowed keys " + (path.empty() ? std::string("at the top level") : "in " + path) + ": " + join(allowed);
      const std::uint32_t line = k.source().begin.line > 0 ? k.source().begin.line : v.source().begin.line;
      fail(Where{file_, line, child(path, key)}, what);
    }
  }

  [[noreturn]] void missing(const toml::table& t, const std::string& path, std::string_view key,
                            const std::string& what) const {
    fail_at(&t, child(path, key), "missing required key, expected " + what);
  }

  [[nodiscard]] const toml::table* opt_table(const toml::table& t, const std::string& path,
                                             std::string_view key) const {
    const toml::node* n = t.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail_at(n, child(path, key), "expected a table, got " + describe(*n));
    return n->as_table();
  }
  [[nodiscard]] const toml::table& table(const toml::table& t, const std::string& path, std::string_view key) const {
    const toml::table* r = opt_table(t, path, key);
    if (!r) missing(t, path, key, "a table [" + child(path, key) + "]");
    return *r;
  }

  [[nodiscard]] std::string as_string(const toml::node& n, const std::string& path) const {
    if (!n.is_string()) fail_at(&n, path, "expected a string, got " + describe(n));
    return n.as_string()->get();
  }
  [[nodiscard]] std::optional<std::string> opt_string(const toml::table& t, const std::string& path,
                                                      std::string_view key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    return as_string(*n, child(path, key));
  }
  [[nodiscard]] std::string string(const toml::table& t, const std::string& path, std::string_view key,
                                   bool non_empty = true) const {
    auto s = opt_string(t, path, key);
    if (!s) missing(t, path, key, "a string");
    if (non_empty && s->empty()) fail_at(t.get(key), child(path, key), "expected a non-empty string");
    return *s;
  }

  [[nodiscard]] double as_number(const toml::node& n, const std::string& path, Sign sign) const {
    double v = 0.0;
    if (const auto* i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = n.as_floating_point()) {
      v = f->get();
    } else {
      fail_at(&n, path, "expected " + expected(sign) + ", got " + describe(n));
    }
    check_number(at(&n, path), v, sign);
    return v;
  }
  static void check_number(const Where& w, double v, Sign sign) {
    if (!std::isfinite(v)) fail(w, "expected " + expected(sign) + ", got " + fmt(v));
    if ((sign == Sign::positive && !(v > 0.0)) || (sign == Sign::non_negative && v < 0.0))
      fail(w, "expected " + expected(sign) + ", got " + fmt(v));
  }
  [[nodiscard]] double number(const toml::table& t, const std::string& path, std::string_view key, Sign sign) const {
    const toml::node* n = t.get(key);
    if (!n) missing(t, path, key, expected(sign));
    return as_number(*n, child(path, key), sign);
  }
  [[nodiscard]] double number_or(const toml::table& t, const std::string& path, std::string_view key, Sign sign,
                                 double fallback) const {
    const toml::node* n = t.get(key);
    return n ? as_number(*n, child(path, key), sign) : fallback;
  }

  // A non-empty array of strings.
  [[nodiscard]] std::vector<std::pair<std::string, const toml::node*>> string_list(const toml::node& n,
                                                                                   const std::string& path) const {
    const toml::array* a = n.as_array();
    if (!a) fail_at(&n, path, "expected an array of strings, got " + describe(n));
    if (a->empty()) fail_at(&n, path, "expected a non-empty array of strings");
    std::vector<std::pair<std::string, const toml::node*>> out;
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      out.emplace_back(as_string(e, indexed(path, i)), &e);
    }
    return out;
  }

  // A non-empty array of numbers, each checked against `sign` (errors name "path[i]").
  [[nodiscard]] std::vector<double> as_number_list(const toml::node& n, const std::string& path, Sign sign) const {
    const toml::array* a = n.as_array();
    if (!a) fail_at(&n, path, "expected an array of numbers, got " + describe(n));
    if (a->empty()) fail_at(&n, path, "expected a non-empty array of numbers");
    std::vector<double> out;
    out.reserve(a->size());
    for (size_t i = 0; i < a->size(); ++i) out.push_back(as_number(*a->get(i), indexed(path, i), sign));
    return out;
  }
  [[nodiscard]] std::vector<double> number_list(const toml::table& t, const std::string& path, std::string_view key,
                                                Sign sign) const {
    const toml::node* n = t.get(key);
    if (!n) missing(t, path, key, "an array of numbers");
    return as_number_list(*n, child(path, key), sign);
  }

  // "either file or <inline> (not both, not neither)"; returns true when `file` is given.
  bool file_or_inline(const toml::table& t, const std::string& path, std::string_view inline_key) const {
    const bool has_file = t.contains("file");
    const bool has_inline = t.contains(inline_key);
    if (has_file && has_inline)
      fail_at(&t, path, "give either " + child(path, "file") + " or " + child(path, inline_key) + ", not both");
    if (!has_file && !has_inline)
      fail_at(&t, path,
              "expected " + child(path, "file") + " (a CSV file) or " + child(path, inline_key) + " (inline)");
    return has_file;
  }

 private:
  std::string file_;
};

}  // namespace taxi::cases::detail
