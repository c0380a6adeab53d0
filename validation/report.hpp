#pragma once
// The human-readable side of the diagnosis: plots of measured against simulated with the
// residual per test (tools/taxi_plot_diagnosis.py: Bode for FRF tests, time histories for time
// tests), and DIR/report.md with the tests, the discrepancy table, the plots, the split, the
// ranked candidates and the sentence naming the cause.
#include <filesystem>
#include <string>
#include <vector>

#include "validation/diagnose.hpp"

namespace taxi::validation {

struct PlotOutcome {
  std::vector<std::filesystem::path> plots;  // PNGs written
  std::string status;                        // "" on success, else what went wrong
};

// Runs `python script --measured M --replay R [--extended E] --diagnosis J --out-dir D`, which
// writes D/<test id>.png per test and prints the paths. Never throws for a failing script
// (a diagnosis without plots is still a diagnosis): the status says why.
PlotOutcome make_plots(const std::string& python, const std::filesystem::path& script,
                       const std::filesystem::path& measured, const std::filesystem::path& replay,
                       const std::filesystem::path& extended_replay, const std::filesystem::path& diagnosis_json,
                       const std::filesystem::path& out_dir);

// The sentence naming the cause (also in the report's first lines).
std::string cause_sentence(const Diagnosis& d);

// The report's opening paragraph, for a structures engineer: what is wrong, where, how sure, what
// to change in the case, with the numbers ("**Answer.** ..."). The rest of report.md is the detail.
std::string answer_paragraph(const Diagnosis& d);

std::string report_markdown(const Diagnosis& d);
// Writes report_markdown(d) atomically. Throws std::runtime_error naming the file.
void write_report(const std::filesystem::path& path, const Diagnosis& d);

}  // namespace taxi::validation
