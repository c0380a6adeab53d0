#pragma once
// An editable case file: read a case's TOML, change, add or remove keys by dotted path, turn a
// same_as gear into its own copy, add a mode, write the result as a case file that every command
// runs, or load it as a Case with the loader's validation (format: cases/README.md).
//
// Key paths: dotted, as in the loader's messages, with two conveniences:
//   gear.<point>.<...>        the [[gear]] at that point    "gear.left_main.strut.friction.breakaway_n"
//   extra_mode.<name>.<...>   the [[extra_mode]] of that name             "extra_mode.X1.freq_hz"
//   name[i]                   the i-th element (from 1) of an array  "modes.table[2].freq_hz",
//                             "gear[3].tyre.damping_n_s_per_m", "gear.nose_gear.strut_to_wheel_ratio_table.ratio[2]"
// Reading (get_*, has) a key of a same_as gear reads the gear it copies; changing it is an error
// until unshare_gear makes the gear its own copy. Every error is a CaseError naming the case
// file and the key.
//
// toml++ stays behind the pimpl: this header is included by targets that do not link it.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cases/case.hpp"

namespace taxi::cases {

// A mode the GVT table lacks ([[extra_mode]] in the case file; the diagnosis' missing_mode).
struct ExtraMode {
  std::string name;
  std::string description;
  std::string symmetry;           // "S", "A" or ""
  double freq_hz = 0.0;           // suspended (GVT) frequency, as in the mode table
  double gen_mass_kg = 0.0;       // generalized mass for the shape as given
  double damping_pct_crit = 0.0;  // % of critical
  // Vertical displacement per unit modal coordinate at the named points; points not listed: 0.
  std::vector<std::pair<std::string, double>> shape;
};

// How write() rewrites the relative CSV paths (`file` keys) of the original case:
//   absolute: the absolute path of the CSV in the original folder (the written case can then be
//             moved anywhere; the default, what taxi diagnose writes);
//   relative: the path relative to the folder of the written file (both trees must then keep
//             their relative position, as cases/yf16_linear -> ../yf16/modes.csv).
// Absolute paths are kept as they are either way. CSVs are never copied.
enum class CsvPaths { absolute, relative };

class CaseDocument {
 public:
  // Parses the case file (TOML syntax only; load() validates). CaseError if unreadable.
  static CaseDocument read(const std::filesystem::path& path);

  CaseDocument(const CaseDocument& other);
  CaseDocument& operator=(const CaseDocument& other);
  CaseDocument(CaseDocument&&) noexcept;
  CaseDocument& operator=(CaseDocument&&) noexcept;
  ~CaseDocument();

  // The file it was read from.
  [[nodiscard]] const std::filesystem::path& source() const;

  // Sets the key, replacing its value (of any type) or adding it to an existing table. With
  // create = true, missing tables on the way are created; without, they are an error naming the
  // key. An index past the end of an array, a gear point or extra-mode name that does not exist,
  // or a key that names a table are errors either way.
  void set(const std::string& key, double value, bool create = false);
  void set(const std::string& key, int value, bool create = false);  // a TOML integer
  void set(const std::string& key, bool value, bool create = false);
  void set(const std::string& key, const std::string& value, bool create = false);
  void set(const std::string& key, const char* value, bool create = false);
  void set(const std::string& key, const std::vector<double>& values, bool create = false);
  void set(const std::string& key, const std::vector<std::string>& values, bool create = false);

  [[nodiscard]] bool has(const std::string& key) const;
  // The number at the key (TOML integer or float); CaseError if absent or not a number.
  [[nodiscard]] double get_number(const std::string& key) const;
  // The string at the key; CaseError if absent or not a string.
  [[nodiscard]] std::string get_string(const std::string& key) const;
  // Removes the key (a value or a whole table); false if it was not there.
  bool remove(const std::string& key);

  // Turns the same_as gear at `point` into an explicit copy of the gear it names (following a
  // chain of same_as), so that its parameters can differ. False if it was not a same_as gear.
  bool unshare_gear(const std::string& point);
  // Appends an [[extra_mode]] (validated by load(): unique name, known points, ...).
  void add_extra_mode(const ExtraMode& mode);

  // The document as TOML text for a file at `target` (CSV paths rewritten as `paths` says).
  [[nodiscard]] std::string text(const std::filesystem::path& target, CsvPaths paths = CsvPaths::absolute) const;
  // Writes text(path, paths) to `path` (a temporary next to it, renamed when complete).
  void write(const std::filesystem::path& path, CsvPaths paths = CsvPaths::absolute) const;

  // The Case, validated exactly as load_case(source()) would validate the edited file; messages
  // name the original file (and the line of every key that came from it).
  [[nodiscard]] Case load() const;

 private:
  struct Impl;
  explicit CaseDocument(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace taxi::cases
