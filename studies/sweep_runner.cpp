#include "studies/sweep_runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace taxi::studies {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag is set from a signal handler");

constexpr std::size_t kQueueCapacity = 4096;  // records waiting for the writer, at most

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const long long t = std::llround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

}  // namespace

void request_sweep_stop() noexcept { g_stop.store(true); }
void reset_sweep_stop() noexcept { g_stop.store(false); }
bool sweep_stop_requested() noexcept { return g_stop.load(); }

SweepCoordinator::SweepCoordinator(const SweepSpec& spec, const std::filesystem::path& out, const SweepOptions& opt)
    : spec_(spec), opt_(opt), channels_(sweep_channels(spec)), out_(out) {
  writer_ = std::make_unique<SweepFileWriter>(out, spec,
                                              SweepFileInfo{opt.command_line, opt.taxi_version, channels_.names,
                                                            channels_.units, opt.shard, channels_.ride_columns},
                                              opt.overwrite);
  const SweepRange range = sweep_shard_range(spec.case_count(), opt.shard);
  const std::int64_t n = range.size();
  std::vector<bool> done(static_cast<std::size_t>(n), false);
  for (auto i : writer_->done())
    if (range.contains(i)) done[static_cast<std::size_t>(i - range.begin)] = true;
  for (std::int64_t i = 0; i < n; ++i)
    if (!done[static_cast<std::size_t>(i)]) pending_.push_back(range.begin + i);
  limit_ = pending_.size();
  if (opt.stop_after >= 0) limit_ = std::min(limit_, static_cast<std::size_t>(opt.stop_after));
  summary_.case_count = n;
  summary_.range = range;
  summary_.already_done = n - static_cast<std::int64_t>(pending_.size());
  summary_.rows = writer_->rows();
  started_s_ = last_write_s_ = now_s();
  tty_ = isatty(STDERR_FILENO) == 1;
}

SweepCoordinator::~SweepCoordinator() = default;

std::optional<std::int64_t> SweepCoordinator::next_case() {
  if (g_stop.load() || aborted_.load()) return std::nullopt;
  const std::size_t i = next_.fetch_add(1);
  if (i >= limit_) return std::nullopt;
  return pending_[i];
}

std::vector<std::int64_t> SweepCoordinator::next_cases(std::size_t max) {
  std::vector<std::int64_t> out;
  if (max == 0 || g_stop.load() || aborted_.load()) return out;
  const std::size_t i = next_.fetch_add(max);
  for (std::size_t k = i; k < std::min(i + max, limit_); ++k) out.push_back(pending_[k]);
  return out;
}

std::size_t SweepCoordinator::remaining() const {
  const std::size_t handed = next_.load();
  return handed >= limit_ ? 0 : limit_ - handed;
}

void SweepCoordinator::abort() noexcept {
  aborted_.store(true);
  try {
    const std::lock_guard<std::mutex> lock(mutex_);  // so a worker about to wait sees the flag
  } catch (...) {
  }
  drained_.notify_all();
}

void SweepCoordinator::submit(SweepRecord r, bool may_wait) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (may_wait) drained_.wait(lock, [&] { return queue_.size() < kQueueCapacity || aborted_.load(); });
  queue_.push_back(std::move(r));
  arrived_.notify_one();
}

void SweepCoordinator::service(double wait_s, bool force) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (queue_.empty() && wait_s > 0)
      arrived_.wait_for(lock, std::chrono::duration<double>(wait_s), [&] { return !queue_.empty(); });
    while (!queue_.empty()) {
      batch_.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
    drained_.notify_all();
  }
  const double t = now_s();
  if (!batch_.empty() && (force || batch_.size() >= opt_.batch_size || t - last_write_s_ >= opt_.flush_interval_s)) {
    for (const auto& r : batch_) {
      ++summary_.run_now;
      if (r.status != SweepStatus::ok) ++summary_.failed_now;
    }
    // Write in slices of batch_size rows, each committed and flushed.
    for (std::size_t b = 0; b < batch_.size(); b += opt_.batch_size) {
      const auto e = std::min(batch_.size(), b + opt_.batch_size);
      writer_->append(
          std::vector<SweepRecord>(std::make_move_iterator(batch_.begin() + static_cast<std::ptrdiff_t>(b)),
                                   std::make_move_iterator(batch_.begin() + static_cast<std::ptrdiff_t>(e))));
    }
    batch_.clear();
    last_write_s_ = t;
    summary_.rows = writer_->rows();
  }
  if (opt_.progress && t - last_draw_s_ >= (tty_ ? 0.2 : 10.0)) {
    redraw(false);
    last_draw_s_ = t;
  }
}

void SweepCoordinator::redraw(bool final_line) {
  const double elapsed = now_s() - started_s_;
  const auto total = static_cast<double>(limit_);
  const auto done = static_cast<double>(summary_.run_now);
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total - done) / rate : NAN;
  const double frac = total > 0 ? done / total : 1.0;
  constexpr int width = 30;
  const int filled = static_cast<int>(frac * width);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar += std::string(static_cast<std::size_t>(width - filled), '.');
  std::fprintf(stderr, "%ssweep [%s] %lld/%lld %5.1f%%  %.1f cases/s  ETA %s%s%s", tty_ ? "\r" : "", bar.c_str(),
               static_cast<long long>(summary_.run_now), static_cast<long long>(limit_), 100.0 * frac, rate,
               final_line ? hms(0).c_str() : hms(eta).c_str(),
               summary_.failed_now ? ("  " + std::to_string(summary_.failed_now) + " failed").c_str() : "",
               tty_ && !final_line ? "" : "\n");
  std::fflush(stderr);
}

SweepSummary SweepCoordinator::finish() {
  service(0.0, true);
  summary_.rows = writer_->rows();
  summary_.complete = summary_.rows == summary_.case_count;
  summary_.interrupted = !summary_.complete;
  if (opt_.progress) {
    redraw(true);
    // (Large with histories: one pass over the journal.)
    std::fprintf(stderr, "sweep: writing %s from the journal (%lld cases)\n", out_.c_str(),
                 static_cast<long long>(summary_.rows));
  }
  writer_->finish(summary_.complete);
  summary_.wall_s = now_s() - started_s_;
  return summary_;
}

SweepWorkerThreads::SweepWorkerThreads(const SweepSpec& spec, SweepCoordinator& coordinator, int requested) {
  threads_.reserve(static_cast<std::size_t>(std::max(0, requested)));
  std::string refused;
  for (int t = 0; t < requested; ++t) {
    running_.fetch_add(1);
    try {
      threads_.emplace_back([this, &spec, &coordinator] {
        try {
          SweepWorker worker(spec, coordinator.channels());
          while (auto i = coordinator.next_case()) coordinator.submit(worker.run(*i));
        } catch (...) {
          // SweepWorker::run records case failures itself; this is out of memory and the like.
          const std::lock_guard<std::mutex> lock(error_mutex_);
          if (!error_) error_ = std::current_exception();
          coordinator.abort();
        }
        running_.fetch_sub(1);
      });
    } catch (const std::system_error& e) {
      running_.fetch_sub(1);
      refused = e.what();
      break;
    }
  }
  if (!refused.empty()) {
    if (threads_.empty())
      throw std::runtime_error("--threads " + std::to_string(requested) +
                               ": the system refused to start a worker thread (" + refused + ")");
    std::fprintf(stderr, "sweep: --threads %d: the system refused more than %zu threads (%s); running on %zu\n",
                 requested, threads_.size(), refused.c_str(), threads_.size());
  }
}

SweepWorkerThreads::~SweepWorkerThreads() { join(); }

void SweepWorkerThreads::join() noexcept {
  for (auto& th : threads_)
    if (th.joinable()) th.join();
}

void SweepWorkerThreads::rethrow_worker_error() {
  if (error_) std::rethrow_exception(error_);
}

SweepSummary run_sweep(const SweepSpec& spec, const std::filesystem::path& out, const SweepOptions& opt) {
  SweepCoordinator coord(spec, out, opt);
  SweepWorkerThreads workers(spec, coord, std::max(1, opt.threads));
  try {
    while (workers.running()) coord.service(0.05);
  } catch (...) {
    coord.abort();
    workers.join();
    throw;
  }
  workers.join();
  const SweepSummary s = coord.finish();
  workers.rethrow_worker_error();
  return s;
}

}  // namespace taxi::studies
