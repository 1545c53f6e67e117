#pragma once
// The options of a decision's time budget (docs/simulation.md, "Decisions in time"), shared
// by `run` and `campaign`: one wording, one check, one way to name them in a command line.
#include <CLI/CLI.hpp>
#include <string>

#include "uavplan/core/input_error.hpp"
#include "uavplan/core/round_trip_number.hpp"
#include "uavplan/sim/flight_simulator.hpp"

namespace uavplan::cli {

struct DecisionTimeOptions {
  double cap_s = SimulationOptions{}.decision_time_cap_s;
  double fraction = SimulationOptions{}.decision_time_fraction;
  std::string clock{to_string(SimulationOptions{}.decision_clock)};
};

inline void add_decision_time_options(CLI::App& cmd, DecisionTimeOptions& o) {
  cmd.add_option("--decision-time", o.cap_s,
                 "most simulated time a replan decision is given, seconds: the vehicle flies on along its plan for "
                 "the lesser of this and --decision-fraction of the time to contact, then decides from where it is "
                 "(default 1; 0: decide at once)");
  cmd.add_option("--decision-fraction", o.fraction,
                 "fraction of the time to contact (flight time to the plan's unsafe part, or to the event's reach) "
                 "a replan decision is given (default 0.1; 0: decide at once)");
  cmd.add_option("--decision-clock", o.clock,
                 "simulated (default: the flight waits the decision's time whatever the computer took; "
                 "reproducible) or measured (that time is also the decision's wall-clock deadline; depends on the "
                 "machine)");
}

/// Checks the options and sets them on `simulation`; InputError names the bad option.
inline void apply_decision_time_options(const DecisionTimeOptions& o, SimulationOptions& simulation) {
  if (!(o.cap_s >= 0.0 && o.cap_s <= 600.0)) throw InputError("", "--decision-time", "must be in [0, 600] s");
  if (!(o.fraction >= 0.0 && o.fraction <= 1.0)) throw InputError("", "--decision-fraction", "must be in [0, 1]");
  const auto clock = decision_clock_named(o.clock);
  if (!clock) throw InputError("", "--decision-clock", "must be simulated or measured, not '" + o.clock + "'");
  simulation.decision_time_cap_s = o.cap_s;
  simulation.decision_time_fraction = o.fraction;
  simulation.decision_clock = *clock;
}

/// The options that differ from their defaults, as a command line names them.
inline std::string decision_time_arguments(const DecisionTimeOptions& o) {
  const DecisionTimeOptions d;
  std::string out;
  if (o.cap_s != d.cap_s) out += " --decision-time " + round_trip_number(o.cap_s);
  if (o.fraction != d.fraction) out += " --decision-fraction " + round_trip_number(o.fraction);
  if (o.clock != d.clock) out += " --decision-clock " + o.clock;
  return out;
}

}  // namespace uavplan::cli
