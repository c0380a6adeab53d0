// taxi-sweep v3 (docs/sweep.md). Extendible chunked datasets under /cases, one row per finished
// case in case order (v3: with the ride and loads columns, /cases/ride); the histories of all
// cases concatenated in a few chunked datasets under /histories. Read too: v2 (no ride columns)
// and v1 (histories as one group per case, which HDF5 and h5py slow down badly at 10^5-10^6
// members).
#include "studies/sweep_file.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <stdexcept>

#include <hdf5_hl.h>

#include "io/atomic_file.hpp"
#include "io/hdf5_util.hpp"
#include "studies/sweep_journal.hpp"

namespace taxi::studies {
namespace {

namespace fs = std::filesystem;
using io::h5::Handle;

constexpr const char* kFormat = "taxi-sweep";
constexpr int kVersion = 3;  // 3: /cases/ride (ride and loads columns)
constexpr hsize_t kChunkRows = 256;
constexpr hsize_t kHistoryChunkSamples = 4096;  // samples per chunk of /histories/t_s and values

std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "\n" : "") + v[i];
  return s;
}
std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::size_t pos = 0;
  while (true) {
    const auto nl = s.find('\n', pos);
    out.push_back(s.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos));
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  return out;
}

Handle check(hid_t id, Handle::Closer closer, const std::string& ctx, const std::string& field,
             const std::string& what) {
  if (id < 0) io::h5::fail_hdf5(ctx, field, what);
  return Handle(id, closer);
}
void check(herr_t s, const std::string& ctx, const std::string& field, const std::string& what) {
  if (s < 0) io::h5::fail_hdf5(ctx, field, what);
}

// (Re)writes a scalar 64-bit integer attribute.
void set_int64_attribute(hid_t obj, const char* name, std::int64_t v, const std::string& ctx) {
  if (H5Aexists(obj, name) > 0) check(H5Adelete(obj, name), ctx, name, "cannot replace the attribute");
  Handle space = check(H5Screate(H5S_SCALAR), H5Sclose, ctx, name, "H5Screate failed");
  Handle attr = check(H5Acreate2(obj, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, ctx, name,
                      "cannot create the attribute");
  check(H5Awrite(attr.get(), H5T_NATIVE_INT64, &v), ctx, name, "cannot write the attribute");
}

hid_t vlen_string_type() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// One extendible table column: dims [rows, cols], or [rows] when cols = 0 (a sweep always has
// parameters and channels, so a 2-D column never has zero columns).
struct Column {
  const char* name;
  hid_t file_type;  // for creation
  hid_t mem_type;
  hsize_t cols;
  hsize_t chunk_rows = kChunkRows;
};

void create_column(hid_t group, const Column& c, const std::string& ctx) {
  const int rank = c.cols ? 2 : 1;
  const hsize_t dims[2] = {0, c.cols};
  const hsize_t maxdims[2] = {H5S_UNLIMITED, c.cols};
  const hsize_t chunk[2] = {c.chunk_rows, std::max<hsize_t>(c.cols, 1)};
  Handle space = check(H5Screate_simple(rank, dims, maxdims), H5Sclose, ctx, c.name, "H5Screate failed");
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, ctx, c.name, "H5Pcreate failed");
  check(H5Pset_chunk(dcpl.get(), rank, chunk), ctx, c.name, "H5Pset_chunk failed");
  Handle type;
  hid_t ftype = c.file_type;
  if (ftype < 0) {
    type = Handle(vlen_string_type(), H5Tclose);
    ftype = type.get();
  }
  Handle ds = check(H5Dcreate2(group, c.name, ftype, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose, ctx,
                    c.name, "cannot create the dataset");
}

// A 1-D dataset of variable-length UTF-8 strings (names along a dimension).
void write_string_list(hid_t group, const char* name, const std::vector<std::string>& items, const std::string& ctx) {
  std::vector<const char*> p;
  for (const auto& s : items) p.push_back(s.c_str());
  const hsize_t n = p.size();
  Handle space = check(H5Screate_simple(1, &n, nullptr), H5Sclose, ctx, name, "H5Screate failed");
  Handle type(vlen_string_type(), H5Tclose);
  Handle ds = check(H5Dcreate2(group, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
                    ctx, name, "cannot create the dataset");
  if (n) check(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), ctx, name, "cannot write it");
}

// HDF5 dimension scales (netCDF-4's coordinate variables), so that xarray/h5netcdf and netCDF
// tools open every group without "phony" dimensions: `scale` (a 1-D dataset of `group`) becomes
// the scale of dimension `dim` of each dataset of `users`.
void attach_scale(hid_t group, const char* scale, const std::vector<const char*>& users, unsigned dim,
                  const std::string& ctx) {
  Handle s = check(H5Dopen2(group, scale, H5P_DEFAULT), H5Dclose, ctx, scale, "cannot open the dataset");
  if (H5DSis_scale(s.get()) <= 0) check(H5DSset_scale(s.get(), scale), ctx, scale, "cannot make it a dimension scale");
  for (const char* u : users) {
    Handle d = check(H5Dopen2(group, u, H5P_DEFAULT), H5Dclose, ctx, u, "cannot open the dataset");
    check(H5DSattach_scale(d.get(), s.get(), dim), ctx, u, std::string("cannot attach the scale ") + scale);
  }
}

// Appends `n` rows at row `at` of a column.
void append_rows(hid_t group, const char* name, hid_t mem_type, hsize_t cols, hsize_t at, hsize_t n, const void* data,
                 const std::string& ctx) {
  Handle ds = check(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose, ctx, name, "cannot open the dataset");
  const int rank = cols ? 2 : 1;
  const hsize_t size[2] = {at + n, cols};
  check(H5Dset_extent(ds.get(), size), ctx, name, "cannot extend the dataset");
  if (n == 0) return;
  Handle fspace = check(H5Dget_space(ds.get()), H5Sclose, ctx, name, "H5Dget_space failed");
  const hsize_t start[2] = {at, 0}, count[2] = {n, cols};
  check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), ctx, name,
        "hyperslab failed");
  Handle mspace = check(H5Screate_simple(rank, count, nullptr), H5Sclose, ctx, name, "H5Screate failed");
  check(H5Dwrite(ds.get(), mem_type, mspace.get(), fspace.get(), H5P_DEFAULT, data), ctx, name,
        "cannot write the rows");
}

// Reads rows of a column into `out` (resized): the rows at file positions *at, in that order, or
// rows [0, rows) when at is null.
template <class T>
void read_rows(hid_t group, const char* name, hid_t mem_type, hsize_t cols, hsize_t rows,
               const std::vector<hsize_t>* at, std::vector<T>& out, const std::string& ctx) {
  const hsize_t n = at ? at->size() : rows, width = std::max<hsize_t>(cols, 1);
  out.assign(static_cast<std::size_t>(n * width), T{});
  if (n == 0) return;
  Handle ds = check(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose, ctx, name, "cannot open the dataset");
  Handle fspace = check(H5Dget_space(ds.get()), H5Sclose, ctx, name, "H5Dget_space failed");
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(fspace.get(), dims, nullptr);
  if (rank < 1 || dims[0] < rows || (cols && (rank != 2 || dims[1] != cols)))
    io::h5::fail(ctx, name,
                 "expected at least " + std::to_string(rows) + " rows of " + std::to_string(cols) + " columns");
  if (at) {
    // A point selection is read in the order its points are listed.
    std::vector<hsize_t> coords;
    coords.reserve(static_cast<std::size_t>(n * width * static_cast<hsize_t>(rank)));
    for (hsize_t row : *at) {
      if (row >= rows) throw std::logic_error("sweep file: row position beyond the committed rows");
      for (hsize_t c = 0; c < width; ++c) {
        coords.push_back(row);
        if (cols) coords.push_back(c);
      }
    }
    check(H5Sselect_elements(fspace.get(), H5S_SELECT_SET, static_cast<std::size_t>(n * width), coords.data()), ctx,
          name, "point selection failed");
  } else {
    const hsize_t start[2] = {0, 0}, count[2] = {rows, cols};
    check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), ctx, name,
          "hyperslab failed");
  }
  const hsize_t mcount = n * width;
  Handle mspace = check(H5Screate_simple(1, &mcount, nullptr), H5Sclose, ctx, name, "H5Screate failed");
  check(H5Dread(ds.get(), mem_type, mspace.get(), fspace.get(), H5P_DEFAULT, out.data()), ctx, name,
        "cannot read the rows");
}

std::string history_name(std::int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%09lld", static_cast<long long>(index));
  return buf;
}

struct Layout {
  hsize_t params = 0, channels = 0, ride = 0;
  [[nodiscard]] std::vector<Column> columns() const {
    std::vector<Column> c{{"index", H5T_STD_I64LE, H5T_NATIVE_INT64, 0},
                          {"parameters", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, params},
                          {"status", H5T_STD_I8LE, H5T_NATIVE_INT8, 0},
                          {"error", -1, -1, 0},
                          {"peak", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, channels},
                          {"peak_time_s", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, channels},
                          {"peak_position_m", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, channels},
                          {"rms", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, channels},
                          {"tyre_left_ground", H5T_STD_I8LE, H5T_NATIVE_INT8, 0},
                          {"duration_s", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 0},
                          {"solver_stats", H5T_STD_I64LE, H5T_NATIVE_INT64, kSweepStats},
                          {"wall_time_s", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 0}};
    // (A merge of v2 files has no ride columns: no dataset rather than a 1-D one.)
    if (ride > 0) c.push_back({"ride", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, ride});
    return c;
  }
};

// What a file's structure is made of: a spec (a run) or a shard's file (a merge).
struct FileAxis {
  std::string name;
  std::vector<double> values;
  std::vector<std::string> labels;
};
struct FileHeader {
  std::string spec_hash, spec_text, spec_path, case_path;
  std::int64_t case_count = 0;
  std::vector<FileAxis> axes;
};

FileHeader file_header(const SweepSpec& sp) {
  FileHeader h{sp.hash, sp.text, sp.source.string(), sp.case_path.string(), sp.case_count(), {}};
  const auto names = sp.parameter_names();
  for (std::size_t a = 0; a < sp.axes.size(); ++a) h.axes.push_back({names[a], sp.axes[a].values, sp.axes[a].labels});
  return h;
}

}  // namespace

namespace {

// An open sweep file: its header (a SweepTable without records) and its rows on demand.
struct SweepFileReader {
  std::string ctx;
  Handle f, g;
  SweepTable header;
  FileHeader structure;  // what a merged file copies
  hsize_t rows = 0;
  long long version = 0;

  explicit SweepFileReader(const fs::path& path) : ctx(path.string() + ": ") {
    f = io::h5::open_file_read(path, ctx);
    const auto format = io::h5::read_optional_string_attribute(f.get(), "format", ctx, "format");
    if (format.value_or("") != kFormat) io::h5::fail(ctx, "format", "not a taxi-sweep file");
    SweepTable& t = header;
    t.spec_hash = io::h5::read_string_attribute(f.get(), "spec_hash", ctx, "spec_hash");
    t.spec_text = io::h5::read_string_dataset(f.get(), "spec", ctx, "spec");
    t.case_count = io::h5::read_integer_attribute(f.get(), "case_count", ctx, "case_count");
    t.complete = io::h5::read_integer_attribute(f.get(), "complete", ctx, "complete") != 0;
    read_shard(t);
    FileHeader& s = structure;
    s.spec_hash = t.spec_hash;
    s.spec_text = t.spec_text;
    s.case_count = t.case_count;
    s.spec_path = io::h5::read_optional_string_attribute(f.get(), "spec_path", ctx, "spec_path").value_or("");
    s.case_path = io::h5::read_optional_string_attribute(f.get(), "case_path", ctx, "case_path").value_or("");
    {
      Handle axes = io::h5::open_group(f.get(), "axes", ctx);
      for (const auto& nm : io::h5::member_names(axes.get(), ctx, "axes")) {
        Handle ds = io::h5::open_dataset(axes.get(), nm, ctx);
        t.parameter_names.push_back(io::h5::read_string_attribute(ds.get(), "name", ctx, "axes/" + nm + "/name"));
        t.parameter_labels.push_back(
            split_lines(io::h5::read_string_attribute(ds.get(), "labels", ctx, "axes/" + nm + "/labels")));
        s.axes.push_back({t.parameter_names.back(),
                          io::h5::read_double_dataset(axes.get(), nm, ctx, "axes/" + nm).values,
                          t.parameter_labels.back()});
      }
    }
    g = io::h5::open_group(f.get(), "cases", ctx);
    t.channels = io::h5::split_list(io::h5::read_string_attribute(g.get(), "channels", ctx, "cases/channels"));
    t.units = io::h5::split_list(io::h5::read_string_attribute(g.get(), "units", ctx, "cases/units"));
    // v3: the ride and loads columns (v1 and v2 files have none).
    version =
        H5Aexists(f.get(), "version") > 0 ? io::h5::read_integer_attribute(f.get(), "version", ctx, "version") : 1;
    t.ride_columns = io::h5::split_list(
        io::h5::read_optional_string_attribute(g.get(), "ride_columns", ctx, "cases/ride_columns").value_or(""));
    rows = static_cast<hsize_t>(io::h5::read_integer_attribute(g.get(), "rows", ctx, "cases/rows"));
  }

  // The shard attributes (absent in files of whole sweeps written before shards existed).
  void read_shard(SweepTable& t) const {
    t.range = {0, t.case_count};
    const auto shard = io::h5::read_optional_string_attribute(f.get(), "shard", ctx, "shard");
    if (!shard) return;
    try {
      t.shard = parse_sweep_shard(*shard);
    } catch (const std::invalid_argument& e) {
      io::h5::fail(ctx, "shard", e.what());
    }
    t.range = {io::h5::read_integer_attribute(f.get(), "case_begin", ctx, "case_begin"),
               io::h5::read_integer_attribute(f.get(), "case_end", ctx, "case_end")};
    const SweepRange expected = sweep_shard_range(t.case_count, t.shard);
    if (t.range.begin != expected.begin || t.range.end != expected.end)
      io::h5::fail(ctx, "case_begin",
                   "cases [" + std::to_string(t.range.begin) + ", " + std::to_string(t.range.end) + ") are not shard " +
                       *shard + " of " + std::to_string(t.case_count) + " cases ([" + std::to_string(expected.begin) +
                       ", " + std::to_string(expected.end) + "))");
  }

  // Where each stored history is (v2), read once.
  mutable bool history_index_read = false;
  mutable std::vector<std::int64_t> history_case, history_start, history_length;

  // The full history of one case (empty when not stored): t_s [samples], values [channel][sample].
  void history(std::int64_t index, std::vector<double>& t_s, std::vector<double>& values) const {
    t_s.clear();
    values.clear();
    Handle hs = io::h5::open_group(f.get(), "histories", ctx);
    if (io::h5::object_kind(hs.get(), "case_index") == io::h5::ObjectKind::dataset) {
      history_v2(hs.get(), index, t_s, values);
      return;
    }
    const std::string name = history_name(index);
    if (io::h5::object_kind(hs.get(), name) != io::h5::ObjectKind::group) return;
    Handle hg = io::h5::open_group(hs.get(), name, ctx);
    t_s = io::h5::read_double_dataset(hg.get(), "t_s", ctx, "histories/" + name + "/t_s").values;
    values = io::h5::read_double_dataset(hg.get(), "values", ctx, "histories/" + name + "/values").values;
  }

  void history_v2(hid_t hs, std::int64_t index, std::vector<double>& t_s, std::vector<double>& values) const {
    const std::string hctx = ctx + "histories/";
    if (!history_index_read) {
      const auto h = static_cast<hsize_t>(io::h5::read_integer_attribute(hs, "rows", hctx, "rows"));
      read_rows(hs, "case_index", H5T_NATIVE_INT64, 0, h, nullptr, history_case, hctx);
      read_rows(hs, "start", H5T_NATIVE_INT64, 0, h, nullptr, history_start, hctx);
      read_rows(hs, "length", H5T_NATIVE_INT64, 0, h, nullptr, history_length, hctx);
      history_index_read = true;
    }
    // Rows are in case order: a binary search.
    const auto it = std::lower_bound(history_case.begin(), history_case.end(), index);
    if (it == history_case.end() || *it != index) return;
    const auto k = static_cast<std::size_t>(it - history_case.begin());
    const auto start = static_cast<hsize_t>(history_start[k]), n = static_cast<hsize_t>(history_length[k]);
    const hsize_t nc = header.channels.size();
    const auto slab = [&](const char* name, hsize_t cols, std::vector<double>& out) {
      Handle ds = check(H5Dopen2(hs, name, H5P_DEFAULT), H5Dclose, hctx, name, "cannot open the dataset");
      Handle fspace = check(H5Dget_space(ds.get()), H5Sclose, hctx, name, "H5Dget_space failed");
      hsize_t dims[2] = {0, 0};
      const int rank = H5Sget_simple_extent_dims(fspace.get(), dims, nullptr);
      if (rank != (cols ? 2 : 1) || dims[0] < start + n || (cols && dims[1] != cols))
        io::h5::fail(hctx, name,
                     "expected at least " + std::to_string(start + n) + " samples of " + std::to_string(cols) +
                         " channels (case " + std::to_string(index) + ")");
      const hsize_t s0[2] = {start, 0}, cnt[2] = {n, cols};
      check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, s0, nullptr, cnt, nullptr), hctx, name,
            "hyperslab failed");
      const hsize_t m = n * std::max<hsize_t>(cols, 1);
      out.assign(static_cast<std::size_t>(m), 0.0);
      Handle mspace = check(H5Screate_simple(1, &m, nullptr), H5Sclose, hctx, name, "H5Screate failed");
      check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, out.data()), hctx, name,
            "cannot read the samples");
    };
    slab("t_s", 0, t_s);
    std::vector<double> by_sample;
    slab("values", nc, by_sample);
    // Stored [sample][channel] (appendable); handed out [channel][sample] as v1 and the record.
    values.assign(by_sample.size(), 0.0);
    for (hsize_t s = 0; s < n; ++s)
      for (hsize_t c = 0; c < nc; ++c) values[c * n + s] = by_sample[s * nc + c];
  }

  // The case index of every row, in file order.
  [[nodiscard]] std::vector<std::int64_t> indices() const {
    std::vector<std::int64_t> index;
    read_rows(g.get(), "index", H5T_NATIVE_INT64, 0, rows, nullptr, index, ctx + "cases/");
    return index;
  }

  // The records at file positions *at (in that order), or of every row when at is null.
  [[nodiscard]] std::vector<SweepRecord> read(const std::vector<hsize_t>* at) const {
    const hsize_t np = header.parameter_names.size(), nc = header.channels.size(), nr = header.ride_columns.size();
    const std::string cctx = ctx + "cases/";
    const hid_t gg = g.get();
    std::vector<std::int64_t> index, stats;
    std::vector<std::int8_t> status, lifted;
    std::vector<double> params, peak, peak_t, peak_x, rms, duration, wall, ride;
    std::vector<char*> errors;
    read_rows(gg, "index", H5T_NATIVE_INT64, 0, rows, at, index, cctx);
    read_rows(gg, "parameters", H5T_NATIVE_DOUBLE, np, rows, at, params, cctx);
    read_rows(gg, "status", H5T_NATIVE_INT8, 0, rows, at, status, cctx);
    {
      Handle st(vlen_string_type(), H5Tclose);
      read_rows(gg, "error", st.get(), 0, rows, at, errors, cctx);
    }
    read_rows(gg, "peak", H5T_NATIVE_DOUBLE, nc, rows, at, peak, cctx);
    read_rows(gg, "peak_time_s", H5T_NATIVE_DOUBLE, nc, rows, at, peak_t, cctx);
    read_rows(gg, "peak_position_m", H5T_NATIVE_DOUBLE, nc, rows, at, peak_x, cctx);
    read_rows(gg, "rms", H5T_NATIVE_DOUBLE, nc, rows, at, rms, cctx);
    read_rows(gg, "tyre_left_ground", H5T_NATIVE_INT8, 0, rows, at, lifted, cctx);
    read_rows(gg, "duration_s", H5T_NATIVE_DOUBLE, 0, rows, at, duration, cctx);
    read_rows(gg, "solver_stats", H5T_NATIVE_INT64, kSweepStats, rows, at, stats, cctx);
    read_rows(gg, "wall_time_s", H5T_NATIVE_DOUBLE, 0, rows, at, wall, cctx);
    if (nr > 0) read_rows(gg, "ride", H5T_NATIVE_DOUBLE, nr, rows, at, ride, cctx);
    std::vector<SweepRecord> out(index.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      SweepRecord& r = out[i];
      r.index = index[i];
      r.parameters.assign(params.begin() + static_cast<std::ptrdiff_t>(i * np),
                          params.begin() + static_cast<std::ptrdiff_t>((i + 1) * np));
      r.status = static_cast<SweepStatus>(status[i]);
      r.error = errors[i] ? errors[i] : "";
      std::free(errors[i]);  // NOLINT: HDF5 allocated the variable-length strings with malloc
      if (r.status == SweepStatus::ok) {
        const auto slice = [&](const std::vector<double>& v) {
          return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(i * nc),
                                     v.begin() + static_cast<std::ptrdiff_t>((i + 1) * nc));
        };
        r.peak = slice(peak);
        r.peak_time_s = slice(peak_t);
        r.peak_position_m = slice(peak_x);
        r.rms = slice(rms);
        r.ride.assign(ride.begin() + static_cast<std::ptrdiff_t>(i * nr),
                      ride.begin() + static_cast<std::ptrdiff_t>((i + 1) * nr));
      }
      r.tyre_left_ground = lifted[i];
      r.duration_s = duration[i];
      for (std::size_t k = 0; k < kSweepStats; ++k) r.stats[k] = stats[i * kSweepStats + k];
      r.wall_time_s = wall[i];
    }
    return out;
  }
};

}  // namespace

namespace {

// Writes a sweep file from scratch: its structure, then rows appended in batches.
struct SweepFileBuilder {
  std::string ctx;
  Layout layout;
  FileHeader header;
  SweepFileInfo info;
  SweepRange range;
  Handle file, cases, histories;
  std::int64_t rows = 0, history_rows = 0, history_samples = 0;

  SweepFileBuilder(const fs::path& target, FileHeader h, const SweepFileInfo& in)
      : ctx(target.string() + ": "), header(std::move(h)), info(in) {
    layout.params = header.axes.size();
    layout.channels = in.channels.size();
    layout.ride = in.ride_columns.size();
    range = sweep_shard_range(header.case_count, in.shard);
  }
  void create(const fs::path& at);
  void write_rows(const std::vector<SweepRecord>& batch);
};

// The journal's intact records, each case once (the first time it appears), in journal order.
// A case outside `range` (a checksummed record, so not damage) means the journal of another
// shard of the same spec at this output: refused, naming the case and the range.
std::optional<SweepJournalHeader> read_journal_cases(const fs::path& journal_path, const SweepRange& range,
                                                     const SweepShard& shard,
                                                     const std::function<void(SweepRecord&&)>& each,
                                                     std::uint64_t& intact_bytes) {
  std::vector<bool> have(static_cast<std::size_t>(range.size()), false);
  std::int64_t records = 0;
  return read_sweep_journal(
      journal_path,
      [&](SweepRecord&& r) {
        if (!range.contains(r.index))
          throw std::runtime_error(journal_path.string() + ": holds case " + std::to_string(r.index) +
                                   ", outside the cases [" + std::to_string(range.begin) + ", " +
                                   std::to_string(range.end) + ") of shard " + shard.text() +
                                   ": the journal of another shard; use another output or --overwrite");
        const auto k = static_cast<std::size_t>(r.index - range.begin);
        if (have[k]) return;
        have[k] = true;
        each(std::move(r));
      },
      intact_bytes, records);
}

// The file at `target` from the journal's intact records, each case once (its first record),
// in case order whatever order the cases finished in (threads, ranks, resumed runs), so that
// equal sweeps give equal files; through a temporary renamed over it: `temp`, or a random name
// when empty. Two passes over the journal: where each record is, then the records in order.
void write_from_journal(const fs::path& journal_path, const fs::path& target, const fs::path& temp,
                        const SweepSpec& spec, const SweepFileInfo& info, bool complete) {
  SweepFileBuilder m(target, file_header(spec), info);
  std::vector<SweepJournalEntry> entries;
  const auto journal = index_sweep_journal(journal_path, entries);
  if (!journal) io::h5::fail(journal_path.string() + ": ", "", "no sweep journal here");
  if (journal->spec_hash != spec.hash)
    io::h5::fail(journal_path.string() + ": ", "",
                 "is the journal of another spec (hash " + journal->spec_hash + ", this spec " + spec.hash + ")");
  for (const auto& en : entries)
    if (!m.range.contains(en.index))
      throw std::runtime_error(journal_path.string() + ": holds case " + std::to_string(en.index) +
                               ", outside the cases [" + std::to_string(m.range.begin) + ", " +
                               std::to_string(m.range.end) + ") of shard " + info.shard.text() +
                               ": the journal of another shard; use another output or --overwrite");
  // Stable: of a case journaled twice (a resumed batch), the first record stays.
  std::stable_sort(entries.begin(), entries.end(),
                   [](const SweepJournalEntry& a, const SweepJournalEntry& b) { return a.index < b.index; });
  entries.erase(std::unique(entries.begin(), entries.end(),
                            [](const SweepJournalEntry& a, const SweepJournalEntry& b) { return a.index == b.index; }),
                entries.end());
  const auto out =
      temp.empty() ? std::make_unique<io::AtomicFile>(target) : std::make_unique<io::AtomicFile>(target, temp);
  m.create(out->temp_path());
  SweepJournalEntryReader reader(journal_path);
  std::vector<SweepRecord> batch;
  for (const auto& en : entries) {
    batch.push_back(reader.read(en));
    if (batch.size() >= kChunkRows) {
      m.write_rows(batch);
      batch.clear();
    }
  }
  m.write_rows(batch);
  set_int64_attribute(m.file.get(), "complete", complete ? 1 : 0, m.ctx);
  m.histories.close();
  m.cases.close();
  io::h5::close_file(m.file, m.ctx);
  out->commit();
}

}  // namespace

struct SweepFileWriter::Impl {
  fs::path path, journal_path;
  std::string ctx;
  SweepRange range;                // this run's cases
  std::vector<std::int64_t> done;  // journaled cases, in journal order
  std::uint64_t journal_bytes = 0;
  bool resumed = false;
  std::unique_ptr<SweepJournalWriter> journal;
  SweepFileInfo info;
  const SweepSpec* spec = nullptr;

  void seed_journal_from_file();
};

// The file's structure, no rows yet.
void SweepFileBuilder::create(const fs::path& at) {
  SweepFileBuilder& m = *this;
  const FileHeader& sp = m.header;
  m.file = io::h5::create_file(at, m.ctx);
  const hid_t f = m.file.get();
  io::h5::write_string_attribute(f, "format", kFormat, m.ctx);
  io::h5::write_int_attribute(f, "version", kVersion, m.ctx);
  io::h5::write_string_attribute(f, "spec_hash", sp.spec_hash, m.ctx);
  set_int64_attribute(f, "case_count", sp.case_count, m.ctx);
  io::h5::write_string_attribute(f, "shard", info.shard.text(), m.ctx);
  set_int64_attribute(f, "case_begin", m.range.begin, m.ctx);
  set_int64_attribute(f, "case_end", m.range.end, m.ctx);
  set_int64_attribute(f, "complete", 0, m.ctx);
  io::h5::write_string_attribute(f, "taxi_version", info.taxi_version, m.ctx);
  io::h5::write_string_attribute(f, "command_line", info.command_line, m.ctx);
  io::h5::write_string_attribute(f, "spec_path", sp.spec_path, m.ctx);
  io::h5::write_string_attribute(f, "case_path", sp.case_path, m.ctx);
  io::h5::write_string_dataset(f, "spec", sp.spec_text, m.ctx);
  std::vector<std::string> names;
  {
    Handle axes = io::h5::create_group(f, "axes", m.ctx);
    for (std::size_t a = 0; a < sp.axes.size(); ++a) {
      char nm[32];
      std::snprintf(nm, sizeof nm, "axis_%02zu", a);
      const auto& ax = sp.axes[a];
      Handle ds = io::h5::write_double_dataset(axes.get(), nm, ax.values.data(), {ax.values.size()}, false, m.ctx);
      check(H5DSset_scale(ds.get(), nm), m.ctx, nm, "cannot make it a dimension scale");  // its own coordinate
      io::h5::write_string_attribute(ds.get(), "name", ax.name, m.ctx);
      io::h5::write_string_attribute(ds.get(), "labels", join_lines(ax.labels), m.ctx);
      names.push_back(ax.name);
    }
  }
  m.cases = io::h5::create_group(f, "cases", m.ctx);
  io::h5::write_string_attribute(m.cases.get(), "parameters", join_lines(names), m.ctx);
  io::h5::write_string_attribute(m.cases.get(), "channels", io::h5::join_list(info.channels), m.ctx);
  io::h5::write_string_attribute(m.cases.get(), "units", io::h5::join_list(info.units), m.ctx);
  std::vector<std::string> stat_names(kSweepStatNames.begin(), kSweepStatNames.end());
  io::h5::write_string_attribute(m.cases.get(), "solver_stats", io::h5::join_list(stat_names), m.ctx);
  io::h5::write_string_attribute(m.cases.get(), "ride_columns", io::h5::join_list(info.ride_columns), m.ctx);
  for (const auto& c : m.layout.columns()) create_column(m.cases.get(), c, m.ctx + "cases/");
  set_int64_attribute(m.cases.get(), "rows", 0, m.ctx);
  {
    // Dimension scales: the case (its index), the channel, the parameter and the statistic.
    const std::string cctx = m.ctx + "cases/";
    const hid_t g = m.cases.get();
    write_string_list(g, "channel", info.channels, cctx);
    write_string_list(g, "parameter", names, cctx);
    write_string_list(g, "solver_stat", stat_names, cctx);
    write_string_list(g, "ride_column", info.ride_columns, cctx);
    std::vector<const char*> per_case;
    for (const auto& c : m.layout.columns())
      if (std::string(c.name) != "index") per_case.push_back(c.name);
    attach_scale(g, "index", per_case, 0, cctx);
    attach_scale(g, "channel", {"peak", "peak_time_s", "peak_position_m", "rms"}, 1, cctx);
    attach_scale(g, "parameter", {"parameters"}, 1, cctx);
    attach_scale(g, "solver_stat", {"solver_stats"}, 1, cctx);
    if (m.layout.ride > 0) attach_scale(g, "ride_column", {"ride"}, 1, cctx);
  }
  m.histories = io::h5::create_group(f, "histories", m.ctx);
  {
    const std::string hctx = m.ctx + "histories/";
    const hid_t h = m.histories.get();
    create_column(h, {"case_index", H5T_STD_I64LE, H5T_NATIVE_INT64, 0}, hctx);
    create_column(h, {"start", H5T_STD_I64LE, H5T_NATIVE_INT64, 0}, hctx);
    create_column(h, {"length", H5T_STD_I64LE, H5T_NATIVE_INT64, 0}, hctx);
    create_column(h, {"t_s", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 0, kHistoryChunkSamples}, hctx);
    create_column(h,
                  {"values", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, m.layout.channels,
                   std::max<hsize_t>(kHistoryChunkSamples / std::max<hsize_t>(m.layout.channels, 1), 64)},
                  hctx);
    io::h5::write_string_attribute(h, "channels", io::h5::join_list(info.channels), m.ctx);
    write_string_list(h, "channel", info.channels, hctx);
    // Scales: the stored history (its case index) and the sample (its time; repeated per case).
    attach_scale(h, "case_index", {"start", "length"}, 0, hctx);
    attach_scale(h, "t_s", {"values"}, 0, hctx);
    attach_scale(h, "channel", {"values"}, 1, hctx);
    set_int64_attribute(h, "rows", 0, m.ctx);
    set_int64_attribute(h, "samples", 0, m.ctx);
  }
  m.rows = 0;
  m.history_rows = 0;
  m.history_samples = 0;
}

// Appends rows (and their histories) to the file being written.
void SweepFileBuilder::write_rows(const std::vector<SweepRecord>& batch) {
  if (batch.empty()) return;
  SweepFileBuilder& m = *this;
  const std::string cctx = m.ctx + "cases/";
  const auto n = static_cast<hsize_t>(batch.size());
  const auto at = static_cast<hsize_t>(m.rows);
  const std::size_t np = m.layout.params, nc = m.layout.channels, nr = m.layout.ride;
  std::vector<std::int64_t> index, stats;
  std::vector<std::int8_t> status, lifted;
  std::vector<double> params, peak, peak_t, peak_x, rms, duration, wall, ride;
  std::vector<const char*> errors;
  for (const auto& r : batch) {
    if (r.parameters.size() != np) throw std::logic_error("sweep record: wrong parameter count");
    index.push_back(r.index);
    params.insert(params.end(), r.parameters.begin(), r.parameters.end());
    status.push_back(static_cast<std::int8_t>(r.status));
    errors.push_back(r.error.c_str());
    const auto put = [&](std::vector<double>& dst, const std::vector<double>& src, std::size_t width = 0) {
      width = width ? width : nc;
      if (src.size() == width)
        dst.insert(dst.end(), src.begin(), src.end());
      else  // a failed case (or, for the ride, a record of a journal before the ride columns)
        dst.insert(dst.end(), width, std::numeric_limits<double>::quiet_NaN());
    };
    put(peak, r.peak);
    put(peak_t, r.peak_time_s);
    put(peak_x, r.peak_position_m);
    put(rms, r.rms);
    if (nr > 0) put(ride, r.ride, nr);
    lifted.push_back(r.tyre_left_ground);
    duration.push_back(r.duration_s);
    stats.insert(stats.end(), r.stats.begin(), r.stats.end());
    wall.push_back(r.wall_time_s);
  }
  const hid_t g = m.cases.get();
  append_rows(g, "index", H5T_NATIVE_INT64, 0, at, n, index.data(), cctx);
  append_rows(g, "parameters", H5T_NATIVE_DOUBLE, np, at, n, params.data(), cctx);
  append_rows(g, "status", H5T_NATIVE_INT8, 0, at, n, status.data(), cctx);
  {
    Handle t(vlen_string_type(), H5Tclose);
    append_rows(g, "error", t.get(), 0, at, n, errors.data(), cctx);
  }
  append_rows(g, "peak", H5T_NATIVE_DOUBLE, nc, at, n, peak.data(), cctx);
  append_rows(g, "peak_time_s", H5T_NATIVE_DOUBLE, nc, at, n, peak_t.data(), cctx);
  append_rows(g, "peak_position_m", H5T_NATIVE_DOUBLE, nc, at, n, peak_x.data(), cctx);
  append_rows(g, "rms", H5T_NATIVE_DOUBLE, nc, at, n, rms.data(), cctx);
  append_rows(g, "tyre_left_ground", H5T_NATIVE_INT8, 0, at, n, lifted.data(), cctx);
  append_rows(g, "duration_s", H5T_NATIVE_DOUBLE, 0, at, n, duration.data(), cctx);
  append_rows(g, "solver_stats", H5T_NATIVE_INT64, kSweepStats, at, n, stats.data(), cctx);
  append_rows(g, "wall_time_s", H5T_NATIVE_DOUBLE, 0, at, n, wall.data(), cctx);
  if (nr > 0) append_rows(g, "ride", H5T_NATIVE_DOUBLE, nr, at, n, ride.data(), cctx);
  {
    // Histories: appended to the concatenated datasets, [sample][channel].
    std::vector<std::int64_t> hcase, hstart, hlength;
    std::vector<double> ts, values;
    std::int64_t at_sample = m.history_samples;
    for (const auto& r : batch) {
      if (r.t_s.empty()) continue;
      const std::size_t ns = r.t_s.size();
      if (r.history.size() != ns * nc) throw std::logic_error("sweep record: history size is not channels x samples");
      hcase.push_back(r.index);
      hstart.push_back(at_sample);
      hlength.push_back(static_cast<std::int64_t>(ns));
      at_sample += static_cast<std::int64_t>(ns);
      ts.insert(ts.end(), r.t_s.begin(), r.t_s.end());
      for (std::size_t s = 0; s < ns; ++s)
        for (std::size_t c = 0; c < nc; ++c) values.push_back(r.history[c * ns + s]);
    }
    if (!hcase.empty()) {
      const std::string hctx = m.ctx + "histories/";
      const hid_t h = m.histories.get();
      const auto hr = static_cast<hsize_t>(m.history_rows), k = static_cast<hsize_t>(hcase.size());
      append_rows(h, "case_index", H5T_NATIVE_INT64, 0, hr, k, hcase.data(), hctx);
      append_rows(h, "start", H5T_NATIVE_INT64, 0, hr, k, hstart.data(), hctx);
      append_rows(h, "length", H5T_NATIVE_INT64, 0, hr, k, hlength.data(), hctx);
      const auto s0 = static_cast<hsize_t>(m.history_samples), ns = static_cast<hsize_t>(ts.size());
      append_rows(h, "t_s", H5T_NATIVE_DOUBLE, 0, s0, ns, ts.data(), hctx);
      append_rows(h, "values", H5T_NATIVE_DOUBLE, nc, s0, ns, values.data(), hctx);
      m.history_rows += static_cast<std::int64_t>(k);
      m.history_samples = at_sample;
      set_int64_attribute(h, "rows", m.history_rows, m.ctx);
      set_int64_attribute(h, "samples", m.history_samples, m.ctx);
    }
  }
  m.rows += static_cast<std::int64_t>(n);
  set_int64_attribute(g, "rows", m.rows, m.ctx);
}

// A sweep file written before journals existed (or whose journal was deleted): its committed
// cases, histories included, become the journal, which from then on holds the sweep.
void SweepFileWriter::Impl::seed_journal_from_file() {
  Impl& m = *this;
  SweepTable header;
  long long version = 0;
  {
    const io::h5::QuietErrors quiet;
    const SweepFileReader reader(m.path);
    header = reader.header;
    version = reader.version;
  }
  // Before the hash: a file of an older taxi differs in its hash too, but this says why.
  if (version < 3)
    io::h5::fail(m.ctx, "version",
                 "is a taxi-sweep v" + std::to_string(version) +
                     " file (before the ride and loads columns): refusing to resume it. Finish it with the taxi "
                     "that started it, or pass --overwrite to start again");
  if (header.spec_hash != m.spec->hash)
    io::h5::fail(m.ctx, "spec_hash",
                 "was written for another spec (hash " + header.spec_hash + ", this spec " + m.spec->hash +
                     "); refusing to resume. Remove it or pass --overwrite to start again");
  if (header.channels != m.info.channels)
    io::h5::fail(m.ctx, "cases/channels", "holds other channels than this run; refusing to resume");
  if (header.ride_columns != m.info.ride_columns)
    io::h5::fail(m.ctx, "cases/ride_columns", "holds other ride columns than this run; refusing to resume");
  if (header.shard.index != m.info.shard.index || header.shard.count != m.info.shard.count)
    io::h5::fail(m.ctx, "shard",
                 "holds shard " + header.shard.text() + " of this spec, this run is shard " + m.info.shard.text() +
                     "; refusing to resume. Use another output or pass --overwrite");
  m.journal = std::make_unique<SweepJournalWriter>(m.journal_path, SweepJournalHeader{m.spec->hash});
  std::vector<SweepRecord> batch;
  (void)for_each_sweep_record(
      m.path,
      [&](SweepRecord&& r) {
        m.done.push_back(r.index);
        batch.push_back(std::move(r));
        if (batch.size() >= kChunkRows) {
          m.journal->append(batch);
          batch.clear();
        }
      },
      kChunkRows, true);
  m.journal->append(batch);
}

SweepFileWriter::SweepFileWriter(const fs::path& path, const SweepSpec& spec, const SweepFileInfo& info, bool overwrite)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.journal_path = sweep_journal_path(path);
  m.ctx = path.string() + ": ";
  m.range = sweep_shard_range(spec.case_count(), info.shard);
  m.info = info;
  m.spec = &spec;
  const io::h5::QuietErrors quiet;
  std::error_code ec;
  // --overwrite starts a fresh journal (an existing file is replaced when the new one is written).
  // The journal is locked before it is cut: removing it first would let this sweep truncate the
  // records of one still running with the same output, which then wrote an incomplete file as
  // complete; now the running sweep's lock refuses this one.
  if (overwrite) {
    m.journal = std::make_unique<SweepJournalWriter>(m.journal_path, SweepJournalHeader{spec.hash});
    return;
  }
  const auto journal = read_journal_cases(
      m.journal_path, m.range, info.shard, [&](SweepRecord&& r) { m.done.push_back(r.index); }, m.journal_bytes);
  if (journal) {
    if (journal->version < 2)
      io::h5::fail(m.journal_path.string() + ": ", "",
                   "is a sweep journal of format " + std::to_string(journal->version) +
                       " (before the ride and loads columns): refusing to resume it. Finish it with the taxi that "
                       "started it, or pass --overwrite to start again");
    if (journal->spec_hash != spec.hash)
      io::h5::fail(m.journal_path.string() + ": ", "",
                   "is the journal of another spec (hash " + journal->spec_hash + ", this spec " + spec.hash +
                       "); refusing to resume. Remove it or pass --overwrite to start again");
    m.journal = std::make_unique<SweepJournalWriter>(m.journal_path, m.journal_bytes);
    m.resumed = true;
    return;
  }
  if (!overwrite && fs::exists(path, ec)) {
    if (H5Fis_hdf5(path.c_str()) <= 0)
      io::h5::fail(m.ctx, "", "exists and is not a sweep file (HDF5); remove it or pass --overwrite");
    {
      Handle f = io::h5::open_file_read(path, m.ctx);
      const auto format = io::h5::read_optional_string_attribute(f.get(), "format", m.ctx, "format");
      if (format.value_or("") != kFormat)
        io::h5::fail(m.ctx, "format", "exists and is not a taxi-sweep file; remove it or pass --overwrite");
    }
    m.seed_journal_from_file();
    m.resumed = true;
    return;
  }
  m.journal = std::make_unique<SweepJournalWriter>(m.journal_path, SweepJournalHeader{spec.hash});
}

SweepFileWriter::~SweepFileWriter() = default;

const std::vector<std::int64_t>& SweepFileWriter::done() const { return impl_->done; }
bool SweepFileWriter::resumed() const { return impl_->resumed; }
std::int64_t SweepFileWriter::rows() const { return static_cast<std::int64_t>(impl_->done.size()); }

void SweepFileWriter::append(const std::vector<SweepRecord>& batch) {
  if (batch.empty()) return;
  impl_->journal->append(batch);
  for (const auto& r : batch) impl_->done.push_back(r.index);
}

// The file from the journal, in journal (completion) order, through a temporary renamed over the
// old file; then, when complete, the journal goes. (A temporary of a fixed name: one left by a
// kill in the middle of this is replaced next time.)
void SweepFileWriter::finish(bool complete) {
  Impl& m = *impl_;
  const io::h5::QuietErrors quiet;
  write_from_journal(m.journal_path, m.path, fs::path(m.path.string() + ".tmp"), *m.spec, m.info, complete);
  if (complete) m.journal->remove();
}

void write_sweep_snapshot(const fs::path& sweep_file, const fs::path& snapshot, const SweepSpec& spec,
                          const SweepFileInfo& info) {
  const io::h5::QuietErrors quiet;
  if (fs::absolute(snapshot).lexically_normal() == fs::absolute(sweep_file).lexically_normal())
    throw std::runtime_error(snapshot.string() +
                             ": the snapshot must not be the sweep's own output (the sweep writes it when it ends)");
  // (A temporary of a random name: snapshots may be taken side by side.)
  write_from_journal(sweep_journal_path(sweep_file), snapshot, fs::path(), spec, info, false);
}

SweepTable read_sweep_file(const fs::path& path) {
  const io::h5::QuietErrors quiet;
  const SweepFileReader reader(path);
  SweepTable t = reader.header;
  t.records = reader.read(nullptr);
  std::sort(t.records.begin(), t.records.end(),
            [](const SweepRecord& a, const SweepRecord& b) { return a.index < b.index; });
  return t;
}

SweepTable for_each_sweep_record(const fs::path& path, const std::function<void(SweepRecord&&)>& each,
                                 std::size_t block, bool histories) {
  const io::h5::QuietErrors quiet;
  const SweepFileReader reader(path);
  // File positions in case-index order (rows are in completion order): 16 bytes per row.
  std::vector<hsize_t> order;
  {
    const std::vector<std::int64_t> index = reader.indices();
    order.resize(index.size());
    std::iota(order.begin(), order.end(), hsize_t{0});
    std::sort(order.begin(), order.end(), [&](hsize_t a, hsize_t b) { return index[a] < index[b]; });
  }
  block = std::max<std::size_t>(block, 1);
  std::vector<hsize_t> at;
  for (std::size_t b = 0; b < order.size(); b += block) {
    at.assign(order.begin() + static_cast<std::ptrdiff_t>(b),
              order.begin() + static_cast<std::ptrdiff_t>(std::min(order.size(), b + block)));
    for (auto& r : reader.read(&at)) {
      if (histories) reader.history(r.index, r.t_s, r.history);
      each(std::move(r));
    }
  }
  return reader.header;
}

void read_sweep_history(const fs::path& path, std::int64_t index, std::vector<double>& t_s,
                        std::vector<double>& history) {
  const io::h5::QuietErrors quiet;
  SweepFileReader(path).history(index, t_s, history);
}

SweepMergeSummary merge_sweep_files(const fs::path& output, const std::vector<fs::path>& shards,
                                    const std::string& command_line, const std::string& taxi_version) {
  const io::h5::QuietErrors quiet;
  if (shards.empty()) throw std::runtime_error("sweep-merge: no shard files given");
  struct Input {
    fs::path path;
    SweepTable head;
    FileHeader structure;
    std::int64_t rows = 0;
  };
  std::vector<Input> in;
  for (const auto& p : shards) {
    const SweepFileReader r(p);
    in.push_back({p, r.header, r.structure, static_cast<std::int64_t>(r.rows)});
  }
  const Input& ref = in.front();
  for (const auto& x : in) {
    const std::string ctx = x.path.string() + ": ";
    if (x.head.spec_hash != ref.head.spec_hash)
      io::h5::fail(ctx, "spec_hash",
                   "is a shard of another spec (hash " + x.head.spec_hash + "; " + ref.path.string() + " has " +
                       ref.head.spec_hash + ")");
    if (x.head.case_count != ref.head.case_count || x.head.parameter_names != ref.head.parameter_names)
      io::h5::fail(ctx, "axes", "has another product than " + ref.path.string());
    if (x.head.channels != ref.head.channels || x.head.units != ref.head.units)
      io::h5::fail(ctx, "cases/channels", "holds other channels than " + ref.path.string());
    if (x.head.ride_columns != ref.head.ride_columns)
      io::h5::fail(ctx, "cases/ride_columns", "holds other ride columns than " + ref.path.string());
  }
  std::sort(in.begin(), in.end(),
            [](const Input& a, const Input& b) { return a.head.range.begin < b.head.range.begin; });
  SweepMergeSummary s;
  s.case_count = ref.head.case_count;
  std::int64_t covered = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const SweepRange r = in[i].head.range;
    if (i > 0 && r.begin < in[i - 1].head.range.end)
      throw std::runtime_error("sweep-merge: " + in[i - 1].path.string() + " (shard " + in[i - 1].head.shard.text() +
                               ", cases [" + std::to_string(in[i - 1].head.range.begin) + ", " +
                               std::to_string(in[i - 1].head.range.end) + ")) and " + in[i].path.string() + " (shard " +
                               in[i].head.shard.text() + ", cases [" + std::to_string(r.begin) + ", " +
                               std::to_string(r.end) + ")) overlap");
    if (r.begin > covered) s.missing.push_back({covered, r.begin});
    covered = r.end;
    if (!in[i].head.complete) s.incomplete.push_back(in[i].path.string());
  }
  if (covered < s.case_count) s.missing.push_back({covered, s.case_count});

  SweepFileBuilder m(output, ref.structure,
                     SweepFileInfo{command_line, taxi_version, ref.head.channels, ref.head.units, SweepShard{},
                                   ref.head.ride_columns});
  io::AtomicFile out(output);
  m.create(out.temp_path());
  std::vector<SweepRecord> batch;
  for (const auto& x : in)
    (void)for_each_sweep_record(
        x.path,
        [&](SweepRecord&& r) {
          batch.push_back(std::move(r));
          if (batch.size() >= kChunkRows) {
            m.write_rows(batch);
            batch.clear();
          }
        },
        kChunkRows, true);
  m.write_rows(batch);
  s.rows = m.rows;
  s.complete = s.missing.empty() && s.incomplete.empty() && s.rows == s.case_count;
  set_int64_attribute(m.file.get(), "complete", s.complete ? 1 : 0, m.ctx);
  m.histories.close();
  m.cases.close();
  io::h5::close_file(m.file, m.ctx);
  out.commit();
  return s;
}

namespace {
std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}  // namespace

void write_sweep_csv(const fs::path& sweep_file, const fs::path& csv_path, std::size_t block) {
  io::write_atomically(csv_path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(csv_path.string() + ": cannot create the CSV file");
    const auto num = [](double v) { return sweep_number_text(v); };
    SweepTable t;
    {
      const io::h5::QuietErrors quiet;
      t = SweepFileReader(sweep_file).header;
    }
    out << "case_index";
    for (const auto& p : t.parameter_names) out << "," << csv_cell(p);
    out << ",status,error,tyre_left_ground,duration_s";
    for (const char* s : kSweepStatNames) out << "," << s;
    out << ",wall_time_s";
    for (const auto& c : t.channels)
      for (const char* q : {".peak", ".peak_time_s", ".peak_position_m", ".rms"}) out << "," << csv_cell(c + q);
    for (const auto& c : t.ride_columns) out << "," << csv_cell(c);
    out << "\n";
    (void)for_each_sweep_record(
        sweep_file,
        [&](SweepRecord&& r) {
          out << r.index;
          for (std::size_t a = 0; a < r.parameters.size(); ++a) {
            const auto& labels = t.parameter_labels[a];
            const auto li = static_cast<std::size_t>(r.parameters[a]);
            out << "," << (labels.empty() || li >= labels.size() ? num(r.parameters[a]) : csv_cell(labels[li]));
          }
          out << "," << (r.status == SweepStatus::ok ? "ok" : "failed") << "," << csv_cell(r.error) << ","
              << static_cast<int>(r.tyre_left_ground) << "," << num(r.duration_s);
          for (auto s : r.stats) out << "," << s;
          out << "," << num(r.wall_time_s);
          for (std::size_t c = 0; c < t.channels.size(); ++c) {
            if (r.status != SweepStatus::ok || r.peak.size() != t.channels.size()) {
              out << ",,,,";
              continue;
            }
            out << "," << num(r.peak[c]) << "," << num(r.peak_time_s[c]) << "," << num(r.peak_position_m[c]) << ","
                << num(r.rms[c]);
          }
          // Ride columns: "nan" where an ok case has no figure, empty cells for a failed one.
          for (std::size_t c = 0; c < t.ride_columns.size(); ++c)
            out << "," << (r.status == SweepStatus::ok && r.ride.size() == t.ride_columns.size() ? num(r.ride[c]) : "");
          out << "\n";
        },
        block);
    out.close();
    if (!out) throw std::runtime_error(csv_path.string() + ": write error");
  });
}

}  // namespace taxi::studies
