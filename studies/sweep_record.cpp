// Flat byte image of a SweepRecord: fixed-size fields in order, each vector as its length
// (uint64) then its elements. Doubles are copied bit for bit. The ride vector is the last field:
// images of journal format 1 end before it.
#include "studies/sweep_record.hpp"

#include <cstring>
#include <stdexcept>

namespace taxi::studies {
namespace {

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const char*>(v.data());
    out.insert(out.end(), p, p + v.size() * sizeof(T));
  }
  std::vector<char> out;
};

class Reader {
 public:
  Reader(const char* d, std::size_t n) : data_(d), size_(n) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > (size_ - pos_) / sizeof(T)) fail();
    std::vector<T> v(static_cast<std::size_t>(n));
    std::memcpy(v.data(), data_ + pos_, v.size() * sizeof(T));
    pos_ += v.size() * sizeof(T);
    return v;
  }
  [[nodiscard]] bool at_end() const { return pos_ == size_; }
  void finish() const {
    if (pos_ != size_) fail();
  }

 private:
  void need(std::size_t n) const {
    if (size_ - pos_ < n) fail();
  }
  [[noreturn]] static void fail() { throw std::runtime_error("sweep record: truncated or malformed message"); }
  const char* data_;
  std::size_t size_, pos_ = 0;
};

}  // namespace

std::vector<std::string> sweep_ride_columns(const std::vector<std::string>& gears) {
  std::vector<std::string> out;
  for (const char* point : {"pilot_", "cg_"})
    for (const char* c : kSweepRidePointColumns) out.push_back(std::string(point) + c);
  for (const auto& g : gears)
    for (const char* c : kSweepRideGearColumns) out.push_back(g + "_" + c);
  return out;
}

std::vector<char> pack(const SweepRecord& r) {
  Writer w;
  w.put(r.index);
  w.put_vector(r.parameters);
  w.put(static_cast<std::int8_t>(r.status));
  w.put_vector(std::vector<char>(r.error.begin(), r.error.end()));
  w.put_vector(r.peak);
  w.put_vector(r.peak_time_s);
  w.put_vector(r.peak_position_m);
  w.put_vector(r.rms);
  w.put(r.tyre_left_ground);
  w.put(r.duration_s);
  for (auto s : r.stats) w.put(s);
  w.put(r.wall_time_s);
  w.put_vector(r.t_s);
  w.put_vector(r.history);
  w.put_vector(r.ride);
  return std::move(w.out);
}

SweepRecord unpack(const char* data, std::size_t size) {
  Reader rd(data, size);
  SweepRecord r;
  r.index = rd.get<std::int64_t>();
  r.parameters = rd.get_vector<double>();
  r.status = static_cast<SweepStatus>(rd.get<std::int8_t>());
  const auto err = rd.get_vector<char>();
  r.error.assign(err.begin(), err.end());
  r.peak = rd.get_vector<double>();
  r.peak_time_s = rd.get_vector<double>();
  r.peak_position_m = rd.get_vector<double>();
  r.rms = rd.get_vector<double>();
  r.tyre_left_ground = rd.get<std::int8_t>();
  r.duration_s = rd.get<double>();
  for (auto& s : r.stats) s = rd.get<std::int64_t>();
  r.wall_time_s = rd.get<double>();
  r.t_s = rd.get_vector<double>();
  r.history = rd.get_vector<double>();
  if (!rd.at_end()) r.ride = rd.get_vector<double>();
  rd.finish();
  return r;
}

}  // namespace taxi::studies
