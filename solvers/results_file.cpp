#include "solvers/results_file.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>

#include "solvers/atomic_file.hpp"
#include "solvers/hdf5_util.hpp"
#include "solvers/measured_data.hpp"

namespace taxi::solvers {

namespace {

constexpr const char* kFormat = "taxi-result";
constexpr int kVersion = 1;
constexpr const char* kKindFrf = "frf";

// /settings attributes the writer fills from FrfSettings.
constexpr std::array<const char*, 4> kReservedSettings = {"driven_gears", "shaker_phase_deg",
                                                          "shaker_amplitude_m", "method"};

bool is_reserved_setting(const std::string& key) {
  return std::any_of(kReservedSettings.begin(), kReservedSettings.end(),
                     [&](const char* r) { return key == r; });
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// Size and value checks that need no file; ctx names the file.
void check_result(const FrfResult& r, const std::string& ctx) {
  const FrfSettings& s = r.settings;
  if (s.freq_hz.empty()) h5::fail(ctx, "freq_hz", "is empty");
  for (std::size_t k = 0; k < s.freq_hz.size(); ++k) {
    if (!std::isfinite(s.freq_hz[k])) {
      h5::fail(ctx, "freq_hz", "non-finite value at index " + std::to_string(k));
    }
    if (k > 0 && !(s.freq_hz[k] > s.freq_hz[k - 1])) {
      h5::fail(ctx, "freq_hz", "not strictly increasing at index " + std::to_string(k));
    }
  }
  if (r.response.size() != s.channels.size()) {
    h5::fail(ctx, "channels", std::to_string(r.response.size()) + " responses for " +
                                  std::to_string(s.channels.size()) + " channels");
  }
  if (r.channel_units.size() != s.channels.size()) {
    h5::fail(ctx, "channels", std::to_string(r.channel_units.size()) + " units for " +
                                  std::to_string(s.channels.size()) + " channels");
  }
  for (std::size_t c = 0; c < r.response.size(); ++c) {
    if (r.response[c].size() != s.freq_hz.size()) {
      h5::fail(ctx, "channels/" + s.channels[c],
               std::to_string(r.response[c].size()) + " values for " +
                   std::to_string(s.freq_hz.size()) + " frequencies");
    }
  }
  if (s.phase_deg.size() != s.driven_gears.size()) {
    h5::fail(ctx, "settings/shaker_phase_deg",
             std::to_string(s.phase_deg.size()) + " phases for " +
                 std::to_string(s.driven_gears.size()) + " driven gears");
  }
  for (const std::string& gear : s.driven_gears) {
    if (gear.empty() || gear.find(',') != std::string::npos) {
      h5::fail(ctx, "settings/driven_gears", "invalid gear point name '" + gear + "'");
    }
  }
}

void write_file(const std::filesystem::path& temp, const FrfResult& r, const RunMetadata& m,
                const std::string& ctx) {
  const FrfSettings& s = r.settings;
  h5::Handle f = h5::create_file(temp, ctx);
  {
    h5::Handle root = h5::open_root(f.get(), ctx);
    h5::write_string_attribute(root.get(), "format", kFormat, ctx);
    h5::write_int_attribute(root.get(), "version", kVersion, ctx);
    h5::write_string_attribute(root.get(), "kind", kKindFrf, ctx);
    h5::write_string_attribute(root.get(), "taxi_version", m.taxi_version, ctx);
    h5::write_string_attribute(root.get(), "command_line", m.command_line, ctx);
    h5::write_string_attribute(root.get(), "case_path", m.case_path, ctx);
    h5::write_string_attribute(root.get(), "case_name", m.case_name, ctx);
    h5::write_string_attribute(root.get(), "configuration", to_string(s.configuration), ctx);
    h5::write_string_attribute(root.get(), "created_utc", utc_now(), ctx);

    {
      h5::Handle case_group = h5::create_group(f.get(), "case", ctx);
      h5::write_string_dataset(case_group.get(), "text", m.case_text, ctx + "case/");
    }
    {
      const std::string sctx = ctx + "settings/";
      h5::Handle settings = h5::create_group(f.get(), "settings", ctx);
      h5::write_string_attribute(settings.get(), "method", s.method, sctx);
      h5::write_string_attribute(settings.get(), "driven_gears", h5::join_list(s.driven_gears),
                                 sctx);
      h5::write_string_attribute(settings.get(), "shaker_phase_deg",
                                 h5::join_doubles(s.phase_deg), sctx);
      h5::write_double_attribute(settings.get(), "shaker_amplitude_m", s.amplitude_m, sctx);
      std::vector<std::string> written;
      for (const auto& [key, value] : m.settings) {
        if (key.empty()) h5::fail(sctx, "", "a settings key is empty");
        if (is_reserved_setting(key)) continue;
        if (std::find(written.begin(), written.end(), key) != written.end()) {
          h5::fail(sctx, key, "settings key given twice");
        }
        h5::write_string_attribute(settings.get(), key, value, sctx);
        written.push_back(key);
      }
    }
    h5::write_double_dataset(f.get(), "freq_hz", s.freq_hz.data(), {s.freq_hz.size()}, false,
                             ctx);
    {
      const std::string cctx = ctx + "channels/";
      h5::Handle channels = h5::create_group(f.get(), "channels", ctx);
      for (std::size_t c = 0; c < s.channels.size(); ++c) {
        const std::string& name = s.channels[c];
        try {
          (void)split_channel_name(name);
        } catch (const std::invalid_argument& e) {
          h5::fail(cctx, name, e.what());
        }
        if (h5::object_kind(channels.get(), name) != h5::ObjectKind::missing) {
          h5::fail(cctx, name, "channel given twice");
        }
        // std::complex<double> is layout-compatible with double[2]: (real, imag) rows.
        const auto* data = reinterpret_cast<const double*>(r.response[c].data());
        h5::Handle dset = h5::write_double_dataset(channels.get(), name, data,
                                                   {r.response[c].size(), 2}, true, cctx);
        h5::write_string_attribute(dset.get(), "unit", r.channel_units[c], cctx + name + "/");
      }
    }
  }
  h5::close_file(f, ctx);
}

}  // namespace

void write_frf_result(const std::filesystem::path& path, const FrfResult& result,
                      const RunMetadata& metadata) {
  const std::string ctx = "cannot write '" + path.string() + "': ";
  check_result(result, ctx);
  h5::QuietErrors quiet;
  write_atomically(path, [&](const std::filesystem::path& temp) {
    write_file(temp, result, metadata, ctx);
  });
}

StoredFrfResult read_frf_result_file(const std::filesystem::path& path) {
  const std::string ctx = path.string() + ": ";
  h5::QuietErrors quiet;
  h5::Handle f = h5::open_file_read(path, ctx);
  h5::Handle root = h5::open_root(f.get(), ctx);
  const std::string format = h5::read_string_attribute(root.get(), "format", ctx, "format");
  if (format != kFormat) h5::fail(ctx, "format", "'" + format + "' is not '" + kFormat + "'");
  const long long version = h5::read_integer_attribute(root.get(), "version", ctx, "version");
  if (version != kVersion) {
    h5::fail(ctx, "version",
             "unsupported version " + std::to_string(version) + " (this reader reads version 1)");
  }
  const std::string kind = h5::read_string_attribute(root.get(), "kind", ctx, "kind");
  if (kind != kKindFrf) h5::fail(ctx, "kind", "'" + kind + "' is not 'frf'");

  StoredFrfResult out;
  RunMetadata& m = out.metadata;
  FrfSettings& s = out.result.settings;
  m.taxi_version = h5::read_string_attribute(root.get(), "taxi_version", ctx, "taxi_version");
  m.command_line = h5::read_string_attribute(root.get(), "command_line", ctx, "command_line");
  m.case_path = h5::read_string_attribute(root.get(), "case_path", ctx, "case_path");
  m.case_name = h5::read_string_attribute(root.get(), "case_name", ctx, "case_name");
  out.created_utc = h5::read_string_attribute(root.get(), "created_utc", ctx, "created_utc");
  const std::string configuration =
      h5::read_string_attribute(root.get(), "configuration", ctx, "configuration");
  try {
    s.configuration = configuration_from_string(configuration);
  } catch (const std::invalid_argument& e) {
    h5::fail(ctx, "configuration", e.what());
  }

  {
    h5::Handle case_group = h5::open_group(f.get(), "case", ctx);
    m.case_text = h5::read_string_dataset(case_group.get(), "text", ctx + "case/", "text");
  }
  {
    const std::string sctx = ctx + "settings/";
    h5::Handle settings = h5::open_group(f.get(), "settings", ctx);
    s.method = h5::read_string_attribute(settings.get(), "method", sctx, "method");
    s.driven_gears = h5::split_list(
        h5::read_string_attribute(settings.get(), "driven_gears", sctx, "driven_gears"));
    const std::string phases =
        h5::read_string_attribute(settings.get(), "shaker_phase_deg", sctx, "shaker_phase_deg");
    try {
      s.phase_deg = h5::parse_doubles(phases);
    } catch (const std::invalid_argument& e) {
      h5::fail(sctx, "shaker_phase_deg", e.what());
    }
    if (s.phase_deg.size() != s.driven_gears.size()) {
      h5::fail(sctx, "shaker_phase_deg",
               std::to_string(s.phase_deg.size()) + " phases for " +
                   std::to_string(s.driven_gears.size()) + " driven gears");
    }
    s.amplitude_m = h5::read_double_attribute(settings.get(), "shaker_amplitude_m", sctx,
                                              "shaker_amplitude_m");
    for (const std::string& key : h5::attribute_names(settings.get(), ctx, "settings")) {
      if (is_reserved_setting(key)) continue;
      m.settings.emplace_back(key, h5::read_string_attribute(settings.get(), key, sctx, key));
    }
  }

  h5::DoubleArray freq = h5::read_double_dataset(f.get(), "freq_hz", ctx, "freq_hz");
  if (freq.dims.size() != 1) {
    h5::fail(ctx, "freq_hz", "rank " + std::to_string(freq.dims.size()) + ", expected 1");
  }
  s.freq_hz = std::move(freq.values);
  const std::size_t n = s.freq_hz.size();

  const std::string cctx = ctx + "channels/";
  h5::Handle channels = h5::open_group(f.get(), "channels", ctx);
  for (const std::string& name : h5::member_names(channels.get(), ctx, "channels")) {
    h5::DoubleArray a = h5::read_double_dataset(channels.get(), name, cctx, name);
    if (a.dims.size() != 2 || a.dims[0] != n || a.dims[1] != 2) {
      h5::fail(cctx, name, "shape is not [" + std::to_string(n) + ", 2]");
    }
    std::vector<std::complex<double>> values(n);
    for (std::size_t k = 0; k < n; ++k) values[k] = {a.values[2 * k], a.values[2 * k + 1]};
    h5::Handle dset = h5::open_dataset(channels.get(), name, cctx);
    out.result.channel_units.push_back(
        h5::read_string_attribute(dset.get(), "unit", cctx + name + "/", "unit"));
    s.channels.push_back(name);
    out.result.response.push_back(std::move(values));
  }
  return out;
}

FrfResult read_frf_result(const std::filesystem::path& path) {
  return read_frf_result_file(path).result;
}

}  // namespace taxi::solvers
