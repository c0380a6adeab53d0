#include "solvers/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>

namespace taxi::solvers {

namespace {

std::string random_suffix() {
  std::random_device device;
  std::uniform_int_distribution<unsigned> dist(0, 0xffffffffu);
  char text[16];
  std::snprintf(text, sizeof text, "%08x", dist(device));
  return text;
}

// fsync a file or directory; best effort for directories (not every file system allows it).
bool sync_path(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

// Temporaries of this target left by a writer that was killed (SIGKILL, or a signal during the
// write): `<target>.tmp-<pid>-<8 hex>` whose process is gone. Removed when the target is next
// written, so they do not pile up. A live pid (another writer, or a reused pid) is left alone.
void remove_abandoned_temporaries(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = target.filename().string() + ".tmp-";
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // "<pid>-<8 hex>"
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || rest.size() != dash + 9) continue;
    if (rest.find_first_not_of("0123456789") != dash) continue;
    if (rest.find_first_not_of("0123456789abcdef", dash + 1) != std::string::npos) continue;
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  remove_abandoned_temporaries(target_);
  temp_ = target_;
  temp_ += ".tmp-" + std::to_string(::getpid()) + "-" + random_suffix();
}

AtomicFile::AtomicFile(std::filesystem::path target, std::filesystem::path temp)
    : target_(std::move(target)), temp_(std::move(temp)) {
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  if (committed_) return;
  const std::string where = "cannot write '" + target_.string() + "': ";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(temp_, ec)) {
    throw std::runtime_error(where + "the writer left no file at '" + temp_.string() + "'");
  }
  if (!sync_path(temp_, false)) {
    std::filesystem::remove(temp_, ec);
    throw std::runtime_error(where + "cannot flush '" + temp_.string() + "' to disk");
  }
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
    throw std::runtime_error(where + "cannot rename the temporary file over it: " + ec.message());
  }
  committed_ = true;
  const auto dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  (void)sync_path(dir, true);
}

}  // namespace taxi::solvers
