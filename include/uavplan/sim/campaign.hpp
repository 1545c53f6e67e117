#pragma once
// A campaign of random pop-up events (SPEC §4.1, docs/safety.md): seeded events drawn
// along a scene's reference, each flown with each local replanner, every flight
// classified as safe, unavoidable or unsafe.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/scenario/pop_up_event.hpp"
#include "uavplan/scenario/scenario.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan {

enum class CampaignEventKind { Threat, NoFlyZone };

/// How events are drawn. Distances are in the scenario's formula units
/// (map.horizontal_unit_m), so one set of defaults fits the mountain (km) and the city
/// (100 m). Every draw is uniform in its interval.
struct CampaignEventRanges {
  /// Where along the reference (fraction of its length) the event is centred, and how
  /// far to either side of it.
  double along_min = 0.15, along_max = 0.9;
  double offset_units = 1.5;
  /// Threats (eq. 10): alpha, and c = d (the spread; b = 1, n = 1).
  double alpha_min = 1200.0, alpha_max = 3600.0;
  double spread_min = 0.25, spread_max = 0.5;
  /// No-fly circles: radius.
  double radius_min_units = 1.5, radius_max_units = 3.5;
  /// Appearance time as a fraction of the time the vehicle needs to reach the event's
  /// place along the reference: late events can appear around the vehicle.
  double appear_min = 0.0, appear_max = 1.05;
  /// The hold mix puts its event beside where the vehicle holds: about this much flight
  /// time past where the goal was closed (run_campaign sets it to the flights' own
  /// SimulationOptions::replan_lead_time_s, where a hold is entered).
  double hold_lead_s = SimulationOptions{}.replan_lead_time_s;
};

/// What each flight meets (docs/safety.md, "The campaign's mixes"). Single: one random
/// event. DuringHold: the goal is closed at a random time (a broadcast zone round it), so
/// the vehicle holds, then the random event appears beside where it holds. OnWayBack: the
/// goal is closed the same way, so it turns back, then the random event appears on the
/// way back. WideSensed: one random sensed event wider than the sensor can see across: a
/// zone larger than the sensor range, a thin polygon across the path, an elongated threat.
enum class CampaignMix { Single, DuringHold, OnWayBack, WideSensed };
std::string_view to_string(CampaignMix mix) noexcept;
/// By the names to_string gives ("single", "hold", "way-back", "wide"); nullopt otherwise.
std::optional<CampaignMix> campaign_mix_named(std::string_view name) noexcept;

/// The events a flight of a campaign meets: those that set its scene first (none in the
/// Single mix), then the random one.
struct CampaignDraw {
  std::vector<PopUpEvent> events;               ///< the random event of each flight
  std::vector<std::vector<PopUpEvent>> setups;  ///< per flight, the events before it
};

/// `count` flights' events along `reference` for the mix, deterministic in `seed`. The
/// Single mix draws draw_campaign_events' events, with no setups.
CampaignDraw draw_campaign(const Scenario& scenario, std::span<const Vec3> reference, std::size_t count,
                           std::uint64_t seed, CampaignEventKind kind, CampaignMix mix,
                           const CampaignEventRanges& ranges = {});

/// The scenario's own events' kind (no-fly zones when it has any), threats otherwise.
CampaignEventKind campaign_kind_of(const Scenario& scenario) noexcept;

/// `count` events along `reference`, deterministic in `seed`. Threats are sensed
/// (Detection::Sensor), no-fly zones broadcast.
std::vector<PopUpEvent> draw_campaign_events(const Scenario& scenario, std::span<const Vec3> reference,
                                             std::size_t count, std::uint64_t seed, CampaignEventKind kind,
                                             const CampaignEventRanges& ranges = {});

/// safe: the flown track passes the validator and the vehicle reached the goal, or ended
/// in a validated hold or back at the start. unavoidable: not safe, and the event left no
/// reaction distance (DetectionRecord::no_reaction_distance: no straight or full-rate
/// escape kept clear of it). unsafe: anything else, the outcome that must never happen.
enum class CampaignOutcome { Safe, Unavoidable, Unsafe };
std::string_view to_string(CampaignOutcome outcome) noexcept;
CampaignOutcome classify_flight(const SimulationResult& flight) noexcept;

struct CampaignOptions {
  std::size_t events = 200;
  std::uint64_t seed = 1;
  std::vector<std::string> local_replanners{"de", "sparse-astar"};
  CampaignMix mix = CampaignMix::Single;
  /// Global planner, budgets and simulation options of every flight. A request on
  /// mission.stop ends the campaign early: flights not yet started are left default.
  MissionConfig mission{};
  CampaignEventRanges ranges{};
  /// Flights run on this many threads (results do not depend on it, apart from timing).
  std::size_t jobs = 1;
  /// When not empty, only these events (indices into the `events` drawn) are flown: each
  /// the same flight as in the whole campaign, since the draw and a flight's seed do not
  /// depend on which others fly. Each index must be below `events`.
  std::vector<std::size_t> only_events{};
};

/// One flight of the campaign: the event, the method, and what came of it.
struct CampaignFlight {
  std::size_t event_index = 0;
  std::string local_replanner;
  PopUpEvent event;
  std::vector<PopUpEvent> setup;  ///< the events that set the flight's scene first
  CampaignOutcome outcome = CampaignOutcome::Unsafe;
  MissionStatus status = MissionStatus::TimeLimit;
  std::string reason;
  /// "none", or the last contingency action taken (hold, return, ...).
  std::string contingency = "none";
  std::size_t replans = 0;
  std::size_t accepted_replans = 0;
  /// Slowest replanning decision (all attempts of one event), seconds.
  double latency_max_s = 0.0;
  /// Slowest single call of the local replanner (the global fallback's left out): what
  /// --local-budget bounds, seconds.
  double local_attempt_max_s = 0.0;
  /// Slowest whole decision (ReplanRecord::decision_s; a retry from a hold's too), seconds.
  double decision_max_s = 0.0;
  /// Its two kinds apart (docs/simulation.md, "Decisions in time"): the slowest replan
  /// decision (made while the vehicle flies on towards the event), and the slowest retry
  /// from a hold (made while it loiters in a validated circle), seconds.
  double replan_decision_max_s = 0.0;
  double hold_retry_decision_max_s = 0.0;
  /// The most thread CPU time of a replan decision (ReplanRecord::decision_cpu_s), seconds.
  double replan_decision_cpu_max_s = 0.0;
  /// Replan decisions that took longer than their budget (ReplanRecord::late).
  std::size_t late_decisions = 0;
  /// Sum of the accepted detours' J, and of the parts of the plan they replaced.
  double detour_cost = 0.0;
  bool affected = false;  ///< the event made the plan unacceptable (a replan was asked for)
  /// Horizontal distance from the vehicle to the event's centre when it became known
  /// (negative when it never did), and whether it left no reaction distance.
  double detection_distance_m = -1.0;
  bool no_reaction_distance = false;
  std::size_t flown_violations = 0;
  std::string first_violation;  ///< of the flown track, for unsafe and unavoidable flights
  double flown_cost = 0.0;
  double max_cross_track_m = 0.0;
};

struct CampaignResult {
  std::string scenario;
  CampaignEventKind kind = CampaignEventKind::Threat;
  CampaignMix mix = CampaignMix::Single;
  PlanResult reference;
  /// Every event drawn (also those only_events left unflown), in draw order.
  std::vector<PopUpEvent> events;
  /// Per event, the events that set its flight's scene first (empty in the Single mix).
  std::vector<std::vector<PopUpEvent>> setups;
  std::vector<CampaignFlight> flights;
};

/// Why `only_events` cannot be flown from a draw of `events` (an index past it, or one
/// named twice), or nothing when it can: run_campaign's check, for a caller to make first.
std::optional<std::string> only_events_problem(std::span<const std::size_t> only_events, std::size_t events);

/// Plans the scenario's reference once (on what is known before take-off) and flies it
/// with every drawn event alone (the scenario's own events are replaced) and each local
/// replanner. Throws InputError when a replanner name is unknown, an only_events index is
/// out of range, or the reference cannot be planned.
CampaignResult run_campaign(const Scenario& scenario, const CampaignOptions& options);

/// The scenario that `uavplan run` flies as the campaign flies event `index`: the
/// scenario with that event's setup and the event as its only events, and the flight's
/// seed (the campaign's seed plus the index) as its seed. Throws std::out_of_range when
/// `index` is not one of `events`.
Scenario campaign_event_scenario(const Scenario& scenario, std::span<const PopUpEvent> events, std::size_t index,
                                 std::uint64_t campaign_seed, std::span<const std::vector<PopUpEvent>> setups = {});

}  // namespace uavplan
