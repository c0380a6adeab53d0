#include "solvers/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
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

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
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
