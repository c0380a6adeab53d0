#include "modal/gvt_uff.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

namespace taxi::modal {
namespace {

using cd = std::complex<double>;

std::string at(const std::string& file, const uff::Dataset& d) {
  return file + ":" + std::to_string(d.line) + ": dataset " + std::to_string(d.type) + ": ";
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Index of a direction's value in a node's data (-1 when the data have no such component).
int component(const uff::NodalData55& d, int direction) {
  const int a = std::abs(direction);
  if (d.values_per_node == 1) return 0;  // scalar data: the one value, whatever the direction
  if (a < 1 || a > d.values_per_node) return -1;
  return a - 1;
}

struct ModeSet {
  const uff::Dataset* ds;
  const uff::NodalData55* d;
};

}  // namespace

std::string dof_name(int node, int direction) { return std::to_string(node) + ":" + uff::direction_name(direction); }

ModalData modal_data_from_uff(const uff::File& file, const std::string& fname, const GvtImportSpec& spec,
                              std::vector<std::string>& notes) {
  if (spec.points.empty()) throw std::runtime_error(fname + ": the map names no point");
  notes.insert(notes.end(), file.notes.begin(), file.notes.end());
  // Modes of the file, by mode number.
  std::vector<ModeSet> found;
  std::vector<size_t> index_of;  // dataset index
  for (size_t i = 0; i < file.datasets.size(); ++i) {
    const auto& ds = file.datasets[i];
    const auto* d = std::get_if<uff::NodalData55>(&ds.content);
    if (!d) continue;
    if (!d->is_normal_mode() && !d->is_complex_mode()) {
      notes.push_back(at(fname, ds) + "analysis type " + std::to_string(d->analysis_type) + " is not a mode; skipped");
      continue;
    }
    if (spec.load_case != 0 && d->load_case() != spec.load_case) continue;
    for (const auto& f : found)
      if (f.d->mode_number() == d->mode_number())
        throw std::runtime_error(at(fname, ds) + "mode " + std::to_string(d->mode_number()) + " again (first at line " +
                                 std::to_string(f.ds->line) + "); select a load case in the map ([options] load_case)");
    found.push_back({&ds, d});
    index_of.push_back(i);
  }
  if (found.empty()) throw std::runtime_error(fname + ": no mode shapes (dataset 55 of a normal or complex mode)");

  // Which modes, in which order, named how.
  std::vector<std::pair<size_t, GvtModeMap>> chosen;
  if (spec.modes.empty()) {
    for (size_t k = 0; k < found.size(); ++k) {
      GvtModeMap m;
      m.number = found[k].d->mode_number();
      m.name = "mode" + std::to_string(m.number);
      const std::string id1 = found[k].d->id[0];
      m.description = (id1 == "NONE") ? "" : uff::to_utf8(id1);
      chosen.emplace_back(k, m);
    }
  } else {
    for (const auto& m : spec.modes) {
      size_t k = found.size();
      for (size_t j = 0; j < found.size(); ++j)
        if (found[j].d->mode_number() == m.number) k = j;
      if (k == found.size()) {
        std::string have;
        for (const auto& f : found) have += (have.empty() ? "" : ", ") + std::to_string(f.d->mode_number());
        throw std::runtime_error(m.where + ": mode " + std::to_string(m.number) + " is not in " + fname +
                                 " (modes there: " + have + ")");
      }
      chosen.emplace_back(k, m);
    }
  }

  ModalData out;
  const auto np = static_cast<Eigen::Index>(spec.points.size());
  const auto nm = static_cast<Eigen::Index>(chosen.size());
  out.shapes.resize(np, nm);
  for (Eigen::Index c = 0; c < nm; ++c) {
    const auto& [k, map] = chosen[static_cast<size_t>(c)];
    const auto& ds = *found[k].ds;
    const uff::NodalData55& d = *found[k].d;
    const uff::Units164 units = file.units_for(index_of[k]);
    const std::string where = at(fname, ds) + "mode " + std::to_string(d.mode_number()) + ": ";
    Mode mode;
    mode.name = map.name;
    mode.description = map.description;
    mode.symmetry = map.symmetry;
    mode.freq_hz = d.frequency_hz();
    double mass = 0.0;
    std::string mass_field;  // where the mass comes from, for messages
    if (d.is_normal_mode()) {
      mode.damping_ratio = d.viscous_damping_ratio();
      if (mode.damping_ratio == 0.0 && d.hysteretic_damping_ratio() > 0.0) {
        mode.damping_ratio = 0.5 * d.hysteretic_damping_ratio();
        notes.push_back(where + "hysteretic damping " + fmt(d.hysteretic_damping_ratio()) +
                        " taken as viscous damping ratio " + fmt(mode.damping_ratio) + " (η / 2)");
      }
      mass = d.modal_mass();
      mass_field = d.real_params.size() >= 2 ? "modal mass (record 8 field 2)" : "modal mass (record 8 has no field 2)";
    } else {
      mode.damping_ratio = d.viscous_damping_ratio();
      const double wd = d.eigenvalue().imag();
      if (std::abs(d.modal_a()) > 0.0 && wd != 0.0) mass = std::abs(d.modal_a()) / (2.0 * std::abs(wd));
      mass_field = "modal mass |modal A| / 2|Im λ| (record 8 fields 3-4)";
    }
    // A negative or non-finite mass is not a mass: refused whatever the map says (unit_modal_mass
    // stands for a mass the file does not give, 0, and replaces nothing else).
    if (!std::isfinite(mass) || mass < 0.0)
      throw std::runtime_error(
          where + mass_field + " is " + fmt(mass) + (mass < 0.0 ? ", negative" : ", not a finite number") +
          "; a modal mass must be positive (a negative one is a sign error in the export or "
          "the fit)" +
          (spec.unit_modal_mass ? "; [options] unit_modal_mass = true replaces only a mass of 0" : ""));
    if (mass == 0.0) {
      if (!spec.unit_modal_mass)
        throw std::runtime_error(where + "no modal mass in the file (" + mass_field +
                                 " is 0); if the shapes are scaled to unit modal mass, say so in the map ([options] "
                                 "unit_modal_mass = true)");
      mass = 1.0;
      notes.push_back(where + mass_field + " is 0: taken as 1 (unit modal mass, [options] unit_modal_mass = true) = " +
                      fmt(mass * uff::si_factor(units, -1, 1, 0)) + " kg");
    }
    // Mass: file units of force s² / length to kg.
    mode.gen_mass_kg = mass * uff::si_factor(units, -1, 1, 0);
    if (!(mode.damping_ratio >= 0.0 && mode.damping_ratio < 1.0))
      throw std::runtime_error(where + "damping ratio " + fmt(mode.damping_ratio) + " is outside [0, 1)");

    // Complex shapes: rotated to be as real as possible, then the real part.
    cd rot = 1.0;
    if (d.is_complex()) {
      cd sum_sq = 0.0;
      double energy = 0.0;
      for (const auto& v : d.values) {
        sum_sq += v * v;
        energy += std::norm(v);
      }
      rot = std::polar(1.0, -0.5 * std::arg(sum_sq));
      const double mpc = energy > 0.0 ? std::norm(sum_sq) / (energy * energy) : 1.0;
      notes.push_back(where + "complex shape realized (modal phase collinearity " + fmt(mpc) + ")");
    }
    for (Eigen::Index p = 0; p < np; ++p) {
      const auto& pm = spec.points[static_cast<size_t>(p)];
      const auto it = std::find(d.nodes.begin(), d.nodes.end(), pm.node);
      if (it == d.nodes.end())
        throw std::runtime_error(pm.where + ": " + pm.point + " is node " + std::to_string(pm.node) +
                                 ", which has no data in " + fname + ":" + std::to_string(ds.line) +
                                 " (dataset 55, mode " + std::to_string(d.mode_number()) + ")");
      const int comp = component(d, pm.direction);
      if (comp < 0)
        throw std::runtime_error(pm.where + ": direction " + uff::direction_name(pm.direction) + " of node " +
                                 std::to_string(pm.node) + " is not in " + fname + ":" + std::to_string(ds.line) +
                                 " (" + std::to_string(d.values_per_node) + " values per node)");
      const auto ni = static_cast<size_t>(it - d.nodes.begin());
      const cd v = d.values[ni * static_cast<size_t>(d.values_per_node) + static_cast<size_t>(comp)] * rot;
      const double sign = pm.direction < 0 ? -1.0 : 1.0;
      out.shapes(p, c) = sign * v.real();
    }
    out.modes.push_back(std::move(mode));
  }

  // Points: coordinates from the last nodes dataset that holds the node, or from the map.
  for (const auto& pm : spec.points) {
    Point p;
    p.name = pm.point;
    p.role = pm.role;
    if (pm.has_xyz) {
      p.x_m = pm.x_m;
      p.y_m = pm.y_m;
      p.z_m = pm.z_m;
    } else {
      bool got = false;
      for (size_t i = 0; i < file.datasets.size(); ++i) {
        const auto* nodes = std::get_if<uff::Nodes>(&file.datasets[i].content);
        if (!nodes) continue;
        for (const auto& n : nodes->nodes)
          if (n.label == pm.node) {
            const double f = uff::si_factor(file.units_for(i), 1, 0, 0);
            p.x_m = n.x * f;
            p.y_m = n.y * f;
            p.z_m = n.z * f;
            if (n.definition_cs != 0 && !got)
              notes.push_back(at(fname, file.datasets[i]) + "node " + std::to_string(n.label) +
                              " is defined in coordinate system " + std::to_string(n.definition_cs) +
                              "; its coordinates are taken as global");
            got = true;
          }
      }
      if (!got)
        throw std::runtime_error(pm.where + ": node " + std::to_string(pm.node) + " of " + pm.point +
                                 " has no coordinates in " + fname +
                                 " (datasets 15/2411); give x_m, y_m, z_m in the map");
    }
    out.points.push_back(std::move(p));
  }
  out.suspension_N_per_m = spec.suspension_N_per_m;
  return out;
}

uff::File modal_data_to_uff(const ModalData& data, const GvtExportOptions& o) {
  uff::File f;
  uff::Header151 h;
  h.records = {o.model_name, "GVT modal model", "taxi", "NONE", "NONE", "taxi", "NONE"};
  f.datasets.push_back({151, 0, h});
  f.datasets.push_back({164, 0, uff::Units164{}});
  uff::Nodes nodes;
  nodes.type = 2411;
  for (size_t i = 0; i < data.points.size(); ++i) {
    uff::Node n;
    n.label = static_cast<int>(i + 1);
    n.color = 1;
    n.x = data.points[i].x_m;
    n.y = data.points[i].y_m;
    n.z = data.points[i].z_m;
    nodes.nodes.push_back(n);
  }
  f.datasets.push_back({2411, 0, nodes});
  for (size_t r = 0; r < data.modes.size(); ++r) {
    const auto& m = data.modes[r];
    uff::NodalData55 d;
    d.id = {m.name, m.description.empty() ? "NONE" : m.description,
            m.symmetry.empty() ? "NONE" : "symmetry " + m.symmetry, "NONE", "NONE"};
    d.int_params = {1, static_cast<int>(r + 1)};
    d.real_params = {m.freq_hz, m.gen_mass_kg, m.damping_ratio, 0.0};
    d.wide_values = o.wide_values;
    for (size_t i = 0; i < data.points.size(); ++i) {
      d.nodes.push_back(static_cast<int>(i + 1));
      d.values.insert(d.values.end(),
                      {0.0, 0.0, data.shapes(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(r))});
    }
    f.datasets.push_back({55, 0, d});
  }
  return f;
}

FrfSet frf_set_from_uff(const uff::File& file, const std::string& fname, std::vector<std::string>& notes) {
  struct Item {
    const uff::Dataset* ds;
    const uff::Function58* f;
    double factor;
  };
  std::vector<Item> items;
  notes.insert(notes.end(), file.notes.begin(), file.notes.end());
  for (size_t i = 0; i < file.datasets.size(); ++i) {
    const auto& ds = file.datasets[i];
    const auto* f = std::get_if<uff::Function58>(&ds.content);
    if (!f) continue;
    if (f->function_type != 4) {
      notes.push_back(at(fname, ds) + uff::function_type_name(f->function_type) + ", not an FRF; skipped");
      continue;
    }
    if (f->abscissa.specific_data_type == 17) {
      notes.push_back(at(fname, ds) + "abscissa is time; skipped");
      continue;
    }
    items.push_back({&ds, f, uff::ordinate_si_factor(*f, file.units_for(i))});
  }
  if (items.empty()) throw std::runtime_error(fname + ": no FRF (dataset 58 of function type 4)");

  FrfSet s;
  std::map<std::pair<int, int>, int> out_index, in_index;
  for (const auto& it : items) {
    const auto ok = std::make_pair(it.f->response_node, it.f->response_direction);
    const auto ik = std::make_pair(it.f->reference_node, it.f->reference_direction);
    if (!out_index.count(ok)) {
      out_index[ok] = static_cast<int>(s.outputs.size());
      s.outputs.push_back({dof_name(ok.first, ok.second), ok.first, ok.second});
      const int t = it.f->ordinate.specific_data_type;
      s.output_derivative.push_back(t == 12 ? 2 : t == 11 ? 1 : 0);
    }
    if (!in_index.count(ik)) {
      in_index[ik] = static_cast<int>(s.inputs.size());
      s.inputs.push_back({dof_name(ik.first, ik.second), ik.first, ik.second});
    }
  }
  // Common axis: that of the first FRF, lines at f > 0.
  const auto& x0 = items.front().f->x;
  std::vector<size_t> keep;
  for (size_t k = 0; k < x0.size(); ++k)
    if (x0[k] > 0.0) keep.push_back(k);
  if (keep.size() < x0.size())
    notes.push_back(fname + ": " + std::to_string(x0.size() - keep.size()) + " line(s) at f <= 0 Hz dropped");
  for (size_t k : keep) s.freq_hz.push_back(x0[k]);
  const auto nf = static_cast<Eigen::Index>(keep.size());
  s.h.resize(nf, static_cast<Eigen::Index>(s.outputs.size() * s.inputs.size()));
  std::vector<const uff::Dataset*> filled(s.outputs.size() * s.inputs.size(), nullptr);
  bool force = true;
  std::string num_units, den_units;
  for (const auto& it : items) {
    const auto& f = *it.f;
    if (f.x.size() != x0.size())
      throw std::runtime_error(at(fname, *it.ds) + std::to_string(f.x.size()) + " lines, the first FRF (line " +
                               std::to_string(items.front().ds->line) + ") has " + std::to_string(x0.size()) +
                               "; all FRFs must share one frequency axis");
    for (size_t k = 0; k < x0.size(); ++k)
      if (std::abs(f.x[k] - x0[k]) > 1e-6 * std::max(1.0, std::abs(x0[k])))
        throw std::runtime_error(at(fname, *it.ds) + "line " + std::to_string(k + 1) + " is at " + fmt(f.x[k]) +
                                 ", the first FRF's at " + fmt(x0[k]) + "; all FRFs must share one frequency axis");
    const int o = out_index[{f.response_node, f.response_direction}];
    const int i = in_index[{f.reference_node, f.reference_direction}];
    const auto col = s.column(o, i);
    if (filled[static_cast<size_t>(col)])
      throw std::runtime_error(at(fname, *it.ds) + "a second FRF of response " +
                               s.outputs[static_cast<size_t>(o)].name + " for reference " +
                               s.inputs[static_cast<size_t>(i)].name + " (first at line " +
                               std::to_string(filled[static_cast<size_t>(col)]->line) + ")");
    filled[static_cast<size_t>(col)] = it.ds;
    const int t = f.ordinate.specific_data_type;
    const int kd = t == 12 ? 2 : t == 11 ? 1 : 0;
    if (kd != s.output_derivative[static_cast<size_t>(o)])
      throw std::runtime_error(at(fname, *it.ds) + "response " + s.outputs[static_cast<size_t>(o)].name + " is " +
                               uff::data_type_name(t) + " here but not in its other FRFs");
    const int dt = f.denominator.specific_data_type;
    if (dt == 8 || dt == 11 || dt == 12) force = false;
    num_units = t == 8 ? "m" : t == 11 ? "m/s" : t == 12 ? "m/s^2" : (t == 9 || t == 13) ? "N" : "?";
    den_units = dt == 8 ? "m" : dt == 11 ? "m/s" : dt == 12 ? "m/s^2" : (dt == 9 || dt == 13) ? "N" : "?";
    for (Eigen::Index k = 0; k < nf; ++k) s.h(k, col) = f.y[keep[static_cast<size_t>(k)]] * it.factor;
  }
  for (size_t o = 0; o < s.outputs.size(); ++o)
    for (size_t i = 0; i < s.inputs.size(); ++i)
      if (!filled[static_cast<size_t>(s.column(static_cast<int>(o), static_cast<int>(i)))])
        throw std::runtime_error(fname + ": no FRF of response " + s.outputs[o].name + " for reference " +
                                 s.inputs[i].name + "; every response needs an FRF for every reference");
  s.force_input = force;
  s.units = num_units + "/" + den_units;
  s.validate();
  return s;
}

}  // namespace taxi::modal
