#include "io/frf_run_settings.hpp"

#include <cstdio>

#include "io/gear_model_setting.hpp"
#include "io/number_text.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/stepped_sine.hpp"

namespace taxi::io {

std::string frequency_ranges(const std::vector<double>& freq_hz, const std::vector<bool>& flagged) {
  std::string out;
  char buf[64];
  for (std::size_t k = 0; k < freq_hz.size();) {
    if (!flagged[k]) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e + 1 < freq_hz.size() && flagged[e + 1]) ++e;
    if (e == k)
      std::snprintf(buf, sizeof buf, "%.4g", freq_hz[k]);
    else
      std::snprintf(buf, sizeof buf, "%.4g-%.4g", freq_hz[k], freq_hz[e]);
    if (!out.empty()) out += ", ";
    out += buf;
    k = e + 1;
  }
  return out.empty() ? out : out + " Hz";
}

FrfLineFlags frf_line_flags(const solvers::Aircraft& aircraft, const solvers::FrfResult& r,
                            const solvers::HarmonicBalanceReport* hb, const solvers::MultiHarmonicReport* mhb,
                            const solvers::LinesInTime* in_time) {
  FrfLineFlags out;
  const std::vector<double>& f = r.settings.freq_hz;
  // Where the first harmonic is not to be trusted.
  if (hb != nullptr && r.settings.method == "harmonic-balance" && hb->frequencies.size() == f.size()) {
    std::vector<bool> unconverged, lost;
    std::vector<bool> gear_lost(aircraft.gears().size(), false);
    for (const auto& fq : hb->frequencies) {
      unconverged.push_back(!fq.converged);
      lost.push_back(!fq.contact_lost.empty());
      for (int g : fq.contact_lost) gear_lost[static_cast<std::size_t>(g)] = true;
    }
    for (std::size_t g = 0; g < gear_lost.size(); ++g)
      if (gear_lost[g]) {
        if (!out.hb_lost_gears.empty()) out.hb_lost_gears += ", ";
        out.hb_lost_gears += aircraft.gears()[g].point;
      }
    out.hb_unconverged = frequency_ranges(f, unconverged);
    out.hb_contact_lost = frequency_ranges(f, lost);
  }
  // Multi-harmonic balance: the lines to look at twice, by kind.
  if (mhb != nullptr && r.settings.method == "multi-harmonic-balance" && mhb->lines.size() == f.size()) {
    std::vector<bool> unconverged, unstable, multiple, lost, sticking, balance_sticks, timed(f.size(), false),
        unsteady(f.size(), false), subharmonic(f.size(), false);
    if (in_time != nullptr)
      for (std::size_t j = 0; j < in_time->lines.size() && j < in_time->report.frequencies.size(); ++j) {
        const auto& fq = in_time->report.frequencies[j];
        const std::size_t k = in_time->lines[j];
        if (k >= f.size()) continue;
        timed[k] = true;
        unsteady[k] = !fq.converged;
        subharmonic[k] = fq.period_multiple > 1 && fq.period_variation > solvers::kSubharmonicVariation;
      }
    out.mhb_in_time = frequency_ranges(f, timed);
    if (in_time != nullptr && !out.mhb_in_time.empty())
      out.in_time_integrator = "relative " + number_text(in_time->stepped.relative_tolerance) + ", absolute " +
                               number_text(in_time->stepped.absolute_tolerance) +
                               " (CVODES, the stepped sine of the lines measured in time)";
    out.in_time_unsteady = frequency_ranges(f, unsteady);
    out.in_time_subharmonic = frequency_ranges(f, subharmonic);
    std::vector<bool> unconverged_timed(f.size(), false), failed(f.size(), false);
    int checked = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      unconverged_timed[k] = timed[k] && !mhb->lines[k].converged;
      failed[k] = timed[k] && mhb->lines[k].converged;
      if (in_time != nullptr && k < in_time->check.size() && in_time->check[k] >= 0.0) ++checked;
    }
    out.mhb_unconverged_in_time = frequency_ranges(f, unconverged_timed);
    out.mhb_failed_check = frequency_ranges(f, failed);
    std::vector<bool> kept(f.size(), false);
    if (in_time != nullptr)
      for (std::size_t k : in_time->kept_balance)
        if (k < f.size()) kept[k] = true;
    out.kept_balance = frequency_ranges(f, kept);
    if (checked > 0) {
      out.checked_in_time = true;
      out.time_check =
          std::to_string(checked) + " converged lines run " + std::to_string(in_time->check_periods) +
          " periods in time from the balance's state (strut friction); measured in time where the "
          "last period's first harmonic is off the balance's by more than " +
          number_text(in_time->check_tolerance) + " (|ln ratio|, /lines/time_check): " +
          (out.mhb_failed_check.empty() ? std::string("none") : out.mhb_failed_check) +
          (out.kept_balance.empty() ? std::string()
                                    : "; off but not steady in time (the balance's line written): " + out.kept_balance);
    }
    for (std::size_t k = 0; k < mhb->lines.size(); ++k) {
      const auto& l = mhb->lines[k];
      // "unconverged": the last iterate is what is written (not measured in time).
      unconverged.push_back(!l.converged && !timed[k]);
      unstable.push_back(l.stability != solvers::LineStability::stable &&
                         l.stability != solvers::LineStability::unknown);
      multiple.push_back(l.periodic_solutions > 1);
      lost.push_back(!l.contact_lost.empty());
      sticking.push_back(!l.sticking.empty());
      // (a line kept from the balance after a failed check is named on its own)
      balance_sticks.push_back(!l.sticking.empty() && l.converged && !timed[k] && !kept[k]);
    }
    out.mhb_unconverged = frequency_ranges(f, unconverged);
    out.mhb_unstable = frequency_ranges(f, unstable);
    out.mhb_multiple = frequency_ranges(f, multiple);
    out.mhb_lost = frequency_ranges(f, lost);
    out.mhb_sticking = frequency_ranges(f, sticking);
    out.sticking_in_balance = frequency_ranges(f, balance_sticks);
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> frf_run_settings(const solvers::FrfResult& r,
                                                                  const std::string& frequency_grid,
                                                                  const FrfLineFlags& flags,
                                                                  const solvers::MultiHarmonicReport* mhb,
                                                                  const solvers::SteppedSineReport* stepped,
                                                                  const solvers::SteppedSineOptions* stepped_options) {
  std::vector<std::pair<std::string, std::string>> settings = {{"frequency_grid", frequency_grid},
                                                               {"gear_model", frf_gear_model(r.settings.method)}};
  if (mhb != nullptr && r.settings.method == "multi-harmonic-balance") {
    settings.emplace_back("multi_harmonic_max_harmonics", std::to_string(mhb->max_harmonics_used));
    for (const auto& [key, value] : {std::pair{"multi_harmonic_unconverged", flags.mhb_unconverged},
                                     std::pair{"multi_harmonic_in_time", flags.mhb_in_time},
                                     std::pair{"multi_harmonic_time_check", flags.time_check},
                                     std::pair{"multi_harmonic_in_time_tolerances", flags.in_time_integrator},
                                     std::pair{"multi_harmonic_unstable", flags.mhb_unstable},
                                     std::pair{"multi_harmonic_several_solutions", flags.mhb_multiple},
                                     std::pair{"multi_harmonic_contact_lost", flags.mhb_lost},
                                     std::pair{"multi_harmonic_struts_sticking", flags.mhb_sticking}})
      if (!value.empty()) settings.emplace_back(key, value);
  }
  if (!flags.hb_unconverged.empty())
    settings.emplace_back("harmonic_balance_unconverged", flags.hb_unconverged + " (last iterate written)");
  if (!flags.hb_contact_lost.empty())
    settings.emplace_back("harmonic_balance_contact_lost", flags.hb_contact_lost + " (" + flags.hb_lost_gears +
                                                               ": tyre deflection amplitude above the static "
                                                               "deflection; the motion is not harmonic there)");
  if (stepped != nullptr && stepped_options != nullptr && r.settings.method == "stepped-sine") {
    const solvers::SteppedSineOptions& o = *stepped_options;
    const auto append = [](std::string& list, const std::string& item) {
      if (!list.empty()) list += ' ';
      list += item;
    };
    // Per-frequency convergence: the result layout holds only H, so the periods go here.
    std::string periods;
    for (const auto& fq : stepped->frequencies)
      append(periods, std::to_string(fq.converged ? fq.periods_to_steady : -fq.periods_simulated));
    settings.emplace_back(
        "stepped_sine_periods_to_steady",
        periods +
            (o.start == "balance" ? std::string(" (per frequency, from the multi-harmonic balance's periodic state")
                                  : " (per frequency, after a " + std::to_string(o.ramp_periods) + "-period ramp") +
            "; negative: not steady after that many)");
    std::string multiples;
    for (const auto& fq : stepped->frequencies) append(multiples, std::to_string(fq.period_multiple));
    settings.emplace_back("stepped_sine_period_multiple",
                          multiples +
                              " (per frequency: the response repeats every q periods of the drive, its "
                              "first harmonic over whole q-periods; 1 periodic, q > 1 subharmonic where "
                              "the period variation is above " +
                              number_text(solvers::kSubharmonicVariation) + "; 0 not steady)");
    std::string variations;
    for (const auto& fq : stepped->frequencies) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g", fq.period_variation);
      append(variations, buf);
    }
    settings.emplace_back("stepped_sine_period_variation",
                          variations +
                              " (per frequency: max over channels and the periods averaged of "
                              "|Y(period) - Y| / |Y|)");
    settings.emplace_back("stepped_sine_start", o.start);
    settings.emplace_back("stepped_sine_tolerance", std::to_string(o.tolerance));
    settings.emplace_back("stepped_sine_worst_distortion", std::to_string(stepped->worst_distortion));
  }
  return settings;
}

}  // namespace taxi::io
