#pragma once
// Shared by the fuzz targets: a private scratch directory (the readers under test take paths)
// and the split of one fuzz input into several named files.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace taxi::fuzz {

// One directory per fuzzer process, made on first use and emptied by each input that writes
// files, so nothing of a previous input leaks into the next one.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/taxi-fuzz-XXXXXX";
    if (mkdtemp(tmpl.data()) == nullptr) std::abort();
    return std::filesystem::path(tmpl);
  }();
  return dir;
}

inline void clear_scratch_dir() {
  for (const auto& entry : std::filesystem::directory_iterator(scratch_dir())) std::filesystem::remove_all(entry);
}

inline void write_file(const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

// The readers open whatever path the text names. Inputs that could name a file outside the
// scratch directory (an absolute or parent path such as /dev/zero) are skipped: reading
// /dev/zero for ever is not a bug of the reader.
inline bool names_outside_files(std::string_view path) {
  return path.find('/') != std::string_view::npos || path.find('~') != std::string_view::npos;
}

struct NamedFile {
  std::string name;
  std::string text;
};

// Splits "<main text>\n--- name.csv\n<text>\n--- other.csv\n<text>..." into the main file and
// named files. A marker is a line "--- " followed by a plain file name (letters, digits, '_',
// '-', '.'); anything else stays text, so the mutator can break markers without losing input.
inline std::vector<NamedFile> split_files(std::string_view input, const std::string& main_name) {
  std::vector<NamedFile> files{{main_name, {}}};
  std::size_t pos = 0;
  while (pos < input.size()) {
    std::size_t eol = input.find('\n', pos);
    const std::size_t end = eol == std::string_view::npos ? input.size() : eol + 1;
    std::string_view line = input.substr(pos, end - pos);
    std::string_view name = line.substr(0, line.find_last_not_of("\r\n") + 1);
    bool marker = name.size() > 4 && name.substr(0, 4) == "--- ";
    if (marker) {
      name.remove_prefix(4);
      for (char c : name) {
        const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                           c == '-' || c == '.';
        if (!plain) marker = false;
      }
      if (name == "." || name == ".." || name == main_name) marker = false;
    }
    if (marker) {
      files.push_back({std::string(name), {}});
    } else {
      files.back().text.append(line);
    }
    pos = end;
  }
  return files;
}

}  // namespace taxi::fuzz
