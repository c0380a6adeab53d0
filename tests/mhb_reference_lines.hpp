#pragma once
// The sidecar of a committed balance reference (tests/data/mhb_reference/<name>.lines.csv, its
// README): per line the frequency, whether the first run passed the steady test (steady_a), and
// the class (steady, stationary, approximate, unreliable).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace taxi::testing_support {

struct ReferenceLine {
  std::string freq_hz;
  bool steady_a = false;
  std::string cls;
};

inline std::vector<ReferenceLine> reference_lines(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<ReferenceLine> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    ReferenceLine r;
    std::string steady;
    std::getline(ss, r.freq_hz, ',');
    std::getline(ss, steady, ',');
    r.steady_a = steady == "1";
    r.cls = line.substr(line.rfind(',') + 1);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace taxi::testing_support
