#include "modal/gvt_tables.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace taxi::modal {
namespace {

std::string num(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s(buf.data(), res.ptr);
  // Keep a decimal point or an exponent so the column reads as a real number.
  if (s.find_first_of(".eE") == std::string::npos && s.find_first_of("ni") == std::string::npos) s += ".0";
  return s;
}

std::string name_cell(const std::string& s, const std::string& what) {
  if (s.empty()) throw std::invalid_argument(what + ": empty name");
  if (s.find_first_of(",\r\n") != std::string::npos)
    throw std::invalid_argument(what + " '" + s + "': a CSV name may not contain ',' or a line break");
  if (s.front() == ' ' || s.back() == ' ')
    throw std::invalid_argument(what + " '" + s + "': leading or trailing blanks are trimmed by the CSV reader");
  return s;
}

std::string text_cell(std::string s) {
  for (auto& c : s)
    if (c == ',')
      c = ';';
    else if (c == '\r' || c == '\n')
      c = ' ';
  const auto b = s.find_first_not_of(' ');
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(' ') - b + 1);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(path.string() + ": write error");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path.string() + ": cannot replace the file: " + ec.message());
  }
}

}  // namespace

std::string modes_csv(const ModalData& d) {
  std::string s = "mode,description,symmetry,freq_hz,gen_mass_kg,damping_pct_crit\n";
  for (const auto& m : d.modes)
    s += name_cell(m.name, "mode") + "," + text_cell(m.description) + "," + text_cell(m.symmetry) + "," +
         num(m.freq_hz) + "," + num(m.gen_mass_kg) + "," + num(m.damping_ratio * 100.0) + "\n";
  return s;
}

std::string points_csv(const ModalData& d) {
  std::string s = "point,x_m,y_m,z_m,role\n";
  for (const auto& p : d.points)
    s += name_cell(p.name, "point") + "," + num(p.x_m) + "," + num(p.y_m) + "," + num(p.z_m) + "," +
         (p.role == PointRole::gear ? "gear" : "response") + "\n";
  return s;
}

std::string mode_shapes_csv(const ModalData& d) {
  if (d.shapes.rows() != static_cast<Eigen::Index>(d.points.size()) ||
      d.shapes.cols() != static_cast<Eigen::Index>(d.modes.size()))
    throw std::invalid_argument("mode-shape table is not points x modes");
  std::string s = "point";
  for (const auto& m : d.modes) {
    s += ',';
    s += name_cell(m.name, "mode");
  }
  s += "\n";
  for (size_t i = 0; i < d.points.size(); ++i) {
    s += name_cell(d.points[i].name, "point");
    for (Eigen::Index r = 0; r < d.shapes.cols(); ++r) {
      s += ',';
      s += num(d.shapes(static_cast<Eigen::Index>(i), r));
    }
    s += "\n";
  }
  return s;
}

std::string suspension_csv(const ModalData& d) {
  std::string s = "point,stiffness_n_per_m\n";
  for (const auto& [p, k] : d.suspension_N_per_m) s += name_cell(p, "suspension point") + "," + num(k) + "\n";
  return s;
}

GvtTableFiles write_gvt_tables(const ModalData& data, const std::filesystem::path& dir) {
  // Format everything first so a bad name writes nothing.
  const std::string modes = modes_csv(data), points = points_csv(data), shapes = mode_shapes_csv(data),
                    susp = suspension_csv(data);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the folder: " + ec.message());
  GvtTableFiles f{dir / "modes.csv", dir / "points.csv", dir / "mode_shapes.csv", {}};
  write_text(f.modes, modes);
  write_text(f.points, points);
  write_text(f.mode_shapes, shapes);
  if (!data.suspension_N_per_m.empty()) {
    f.suspension = dir / "suspension.csv";
    write_text(f.suspension, susp);
  }
  return f;
}

}  // namespace taxi::modal
