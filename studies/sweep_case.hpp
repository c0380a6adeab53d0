#pragma once
// One sweep case from its index: load the case with the point's overrides, static equilibrium,
// the runway of the point, solvers::simulate, and the reduction to a SweepRecord (with the ride
// and loads summary columns: studies::ride_summary of the same result). A SweepWorker
// is one thread's workspace: it keeps the last few prepared aircraft (case file + overrides →
// Aircraft + static state), which depend only on the case parameters, so consecutive cases of
// the product reuse them. Nothing is shared between workers; a case's record depends on its
// index only (the prepared aircraft is a pure function of the overrides).
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solvers/static_equilibrium.hpp"
#include "studies/sweep_record.hpp"
#include "studies/sweep_spec.hpp"

namespace taxi::studies {

// The channel list of a sweep (the spec's, else the case's [outputs], else the defaults of the
// case without overrides) and their units, and the ride and loads columns (sweep_ride_columns
// of the case's gears). Throws cases::CaseError / std::invalid_argument when the case does not
// load, a channel is unknown or the spec's ride.pilot_point is not a point of the case.
struct SweepChannels {
  std::vector<std::string> names, units;
  std::vector<std::string> ride_columns;
  std::vector<std::string> gears;  // the gear points of the ride columns, in their order
};
SweepChannels sweep_channels(const SweepSpec& spec);

class SweepWorker {
 public:
  SweepWorker(const SweepSpec& spec, SweepChannels channels);
  // Never throws for a case that fails: the record says failed, with the error.
  SweepRecord run(std::int64_t index);

 private:
  struct Prepared;
  std::shared_ptr<const Prepared> prepare(const SweepPoint& p);

  const SweepSpec& spec_;
  SweepChannels channels_;
  std::vector<std::pair<std::int64_t, std::shared_ptr<const Prepared>>> cache_;  // most recent last
};

}  // namespace taxi::studies
