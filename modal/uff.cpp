// Universal File Format (ASCII) reader and writer: datasets 151, 164, 15, 2411, 55, 58.
//
// Reading. The file is split into lines (a trailing '\r' is dropped) and into datasets at the
// lines that hold only "-1". Records with text fields (58 records 6 and 8-11, 164 record 1) are
// read by the columns of their Fortran formats, blanks reading as 0 as in Fortran; all-numeric
// records are read field by field across blanks, which accepts the widths other tools use
// (E12.5, E13.5, E20.12, D25.17, Fortran 'D' exponents, numbers that touch such as
// "1.0E-120-2.0E+00"). A record that spans lines (55 records 7, 8 and 10, 58 record 12) is read
// line by line until its announced count is reached; a line holding more is an error.
#include "modal/uff.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <system_error>

namespace taxi::modal::uff {
namespace {

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r\n\f\v";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::string rtrim(std::string_view s) {
  const auto e = s.find_last_not_of(" \t\r\n\f\v");
  return e == std::string_view::npos ? std::string() : std::string(s.substr(0, e + 1));
}

// Columns [begin, end) of a line (shorter lines read as blank, like a Fortran record).
std::string_view columns(std::string_view line, size_t begin, size_t end) {
  if (begin >= line.size()) return {};
  return line.substr(begin, std::min(end, line.size()) - begin);
}

std::string shown(std::string_view s) {
  std::string t(trim(s));
  if (t.size() > 40) t = t.substr(0, 37) + "...";
  return "'" + to_utf8(t) + "'";
}

bool parse_int(std::string_view tok, int& out) {
  tok = trim(tok);
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return res.ec == std::errc() && res.ptr == tok.data() + tok.size();
}

bool parse_double(std::string_view tok, double& out) {
  tok = trim(tok);
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty() || tok.size() > 64) return false;
  char buf[72];
  size_t n = 0;
  for (char c : tok) buf[n++] = (c == 'D' || c == 'd') ? 'e' : c;  // Fortran double exponent
  const auto res = std::from_chars(buf, buf + n, out, std::chars_format::general);
  return res.ec == std::errc() && res.ptr == buf + n && std::isfinite(out);
}

// Blank-separated fields of a line; a sign that follows a digit or '.' (not an exponent letter)
// starts a new field, so numbers written without a separating blank are split.
std::vector<std::string_view> fields(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  const size_t n = line.size();
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (i < n) {
    while (i < n && is_space(line[i])) ++i;
    if (i >= n) break;
    size_t j = i + 1;
    while (j < n && !is_space(line[j])) {
      const char c = line[j];
      if ((c == '-' || c == '+')) {
        const char p = line[j - 1];
        if ((p >= '0' && p <= '9') || p == '.') break;
      }
      ++j;
    }
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string fmt_g(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// ---------------------------------------------------------------------------------------------
// Reader.

class Reader {
 public:
  Reader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  File read() {
    File f;
    size_t i = 0;
    while (has_line(i)) {
      if (trim(lines_[i]).empty()) {
        ++i;
        continue;
      }
      if (trim(lines_[i]) != "-1") fail_outside(i, "expected the dataset delimiter '-1', got " + shown(lines_[i]));
      const size_t open = i++;
      // The dataset number is the record right after '-1' (pyuff reads it there too): a blank
      // line is not skipped, or the dataset's first record would be taken for its number.
      if (!has_line(i)) fail_outside(open, "'-1' at the end of the file opens no dataset");
      const std::string_view head = trim(lines_[i]);
      const auto head_fields = fields(head);
      std::string_view num = head_fields.empty() ? std::string_view{} : head_fields[0];
      // "58b" (or "58" followed by 'b' in column 7): the binary variant.
      bool binary = false;
      if (!num.empty() && (num.back() == 'b' || num.back() == 'B')) {
        binary = true;
        num.remove_suffix(1);
      }
      int type = 0;
      // An ASCII dataset's number stands alone on its line; more fields mean a record of the
      // dataset (the number line missing), which must not be read as a dataset of that number.
      if (!parse_int(num, type) || type <= 0 || (!binary && head_fields.size() > 1))
        fail_outside(i, "expected the dataset number alone on the line after '-1' (line " +
                            std::to_string(line_number(open)) + "), got " +
                            (head.empty() ? std::string("a blank line") : shown(lines_[i])));
      type_ = type;
      if (binary && type != 58)
        fail(i, "binary dataset " + std::to_string(type) + "b is not supported (58b is); export the file as ASCII UFF");

      Dataset d;
      d.type = type;
      d.line = static_cast<int>(line_number(open));
      size_t close = i + 1;
      if (binary) {
        d.content = read_58b(i, f.notes);
        close = pos_;  // read_58b leaves pos_ at the closing '-1'
      } else {
        while (has_line(close) && trim(lines_[close]) != "-1") ++close;
        if (!has_line(close)) fail(open, "no closing '-1' before the end of the file");
        begin_ = i + 1;
        pos_ = begin_;
        end_ = close;
        switch (type) {
          case 151:
            d.content = read_151();
            break;
          case 164:
            d.content = read_164();
            break;
          case 15:
            d.content = read_15();
            break;
          case 2411:
            d.content = read_2411();
            break;
          case 55:
            d.content = read_55();
            break;
          case 58:
            d.content = read_58();
            break;
          default: {
            Unsupported u;
            u.header = std::string(lines_[i]);
            for (size_t k = begin_; k < end_; ++k) u.lines.emplace_back(lines_[k]);
            d.content = std::move(u);
          }
        }
      }
      f.datasets.push_back(std::move(d));
      i = close + 1;
    }
    return f;
  }

 private:
  [[noreturn]] void fail(size_t line_index, const std::string& what) const {
    fail_number(line_number(line_index), what);
  }
  [[noreturn]] void fail_number(size_t number, const std::string& what) const {
    throw UffError(file_ + ":" + std::to_string(number) + ": dataset " + std::to_string(type_) + ": " + what);
  }
  [[noreturn]] void fail_outside(size_t line_index, const std::string& what) const {
    throw UffError(file_ + ":" + std::to_string(line_number(line_index)) + ": " + what);
  }

  // ---- lines, split as they are needed (a 58b's bytes are not lines) ------------------------
  // True when line i exists, splitting the text up to it. A trailing '\r' is dropped; a last
  // line without '\n' counts when it is not empty.
  bool has_line(size_t i) {
    while (lines_.size() <= i && !split_done_) {
      const auto nl = text_.find('\n', cursor_);
      std::string_view line =
          text_.substr(cursor_, nl == std::string_view::npos ? std::string_view::npos : nl - cursor_);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (nl == std::string_view::npos) {
        split_done_ = true;
        cursor_ = text_.size();
        if (line.empty()) break;
      } else {
        cursor_ = nl + 1;
      }
      lines_.push_back(line);
      numbers_.push_back(next_number_++);
      ends_.push_back(cursor_);
    }
    return i < lines_.size();
  }
  // Line number (1-based, as an editor counts) of line index i; past the end: the next one.
  size_t line_number(size_t i) const { return i < numbers_.size() ? numbers_[i] : next_number_; }
  // Forgets the lines from index `keep` on and goes on splitting at byte `offset`, whose line
  // number is `number`.
  void resplit(size_t keep, size_t offset, size_t number) {
    lines_.resize(keep);
    numbers_.resize(keep);
    ends_.resize(keep);
    cursor_ = offset;
    next_number_ = number;
    split_done_ = false;
  }

  bool at_end() const { return pos_ >= end_; }

  // The next line of the dataset, for the record named.
  std::pair<std::string_view, size_t> next_line(const std::string& record) {
    if (pos_ >= end_) fail(end_, record + " is missing (the dataset closes here)");
    const size_t at = pos_++;
    return {lines_[at], at};
  }

  std::string text_record(const std::string& record) { return rtrim(next_line(record).first); }

  int int_field(std::string_view line, size_t line_index, size_t b, size_t e, const std::string& what) const {
    const std::string_view f = columns(line, b, e);
    if (trim(f).empty()) return 0;  // a blank field reads as 0 (Fortran I format)
    int v = 0;
    if (!parse_int(f, v))
      fail(line_index, what + " (columns " + std::to_string(b + 1) + "-" + std::to_string(e) +
                           "): expected an integer, got " + shown(f));
    return v;
  }

  // Exactly `count` blank-separated integers on one line.
  std::vector<int> ints_on_line(const std::string& record, size_t count, const std::vector<std::string>& names) {
    const auto [line, at] = next_line(record);
    const auto fs = fields(line);
    if (fs.size() != count)
      fail(at, record + ": expected " + std::to_string(count) + " integers (" + join(names) + "), got " +
                   std::to_string(fs.size()) + " fields: " + shown(line));
    std::vector<int> out(count);
    for (size_t k = 0; k < count; ++k)
      if (!parse_int(fs[k], out[k]))
        fail(at, record + " field " + std::to_string(k + 1) + " (" + names[k] + "): expected an integer, got " +
                     shown(fs[k]));
    return out;
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

  // `count` numbers read line by line (a record that may span lines); a line may not hold more
  // than the record still needs.
  template <class T>
  std::vector<T> values(const std::string& record, size_t count) {
    std::vector<T> out;
    // count comes from the file: reserve no more than the dataset's remaining lines hold as the
    // format writes them (at most 6 per line), so a wrong count is the error below, not gigabytes.
    out.reserve(std::min(count, (end_ > pos_ ? end_ - pos_ : 0) * 6));
    while (out.size() < count) {
      if (pos_ >= end_)
        fail(end_, record + ": expected " + std::to_string(count) + " values, the dataset closes after " +
                       std::to_string(out.size()));
      const size_t at = pos_++;
      const auto fs = fields(lines_[at]);
      if (fs.empty()) continue;
      if (out.size() + fs.size() > count)
        fail(at, record + ": expected " + std::to_string(count) + " values, this line brings the count to " +
                     std::to_string(out.size() + fs.size()));
      for (const auto& f : fs) {
        widest_ = std::max(widest_, f.size());
        T v{};
        bool ok = false;
        if constexpr (std::is_same_v<T, int>)
          ok = parse_int(f, v);
        else
          ok = parse_double(f, v);
        if (!ok)
          fail(at, record + ": value " + std::to_string(out.size() + 1) + ": expected " +
                       (std::is_same_v<T, int> ? "an integer" : "a finite number") + ", got " + shown(f));
        out.push_back(v);
      }
    }
    return out;
  }

  void expect_end(const std::string& after) {
    while (pos_ < end_ && trim(lines_[pos_]).empty()) ++pos_;
    if (pos_ < end_) fail(pos_, "unexpected line after " + after + ": " + shown(lines_[pos_]));
  }

  // --- 151 ---------------------------------------------------------------------------------
  Header151 read_151() {
    Header151 h;
    while (!at_end()) {
      if (h.records.size() == 7) fail(pos_, "unexpected line after record 7: " + shown(lines_[pos_]));
      h.records.push_back(text_record("record " + std::to_string(h.records.size() + 1)));
    }
    return h;
  }

  // --- 164 ---------------------------------------------------------------------------------
  Units164 read_164() {
    Units164 u;
    const auto [line, at] = next_line("record 1 (units code, description, temperature mode)");
    u.code = int_field(line, at, 0, 10, "record 1 field 1 (units code)");
    u.description = std::string(trim(columns(line, 10, 30)));
    u.temperature_mode = int_field(line, at, 30, 40, "record 1 field 3 (temperature mode)");
    const auto f = values<double>("record 2 (length, force, temperature factors)", 3);
    const size_t factors_line = pos_ - 1;
    for (size_t k = 0; k < 3; ++k)
      if (!(f[k] > 0.0))
        fail(factors_line, std::string("record 2: the ") +
                               (k == 0   ? "length"
                                : k == 1 ? "force"
                                         : "temperature") +
                               " factor must be positive, got " + fmt_g(f[k]));
    u.length = f[0];
    u.force = f[1];
    u.temperature = f[2];
    u.temperature_offset = values<double>("record 3 (temperature offset)", 1)[0];
    expect_end("record 3");
    return u;
  }

  // --- 15 ----------------------------------------------------------------------------------
  Nodes read_15() {
    Nodes nodes;
    nodes.type = 15;
    while (!at_end()) {
      const auto [line, at] = next_line("record 1");
      const auto fs = fields(line);
      if (fs.empty()) continue;
      if (fs.size() != 7)
        fail(at,
             "record 1: expected 7 fields (node label, definition and displacement coordinate "
             "systems, color, x, y, z), got " +
                 std::to_string(fs.size()) + ": " + shown(line));
      Node nd;
      int* ints[4] = {&nd.label, &nd.definition_cs, &nd.displacement_cs, &nd.color};
      for (size_t k = 0; k < 4; ++k)
        if (!parse_int(fs[k], *ints[k]))
          fail(at, "record 1 field " + std::to_string(k + 1) + ": expected an integer, got " + shown(fs[k]));
      double* xyz[3] = {&nd.x, &nd.y, &nd.z};
      for (size_t k = 0; k < 3; ++k)
        if (!parse_double(fs[k + 4], *xyz[k]))
          fail(at, "record 1 field " + std::to_string(k + 5) + ": expected a finite number, got " + shown(fs[k + 4]));
      nodes.nodes.push_back(nd);
    }
    return nodes;
  }

  // --- 2411 --------------------------------------------------------------------------------
  Nodes read_2411() {
    Nodes nodes;
    nodes.type = 2411;
    while (!at_end()) {
      if (trim(lines_[pos_]).empty()) {
        ++pos_;
        continue;
      }
      Node nd;
      const auto r1 = ints_on_line(
          "record 1", 4, {"node label", "export coordinate system", "displacement coordinate system", "color"});
      nd.label = r1[0];
      nd.definition_cs = r1[1];
      nd.displacement_cs = r1[2];
      nd.color = r1[3];
      const auto [line, at] = next_line("record 2 (coordinates of node " + std::to_string(nd.label) + ")");
      const auto fs = fields(line);
      if (fs.size() != 3)
        fail(at, "record 2: expected 3 coordinates of node " + std::to_string(nd.label) + ", got " +
                     std::to_string(fs.size()) + " fields: " + shown(line));
      double* xyz[3] = {&nd.x, &nd.y, &nd.z};
      for (size_t k = 0; k < 3; ++k)
        if (!parse_double(fs[k], *xyz[k]))
          fail(at, "record 2 field " + std::to_string(k + 1) + ": expected a finite number, got " + shown(fs[k]));
      nodes.nodes.push_back(nd);
    }
    return nodes;
  }

  // --- 55 ----------------------------------------------------------------------------------
  NodalData55 read_55() {
    NodalData55 d;
    for (size_t k = 0; k < 5; ++k) d.id[k] = text_record("record " + std::to_string(k + 1) + " (ID line)");
    const size_t r6_line = pos_;
    const auto r6 = ints_on_line(
        "record 6", 6,
        {"model type", "analysis type", "data characteristic", "specific data type", "data type", "values per node"});
    d.model_type = r6[0];
    d.analysis_type = r6[1];
    d.data_characteristic = r6[2];
    d.specific_data_type = r6[3];
    d.data_type = r6[4];
    d.values_per_node = r6[5];
    if (d.data_type != 2 && d.data_type != 5)
      fail(r6_line,
           "record 6 field 5 (data type): expected 2 (real) or 5 (complex), got " + std::to_string(d.data_type));
    if (d.values_per_node < 1 || d.values_per_node > 1000)
      fail(r6_line,
           "record 6 field 6 (values per node): expected a positive count, got " + std::to_string(d.values_per_node));
    // Record 7: NINT, NREAL, then NINT integers (8 a line).
    const size_t r7_line = pos_;
    const auto [l7, at7] = next_line("record 7 (number of integer and real values, parameters)");
    const auto f7 = fields(l7);
    int nint = 0, nreal = 0;
    if (f7.size() < 2 || !parse_int(f7[0], nint) || !parse_int(f7[1], nreal))
      fail(at7, "record 7: expected the number of integer values and of real values, got " + shown(l7));
    if (nint < 0 || nint > 1000 || nreal < 0 || nreal > 1000)
      fail(r7_line, "record 7: implausible counts of integer (" + std::to_string(nint) + ") and real (" +
                        std::to_string(nreal) + ") values");
    pos_ = at7;  // re-read record 7 as a whole, spanning lines
    const auto r7 = values<int>("record 7", static_cast<size_t>(nint) + 2);
    d.int_params.assign(r7.begin() + 2, r7.end());
    d.real_params = values<double>("record 8", static_cast<size_t>(nreal));
    const size_t per_node = static_cast<size_t>(d.values_per_node) * (d.is_complex() ? 2 : 1);
    widest_ = 0;
    while (!at_end()) {
      if (trim(lines_[pos_]).empty()) {
        ++pos_;
        continue;
      }
      const auto node = ints_on_line("record 9", 1, {"node number"})[0];
      const auto v = values<double>("record 10 (data at node " + std::to_string(node) + ")", per_node);
      d.nodes.push_back(node);
      for (int k = 0; k < d.values_per_node; ++k) {
        const size_t kk = static_cast<size_t>(k);
        d.values.emplace_back(d.is_complex() ? std::complex<double>(v[2 * kk], v[2 * kk + 1])
                                             : std::complex<double>(v[kk], 0.0));
      }
    }
    d.wide_values = widest_ > 13;  // written in wider fields than 6E13.5: keep them when rewritten
    return d;
  }

  // --- 58 ----------------------------------------------------------------------------------
  AxisUnits read_axis(const std::string& record) {
    const auto [line, at] = next_line(record);
    AxisUnits a;
    a.specific_data_type = int_field(line, at, 0, 10, record + " field 1 (specific data type)");
    a.length_exp = int_field(line, at, 10, 15, record + " field 2 (length units exponent)");
    a.force_exp = int_field(line, at, 15, 20, record + " field 3 (force units exponent)");
    a.temperature_exp = int_field(line, at, 20, 25, record + " field 4 (temperature units exponent)");
    a.label = std::string(trim(columns(line, 26, 46)));
    a.units_label = std::string(trim(columns(line, 47, std::string_view::npos)));
    if (a.label.empty()) a.label = "NONE";
    if (a.units_label.empty()) a.units_label = "NONE";
    return a;
  }

  // Record 6 field `field` (an entity name, A10 in columns b+1..b+10) followed by a node number
  // (I10) that does not read as an integer: when the name fills its 10 columns, it ran over them.
  void check_entity_overflow(std::string_view line, size_t at, size_t b, int field, const char* name,
                             const char* next) const {
    const std::string_view node = columns(line, b + 10, b + 20);
    int v = 0;
    if (trim(node).empty() || parse_int(node, v) || line.size() < b + 10 || line[b + 9] == ' ') return;
    std::string_view run = columns(line, b, std::string_view::npos);
    const auto blank = run.find(' ', 10);
    if (blank != std::string_view::npos) run = run.substr(0, blank);
    fail(at, "record 6 field " + std::to_string(field) + " (" + name + ", columns " + std::to_string(b + 1) + "-" +
                 std::to_string(b + 10) + "): " + shown(run) + " overflows its 10 columns into field " +
                 std::to_string(field + 1) + " (" + next + ", columns " + std::to_string(b + 11) + "-" +
                 std::to_string(b + 20) +
                 "); an entity name has at most 10 characters (rename the point in the "
                 "exporting program)");
  }

  // Records 1-11 of dataset 58 (ASCII in 58 and 58b); returns the number of values.
  size_t read_58_header(Function58& f) {
    for (size_t k = 0; k < 5; ++k) f.id[k] = text_record("record " + std::to_string(k + 1) + " (ID line)");
    {
      const auto [line, at] = next_line("record 6 (DOF identification)");
      const std::string r = "record 6 field ";
      f.function_type = int_field(line, at, 0, 5, r + "1 (function type)");
      f.function_id = int_field(line, at, 5, 15, r + "2 (function identification number)");
      f.version = int_field(line, at, 15, 20, r + "3 (version number)");
      f.load_case = int_field(line, at, 20, 30, r + "4 (load case)");
      f.response_entity = std::string(trim(columns(line, 31, 41)));
      check_entity_overflow(line, at, 31, 5, "response entity name", "response node");
      f.response_node = int_field(line, at, 41, 51, r + "6 (response node)");
      f.response_direction = int_field(line, at, 51, 55, r + "7 (response direction)");
      f.reference_entity = std::string(trim(columns(line, 56, 66)));
      check_entity_overflow(line, at, 56, 8, "reference entity name", "reference node");
      f.reference_node = int_field(line, at, 66, 76, r + "9 (reference node)");
      f.reference_direction = int_field(line, at, 76, 80, r + "10 (reference direction)");
      if (f.response_entity.empty()) f.response_entity = "NONE";
      if (f.reference_entity.empty()) f.reference_entity = "NONE";
      if (std::abs(f.response_direction) > 6)
        fail(at, "record 6 field 7 (response direction): expected -6..6, got " + std::to_string(f.response_direction));
      if (std::abs(f.reference_direction) > 6)
        fail(at,
             "record 6 field 10 (reference direction): expected -6..6, got " + std::to_string(f.reference_direction));
    }
    size_t n = 0;
    {
      const auto [line, at] = next_line("record 7 (data form)");
      const auto fs = fields(line);
      if (fs.size() != 6)
        fail(at,
             "record 7: expected 6 fields (ordinate data type, number of values, abscissa "
             "spacing, abscissa minimum, increment, z-axis value), got " +
                 std::to_string(fs.size()) + ": " + shown(line));
      int count = 0, spacing = 0;
      if (!parse_int(fs[0], f.ordinate_data_type))
        fail(at, "record 7 field 1 (ordinate data type): expected an integer, got " + shown(fs[0]));
      if (!parse_int(fs[1], count))
        fail(at, "record 7 field 2 (number of values): expected an integer, got " + shown(fs[1]));
      if (!parse_int(fs[2], spacing))
        fail(at, "record 7 field 3 (abscissa spacing): expected an integer, got " + shown(fs[2]));
      double* r[3] = {&f.abscissa_min, &f.abscissa_increment, &f.z_axis_value};
      const char* names[3] = {"abscissa minimum", "abscissa increment", "z-axis value"};
      for (size_t k = 0; k < 3; ++k)
        if (!parse_double(fs[k + 3], *r[k]))
          fail(at, "record 7 field " + std::to_string(k + 4) + " (" + names[k] + "): expected a finite number, got " +
                       shown(fs[k + 3]));
      const int t = f.ordinate_data_type;
      if (t != 2 && t != 4 && t != 5 && t != 6)
        fail(at,
             "record 7 field 1 (ordinate data type): expected 2 (real single), 4 (real "
             "double), 5 (complex single) or 6 (complex double), got " +
                 std::to_string(t));
      if (spacing != 0 && spacing != 1)
        fail(at,
             "record 7 field 3 (abscissa spacing): expected 0 (uneven) or 1 (even), got " + std::to_string(spacing));
      if (count < 1)
        fail(at, "record 7 field 2 (number of values): expected a positive count, got " + std::to_string(count));
      f.even = spacing == 1;
      if (f.even && count > 1 && !(f.abscissa_increment > 0.0))
        fail(at,
             "record 7 field 5 (abscissa increment): expected a positive increment for even "
             "spacing, got " +
                 fmt_g(f.abscissa_increment));
      n = static_cast<size_t>(count);
    }
    f.abscissa = read_axis("record 8 (abscissa data characteristics)");
    f.ordinate = read_axis("record 9 (ordinate data characteristics)");
    f.denominator = read_axis("record 10 (ordinate denominator data characteristics)");
    f.z_axis = read_axis("record 11 (z-axis data characteristics)");
    return n;
  }

  // Values of record 12 per abscissa point: (x,) re (, im).
  static size_t values_per_point(const Function58& f) { return (f.is_complex() ? 2u : 1u) + (f.even ? 0u : 1u); }

  // x and y from the values of record 12; the abscissa of uneven data must increase.
  void fill_58(Function58& f, const std::vector<double>& v, size_t n, size_t data_number) const {
    const size_t per = values_per_point(f);
    f.x.resize(n);
    f.y.resize(n);
    for (size_t k = 0; k < n; ++k) {
      const double* p = v.data() + k * per;
      size_t c = 0;
      f.x[k] = f.even ? f.abscissa_min + static_cast<double>(k) * f.abscissa_increment : p[c++];
      const double re = p[c++];
      const double im = f.is_complex() ? p[c] : 0.0;
      f.y[k] = {re, im};
    }
    if (!f.even)
      for (size_t k = 1; k < n; ++k)
        if (!(f.x[k] > f.x[k - 1]))
          fail_number(data_number, "record 12: the abscissa must increase, value " + std::to_string(k + 1) + " (" +
                                       fmt_g(f.x[k]) + ") follows " + fmt_g(f.x[k - 1]));
  }

  Function58 read_58() {
    Function58 f;
    const size_t n = read_58_header(f);
    const size_t data_line = pos_;
    const auto v = values<double>("record 12 (data values)", n * values_per_point(f));
    expect_end("record 12");
    fill_58(f, v, n, line_number(data_line));
    return f;
  }

  // Up to 16 bytes at an offset, printable ASCII as it is, the rest as \xNN.
  std::string bytes_at(size_t offset) const {
    if (offset >= text_.size()) return "the end of the file";
    std::string s = "'";
    for (size_t k = offset; k < std::min(text_.size(), offset + 16); ++k) {
      const auto c = static_cast<unsigned char>(text_[k]);
      if (c >= 0x20 && c < 0x7f) {
        s += static_cast<char>(c);
      } else {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02X", c);
        s += buf;
      }
    }
    return s + (offset + 16 < text_.size() ? "...'" : "'");
  }

  // Dataset 58b. The ID line (line index `id`): "58b", byte order (1 little-endian, 2
  // big-endian), floating-point format (2 IEEE 754), ASCII lines that follow (11), bytes of
  // binary data, 4 unused fields. Then records 1-11 in ASCII, then record 12 as bytes, each value
  // at the precision of the ordinate data type (4 or 8 bytes, the abscissa of uneven data too), in
  // the order of the ASCII record; then the closing '-1'. Record 7 says how many bytes there are:
  // the ID line's count is checked against it, not trusted (Test.Lab and old pyuff write counts
  // that disagree), and line ends between the bytes and the closing '-1' are skipped (Test.Lab
  // writes one; the definition none). Leaves pos_ at the closing '-1'.
  Function58 read_58b(size_t id, std::vector<std::string>& notes) {
    const auto idf = fields(trim(lines_[id]));
    const char* names[4] = {"byte ordering", "floating-point format", "number of ASCII lines", "number of bytes"};
    long long v[4] = {0, 0, 0, 0};
    for (size_t k = 0; k < 4; ++k) {
      int x = 0;
      if (idf.size() <= k + 1)
        fail(id, "the 58b line: field " + std::to_string(k + 3) + " (" + names[k] +
                     ") is missing; a 58b line gives byte ordering, floating-point format, ASCII lines and bytes "
                     "(format I6,A1,I6,I6,I12,I12,...), got " +
                     shown(lines_[id]));
      if (!parse_int(idf[k + 1], x) || x < 0)
        fail(id, "the 58b line: field " + std::to_string(k + 3) + " (" + names[k] +
                     "): expected a non-negative integer, got " + shown(idf[k + 1]));
      v[k] = x;
    }
    if (v[0] != 1 && v[0] != 2)
      fail(id, "the 58b line: field 3 (byte ordering): expected 1 (little-endian) or 2 (big-endian), got " +
                   std::to_string(v[0]));
    if (v[1] != 2)
      fail(id, "the 58b line: field 4 (floating-point format): expected 2 (IEEE 754), got " + std::to_string(v[1]) +
                   (v[1] == 1   ? " (DEC VMS)"
                    : v[1] == 3 ? " (IBM 370)"
                                : "") +
                   ", which is not read; export the file as ASCII UFF");
    if (v[2] != 11)
      fail(id, "the 58b line: field 5 (number of ASCII lines): expected 11 (records 1-11 of dataset 58), got " +
                   std::to_string(v[2]));
    const bool big = v[0] == 2;
    const auto stated = static_cast<size_t>(v[3]);

    // Records 1-11: the 11 lines after the ID line, or fewer when a '-1' or the end comes first.
    size_t last = id;
    while (last < id + 11 && has_line(last + 1) && trim(lines_[last + 1]) != "-1") ++last;
    if (last < id + 11)
      fail(last + 1, "record " + std::to_string(last - id + 1) + " is missing: the " +
                         (has_line(last + 1) ? "dataset closes" : "file ends") +
                         " before it (a 58b has 11 ASCII records after the 58b line, then the binary data)");
    begin_ = id + 1;
    pos_ = begin_;
    end_ = last + 1;
    Function58 f;
    f.binary_byte_order = big ? 2 : 1;
    const size_t n = read_58_header(f);

    // Record 12: the bytes right after the line end of record 11.
    const size_t width = f.is_double() ? 8 : 4;
    const size_t count = n * values_per_point(f);
    const size_t need = count * width;
    const size_t start = ends_[last];
    const size_t data_number = line_number(last) + 1;
    const std::string what = std::to_string(count) + " values of " + std::to_string(width) + " bytes (" +
                             std::to_string(n) + " points, ordinate data type " + std::to_string(f.ordinate_data_type) +
                             " in record 7) = " + std::to_string(need) + " bytes";
    const size_t have = text_.size() - start;
    if (have < need)
      fail_number(data_number,
                  "record 12 (binary data): expected " + what +
                      (stated != need ? " (the 58b line says " + std::to_string(stated) + ")" : std::string()) +
                      ", the file ends after " + std::to_string(have));
    std::vector<double> vals(count);
    const auto* p = reinterpret_cast<const unsigned char*>(text_.data() + start);
    for (size_t k = 0; k < count; ++k, p += width) {
      uint64_t u = 0;
      for (size_t b = 0; b < width; ++b) u |= static_cast<uint64_t>(p[b]) << (8 * (big ? width - 1 - b : b));
      const double x = width == 8 ? std::bit_cast<double>(u) : std::bit_cast<float>(static_cast<uint32_t>(u));
      if (!std::isfinite(x))
        fail_number(data_number, "record 12 (binary data): value " + std::to_string(k + 1) + " (bytes " +
                                     std::to_string(k * width + 1) + "-" + std::to_string((k + 1) * width) +
                                     ") is not a finite number (" + (std::isnan(x) ? "NaN" : "infinite") + ")");
      vals[k] = x;
    }
    // After the bytes: optional line ends, then the closing '-1' on a line of its own (or at the end
    // of the file without a line end).
    size_t after = start + need;
    const auto newlines = static_cast<size_t>(std::count(text_.begin() + static_cast<std::ptrdiff_t>(start),
                                                         text_.begin() + static_cast<std::ptrdiff_t>(after), '\n'));
    size_t number = data_number + newlines;
    size_t q = after;
    while (q < text_.size() && (text_[q] == '\r' || text_[q] == '\n')) number += text_[q++] == '\n' ? 1 : 0;
    resplit(last + 1, q, number);
    // The closing delimiter as the definition writes it, "    -1" (I6): a looser match could take
    // the tail of a short block ("-1" after four blanks read as a value) for it.
    const std::string_view closing = has_line(last + 1) ? lines_[last + 1] : std::string_view{};
    if (closing.substr(0, 6) != "    -1" || !trim(closing.substr(std::min<size_t>(6, closing.size()))).empty()) {
      std::string m = "record 12 (binary data): expected " + what + ", then the closing '    -1', got " + bytes_at(q) +
                      " after them";
      if (stated != need) m += "; the 58b line says " + std::to_string(stated) + " bytes";
      if (stated != need && stated <= have) {
        const std::string_view rest = text_.substr(start + stated, 8);
        if (rest.substr(0, 6) == "    -1" || trim(rest).substr(0, 2) == "-1")
          m += ", and the closing '-1' follows that many: record 7 and the byte count disagree";
      }
      fail_number(number, m);
    }
    pos_ = last + 1;
    if (stated != need)
      notes.push_back(file_ + ":" + std::to_string(line_number(id)) + ": dataset 58: the 58b line says " +
                      std::to_string(stated) + " bytes of binary data, record 7 " + what +
                      "; read as record 7 says (the closing '-1' follows them)");
    fill_58(f, vals, n, data_number);
    return f;
  }

  std::string_view text_;
  std::string file_;
  std::vector<std::string_view> lines_;
  std::vector<size_t> numbers_;  // line number of each line (1-based)
  std::vector<size_t> ends_;     // offset just past each line's '\n'
  size_t cursor_ = 0, next_number_ = 1;
  bool split_done_ = false;
  int type_ = 0;
  size_t begin_ = 0, pos_ = 0, end_ = 0;
  size_t widest_ = 0;  // longest number read by values() since reset
};

// ---------------------------------------------------------------------------------------------
// Writer.

class Writer {
 public:
  std::string str() && { return std::move(out_); }

  void line(const std::string& s) {
    out_ += s;
    out_ += '\n';
  }
  template <class... A>
  void printf(const char* format, A... args) {
    char buf[256];
    const int n = std::snprintf(buf, sizeof buf, format, args...);
    if (n > 0) out_.append(buf, std::min(static_cast<size_t>(n), sizeof buf - 1));
  }
  void open(int type) { printf("%6d\n%6d\n", -1, type); }
  void close() { printf("%6d\n", -1); }

  // Numbers in fields of the given printf format, `per_line` a line.
  void numbers(const std::vector<double>& v, const char* format, size_t per_line, bool d_exponent = false) {
    for (size_t k = 0; k < v.size(); ++k) {
      number(v[k], format, d_exponent);
      if ((k + 1) % per_line == 0 || k + 1 == v.size()) out_ += '\n';
    }
  }
  void number(double x, const char* format, bool d_exponent = false) {
    char buf[64];
    const int n = std::snprintf(buf, sizeof buf, format, x);
    if (d_exponent)
      for (int k = 0; k < n; ++k)
        if (buf[k] == 'E') buf[k] = 'D';
    out_.append(buf, static_cast<size_t>(std::max(n, 0)));
  }
  void ints(const std::vector<int>& v, size_t per_line) {
    for (size_t k = 0; k < v.size(); ++k) {
      printf("%10d", v[k]);
      if ((k + 1) % per_line == 0 || k + 1 == v.size()) out_ += '\n';
    }
  }

 private:
  std::string out_;
};

std::string fit(const std::string& s, size_t width) {
  std::string t = s.substr(0, std::min(s.size(), width));
  return t;
}

void write_151(Writer& w, const Header151& h) {
  w.open(151);
  for (const auto& r : h.records) w.line(r);
  w.close();
}

void write_164(Writer& w, const Units164& u) {
  w.open(164);
  if (u.temperature_mode != 0)
    w.printf("%10d%-20s%10d\n", u.code, fit(u.description, 20).c_str(), u.temperature_mode);
  else
    w.printf("%10d%-20s\n", u.code, fit(u.description, 20).c_str());
  w.numbers({u.length, u.force, u.temperature}, "%25.17E", 3, true);
  w.numbers({u.temperature_offset}, "%25.17E", 1, true);
  w.close();
}

void write_nodes(Writer& w, const Nodes& nodes) {
  w.open(nodes.type == 15 ? 15 : 2411);
  for (const auto& n : nodes.nodes) {
    if (nodes.type == 15) {
      w.printf("%10d%10d%10d%10d", n.label, n.definition_cs, n.displacement_cs, n.color);
      w.numbers({n.x, n.y, n.z}, "%13.5E", 3);
    } else {
      w.printf("%10d%10d%10d%10d\n", n.label, n.definition_cs, n.displacement_cs, n.color);
      w.numbers({n.x, n.y, n.z}, "%25.16E", 3, true);
    }
  }
  w.close();
}

void write_55(Writer& w, const NodalData55& d) {
  w.open(55);
  for (const auto& id : d.id) w.line(id);
  w.printf("%10d%10d%10d%10d%10d%10d\n", d.model_type, d.analysis_type, d.data_characteristic, d.specific_data_type,
           d.data_type, d.values_per_node);
  std::vector<int> r7 = {static_cast<int>(d.int_params.size()), static_cast<int>(d.real_params.size())};
  r7.insert(r7.end(), d.int_params.begin(), d.int_params.end());
  w.ints(r7, 8);
  w.numbers(d.real_params, "%13.5E", 6);
  const size_t ndv = static_cast<size_t>(d.values_per_node);
  for (size_t i = 0; i < d.nodes.size(); ++i) {
    w.printf("%10d\n", d.nodes[i]);
    std::vector<double> v;
    for (size_t k = 0; k < ndv; ++k) {
      const auto c = d.values[i * ndv + k];
      v.push_back(c.real());
      if (d.is_complex()) v.push_back(c.imag());
    }
    if (d.wide_values)
      w.numbers(v, "%25.16E", 3);
    else
      w.numbers(v, "%13.5E", 6);
  }
  w.close();
}

void write_axis(Writer& w, const AxisUnits& a) {
  w.printf("%10d%5d%5d%5d %-20s %-20s\n", a.specific_data_type, a.length_exp, a.force_exp, a.temperature_exp,
           fit(a.label, 20).c_str(), fit(a.units_label, 20).c_str());
}

void write_58(Writer& w, const Function58& f) {
  if (f.x.size() != f.y.size() || f.y.empty())
    throw std::invalid_argument("dataset 58: abscissa and ordinate must have the same, positive length");
  const int t = f.ordinate_data_type;
  if (t != 2 && t != 4 && t != 5 && t != 6)
    throw std::invalid_argument("dataset 58: ordinate data type must be 2, 4, 5 or 6");
  w.open(58);
  for (const auto& id : f.id) w.line(id);
  w.printf("%5d%10d%5d%10d %-10s%10d%4d %-10s%10d%4d\n", f.function_type, f.function_id, f.version, f.load_case,
           fit(f.response_entity, 10).c_str(), f.response_node, f.response_direction,
           fit(f.reference_entity, 10).c_str(), f.reference_node, f.reference_direction);
  w.printf("%10d%10d%10d", t, static_cast<int>(f.y.size()), f.even ? 1 : 0);
  w.number(f.even ? f.abscissa_min : 0.0, "%13.5E");
  w.number(f.even ? f.abscissa_increment : 0.0, "%13.5E");
  w.number(f.z_axis_value, "%13.5E");
  w.line("");
  write_axis(w, f.abscissa);
  write_axis(w, f.ordinate);
  write_axis(w, f.denominator);
  write_axis(w, f.z_axis);
  const bool cplx = f.is_complex();
  const size_t n = f.y.size();
  if (!f.is_double()) {
    std::vector<double> v;
    v.reserve(n * 3);
    for (size_t k = 0; k < n; ++k) {
      if (!f.even) v.push_back(f.x[k]);
      v.push_back(f.y[k].real());
      if (cplx) v.push_back(f.y[k].imag());
    }
    w.numbers(v, "%13.5E", 6);
  } else if (f.even) {
    std::vector<double> v;
    v.reserve(n * 2);
    for (size_t k = 0; k < n; ++k) {
      v.push_back(f.y[k].real());
      if (cplx) v.push_back(f.y[k].imag());
    }
    w.numbers(v, "%20.12E", 4);
  } else if (!cplx) {  // 2(E13.5,E20.12)
    for (size_t k = 0; k < n; ++k) {
      w.number(f.x[k], "%13.5E");
      w.number(f.y[k].real(), "%20.12E");
      if (k % 2 == 1 || k + 1 == n) w.line("");
    }
  } else {  // E13.5,2E20.12
    for (size_t k = 0; k < n; ++k) {
      w.number(f.x[k], "%13.5E");
      w.number(f.y[k].real(), "%20.12E");
      w.number(f.y[k].imag(), "%20.12E");
      w.line("");
    }
  }
  w.close();
}

}  // namespace

// ---- NodalData55 -------------------------------------------------------------------------------

double NodalData55::frequency_hz() const {
  if (is_complex_mode()) return std::abs(eigenvalue()) / (2.0 * std::numbers::pi);
  return real_param(0);
}

double NodalData55::viscous_damping_ratio() const {
  if (is_complex_mode()) {
    const double w = std::abs(eigenvalue());
    return w > 0.0 ? -eigenvalue().real() / w : 0.0;
  }
  return is_normal_mode() ? real_param(2) : 0.0;
}

// ---- File ----------------------------------------------------------------------------------------

Units164 File::units_for(size_t i) const {
  Units164 u;
  for (size_t k = 0; k < std::min(i, datasets.size()); ++k)
    if (const auto* x = std::get_if<Units164>(&datasets[k].content)) u = *x;
  return u;
}

bool File::has_units() const {
  return std::any_of(datasets.begin(), datasets.end(),
                     [](const Dataset& d) { return std::holds_alternative<Units164>(d.content); });
}

File parse(std::string_view text, const std::string& file_name) { return Reader(text, file_name).read(); }

File read(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw UffError(path.string() + ": is a directory, expected a UFF file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UffError(path.string() + ": cannot open the file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw UffError(path.string() + ": read error");
  const std::string text = ss.str();
  // Not even a delimiter line: nothing of a UFF file (a file of no datasets still has none).
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw UffError(path.string() + ": empty file, expected UFF datasets (lines of '    -1' around each)");
  return parse(text, path.string());
}

std::string format(const File& file) {
  Writer w;
  for (const auto& d : file.datasets) {
    std::visit(
        [&](const auto& c) {
          using T = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<T, Header151>)
            write_151(w, c);
          else if constexpr (std::is_same_v<T, Units164>)
            write_164(w, c);
          else if constexpr (std::is_same_v<T, Nodes>)
            write_nodes(w, c);
          else if constexpr (std::is_same_v<T, NodalData55>)
            write_55(w, c);
          else if constexpr (std::is_same_v<T, Function58>)
            write_58(w, c);
          else {
            w.printf("%6d\n", -1);
            w.line(c.header.empty() ? std::to_string(d.type) : c.header);
            for (const auto& l : c.lines) w.line(l);
            w.close();
          }
        },
        d.content);
  }
  return std::move(w).str();
}

void write(const std::filesystem::path& path, const File& file) {
  const std::string text = format(file);
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw UffError(path.string() + ": cannot open the file for writing");
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw UffError(path.string() + ": write error");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw UffError(path.string() + ": cannot replace the file: " + ec.message());
  }
}

// ---- helpers ---------------------------------------------------------------------------------------

std::string direction_name(int direction) {
  static const char* names[] = {"scalar", "X", "Y", "Z", "RX", "RY", "RZ"};
  if (direction == 0) return "scalar";
  if (std::abs(direction) > 6) return "?" + std::to_string(direction);
  return std::string(direction > 0 ? "+" : "-") + names[std::abs(direction)];
}

int parse_direction(const std::string& text) {
  std::string t(trim(text));
  int value = 0;
  if (parse_int(t, value) || (t.size() > 1 && t[0] == '-' && parse_int(t, value))) {
    if (std::abs(value) > 6) throw std::invalid_argument("direction code must be -6..6");
    return value;
  }
  int sign = 1;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    sign = t.front() == '-' ? -1 : 1;
    t.erase(0, 1);
  } else if (!t.empty() && (t.back() == '+' || t.back() == '-')) {
    sign = t.back() == '-' ? -1 : 1;
    t.pop_back();
  }
  for (auto& c : t) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  static const char* names[] = {"X", "Y", "Z", "RX", "RY", "RZ"};
  for (int k = 0; k < 6; ++k)
    if (t == names[k]) return sign * (k + 1);
  if (t == "SCALAR") return 0;
  throw std::invalid_argument("expected a direction such as \"+Z\", \"-X\", \"+RY\" or a code -6..6, got \"" + text +
                              "\"");
}

std::string function_type_name(int type) {
  switch (type) {
    case 0:
      return "general";
    case 1:
      return "time response";
    case 2:
      return "auto spectrum";
    case 3:
      return "cross spectrum";
    case 4:
      return "FRF";
    case 5:
      return "transmissibility";
    case 6:
      return "coherence";
    case 7:
      return "auto correlation";
    case 8:
      return "cross correlation";
    case 9:
      return "PSD";
    case 10:
      return "ESD";
    case 11:
      return "probability density";
    case 12:
      return "spectrum";
    case 13:
      return "cumulative frequency distribution";
    case 14:
      return "peaks valley";
    case 15:
      return "stress/cycles";
    case 16:
      return "strain/cycles";
    case 17:
      return "orbit";
    case 18:
      return "mode indicator function";
    case 19:
      return "force pattern";
    case 20:
      return "partial power";
    case 21:
      return "partial coherence";
    case 22:
      return "eigenvalue";
    case 23:
      return "eigenvector";
    case 24:
      return "shock response spectrum";
    case 25:
      return "FIR filter";
    case 26:
      return "multiple coherence";
    case 27:
      return "order function";
    default:
      return "function type " + std::to_string(type);
  }
}

std::string data_type_name(int type) {
  switch (type) {
    case 0:
      return "unknown";
    case 1:
      return "general";
    case 2:
      return "stress";
    case 3:
      return "strain";
    case 5:
      return "temperature";
    case 6:
      return "heat flux";
    case 8:
      return "displacement";
    case 9:
      return "reaction force";
    case 11:
      return "velocity";
    case 12:
      return "acceleration";
    case 13:
      return "excitation force";
    case 15:
      return "pressure";
    case 16:
      return "mass";
    case 17:
      return "time";
    case 18:
      return "frequency";
    case 19:
      return "rpm";
    case 20:
      return "order";
    case 21:
      return "sound pressure";
    case 22:
      return "sound intensity";
    case 23:
      return "sound power";
    default:
      return "data type " + std::to_string(type);
  }
}

double si_factor(const Units164& u, int length_exp, int force_exp, int temperature_exp) {
  return std::pow(u.length, -length_exp) * std::pow(u.force, -force_exp) * std::pow(u.temperature, -temperature_exp);
}

std::array<int, 3> axis_exponents(const AxisUnits& a) {
  if (a.length_exp != 0 || a.force_exp != 0 || a.temperature_exp != 0)
    return {a.length_exp, a.force_exp, a.temperature_exp};
  switch (a.specific_data_type) {
    case 8:
    case 11:
    case 12:
      return {1, 0, 0};  // displacement, velocity, acceleration
    case 9:
    case 13:
      return {0, 1, 0};  // forces
    case 2:
    case 15:
    case 21:
      return {-2, 1, 0};  // stress, pressure
    case 16:
      return {-1, 1, 0};  // mass = force s^2 / length
    default:
      return {0, 0, 0};
  }
}

double ordinate_si_factor(const Function58& f, const Units164& units) {
  const auto n = axis_exponents(f.ordinate);
  const auto d = axis_exponents(f.denominator);
  return si_factor(units, n[0] - d[0], n[1] - d[1], n[2] - d[2]);
}

std::string to_utf8(std::string_view text) {
  // Valid UTF-8 is kept as it is.
  bool valid = true;
  for (size_t i = 0; i < text.size() && valid;) {
    const auto c = static_cast<unsigned char>(text[i]);
    size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (len == 0 || i + len > text.size()) {
      valid = false;
      break;
    }
    for (size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) valid = false;
    i += len;
  }
  if (valid) return std::string(text);
  std::string out;
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out += ch;
    } else {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

}  // namespace taxi::modal::uff
