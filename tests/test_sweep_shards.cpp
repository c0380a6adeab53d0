// Sweeps spread over machines (docs/sweep.md, "Shards"): shard ranges tile the product, a merge
// of shards equals the one-process sweep object by object and bit for bit (every dataset and
// attribute but the wall times and the command line), whatever the threads, the shard order
// and the resumes; mismatched or overlapping shards are refused with the file named.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <hdf5_hl.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "studies/sweep_file.hpp"
#include "studies/sweep_journal.hpp"
#include "studies/sweep_runner.hpp"
#include "studies/sweep_shard.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace taxi::studies;

namespace {

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("taxi_test_shards_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

const std::string kCase = std::string(TAXI_CASES_DIR) + "/oscillator_1dof/case.toml";

// 2 masses x 2 heights x 3 speeds = 12 cases (a prime-free count that 5 shards do not divide),
// histories stored.
fs::path write_spec(const std::string& name, const std::string& mass = "1000.0, 800.0") {
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << "[case]\nfile = \"" << kCase << "\"\n[case.parameters]\n\"modes.table[1].gen_mass_kg\" = ["
                   << mass
                   << "]\n[profile]\nkind = \"repair_mat\"\nheight_m = [0.01, 0.03]\nramp_length_m = 0.5\n"
                      "flat_length_m = 1.0\n[run]\nspeed_m_per_s = { from = 5.0, to = 15.0, count = 3 }\n"
                      "configuration = \"locked\"\nsettle_s = 0.5\noutput_rate_hz = 200.0\nhistories = true\n";
  return p;
}

SweepOptions options(int threads, SweepShard shard = {}) {
  SweepOptions o;
  o.threads = threads;
  o.progress = false;
  o.overwrite = true;
  o.shard = shard;
  o.taxi_version = "test";  // as the merges below say
  return o;
}

// Every object of an HDF5 file: datasets as (type class, dims, raw bytes in the file's type as
// read natively), attributes as raw bytes; variable-length strings as their text.
struct Dump {
  std::map<std::string, std::string> objects;
};

std::string read_attribute(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a), s = H5Aget_space(a);
  std::string out;
  if (H5Tis_variable_str(t) > 0) {
    char* v = nullptr;
    H5Aread(a, t, &v);
    out = v ? v : "";
    H5free_memory(v);
  } else {
    std::string bytes(H5Aget_storage_size(a), '\0');
    H5Aread(a, t, bytes.data());
    out = bytes;
  }
  H5Sclose(s);
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

herr_t visit(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto& dump = *static_cast<Dump*>(data);
  const std::string path = std::string("/") + name;
  const hid_t obj = H5Oopen(root, name, H5P_DEFAULT);
  const int n_attr = static_cast<int>(info->num_attrs);
  for (int i = 0; i < n_attr; ++i) {
    char an[256];
    H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, static_cast<hsize_t>(i), an, sizeof an, H5P_DEFAULT);
    const std::string a = an;
    if (a == "command_line") continue;  // the merge's, not the sweep's
    // Object references (the dimension scales' bookkeeping) are file addresses: compared below
    // by the names of the scales attached to each dimension instead.
    if (a == "DIMENSION_LIST" || a == "REFERENCE_LIST") continue;
    dump.objects[path + "@" + a] = read_attribute(obj, an);
  }
  if (info->type == H5O_TYPE_DATASET && path != "/cases/wall_time_s") {
    const hid_t t = H5Dget_type(obj), s = H5Dget_space(obj);
    const hssize_t count = H5Sget_simple_extent_npoints(s);
    std::string bytes;
    if (H5Tis_variable_str(t) > 0) {
      std::vector<char*> v(static_cast<std::size_t>(count), nullptr);
      H5Dread(obj, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      for (char* c : v) bytes += std::string(c ? c : "") + '\0';
      H5Dvlen_reclaim(t, s, H5P_DEFAULT, v.data());
    } else {
      bytes.assign(static_cast<std::size_t>(count) * H5Tget_size(t), '\0');
      H5Dread(obj, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    }
    hsize_t dims[8] = {};
    const int rank = H5Sget_simple_extent_dims(s, dims, nullptr);
    std::string shape;
    for (int i = 0; i < rank; ++i) {
      shape += std::to_string(dims[i]) + "[";
      if (H5DSis_scale(obj) <= 0 && H5DSget_num_scales(obj, static_cast<unsigned>(i)) > 0) {
        (void)H5DSiterate_scales(
            obj, static_cast<unsigned>(i), nullptr,
            [](hid_t, unsigned, hid_t scale, void* out) -> herr_t {
              char nm[256];
              H5Iget_name(scale, nm, sizeof nm);
              *static_cast<std::string*>(out) += nm;
              return 0;
            },
            &shape);
      }
      shape += "]x";
    }
    dump.objects[path] = shape + ":" + bytes;
    H5Sclose(s);
    H5Tclose(t);
  } else if (info->type == H5O_TYPE_GROUP) {
    dump.objects[path] = "group";
  }
  H5Oclose(obj);
  return 0;
}

Dump dump(const fs::path& file) {
  Dump d;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return d;
  // (H5Ovisit visits the root itself too, as ".".)
  H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, visit, &d, H5O_INFO_BASIC | H5O_INFO_NUM_ATTRS);
  H5Fclose(f);
  return d;
}

void expect_same_files(const fs::path& a, const fs::path& b) {
  const Dump da = dump(a), db = dump(b);
  EXPECT_GT(da.objects.size(), 20u);  // the root, axes, every /cases column, histories
  std::set<std::string> names;
  for (const auto& [k, v] : da.objects) names.insert(k);
  for (const auto& [k, v] : db.objects) names.insert(k);
  for (const auto& k : names) {
    const auto ia = da.objects.find(k), ib = db.objects.find(k);
    ASSERT_TRUE(ia != da.objects.end()) << k << " only in " << b;
    ASSERT_TRUE(ib != db.objects.end()) << k << " only in " << a;
    EXPECT_TRUE(ia->second == ib->second) << k << " differs between " << a << " and " << b;
  }
}

}  // namespace

TEST(SweepShard, RangesTileTheProductAndDifferByAtMostOneCase) {
  for (std::int64_t n : {0, 1, 7, 12, 1000003}) {
    for (std::int64_t count : {1, 2, 3, 5, 12, 13}) {
      std::int64_t at = 0, smallest = n, largest = 0;
      for (std::int64_t k = 1; k <= count; ++k) {
        const SweepRange r = sweep_shard_range(n, {k, count});
        EXPECT_EQ(r.begin, at) << n << " cases, shard " << k << "/" << count;
        at = r.end;
        smallest = std::min(smallest, r.size());
        largest = std::max(largest, r.size());
      }
      EXPECT_EQ(at, n);
      EXPECT_LE(largest - smallest, 1);
    }
  }
  EXPECT_EQ(parse_sweep_shard("3/8").index, 3);
  EXPECT_EQ(parse_sweep_shard("3/8").count, 8);
  for (const char* bad : {"", "3", "0/4", "5/4", "a/4", "1/0", "1/4x", "-1/4", "2/"})
    EXPECT_THROW((void)parse_sweep_shard(bad), std::invalid_argument) << bad;
}

TEST(SweepShard, MergeOfShardsEqualsTheOneProcessSweepBitForBit) {
  const fs::path spec_path = write_spec("merge.toml");
  const SweepSpec spec = load_sweep_spec(spec_path);
  ASSERT_EQ(spec.case_count(), 12);
  const fs::path whole = temp_dir() / "whole.h5";
  ASSERT_TRUE(run_sweep(spec, whole, options(1)).complete);

  // 5 shards (12 does not divide), two threads each, merged in a shuffled order.
  std::vector<fs::path> parts;
  std::int64_t cases = 0;
  for (std::int64_t k = 1; k <= 5; ++k) {
    parts.push_back(temp_dir() / ("part" + std::to_string(k) + ".h5"));
    const SweepSummary s = run_sweep(spec, parts.back(), options(2, {k, 5}));
    EXPECT_TRUE(s.complete);
    EXPECT_EQ(s.range.begin, sweep_shard_range(12, {k, 5}).begin);
    cases += s.case_count;
    const SweepTable t = read_sweep_file(parts.back());
    EXPECT_EQ(t.shard.text(), std::to_string(k) + "/5");
    EXPECT_EQ(static_cast<std::int64_t>(t.records.size()), t.range.size());
  }
  EXPECT_EQ(cases, 12);
  const fs::path merged = temp_dir() / "merged.h5";
  const SweepMergeSummary m =
      merge_sweep_files(merged, {parts[3], parts[0], parts[4], parts[2], parts[1]}, "test", "test");
  EXPECT_TRUE(m.complete);
  EXPECT_EQ(m.rows, 12);
  EXPECT_TRUE(m.missing.empty());
  expect_same_files(whole, merged);

  // The histories came through (the dump compares them too; this checks they are there).
  std::vector<double> t_s, h;
  read_sweep_history(merged, 7, t_s, h);
  EXPECT_GT(t_s.size(), 10u);
}

TEST(SweepShard, APartialMergeSaysWhatIsMissingAndARerunCompletesIt) {
  const SweepSpec spec = load_sweep_spec(write_spec("partial.toml"));
  const fs::path whole = temp_dir() / "partial_whole.h5";
  ASSERT_TRUE(run_sweep(spec, whole, options(1)).complete);
  const fs::path p1 = temp_dir() / "partial1.h5", p3 = temp_dir() / "partial3.h5";
  (void)run_sweep(spec, p1, options(1, {1, 3}));
  (void)run_sweep(spec, p3, options(1, {3, 3}));
  const fs::path merged = temp_dir() / "partial_merged.h5";
  const SweepMergeSummary m = merge_sweep_files(merged, {p3, p1}, "test", "test");
  EXPECT_FALSE(m.complete);
  ASSERT_EQ(m.missing.size(), 1u);
  EXPECT_EQ(m.missing[0].begin, 4);
  EXPECT_EQ(m.missing[0].end, 8);
  EXPECT_FALSE(read_sweep_file(merged).complete);
  // `taxi sweep` on the merged file resumes it: the missing cases run, the file is the whole one.
  SweepOptions again = options(2);
  again.overwrite = false;
  const SweepSummary s = run_sweep(spec, merged, again);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.already_done, 8);
  EXPECT_EQ(s.run_now, 4);
  expect_same_files(whole, merged);
}

TEST(SweepShard, MismatchedOrOverlappingShardsAreRefusedNamingTheFile) {
  const SweepSpec spec = load_sweep_spec(write_spec("refuse.toml"));
  const SweepSpec other = load_sweep_spec(write_spec("refuse_other.toml", "1000.0, 700.0"));
  const fs::path a = temp_dir() / "refuse_a.h5", b = temp_dir() / "refuse_b.h5", c = temp_dir() / "refuse_c.h5";
  (void)run_sweep(spec, a, options(1, {1, 2}));
  (void)run_sweep(other, b, options(1, {2, 2}));
  (void)run_sweep(spec, c, options(1, {1, 3}));  // cases [0, 4): inside shard 1/2's [0, 6)
  const fs::path out = temp_dir() / "refuse_out.h5";
  const auto message = [&](const std::vector<fs::path>& in) {
    try {
      (void)merge_sweep_files(out, in, "test", "test");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string other_spec = message({a, b});
  EXPECT_NE(other_spec.find(b.string()), std::string::npos) << other_spec;
  EXPECT_NE(other_spec.find("another spec"), std::string::npos) << other_spec;
  const std::string overlap = message({a, c});
  EXPECT_NE(overlap.find("overlap"), std::string::npos) << overlap;
  EXPECT_NE(overlap.find("[0, 4)"), std::string::npos) << overlap;
  EXPECT_FALSE(fs::exists(out));  // nothing written on a refusal

  // A shard run on the output of another shard is refused, not mixed in.
  try {
    (void)run_sweep(spec, a, [] {
      SweepOptions o = options(1, {2, 2});
      o.overwrite = false;
      return o;
    }());
    ADD_FAILURE() << "shard 2/2 resumed the file of shard 1/2";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("shard 1/2"), std::string::npos) << e.what();
  }
}

TEST(SweepShard, TheFileIsInCaseOrderWhateverTheCompletionOrder) {
  const SweepSpec spec = load_sweep_spec(write_spec("order.toml"));
  const fs::path one = temp_dir() / "order_one.h5", rev = temp_dir() / "order_rev.h5";
  ASSERT_TRUE(run_sweep(spec, one, options(1)).complete);
  std::vector<SweepRecord> records;
  (void)for_each_sweep_record(
      one, [&](SweepRecord&& r) { records.push_back(std::move(r)); }, 5, true);
  ASSERT_EQ(records.size(), 12u);
  {
    // The journal in reverse completion order, one case twice (a resumed batch): the first
    // record of a case is kept, the file is in case order.
    const SweepChannels ch = sweep_channels(spec);
    SweepFileWriter w(rev, spec, SweepFileInfo{"test", "test", ch.names, ch.units, {}, ch.ride_columns}, true);
    std::vector<SweepRecord> rs(records.rbegin(), records.rend());
    w.append({rs.begin(), rs.begin() + 5});
    SweepRecord dup = rs[2];
    dup.peak.assign(dup.peak.size(), 1e300);  // a later record of the same case: not taken
    w.append({dup});
    w.append({rs.begin() + 5, rs.end()});
    w.finish(true);
  }
  expect_same_files(one, rev);
}
