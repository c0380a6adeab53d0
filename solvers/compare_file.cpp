#include "solvers/compare_file.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>

#include "solvers/atomic_file.hpp"
#include "solvers/hdf5_util.hpp"
#include "solvers/measured_data.hpp"

namespace taxi::solvers {

namespace {

constexpr const char* kFormat = "taxi-result";
constexpr int kVersion = 1;
constexpr const char* kKind = "compare";

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

void check(const FrfComparison& c, const std::string& ctx) {
  const auto& a = c.locked.settings;
  const auto& b = c.unlocked.settings;
  if (a.freq_hz.empty()) h5::fail(ctx, "freq_hz", "is empty");
  if (a.freq_hz != b.freq_hz) h5::fail(ctx, "freq_hz", "the locked and unlocked grids differ");
  for (size_t k = 1; k < a.freq_hz.size(); ++k)
    if (!(a.freq_hz[k] > a.freq_hz[k - 1])) h5::fail(ctx, "freq_hz", "not strictly increasing at index " + std::to_string(k));
  if (a.channels != b.channels) h5::fail(ctx, "channels", "the locked and unlocked channels differ");
  const size_t nc = a.channels.size(), nf = a.freq_hz.size();
  for (const FrfResult* r : {&c.locked, &c.unlocked})
    if (r->response.size() != nc || r->channel_units.size() != nc) h5::fail(ctx, "channels", "responses or units do not match the channels");
  if (c.difference.size() != nc) h5::fail(ctx, "difference", "one difference per channel expected");
  for (size_t i = 0; i < nc; ++i) {
    try {
      (void)split_channel_name(a.channels[i]);
    } catch (const std::invalid_argument& e) {
      h5::fail(ctx, "channels/" + a.channels[i], e.what());
    }
    if (c.locked.response[i].size() != nf || c.unlocked.response[i].size() != nf || c.difference[i].size() != nf)
      h5::fail(ctx, "channels/" + a.channels[i], "not one value per frequency");
  }
  if (c.peaks.size() != nc) h5::fail(ctx, "peaks", "one row per channel expected");
}

void write_channels(hid_t file, const std::string& group, const std::vector<std::string>& names,
                    const std::vector<std::string>& units, const std::vector<std::vector<std::complex<double>>>& data,
                    const std::string& ctx) {
  h5::Handle g = h5::create_group(file, group, ctx);
  h5::Handle ch = h5::create_group(g.get(), "channels", ctx + group + "/");
  const std::string cctx = ctx + group + "/channels/";
  for (size_t c = 0; c < names.size(); ++c) {
    // std::complex<double> is layout-compatible with double[2]: (real, imag) rows.
    const auto* p = reinterpret_cast<const double*>(data[c].data());
    h5::Handle d = h5::write_double_dataset(ch.get(), names[c], p, {data[c].size(), 2}, true, cctx);
    h5::write_string_attribute(d.get(), "unit", units[c], cctx + names[c] + "/");
  }
}

void write_modes(hid_t loc, const std::string& name, const std::vector<CoupledMode>& modes, const std::string& ctx) {
  // [n, 3]: undamped frequency (Hz), damping ratio, unsprung kinetic-energy fraction.
  std::vector<double> rows;
  for (const auto& m : modes) rows.insert(rows.end(), {m.freq_hz, m.damping_ratio, m.unsprung_energy_fraction});
  h5::Handle d = h5::write_double_dataset(loc, name, rows.data(), {modes.size(), 3}, false, ctx);
  h5::write_string_attribute(d.get(), "columns", "freq_hz,damping_ratio,unsprung_energy_fraction", ctx + name + "/");
}

void write_file(const std::filesystem::path& temp, const FrfComparison& c, const RunMetadata& m, const std::string& ctx) {
  const FrfSettings& s = c.locked.settings;
  h5::Handle f = h5::create_file(temp, ctx);
  {
    h5::Handle root = h5::open_root(f.get(), ctx);
    h5::write_string_attribute(root.get(), "format", kFormat, ctx);
    h5::write_int_attribute(root.get(), "version", kVersion, ctx);
    h5::write_string_attribute(root.get(), "kind", kKind, ctx);
    h5::write_string_attribute(root.get(), "domain", "frf", ctx);
    h5::write_string_attribute(root.get(), "taxi_version", m.taxi_version, ctx);
    h5::write_string_attribute(root.get(), "command_line", m.command_line, ctx);
    h5::write_string_attribute(root.get(), "case_path", m.case_path, ctx);
    h5::write_string_attribute(root.get(), "case_name", m.case_name, ctx);
    h5::write_string_attribute(root.get(), "created_utc", utc_now(), ctx);
  }
  {
    h5::Handle cg = h5::create_group(f.get(), "case", ctx);
    h5::write_string_dataset(cg.get(), "text", m.case_text, ctx + "case/");
  }
  {
    const std::string sctx = ctx + "settings/";
    h5::Handle g = h5::create_group(f.get(), "settings", ctx);
    h5::write_string_attribute(g.get(), "locked_method", c.locked.settings.method, sctx);
    h5::write_string_attribute(g.get(), "unlocked_method", c.unlocked.settings.method, sctx);
    h5::write_string_attribute(g.get(), "driven_gears", h5::join_list(s.driven_gears), sctx);
    h5::write_string_attribute(g.get(), "shaker_phase_deg", h5::join_doubles(s.phase_deg), sctx);
    h5::write_double_attribute(g.get(), "shaker_amplitude_m", s.amplitude_m, sctx);
    for (const auto& [key, value] : m.settings) {
      if (key.empty()) h5::fail(sctx, "", "a settings key is empty");
      if (h5::has_attribute(g.get(), key)) h5::fail(sctx, key, "settings key given twice or reserved");
      h5::write_string_attribute(g.get(), key, value, sctx);
    }
  }
  h5::write_double_dataset(f.get(), "freq_hz", s.freq_hz.data(), {s.freq_hz.size()}, false, ctx);
  write_channels(f.get(), "locked", s.channels, c.locked.channel_units, c.locked.response, ctx);
  write_channels(f.get(), "unlocked", s.channels, c.unlocked.channel_units, c.unlocked.response, ctx);
  write_channels(f.get(), "difference", s.channels, c.unlocked.channel_units, c.difference, ctx);
  {
    const std::string pctx = ctx + "peaks/";
    h5::Handle g = h5::create_group(f.get(), "peaks", ctx);
    h5::write_string_attribute(g.get(), "at_unit", "Hz", pctx);
    for (const auto& p : c.peaks) {
      h5::Handle row = h5::create_group(g.get(), p.channel, pctx);
      const std::string rctx = pctx + p.channel + "/";
      h5::write_string_attribute(row.get(), "unit", p.unit, rctx);
      h5::write_double_attribute(row.get(), "locked_peak", p.locked_peak, rctx);
      h5::write_double_attribute(row.get(), "locked_at", p.locked_at, rctx);
      h5::write_double_attribute(row.get(), "unlocked_peak", p.unlocked_peak, rctx);
      h5::write_double_attribute(row.get(), "unlocked_at", p.unlocked_at, rctx);
      h5::write_double_attribute(row.get(), "ratio", p.ratio, rctx);
    }
  }
  {
    const std::string mctx = ctx + "modes/";
    h5::Handle g = h5::create_group(f.get(), "modes", ctx);
    write_modes(g.get(), "locked", c.modes.locked, mctx);
    write_modes(g.get(), "unlocked", c.modes.unlocked, mctx);
    h5::Handle pairs = h5::create_group(g.get(), "pairs", mctx);
    for (size_t k = 0; k < c.modes.pairs.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "%03zu", k);
      const auto& p = c.modes.pairs[k];
      h5::Handle row = h5::create_group(pairs.get(), name, mctx + "pairs/");
      const std::string rctx = mctx + "pairs/" + name + "/";
      h5::write_int_attribute(row.get(), "locked", p.locked, rctx);
      h5::write_int_attribute(row.get(), "unlocked", p.unlocked, rctx);
      h5::write_double_attribute(row.get(), "mac", p.mac, rctx);
      h5::write_string_attribute(row.get(), "classification", p.classification, rctx);
    }
  }
  h5::close_file(f, ctx);
}

std::vector<std::vector<std::complex<double>>> read_channels(hid_t file, const std::string& group, size_t nf,
                                                             std::vector<std::string>& names,
                                                             std::vector<std::string>& units, const std::string& ctx) {
  h5::Handle g = h5::open_group(file, group, ctx);
  h5::Handle ch = h5::open_group(g.get(), "channels", ctx + group + "/");
  const std::string cctx = ctx + group + "/channels/";
  names = h5::member_names(ch.get(), ctx, group + "/channels");
  units.clear();
  std::vector<std::vector<std::complex<double>>> out;
  for (const auto& name : names) {
    const h5::DoubleArray a = h5::read_double_dataset(ch.get(), name, cctx, name);
    if (a.dims.size() != 2 || a.dims[0] != nf || a.dims[1] != 2) h5::fail(cctx, name, "shape is not [" + std::to_string(nf) + ", 2]");
    std::vector<std::complex<double>> v(nf);
    for (size_t k = 0; k < nf; ++k) v[k] = {a.values[2 * k], a.values[2 * k + 1]};
    out.push_back(std::move(v));
    h5::Handle d = h5::open_dataset(ch.get(), name, cctx);
    units.push_back(h5::read_string_attribute(d.get(), "unit", cctx + name + "/", "unit"));
  }
  return out;
}

std::vector<CoupledMode> read_modes(hid_t loc, const std::string& name, const std::string& ctx) {
  const h5::DoubleArray a = h5::read_double_dataset(loc, name, ctx, name);
  if (a.dims.size() != 2 || a.dims[1] != 3) h5::fail(ctx, name, "shape is not [n, 3]");
  std::vector<CoupledMode> out(a.dims[0]);
  for (size_t k = 0; k < out.size(); ++k) {
    out[k].freq_hz = a.values[3 * k];
    out[k].damping_ratio = a.values[3 * k + 1];
    out[k].unsprung_energy_fraction = a.values[3 * k + 2];
  }
  return out;
}

}  // namespace

void write_frf_comparison(const std::filesystem::path& path, const FrfComparison& cmp, const RunMetadata& metadata) {
  const std::string ctx = "cannot write '" + path.string() + "': ";
  check(cmp, ctx);
  h5::QuietErrors quiet;
  write_atomically(path, [&](const std::filesystem::path& temp) { write_file(temp, cmp, metadata, ctx); });
}

FrfComparison read_frf_comparison(const std::filesystem::path& path) {
  const std::string ctx = path.string() + ": ";
  h5::QuietErrors quiet;
  h5::Handle f = h5::open_file_read(path, ctx);
  {
    h5::Handle root = h5::open_root(f.get(), ctx);
    const std::string format = h5::read_string_attribute(root.get(), "format", ctx, "format");
    if (format != kFormat) h5::fail(ctx, "format", "'" + format + "' is not '" + kFormat + "'");
    if (h5::read_integer_attribute(root.get(), "version", ctx, "version") != kVersion)
      h5::fail(ctx, "version", "unsupported version (this reader reads version 1)");
    const std::string kind = h5::read_string_attribute(root.get(), "kind", ctx, "kind");
    if (kind != kKind) h5::fail(ctx, "kind", "'" + kind + "' is not 'compare'");
    const std::string domain = h5::read_string_attribute(root.get(), "domain", ctx, "domain");
    if (domain != "frf") h5::fail(ctx, "domain", "'" + domain + "': this reader reads FRF comparisons");
  }
  FrfComparison c;
  {
    const std::string sctx = ctx + "settings/";
    h5::Handle g = h5::open_group(f.get(), "settings", ctx);
    FrfSettings s;
    s.driven_gears = h5::split_list(h5::read_string_attribute(g.get(), "driven_gears", sctx, "driven_gears"));
    try {
      s.phase_deg = h5::parse_doubles(h5::read_string_attribute(g.get(), "shaker_phase_deg", sctx, "shaker_phase_deg"));
    } catch (const std::invalid_argument& e) {
      h5::fail(sctx, "shaker_phase_deg", e.what());
    }
    s.amplitude_m = h5::read_double_attribute(g.get(), "shaker_amplitude_m", sctx, "shaker_amplitude_m");
    c.locked.settings = s;
    c.unlocked.settings = s;
    c.locked.settings.configuration = Configuration::locked;
    c.unlocked.settings.configuration = Configuration::unlocked;
    c.locked.settings.method = h5::read_string_attribute(g.get(), "locked_method", sctx, "locked_method");
    c.unlocked.settings.method = h5::read_string_attribute(g.get(), "unlocked_method", sctx, "unlocked_method");
  }
  h5::DoubleArray freq = h5::read_double_dataset(f.get(), "freq_hz", ctx, "freq_hz");
  if (freq.dims.size() != 1 || freq.values.empty()) h5::fail(ctx, "freq_hz", "expected a non-empty rank-1 dataset");
  c.locked.settings.freq_hz = c.unlocked.settings.freq_hz = freq.values;
  const size_t nf = freq.values.size();
  std::vector<std::string> names, units;
  c.locked.response = read_channels(f.get(), "locked", nf, c.locked.settings.channels, c.locked.channel_units, ctx);
  c.unlocked.response = read_channels(f.get(), "unlocked", nf, c.unlocked.settings.channels, c.unlocked.channel_units, ctx);
  c.difference = read_channels(f.get(), "difference", nf, names, units, ctx);
  if (c.locked.settings.channels != c.unlocked.settings.channels || names != c.locked.settings.channels)
    h5::fail(ctx, "channels", "locked, unlocked and difference hold different channels");
  {
    const std::string pctx = ctx + "peaks/";
    h5::Handle g = h5::open_group(f.get(), "peaks", ctx);
    for (const auto& name : h5::member_names(g.get(), ctx, "peaks")) {
      h5::Handle row = h5::open_group(g.get(), name, pctx);
      const std::string rctx = pctx + name + "/";
      PeakRow p;
      p.channel = name;
      p.unit = h5::read_string_attribute(row.get(), "unit", rctx, "unit");
      p.locked_peak = h5::read_double_attribute(row.get(), "locked_peak", rctx, "locked_peak");
      p.locked_at = h5::read_double_attribute(row.get(), "locked_at", rctx, "locked_at");
      p.unlocked_peak = h5::read_double_attribute(row.get(), "unlocked_peak", rctx, "unlocked_peak");
      p.unlocked_at = h5::read_double_attribute(row.get(), "unlocked_at", rctx, "unlocked_at");
      p.ratio = h5::read_double_attribute(row.get(), "ratio", rctx, "ratio");
      c.peaks.push_back(p);
    }
  }
  {
    const std::string mctx = ctx + "modes/";
    h5::Handle g = h5::open_group(f.get(), "modes", ctx);
    c.modes.locked = read_modes(g.get(), "locked", mctx);
    c.modes.unlocked = read_modes(g.get(), "unlocked", mctx);
    h5::Handle pairs = h5::open_group(g.get(), "pairs", mctx);
    for (const auto& name : h5::member_names(pairs.get(), mctx, "pairs")) {
      h5::Handle row = h5::open_group(pairs.get(), name, mctx + "pairs/");
      const std::string rctx = mctx + "pairs/" + name + "/";
      ModePair p;
      p.locked = static_cast<int>(h5::read_integer_attribute(row.get(), "locked", rctx, "locked"));
      p.unlocked = static_cast<int>(h5::read_integer_attribute(row.get(), "unlocked", rctx, "unlocked"));
      p.mac = h5::read_double_attribute(row.get(), "mac", rctx, "mac");
      p.classification = h5::read_string_attribute(row.get(), "classification", rctx, "classification");
      if (p.locked >= static_cast<int>(c.modes.locked.size()) || p.unlocked >= static_cast<int>(c.modes.unlocked.size()))
        h5::fail(rctx, "", "mode index out of range");
      c.modes.pairs.push_back(p);
    }
  }
  return c;
}

namespace {

void check_time(const TimeComparison& c, const std::string& ctx) {
  if (c.locked.t_s.empty()) h5::fail(ctx, "t_s", "is empty");
  if (c.locked.t_s != c.unlocked.t_s) h5::fail(ctx, "t_s", "the locked and unlocked output times differ");
  for (size_t k = 1; k < c.locked.t_s.size(); ++k)
    if (!(c.locked.t_s[k] > c.locked.t_s[k - 1])) h5::fail(ctx, "t_s", "not strictly increasing at index " + std::to_string(k));
  if (c.locked.channels != c.unlocked.channels) h5::fail(ctx, "channels", "the locked and unlocked channels differ");
  const size_t nc = c.locked.channels.size(), nt = c.locked.t_s.size();
  for (const TimeResult* r : {&c.locked, &c.unlocked})
    if (r->values.size() != nc || r->units.size() != nc) h5::fail(ctx, "channels", "values or units do not match the channels");
  if (c.difference.size() != nc) h5::fail(ctx, "difference", "one difference per channel expected");
  for (size_t i = 0; i < nc; ++i) {
    try {
      (void)split_channel_name(c.locked.channels[i]);
    } catch (const std::invalid_argument& e) {
      h5::fail(ctx, "channels/" + c.locked.channels[i], e.what());
    }
    if (c.locked.values[i].size() != nt || c.unlocked.values[i].size() != nt || c.difference[i].size() != nt)
      h5::fail(ctx, "channels/" + c.locked.channels[i], "not one value per output time");
  }
  if (c.peaks.size() != nc) h5::fail(ctx, "peaks", "one row per channel expected");
}

void write_real_channels(hid_t file, const std::string& group, const std::vector<std::string>& names,
                         const std::vector<std::string>& units, const std::vector<std::vector<double>>& data,
                         const std::string& ctx) {
  h5::Handle g = h5::create_group(file, group, ctx);
  h5::Handle ch = h5::create_group(g.get(), "channels", ctx + group + "/");
  const std::string cctx = ctx + group + "/channels/";
  for (size_t c = 0; c < names.size(); ++c) {
    h5::Handle d = h5::write_double_dataset(ch.get(), names[c], data[c].data(), {data[c].size()}, true, cctx);
    h5::write_string_attribute(d.get(), "unit", units[c], cctx + names[c] + "/");
  }
}

std::vector<std::vector<double>> read_real_channels(hid_t file, const std::string& group, size_t nt,
                                                    std::vector<std::string>& names, std::vector<std::string>& units,
                                                    const std::string& ctx) {
  h5::Handle g = h5::open_group(file, group, ctx);
  h5::Handle ch = h5::open_group(g.get(), "channels", ctx + group + "/");
  const std::string cctx = ctx + group + "/channels/";
  names = h5::member_names(ch.get(), ctx, group + "/channels");
  units.clear();
  std::vector<std::vector<double>> out;
  for (const auto& name : names) {
    h5::DoubleArray a = h5::read_double_dataset(ch.get(), name, cctx, name);
    if (a.dims.size() != 1 || a.dims[0] != nt) h5::fail(cctx, name, "shape is not [" + std::to_string(nt) + "]");
    out.push_back(std::move(a.values));
    h5::Handle d = h5::open_dataset(ch.get(), name, cctx);
    units.push_back(h5::read_string_attribute(d.get(), "unit", cctx + name + "/", "unit"));
  }
  return out;
}

void write_header(hid_t f, const char* domain, const RunMetadata& m, const std::string& ctx) {
  h5::Handle root = h5::open_root(f, ctx);
  h5::write_string_attribute(root.get(), "format", kFormat, ctx);
  h5::write_int_attribute(root.get(), "version", kVersion, ctx);
  h5::write_string_attribute(root.get(), "kind", kKind, ctx);
  h5::write_string_attribute(root.get(), "domain", domain, ctx);
  h5::write_string_attribute(root.get(), "taxi_version", m.taxi_version, ctx);
  h5::write_string_attribute(root.get(), "command_line", m.command_line, ctx);
  h5::write_string_attribute(root.get(), "case_path", m.case_path, ctx);
  h5::write_string_attribute(root.get(), "case_name", m.case_name, ctx);
  h5::write_string_attribute(root.get(), "created_utc", utc_now(), ctx);
  h5::Handle cg = h5::create_group(f, "case", ctx);
  h5::write_string_dataset(cg.get(), "text", m.case_text, ctx + "case/");
}

void write_peaks_and_modes(hid_t f, const std::vector<PeakRow>& peaks, const ModalComparison& modes, const char* at_unit,
                           const std::string& ctx) {
  {
    const std::string pctx = ctx + "peaks/";
    h5::Handle g = h5::create_group(f, "peaks", ctx);
    h5::write_string_attribute(g.get(), "at_unit", at_unit, pctx);
    for (const auto& p : peaks) {
      h5::Handle row = h5::create_group(g.get(), p.channel, pctx);
      const std::string rctx = pctx + p.channel + "/";
      h5::write_string_attribute(row.get(), "unit", p.unit, rctx);
      h5::write_double_attribute(row.get(), "locked_peak", p.locked_peak, rctx);
      h5::write_double_attribute(row.get(), "locked_at", p.locked_at, rctx);
      h5::write_double_attribute(row.get(), "unlocked_peak", p.unlocked_peak, rctx);
      h5::write_double_attribute(row.get(), "unlocked_at", p.unlocked_at, rctx);
      h5::write_double_attribute(row.get(), "ratio", p.ratio, rctx);
    }
  }
  const std::string mctx = ctx + "modes/";
  h5::Handle g = h5::create_group(f, "modes", ctx);
  write_modes(g.get(), "locked", modes.locked, mctx);
  write_modes(g.get(), "unlocked", modes.unlocked, mctx);
  h5::Handle pairs = h5::create_group(g.get(), "pairs", mctx);
  for (size_t k = 0; k < modes.pairs.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%03zu", k);
    const auto& p = modes.pairs[k];
    h5::Handle row = h5::create_group(pairs.get(), name, mctx + "pairs/");
    const std::string rctx = mctx + "pairs/" + name + "/";
    h5::write_int_attribute(row.get(), "locked", p.locked, rctx);
    h5::write_int_attribute(row.get(), "unlocked", p.unlocked, rctx);
    h5::write_double_attribute(row.get(), "mac", p.mac, rctx);
    h5::write_string_attribute(row.get(), "classification", p.classification, rctx);
  }
}

}  // namespace

void write_time_comparison(const std::filesystem::path& path, const TimeComparison& cmp,
                           const std::string& input_description, const RunMetadata& metadata) {
  const std::string ctx = "cannot write '" + path.string() + "': ";
  check_time(cmp, ctx);
  h5::QuietErrors quiet;
  write_atomically(path, [&](const std::filesystem::path& temp) {
    h5::Handle f = h5::create_file(temp, ctx);
    write_header(f.get(), "time", metadata, ctx);
    {
      const std::string sctx = ctx + "settings/";
      const TimeSettings& s = cmp.settings;
      h5::Handle g = h5::create_group(f.get(), "settings", ctx);
      h5::write_string_attribute(g.get(), "input", input_description, sctx);
      h5::write_double_attribute(g.get(), "t_end_s", s.t_end_s, sctx);
      h5::write_double_attribute(g.get(), "output_rate_hz", s.output_rate_hz, sctx);
      h5::write_double_attribute(g.get(), "relative_tolerance", s.relative_tolerance, sctx);
      h5::write_double_attribute(g.get(), "absolute_tolerance", s.absolute_tolerance, sctx);
      h5::write_string_attribute(g.get(), "friction", s.friction, sctx);
      for (const auto& [key, value] : metadata.settings) {
        if (key.empty()) h5::fail(sctx, "", "a settings key is empty");
        if (h5::has_attribute(g.get(), key)) h5::fail(sctx, key, "settings key given twice or reserved");
        h5::write_string_attribute(g.get(), key, value, sctx);
      }
    }
    const auto& t = cmp.locked.t_s;
    h5::write_double_dataset(f.get(), "t_s", t.data(), {t.size()}, false, ctx);
    write_real_channels(f.get(), "locked", cmp.locked.channels, cmp.locked.units, cmp.locked.values, ctx);
    write_real_channels(f.get(), "unlocked", cmp.unlocked.channels, cmp.unlocked.units, cmp.unlocked.values, ctx);
    write_real_channels(f.get(), "difference", cmp.unlocked.channels, cmp.unlocked.units, cmp.difference, ctx);
    write_peaks_and_modes(f.get(), cmp.peaks, cmp.modes, "s", ctx);
    h5::close_file(f, ctx);
  });
}

TimeComparison read_time_comparison(const std::filesystem::path& path) {
  const std::string ctx = path.string() + ": ";
  h5::QuietErrors quiet;
  h5::Handle f = h5::open_file_read(path, ctx);
  {
    h5::Handle root = h5::open_root(f.get(), ctx);
    const std::string format = h5::read_string_attribute(root.get(), "format", ctx, "format");
    if (format != kFormat) h5::fail(ctx, "format", "'" + format + "' is not '" + kFormat + "'");
    if (h5::read_integer_attribute(root.get(), "version", ctx, "version") != kVersion)
      h5::fail(ctx, "version", "unsupported version (this reader reads version 1)");
    const std::string kind = h5::read_string_attribute(root.get(), "kind", ctx, "kind");
    if (kind != kKind) h5::fail(ctx, "kind", "'" + kind + "' is not 'compare'");
    const std::string domain = h5::read_string_attribute(root.get(), "domain", ctx, "domain");
    if (domain != "time") h5::fail(ctx, "domain", "'" + domain + "': this reader reads time comparisons");
  }
  TimeComparison c;
  {
    const std::string sctx = ctx + "settings/";
    h5::Handle g = h5::open_group(f.get(), "settings", ctx);
    c.settings.t_end_s = h5::read_double_attribute(g.get(), "t_end_s", sctx, "t_end_s");
    c.settings.output_rate_hz = h5::read_double_attribute(g.get(), "output_rate_hz", sctx, "output_rate_hz");
    c.settings.relative_tolerance = h5::read_double_attribute(g.get(), "relative_tolerance", sctx, "relative_tolerance");
    c.settings.absolute_tolerance = h5::read_double_attribute(g.get(), "absolute_tolerance", sctx, "absolute_tolerance");
    c.settings.friction = h5::read_string_attribute(g.get(), "friction", sctx, "friction");
  }
  h5::DoubleArray t = h5::read_double_dataset(f.get(), "t_s", ctx, "t_s");
  if (t.dims.size() != 1 || t.values.empty()) h5::fail(ctx, "t_s", "expected a non-empty rank-1 dataset");
  c.locked.t_s = c.unlocked.t_s = t.values;
  const size_t nt = t.values.size();
  std::vector<std::string> names, units;
  c.locked.values = read_real_channels(f.get(), "locked", nt, c.locked.channels, c.locked.units, ctx);
  c.unlocked.values = read_real_channels(f.get(), "unlocked", nt, c.unlocked.channels, c.unlocked.units, ctx);
  c.difference = read_real_channels(f.get(), "difference", nt, names, units, ctx);
  if (c.locked.channels != c.unlocked.channels || names != c.locked.channels)
    h5::fail(ctx, "channels", "locked, unlocked and difference hold different channels");
  c.settings.channels = c.locked.channels;
  // Peaks and modes: the same groups as the FRF comparison.
  const std::string pctx = ctx + "peaks/";
  h5::Handle g = h5::open_group(f.get(), "peaks", ctx);
  for (const auto& name : h5::member_names(g.get(), ctx, "peaks")) {
    h5::Handle row = h5::open_group(g.get(), name, pctx);
    const std::string rctx = pctx + name + "/";
    PeakRow p;
    p.channel = name;
    p.unit = h5::read_string_attribute(row.get(), "unit", rctx, "unit");
    p.locked_peak = h5::read_double_attribute(row.get(), "locked_peak", rctx, "locked_peak");
    p.locked_at = h5::read_double_attribute(row.get(), "locked_at", rctx, "locked_at");
    p.unlocked_peak = h5::read_double_attribute(row.get(), "unlocked_peak", rctx, "unlocked_peak");
    p.unlocked_at = h5::read_double_attribute(row.get(), "unlocked_at", rctx, "unlocked_at");
    p.ratio = h5::read_double_attribute(row.get(), "ratio", rctx, "ratio");
    c.peaks.push_back(p);
  }
  const std::string mctx = ctx + "modes/";
  h5::Handle mg = h5::open_group(f.get(), "modes", ctx);
  c.modes.locked = read_modes(mg.get(), "locked", mctx);
  c.modes.unlocked = read_modes(mg.get(), "unlocked", mctx);
  h5::Handle pairs = h5::open_group(mg.get(), "pairs", mctx);
  for (const auto& name : h5::member_names(pairs.get(), mctx, "pairs")) {
    h5::Handle row = h5::open_group(pairs.get(), name, mctx + "pairs/");
    const std::string rctx = mctx + "pairs/" + name + "/";
    ModePair p;
    p.locked = static_cast<int>(h5::read_integer_attribute(row.get(), "locked", rctx, "locked"));
    p.unlocked = static_cast<int>(h5::read_integer_attribute(row.get(), "unlocked", rctx, "unlocked"));
    p.mac = h5::read_double_attribute(row.get(), "mac", rctx, "mac");
    p.classification = h5::read_string_attribute(row.get(), "classification", rctx, "classification");
    if (p.locked >= static_cast<int>(c.modes.locked.size()) || p.unlocked >= static_cast<int>(c.modes.unlocked.size()))
      h5::fail(rctx, "", "mode index out of range");
    c.modes.pairs.push_back(p);
  }
  return c;
}

bool is_comparison_file(const std::filesystem::path& path) noexcept {
  try {
    if (!std::filesystem::is_regular_file(path)) return false;
    h5::QuietErrors quiet;
    if (H5Fis_hdf5(path.c_str()) <= 0) return false;
    h5::Handle f = h5::open_file_read(path, "");
    h5::Handle root = h5::open_root(f.get(), "");
    return h5::has_attribute(root.get(), "kind") && h5::read_string_attribute(root.get(), "kind", "", "kind") == kKind;
  } catch (...) {
    return false;
  }
}

}  // namespace taxi::solvers
