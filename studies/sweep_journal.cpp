#include "studies/sweep_journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "studies/fnv1a.hpp"

namespace taxi::studies {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMagic = "taxi-sweep-journal 2";
constexpr const char* kMagicV1 = "taxi-sweep-journal 1";  // before the ride columns: read, not resumed
// A record larger than this is taken as damage, not allocated (a history of 10^9 doubles).
constexpr std::uint64_t kMaxRecordBytes = 8ULL << 30;

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

void write_all(int fd, const char* data, std::size_t size, const fs::path& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, std::string("cannot write the sweep journal: ") + std::strerror(errno));
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

// Two processes appending to one journal would interleave their records: the second is refused.
// A file system without locks (some network ones: ENOLCK, EOPNOTSUPP) only loses this check.
void lock(int fd, const fs::path& path) {
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return;
  if (errno == EWOULDBLOCK) fail(path, "another taxi sweep is running with this output (its journal is locked)");
  if (errno != ENOLCK && errno != EOPNOTSUPP && errno != EINVAL)
    fail(path, std::string("cannot lock the sweep journal: ") + std::strerror(errno));
}

}  // namespace

fs::path sweep_journal_path(const fs::path& sweep_file) {
  fs::path p = sweep_file;
  p += ".journal";
  return p;
}

namespace {

// The journal's header, then each intact record with its frame's place in the file.
std::optional<SweepJournalHeader> scan_journal(
    const fs::path& path, const std::function<void(SweepRecord&&, std::uint64_t offset, std::uint64_t size)>& each,
    std::uint64_t& intact_bytes, std::int64_t& records) {
  intact_bytes = 0;
  records = 0;
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open the sweep journal: ") + std::strerror(errno));
  std::string magic, hash;
  const bool magic_line = static_cast<bool>(std::getline(in, magic)) && !in.eof();
  const bool v1 = magic_line && magic == kMagicV1;
  if (!magic_line || (magic != kMagic && !v1)) {
    // Empty, or its header cut short (a kill right after the journal was created): nothing was
    // journaled yet.
    if (!magic_line && std::string(kMagic).compare(0, magic.size(), magic) == 0) return std::nullopt;
    fail(path, "is not a taxi sweep journal (expected a first line \"" + std::string(kMagic) +
                   "\"); remove it or pass --overwrite");
  }
  if (!std::getline(in, hash) || in.eof()) return std::nullopt;  // the hash line cut short: likewise
  SweepJournalHeader h;
  h.spec_hash = hash;
  h.version = v1 ? 1 : 2;
  intact_bytes = static_cast<std::uint64_t>(in.tellg());
  std::vector<char> bytes;
  while (true) {
    std::uint64_t frame[2] = {0, 0};  // size, checksum
    if (!in.read(reinterpret_cast<char*>(frame), sizeof frame)) break;
    if (frame[0] > kMaxRecordBytes) break;
    bytes.resize(static_cast<std::size_t>(frame[0]));
    if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) break;
    if (fnv1a64(bytes.data(), bytes.size()) != frame[1]) break;
    SweepRecord r;
    try {
      r = unpack(bytes.data(), bytes.size());
    } catch (const std::runtime_error&) {
      break;
    }
    const std::uint64_t at = intact_bytes;
    intact_bytes += sizeof frame + bytes.size();
    ++records;
    if (each) each(std::move(r), at, sizeof frame + bytes.size());
  }
  return h;
}

}  // namespace

std::optional<SweepJournalHeader> read_sweep_journal(const fs::path& path,
                                                     const std::function<void(SweepRecord&&)>& each,
                                                     std::uint64_t& intact_bytes, std::int64_t& records) {
  if (!each) return scan_journal(path, nullptr, intact_bytes, records);
  return scan_journal(
      path, [&](SweepRecord&& r, std::uint64_t, std::uint64_t) { each(std::move(r)); }, intact_bytes, records);
}

std::optional<SweepJournalHeader> index_sweep_journal(const fs::path& path, std::vector<SweepJournalEntry>& entries) {
  entries.clear();
  std::uint64_t bytes = 0;
  std::int64_t records = 0;
  return scan_journal(
      path,
      [&](SweepRecord&& r, std::uint64_t at, std::uint64_t size) {
        entries.push_back({r.index, at, size});
      },
      bytes, records);
}

SweepJournalEntryReader::SweepJournalEntryReader(const fs::path& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) fail(path, std::string("cannot open the sweep journal: ") + std::strerror(errno));
}

SweepRecord SweepJournalEntryReader::read(const SweepJournalEntry& e) {
  std::uint64_t frame[2] = {0, 0};
  in_.seekg(static_cast<std::streamoff>(e.offset));
  buffer_.resize(static_cast<std::size_t>(e.size >= sizeof frame ? e.size - sizeof frame : 0));
  if (!in_.read(reinterpret_cast<char*>(frame), sizeof frame) || frame[0] != buffer_.size() ||
      !in_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size())) ||
      fnv1a64(buffer_.data(), buffer_.size()) != frame[1])
    fail(path_, "changed while it was read (case " + std::to_string(e.index) + ")");
  return unpack(buffer_.data(), buffer_.size());
}

SweepJournalWriter::SweepJournalWriter(const fs::path& path, const SweepJournalHeader& header) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path, std::string("cannot create the sweep journal: ") + std::strerror(errno));
  lock(fd_, path_);
  if (::ftruncate(fd_, 0) != 0) fail(path, std::string("cannot start the sweep journal: ") + std::strerror(errno));
  const std::string text = std::string(kMagic) + "\n" + header.spec_hash + "\n";
  write_all(fd_, text.data(), text.size(), path_);
  if (::fsync(fd_) != 0) fail(path_, std::string("cannot sync the sweep journal: ") + std::strerror(errno));
}

SweepJournalWriter::SweepJournalWriter(const fs::path& path, std::uint64_t intact_bytes) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) fail(path, std::string("cannot open the sweep journal: ") + std::strerror(errno));
  lock(fd_, path_);
  if (::ftruncate(fd_, static_cast<off_t>(intact_bytes)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0)
    fail(path, std::string("cannot cut the damaged tail of the sweep journal: ") + std::strerror(errno));
}

SweepJournalWriter::~SweepJournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void SweepJournalWriter::append(const std::vector<SweepRecord>& batch) {
  if (batch.empty()) return;
  std::vector<char> out;
  for (const auto& r : batch) {
    const std::vector<char> bytes = pack(r);
    const std::uint64_t frame[2] = {bytes.size(), fnv1a64(bytes.data(), bytes.size())};
    const auto* f = reinterpret_cast<const char*>(frame);
    out.insert(out.end(), f, f + sizeof frame);
    out.insert(out.end(), bytes.begin(), bytes.end());
  }
  write_all(fd_, out.data(), out.size(), path_);
  if (::fsync(fd_) != 0) fail(path_, std::string("cannot sync the sweep journal: ") + std::strerror(errno));
}

// Unlinked while still locked: a sweep started meanwhile finds either the locked journal (and is
// refused) or none (and resumes from the complete file), never a journal about to vanish.
void SweepJournalWriter::remove() {
  std::error_code ec;
  fs::remove(path_, ec);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace taxi::studies
