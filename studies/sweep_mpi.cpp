// The MPI sweep (built with -DTAXI_MPI=ON). Rank 0 = coordinator and writer (the serial HDF5
// file is written by rank 0 only, from records gathered to it) plus opt.threads local workers;
// ranks 1..N-1 = one worker each. Guided distribution: a worker asks for a range of cases, the
// remaining cases over 4 x the ranks (at least 1, at most kMaxRange), and sends the records of
// its previous range with the request. One message per range, not per case: an oscillator case
// takes ~0.05 ms, a message round trip about as long; the ranges shrink towards the end so a
// slow case never holds up the others for long.
//
// Messages (MPI_COMM_WORLD):
//   worker → 0, tag kRequest: the packed records of the last range (empty on the first request):
//                             uint64 count, then per record uint64 size and its pack() bytes
//   worker → 0, tag kQuit:    the worker cannot run (its own error printed); no more requests
//   0 → worker, tag kAssign:  int64 case indices (a range of the cases left), or none: stop
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>

#include "studies/sweep_runner.hpp"

namespace taxi::studies {
namespace {

constexpr int kRequest = 1, kAssign = 2, kQuit = 3;
constexpr std::size_t kMaxRange = 256;

std::vector<char> pack_all(const std::vector<SweepRecord>& records) {
  std::vector<char> out(sizeof(std::uint64_t));
  const std::uint64_t n = records.size();
  std::memcpy(out.data(), &n, sizeof n);
  for (const auto& r : records) {
    const std::vector<char> b = pack(r);
    const std::uint64_t size = b.size();
    const auto* s = reinterpret_cast<const char*>(&size);
    out.insert(out.end(), s, s + sizeof size);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

// The records of one message (throws std::runtime_error on a malformed one).
std::vector<SweepRecord> unpack_all(const std::vector<char>& buf) {
  std::vector<SweepRecord> out;
  if (buf.empty()) return out;
  const auto take = [&](std::size_t& at) {
    std::uint64_t v = 0;
    if (buf.size() - at < sizeof v) throw std::runtime_error("MPI sweep: a truncated message of records");
    std::memcpy(&v, buf.data() + at, sizeof v);
    at += sizeof v;
    return v;
  };
  std::size_t at = 0;
  const std::uint64_t n = take(at);
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t size = take(at);
    if (buf.size() - at < size) throw std::runtime_error("MPI sweep: a truncated message of records");
    out.push_back(unpack(buf.data() + at, static_cast<std::size_t>(size)));
    at += static_cast<std::size_t>(size);
  }
  return out;
}

void serve_stop_to_all(int size) {
  // Rank 0 could not start: answer every worker's requests with "stop" until all have gone.
  int active = size - 1;
  while (active > 0) {
    MPI_Status st;
    MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    std::vector<char> buf(static_cast<std::size_t>(count));
    MPI_Recv(buf.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kRequest) MPI_Send(nullptr, 0, MPI_INT64_T, st.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
    --active;
  }
}

SweepSummary run_root(const SweepSpec& spec, const std::filesystem::path& out, const SweepOptions& opt, int size) {
  std::optional<SweepCoordinator> coord;
  try {
    coord.emplace(spec, out, opt);
  } catch (...) {
    serve_stop_to_all(size);
    throw;
  }
  std::optional<SweepWorkerThreads> local;
  try {
    local.emplace(spec, *coord, std::max(0, opt.threads));
  } catch (...) {
    coord->abort();
    serve_stop_to_all(size);
    throw;
  }
  SweepWorkerThreads& workers = *local;
  int active = size - 1;
  std::vector<char> buf;
  try {
    while (active > 0 || workers.running()) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        int count = 0;
        MPI_Get_count(&st, MPI_BYTE, &count);
        buf.resize(static_cast<std::size_t>(count));
        MPI_Recv(buf.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (st.MPI_TAG == kQuit) {
          --active;
          continue;
        }
        for (auto& r : unpack_all(buf)) coord->submit(std::move(r), false);
        const std::size_t range =
            std::clamp<std::size_t>(coord->remaining() / (4 * static_cast<std::size_t>(size)), 1, kMaxRange);
        const std::vector<std::int64_t> next = coord->next_cases(range);
        MPI_Send(next.data(), static_cast<int>(next.size()), MPI_INT64_T, st.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
        if (next.empty()) --active;
        continue;
      }
      coord->service(0.0);
      // Nothing to do: poll again shortly (a blocking MPI wait would spin a core here).
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  } catch (...) {
    coord->abort();
    workers.join();
    throw;
  }
  workers.join();
  const SweepSummary s = coord->finish();
  workers.rethrow_worker_error();
  return s;
}

SweepSummary run_worker(const SweepSpec& spec) {
  SweepSummary s;
  std::optional<SweepWorker> worker;
  try {
    worker.emplace(spec, sweep_channels(spec));
  } catch (...) {
    MPI_Send(nullptr, 0, MPI_BYTE, 0, kQuit, MPI_COMM_WORLD);
    throw;
  }
  std::vector<char> msg;
  std::vector<std::int64_t> indices(kMaxRange);
  std::vector<SweepRecord> done;
  while (true) {
    MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
    MPI_Status st;
    MPI_Recv(indices.data(), static_cast<int>(indices.size()), MPI_INT64_T, 0, kAssign, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_INT64_T, &count);
    if (count <= 0) break;
    done.clear();
    for (int k = 0; k < count; ++k) {
      done.push_back(worker->run(indices[static_cast<std::size_t>(k)]));
      ++s.run_now;
      if (done.back().status != SweepStatus::ok) ++s.failed_now;
    }
    msg = pack_all(done);
  }
  s.case_count = spec.case_count();
  return s;
}

}  // namespace

SweepSummary run_sweep_mpi(const SweepSpec& spec, const std::filesystem::path& out, const SweepOptions& opt) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank == 0) return run_root(spec, out, opt, size);
  return run_worker(spec);
}

}  // namespace taxi::studies
