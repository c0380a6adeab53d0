// Readers of every file the program writes, through the C++ readers (io::, studies::): the kind
// of a file (its HDF5 format and kind attributes), taxi-result frf / time / compare files,
// taxi-measured files, a taxi-sweep file's summary table and one case's history. (diagnosis.json
// is JSON: the Python package reads it with the json module.)
#include <hdf5.h>

#include "io/hdf5_util.hpp"
#include "io/measured_data.hpp"
#include "io/results_file.hpp"
#include "io/time_result_file.hpp"
#include "python/src/py_common.hpp"
#include "studies/compare_file.hpp"
#include "studies/sweep_file.hpp"

namespace taxi::python {
namespace {

// {"format": ..., "kind": ..., "domain": ...} of an HDF5 file's root (absent attributes: None).
py::dict file_kind(const std::string& path) {
  py::dict d;
  d["format"] = py::none();
  d["kind"] = py::none();
  d["domain"] = py::none();
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": not a file");
  io::h5::QuietErrors quiet;
  if (H5Fis_hdf5(path.c_str()) <= 0) return d;
  io::h5::Handle f = io::h5::open_file_read(path, path);
  io::h5::Handle root = io::h5::open_root(f.get(), path);
  for (const char* name : {"format", "kind", "domain"})
    if (io::h5::has_attribute(root.get(), name)) d[name] = io::h5::read_string_attribute(root.get(), name, path, name);
  return d;
}

py::dict metadata_dict(const io::RunMetadata& m, const std::string& created_utc) {
  py::dict d;
  d["taxi_version"] = m.taxi_version;
  d["command_line"] = m.command_line;
  d["case_path"] = m.case_path;
  d["case_name"] = m.case_name;
  d["created_utc"] = created_utc;
  py::dict s;
  for (const auto& [k, v] : m.settings) s[py::str(k)] = v;
  d["settings"] = s;
  return d;
}

py::dict read_frf(const std::string& path) {
  const io::StoredFrfResult r = io::read_frf_result_file(path);
  py::dict d = frf_dict(r.result);
  d["metadata"] = metadata_dict(r.metadata, r.created_utc);
  return d;
}

py::dict read_time(const std::string& path) {
  const io::StoredTimeResult r = io::read_time_result(path);
  py::dict d = time_dict(r.result);
  d["metadata"] = metadata_dict(r.metadata, r.created_utc);
  d["configuration"] = std::string(solvers::to_string(r.settings.configuration));
  d["t_end_s"] = r.settings.t_end_s;
  d["output_rate_hz"] = r.settings.output_rate_hz;
  py::dict in;
  in["kind"] = r.input.kind;
  in["description"] = r.input.description;
  in["speed_mps"] = r.input.speed_mps;
  in["acceleration_mps2"] = r.input.acceleration_mps2;
  in["nose_gear_start_m"] = r.input.nose_gear_start_m;
  in["profile_x_m"] = to_array(r.input.profile_x_m);
  in["profile_z_m"] = to_array(r.input.profile_z_m);
  in["contact_length_m"] = to_array(r.input.contact_length_m);
  in["ground_m"] = series_dict(r.input.ground);
  in["distance_m"] = series_dict(r.input.distance);
  d["input"] = in;
  return d;
}

py::dict read_compare(const std::string& path, const std::string& domain) {
  if (domain == "time") return time_comparison_dict(studies::read_time_comparison(path));
  return frf_comparison_dict(studies::read_frf_comparison(path));
}

py::dict read_measured(const std::string& path) {
  const io::MeasuredFile f = io::read_measured(path);
  py::dict d;
  d["aircraft"] = f.aircraft;
  d["description"] = f.description;
  py::list tests;
  for (const auto& t : f.tests) {
    py::dict x;
    x["id"] = t.id;
    x["kind"] = t.kind;
    x["configuration"] = t.configuration;
    x["description"] = t.description;
    x["channels"] = t.channel_names;
    if (t.kind == "frf") {
      x["drive"] = t.driven_gears;
      x["phase_deg"] = to_array(t.shaker_phase_deg);
      x["amplitude_m"] = t.shaker_amplitude_m;
      x["freq_hz"] = to_array(t.freq_hz);
      x["H"] = to_array(t.frf_channels);
    } else {
      x["input"] = t.input;
      x["t_s"] = to_array(t.t_s);
      x["values"] = to_array(t.time_channels);
      if (t.input == "runway") {
        x["speed_mps"] = t.speed_mps;
        x["nose_gear_start_m"] = t.nose_gear_start_m;
        x["profile_x_m"] = to_array(t.profile_x_m);
        x["profile_z_m"] = to_array(t.profile_z_m);
      } else {
        py::dict sh;
        for (const auto& [point, z] : t.shaker_inputs) sh[py::str(point)] = to_array(z);
        x["shaker_inputs"] = sh;
      }
    }
    tests.append(x);
  }
  d["tests"] = tests;
  return d;
}

// The summary table: one row per case in index order, streamed from the file
// (studies::for_each_sweep_record), histories not loaded.
py::dict read_sweep(const std::string& path) {
  std::vector<std::int64_t> index;
  std::vector<std::vector<double>> parameters, peak, peak_t, peak_x, rms, ride;
  std::vector<int> status, left;
  std::vector<std::string> errors;
  std::vector<double> duration, wall;
  std::vector<std::vector<double>> stats;
  studies::SweepTable head;
  {
    py::gil_scoped_release free;
    head = studies::for_each_sweep_record(path, [&](studies::SweepRecord&& r) {
      index.push_back(r.index);
      parameters.push_back(r.parameters);
      status.push_back(static_cast<int>(r.status));
      errors.push_back(r.error);
      left.push_back(r.tyre_left_ground);
      duration.push_back(r.duration_s);
      wall.push_back(r.wall_time_s);
      stats.emplace_back(r.stats.begin(), r.stats.end());
      peak.push_back(std::move(r.peak));
      peak_t.push_back(std::move(r.peak_time_s));
      peak_x.push_back(std::move(r.peak_position_m));
      rms.push_back(std::move(r.rms));
      ride.push_back(std::move(r.ride));
    });
  }
  // A failed case has no channel values: NaN in its row, so the arrays stay rectangular.
  const std::size_t nch = head.channels.size();
  for (auto* v : {&peak, &peak_t, &peak_x, &rms})
    for (auto& row : *v)
      if (row.size() != nch) row.assign(nch, std::numeric_limits<double>::quiet_NaN());
  const std::size_t nride = head.ride_columns.size();
  for (auto& row : ride)
    if (row.size() != nride) row.assign(nride, std::numeric_limits<double>::quiet_NaN());
  py::dict d;
  d["spec_hash"] = head.spec_hash;
  d["spec_text"] = head.spec_text;
  d["case_count"] = head.case_count;
  d["complete"] = head.complete;
  d["parameter_names"] = head.parameter_names;
  d["parameter_labels"] = head.parameter_labels;
  d["channels"] = head.channels;
  d["units"] = head.units;
  d["case_index"] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(index.size()), index.data());
  py::array_t<double> p = to_array(parameters);
  if (parameters.empty())
    p = py::array_t<double>(std::vector<py::ssize_t>{0, static_cast<py::ssize_t>(head.parameter_names.size())});
  d["parameters"] = p;
  d["status"] = py::array_t<int>(static_cast<py::ssize_t>(status.size()), status.data());
  d["error"] = errors;
  d["tyre_left_ground"] = py::array_t<int>(static_cast<py::ssize_t>(left.size()), left.data());
  d["duration_s"] = to_array(duration);
  d["wall_time_s"] = to_array(wall);
  std::vector<std::string> stat_names(studies::kSweepStatNames.begin(), studies::kSweepStatNames.end());
  d["stat_names"] = stat_names;
  d["stats"] = to_array(stats);
  d["peak"] = to_array(peak);
  d["peak_time_s"] = to_array(peak_t);
  d["peak_position_m"] = to_array(peak_x);
  d["rms"] = to_array(rms);
  // The ride and loads columns (docs/sweep.md; none in files before taxi-sweep v3).
  d["ride_columns"] = head.ride_columns;
  py::array_t<double> rd = to_array(ride);
  if (ride.empty() || nride == 0)
    rd = py::array_t<double>(
        std::vector<py::ssize_t>{static_cast<py::ssize_t>(ride.size()), static_cast<py::ssize_t>(nride)});
  d["ride"] = rd;
  return d;
}

py::dict read_sweep_history(const std::string& path, std::int64_t index) {
  std::vector<double> t, h;
  {
    py::gil_scoped_release free;
    studies::read_sweep_history(path, index, t, h);
  }
  py::dict d;
  d["t_s"] = to_array(t);
  // history[channel * samples + k]: the channel count is its size over the samples'.
  const std::size_t n = t.size(), nch = n == 0 ? 0 : h.size() / n;
  if (n > 0 && h.size() != nch * n)
    throw std::runtime_error(path + ": history of case " + std::to_string(index) + " has " + std::to_string(h.size()) +
                             " values, not a multiple of its " + std::to_string(n) + " samples");
  py::array_t<double> v({static_cast<py::ssize_t>(nch), static_cast<py::ssize_t>(n)});
  std::copy(h.begin(), h.end(), v.mutable_data());
  d["values"] = v;
  return d;
}

}  // namespace

void bind_readers(py::module_& m) {
  m.def("_file_kind", &file_kind, py::arg("path"));
  m.def("_read_frf", &read_frf, py::arg("path"));
  m.def("_read_time", &read_time, py::arg("path"));
  m.def("_read_compare", &read_compare, py::arg("path"), py::arg("domain"));
  m.def("_read_measured", &read_measured, py::arg("path"));
  m.def("_read_sweep", &read_sweep, py::arg("path"));
  m.def("_read_sweep_history", &read_sweep_history, py::arg("path"), py::arg("index"));
}

}  // namespace taxi::python
