#include "app/plot_script.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>

namespace taxi::app {

std::string plot_python() {
  const char* env = std::getenv("TAXI_PYTHON");
  return env ? env : "/usr/bin/python3";
}

std::filesystem::path plot_script(const std::string& name) {
  const char* env_tools = std::getenv("TAXI_TOOLS_DIR");
  const std::filesystem::path script = std::filesystem::path(env_tools ? env_tools : TAXI_TOOLS_DIR) / name;
  if (!std::filesystem::exists(script))
    throw std::runtime_error("plot script not found: " + script.string() + " (set TAXI_TOOLS_DIR)");
  return script;
}

void run_plot_script(const std::filesystem::path& script, const std::vector<std::string>& args) {
  const std::string python = plot_python();
  std::vector<std::string> all = {python, script.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(all.size() + 1);
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start " + python);
  if (pid == 0) {
    execv(python.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) throw std::runtime_error("plot script was killed");
  if (WEXITSTATUS(status) == 127)
    throw std::runtime_error(python +
                             " could not be run (install python3-matplotlib python3-h5py, "
                             "or set TAXI_PYTHON)");
  // The script prints its own error; the exit status follows the program's scheme (2).
  if (WEXITSTATUS(status) != 0)
    throw std::runtime_error("the plot script " + script.string() + " failed (status " +
                             std::to_string(WEXITSTATUS(status)) + "), see its message above");
}

}  // namespace taxi::app
