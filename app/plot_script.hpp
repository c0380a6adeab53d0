#pragma once
// The Python plot scripts of tools/ as the commands run them: Debian's /usr/bin/python3 (or
// TAXI_PYTHON), the script from TAXI_TOOLS_DIR (default: the source tree's tools/).
#include <filesystem>
#include <string>
#include <vector>

namespace taxi::app {

// The interpreter the plot scripts run with.
std::string plot_python();
// tools/<name>; throws std::runtime_error when the script is not there.
std::filesystem::path plot_script(const std::string& name);
// Runs python script args... and waits. Throws std::runtime_error when the interpreter cannot be
// started (saying what to install), when the script is killed, or when it exits non-zero (it
// prints its own message; this one names the script and its status).
void run_plot_script(const std::filesystem::path& script, const std::vector<std::string>& args);

}  // namespace taxi::app
