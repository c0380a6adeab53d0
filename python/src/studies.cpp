// taxi.sweep and taxi.diagnose: studies::run_sweep (the threaded runner of `taxi sweep`) and
// validation::diagnose (as `taxi diagnose` calls it), the GIL released while they run.
#include <unistd.h>
#include <cstdlib>

#include "python/src/py_common.hpp"
#include "studies/sweep_file.hpp"
#include "studies/sweep_runner.hpp"
#include "studies/sweep_spec.hpp"
#include "validation/diagnose.hpp"
#include "validation/diagnosis_json.hpp"

namespace taxi::python {

namespace {

py::dict sweep(const std::string& spec_path, const std::string& output, int threads, bool overwrite,
               const py::object& csv, bool progress) {
  if (threads < 1) throw std::invalid_argument("threads: expected at least 1, got " + std::to_string(threads));
  if (output.empty()) throw std::invalid_argument("output: give the taxi-sweep file (e.g. 'sweep.h5')");
  const studies::SweepSpec spec = studies::load_sweep_spec(spec_path);
  std::vector<std::filesystem::path> inputs = cases::load_case(spec.case_path).files;
  inputs.insert(inputs.begin(), spec.source);
  refuse_output("output", output, inputs);
  const std::string csv_path = csv.is_none() ? std::string() : py::str(csv).cast<std::string>();
  if (!csv_path.empty()) refuse_output("csv", csv_path, inputs);
  studies::SweepOptions opt;
  opt.threads = threads;
  opt.overwrite = overwrite;
  opt.progress = progress;
  opt.command_line =
      "python: taxi.sweep('" + spec_path + "', '" + output + "', threads=" + std::to_string(threads) + ")";
  opt.taxi_version = TAXI_VERSION;
  studies::SweepSummary s;
  {
    py::gil_scoped_release free;
    s = studies::run_sweep(spec, output, opt);
    if (s.complete && !csv_path.empty()) studies::write_sweep_csv(output, csv_path);
  }
  py::dict d;
  d["output"] = output;
  d["case_count"] = s.case_count;
  d["already_done"] = s.already_done;
  d["run_now"] = s.run_now;
  d["failed_now"] = s.failed_now;
  d["rows"] = s.rows;
  d["complete"] = s.complete;
  d["interrupted"] = s.interrupted;
  d["wall_s"] = s.wall_s;
  return d;
}

// The diagnosis JSON as text (the caller parses it with json.loads): the same text as the
// diagnosis.json the run wrote.
std::string diagnose(const py::object& case_arg, const std::string& measured, const std::string& out,
                     const std::string& method, const py::object& candidates, bool plots, int candidate_threads) {
  const PyCase c = to_case(case_arg);
  if (out.empty()) throw std::invalid_argument("out: give the diagnosis folder");
  if (!std::filesystem::exists(measured)) throw std::runtime_error("measured: no such file: " + measured);
  {
    std::error_code ec;
    if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec))
      throw std::invalid_argument("out " + out + ": is a file, expected the output folder (created if needed)");
  }
  validation::DiagnoseOptions opt;
  opt.replay.frf_method = method;
  // True: every candidate; False: none; a list of names: those (as `--candidates`).
  if (py::isinstance<py::bool_>(candidates)) {
    if (!candidates.cast<bool>()) opt.candidates.clear();
  } else if (py::isinstance<py::str>(candidates)) {
    throw std::invalid_argument("candidates: give True, False or a list of candidate names, not one string");
  } else {
    opt.candidates = validation::select_candidates(opt.candidates, candidates.cast<std::vector<std::string>>());
  }
  opt.candidate_threads = candidate_threads;
  if (plots) {
    const char* env_python = std::getenv("TAXI_PYTHON");
    const char* env_tools = std::getenv("TAXI_TOOLS_DIR");
    opt.python = env_python ? env_python : "/usr/bin/python3";
    opt.plot_script = std::filesystem::path(env_tools ? env_tools : TAXI_TOOLS_DIR) / "taxi_plot_diagnosis.py";
  }
  // An edited case goes to a file first (diagnose reads a case path and copies it into its
  // extended case): a folder of its own under the system's temporary directory.
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() /
      ("taxi-python-case-" + std::to_string(::getpid()) + "-" + std::to_string(reinterpret_cast<std::uintptr_t>(&c)));
  const std::filesystem::path case_path = c.as_file(tmp);
  std::string json;
  {
    py::gil_scoped_release free;
    try {
      const validation::Diagnosis d = validation::diagnose(case_path, measured, out, opt);
      json = validation::diagnosis_json(d);
    } catch (...) {
      std::error_code ec;
      if (c.edited()) std::filesystem::remove_all(tmp, ec);
      throw;
    }
    std::error_code ec;
    if (c.edited()) std::filesystem::remove_all(tmp, ec);
  }
  return json;
}

}  // namespace

void bind_studies(py::module_& m) {
  m.def("_sweep", &sweep, py::arg("spec"), py::arg("output"), py::arg("threads") = 1, py::arg("overwrite") = false,
        py::arg("csv") = py::none(), py::arg("progress") = false);
  m.def("_diagnose", &diagnose, py::arg("case"), py::arg("measured"), py::arg("out"), py::arg("method") = "auto",
        py::arg("candidates") = true, py::arg("plots") = false, py::arg("candidate_threads") = 0);
}

}  // namespace taxi::python
