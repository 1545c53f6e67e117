// The random-event campaigns of both paper scenes, judged from outside (issue 31 item 1,
// issues 28 and 35): each mix of `uavplan campaign --mix` (one random event; the goal closed
// and an event beside the hold; the goal closed and an event on the way back; wide sensed
// events), flown as the campaign flies them with budgets that never decide, and every
// flight judged by tests/support's independent judge, never by the validator. A flight is
// safe when the judge finds it within every limit and it reached the goal or came back to
// the start; unavoidable when the test's own escape search, from the state in which the
// vehicle learnt of the event, finds nothing clear either and the flight is within 2 m of
// the least that search leaves (and a fifth of it, see slack()); stranded when it ends holding with no destination left
// (the library's claim, not verified here, counted on its own). Anything else is unsafe:
// there must be none. The counts are pinned: a change that moves them says why in its
// commit.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "independent_escape.hpp"
#include "independent_judge.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/scenario_io/scenario_with_events.hpp"
#include "uavplan/sim/campaign.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan {
namespace {

namespace fs = std::filesystem;

#ifdef UAVPLAN_SANITIZED
constexpr std::size_t events_per_mix = 3;
#else
constexpr std::size_t events_per_mix = 20;
#endif

/// The guidance's tracking bound the README states for every flight (measured at most
/// 1.6 m on the turn-backs of these draws, 0.5 m on straight legs and fillets).
constexpr double max_tracking_m = 2.0;

struct Counts {
  std::size_t safe = 0, unavoidable = 0, stranded = 0, unsafe = 0;
  std::string unsafe_flights;
};

/// Budgets that never decide: the searches stop on their node budgets and DE on its own
/// rules, so the outcome does not depend on the machine's speed.
MissionConfig campaign_config() {
  MissionConfig c;
  c.local_replanner = "de";
  c.simulation.local_time_budget_s = 600.0;
  c.simulation.global_fallback_options.time_budget_s = 600.0;
  return c;
}

/// How much more than the test's own least an unavoidable flight may leave: the own search
/// judges the analytic field and flies ideal climbs, the library ranks its escapes on the
/// planning map as its guidance flies them; 2 m and a fifth of the depth cover the two
/// (measured: the library's least within 15 % of the own search's on the mountain's deep
/// threats).
double slack(double own_least_m) { return 2.0 + 0.2 * std::max(0.0, own_least_m); }

/// The flight's state at the last sample at or before t.
test_support::EscapeState state_before(const Trajectory& flown, double t) {
  std::size_t i = 0;
  while (i + 1 < flown.points.size() && flown.extra(i + 1, 0) <= t) ++i;
  return {flown.points[i], flown.extra(i, 1), flown.extra(i, 2), flown.extra(i, 0)};
}

Counts fly_campaign(const char* scene_file, CampaignMix mix) {
  const Scenario scenario = load_scenario_file(fs::path(UAVPLAN_SOURCE_DIR) / "scenarios" / scene_file);
  const auto map = shared_planning_map(scenario);
  const MissionConfig config = campaign_config();
  const PlanResult reference = plan_reference(scenario, *map, config);
  EXPECT_TRUE(reference.feasible()) << reference.reason;
  const CampaignDraw draw =
      draw_campaign(scenario, reference.trajectory.points, events_per_mix, 1, campaign_kind_of(scenario), mix);
  EXPECT_EQ(draw.events.size(), events_per_mix);
  Counts n;
  for (std::size_t i = 0; i < draw.events.size(); ++i) {
    const Scenario one = campaign_event_scenario(scenario, draw.events, i, 1, draw.setups);
    MissionConfig flight_config = config;
    flight_config.seed = one.seed;
    const MissionRun run = fly_reference(one, *map, flight_config, reference);
    EXPECT_TRUE(run.flight.has_value());
    if (!run.flight) continue;
    const SimulationResult& r = *run.flight;
    std::vector<double> t;
    for (std::size_t k = 0; k < r.flown.points.size(); ++k) t.push_back(r.flown.extra(k, 0));
    const test_support::JudgeReport judged = test_support::judge_independently(one, r.flown.points, t, r.max_range_m);
    const bool ended_well = r.status == MissionStatus::GoalReached || r.status == MissionStatus::ReturnedToStart;
    std::printf("event %zu: %s%s, tracking %.3f m across, %.3f / %.3f m above / below\n", i,
                std::string(to_string(r.status)).c_str(), r.destinations_closed ? " (destinations closed)" : "",
                r.max_cross_track_m, r.max_above_plan_m, r.max_below_plan_m);
    // The tracking claim at its stated bound (README, docs/safety.md): within 2 m of the
    // certified path across, on flights that replan, hold and turn back; up and down too,
    // but for a hold that climbs or descends on its turn or a least-harm escape, which are
    // judged as flown (their pitch transients leave the path's profile by design).
    bool judged_as_flown = false;
    for (const ContingencyRecord& c : r.contingencies) {
      judged_as_flown = judged_as_flown || c.action == ReplanAction::LeastHarm ||
                        c.reason.find("climbing") != std::string::npos ||
                        c.reason.find("descending") != std::string::npos;
    }
    EXPECT_LE(r.max_cross_track_m, max_tracking_m) << "event " << i;
    if (!judged_as_flown) {
      EXPECT_LE(std::max(r.max_above_plan_m, r.max_below_plan_m), max_tracking_m) << "event " << i;
    }
    if (judged.safe(0.5) && ended_well) {
      ++n.safe;
      continue;
    }
    if (judged.safe(0.5) && r.status == MissionStatus::Holding && r.destinations_closed) {
      ++n.stranded;
      continue;
    }
    // Unavoidable only if the test's own escapes, from when the vehicle learnt of the last
    // event before the worst violation, leave as much.
    double worst_t = 0.0, worst = -1.0;
    for (const test_support::JudgeWorst* w :
         {&judged.below_clearance, &judged.lateral, &judged.zone_depth, &judged.zone_margin, &judged.above_ceiling}) {
      if (w->amount_m > worst) worst = w->amount_m, worst_t = w->t_s;
    }
    // From the last sample before the event that the vehicle learnt of last, before the
    // worst, appeared (the judge counts it from then; the vehicle learns of it a step on).
    double appeared = -1.0;
    for (const DetectionRecord& d : r.detections) {
      if (d.time_s > worst_t + flight_config.simulation.time_step_s + 1e-9) continue;
      for (const PopUpEvent& e : one.events) {
        if (e.name == d.name) appeared = std::max(appeared, e.appear_time_s);
      }
    }
    bool verified = false;
    std::string own_best = "no event learnt before the worst";
    if (appeared >= 0.0 && judged.length_m <= judged.max_range_m + 0.5) {
      const test_support::EscapeSearchResult own = test_support::search_escapes(one, state_before(r.flown, appeared));
      const double flown = test_support::worst_excess(judged);
      own_best = "own least " + std::to_string(own.least_worst_m) + " m (" + own.best + "), ending clear " +
                 std::to_string(own.least_worst_ending_clear_m) + " m";
      verified =
          own.least_worst_m > 0.5 && (flown <= own.least_worst_m + slack(own.least_worst_m) ||
                                      flown <= own.least_worst_ending_clear_m + slack(own.least_worst_ending_clear_m));
    }
    if (verified) {
      ++n.unavoidable;
    } else {
      ++n.unsafe;
      n.unsafe_flights += " event " + std::to_string(i) + " (" + std::string(to_string(r.status)) + ": " +
                          judged.describe(0.5) + r.reason + "; " + own_best + ")";
    }
  }
  return n;
}

/// known_unsafe: flights of the pinned draw the library is known to fly worse than the
/// test's own least harm (docs/safety.md, "Least harm, measured"): none may be added.
void expect_counts(const Counts& n, std::size_t safe, std::size_t unavoidable, std::size_t stranded,
                   std::size_t known_unsafe = 0) {
  std::printf("counts: %zu safe, %zu unavoidable, %zu stranded, %zu unsafe\n", n.safe, n.unavoidable, n.stranded,
              n.unsafe);
  EXPECT_EQ(n.safe + n.unavoidable + n.stranded + n.unsafe, events_per_mix);
  if (events_per_mix != 20) {  // the counts are pinned for the Release build's draw of 20
    EXPECT_EQ(n.unsafe, 0u) << n.unsafe_flights;
    return;
  }
  EXPECT_EQ(n.unsafe, known_unsafe) << n.unsafe_flights;
  EXPECT_EQ(n.safe, safe);
  EXPECT_EQ(n.unavoidable, unavoidable);
  EXPECT_EQ(n.stranded, stranded);
}

// Every event a campaign draws can be written alone for `uavplan run` (campaign --only):
// its centre is on the map, where the loader wants it (a single-mix threat drawn past the
// mountain's southern edge, event 44 of 200, used to make `run` of its file refuse it).
TEST(CampaignDraw, EveryEventOfEveryMixIsOnTheMapWhereTheLoaderWantsIt) {
  for (const char* file : {"paper-mountain.yaml", "paper-urban.yaml", "real-gabon.yaml"}) {
    const fs::path dir = fs::path(UAVPLAN_SOURCE_DIR) / "scenarios";
    std::ifstream in(dir / file);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const Scenario scenario = load_scenario_file(dir / file);
    const auto map = shared_planning_map(scenario);
    const PlanResult reference = plan_reference(scenario, *map, campaign_config());
    ASSERT_TRUE(reference.feasible()) << file << ": " << reference.reason;
    const MapBounds& b = scenario.map.bounds;
    for (const CampaignMix mix :
         {CampaignMix::Single, CampaignMix::DuringHold, CampaignMix::OnWayBack, CampaignMix::WideSensed}) {
      const CampaignDraw draw =
          draw_campaign(scenario, reference.trajectory.points, 200, 1, campaign_kind_of(scenario), mix);
      ASSERT_EQ(draw.events.size(), 200u);
      for (std::size_t i = 0; i < draw.events.size(); ++i) {
        const PopUpEvent& e = draw.events[i];
        const Vec2 c = e.anchor();
        // A threat's centre on the map; a zone with a vertex or its circle's centre on it
        // (zones may cross the edge).
        bool on_map = c.x() >= b.x_min_m && c.x() <= b.x_max_m && c.y() >= b.y_min_m && c.y() <= b.y_max_m;
        if (e.no_fly_zone) {
          for (const Vec2& v : e.no_fly_zone->polygon) {
            on_map = on_map || (v.x() >= b.x_min_m && v.x() <= b.x_max_m && v.y() >= b.y_min_m && v.y() <= b.y_max_m);
          }
        }
        EXPECT_TRUE(on_map) << file << ", mix " << int(mix) << ", event " << i << " at (" << c.x() << ", " << c.y()
                            << ")";
      }
      // And the loader reads events written alone, as `campaign --only` writes them for
      // `run` (every 25th, and every event the rule above is about: at the edge).
      for (std::size_t i = 0; i < draw.events.size(); ++i) {
        const Vec2 c = draw.events[i].anchor();
        const bool edge = c.x() <= b.x_min_m + 1.0 || c.x() >= b.x_max_m - 1.0 || c.y() <= b.y_min_m + 1.0 ||
                          c.y() >= b.y_max_m - 1.0 || !b.contains(c.x(), c.y());
        if (i % 25 != 0 && !edge) continue;
        std::vector<PopUpEvent> one = draw.setups.empty() ? std::vector<PopUpEvent>{} : draw.setups[i];
        one.push_back(draw.events[i]);
        try {
          (void)load_scenario_text(scenario_text_with_events(text, file, one, 1, ""), file, dir);
        } catch (const InputError& err) {
          ADD_FAILURE() << file << ", mix " << int(mix) << ", event " << i << ": " << err.what();
        }
      }
    }
  }
}

TEST(PaperMountainCampaignJudged, SingleRandomThreats) {
  expect_counts(fly_campaign("paper-mountain.yaml", CampaignMix::Single), 18, 1, 0, 1);
}
TEST(PaperMountainCampaignJudged, AThreatBesideTheHold) {
  expect_counts(fly_campaign("paper-mountain.yaml", CampaignMix::DuringHold), 15, 4, 1);
}
TEST(PaperMountainCampaignJudged, AThreatOnTheWayBack) {
  // Event 0 was safe by 14 safe, 2 stranded until its detour was refused for starting
  // behind the vehicle's turn (it flew 26 m off the certified path): now stranded.
  // Its one flight known to leave more than the own escape search (docs/safety.md,
  // "Limits") is within it since least harm is ranked by the depth first (issue 31 item 7):
  // unavoidable, no longer unsafe.
  expect_counts(fly_campaign("paper-mountain.yaml", CampaignMix::OnWayBack), 14, 3, 3);
}
TEST(PaperMountainCampaignJudged, WideSensedZonesAndElongatedThreats) {
  expect_counts(fly_campaign("paper-mountain.yaml", CampaignMix::WideSensed), 16, 4, 0);
}
TEST(PaperUrbanCampaignJudged, SingleRandomZones) {
  expect_counts(fly_campaign("paper-urban.yaml", CampaignMix::Single), 17, 3, 0);
}
TEST(PaperUrbanCampaignJudged, AZoneBesideTheHold) {
  // Event 7 was safe by 16 safe, 0 stranded until decisions took time (issue 34): its
  // second zone is broadcast 85 m away on the way back, so the decision gets a tenth of
  // the 5.7 s to contact; the vehicle holds 8 m further on, and from there no exit finds
  // a way out within the range left (before, one did): stranded, its track still clear.
  expect_counts(fly_campaign("paper-urban.yaml", CampaignMix::DuringHold), 15, 4, 1);
}
TEST(PaperUrbanCampaignJudged, AZoneOnTheWayBack) {
  expect_counts(fly_campaign("paper-urban.yaml", CampaignMix::OnWayBack), 18, 0, 2);
}
TEST(PaperUrbanCampaignJudged, WideSensedZones) {
  expect_counts(fly_campaign("paper-urban.yaml", CampaignMix::WideSensed), 10, 9, 1);
}

// ---- least harm when nothing is certified (issue 31 item 7) ----

/// One event of the mountain's seeded 200-event single campaign, flown as the library flies
/// it and flying on along the plan (no replanner: no contingency), each judged by the
/// independent judge on the map with the event: its worst excess over the bare limits.
struct LeastHarmPair {
  double ours_m = 0.0, flying_on_m = 0.0;
  bool least_harm_taken = false;
};

struct MountainCampaign {
  Scenario scenario = load_scenario_file(fs::path(UAVPLAN_SOURCE_DIR) / "scenarios" / "paper-mountain.yaml");
  std::shared_ptr<const EquivalentDigitalMap> map = shared_planning_map(scenario);
  MissionConfig config = [] {
    MissionConfig c = campaign_config();
    c.simulation.local_time_budget_s = 60.0;  // as scripts/least_harm_table.py flies them
    return c;
  }();
  PlanResult reference = plan_reference(scenario, *map, config);
  CampaignDraw draw =
      draw_campaign(scenario, reference.trajectory.points, 200, 1, campaign_kind_of(scenario), CampaignMix::Single);
};

LeastHarmPair fly_mountain_event(std::size_t index) {
  static const MountainCampaign campaign;  // planned once for every event
  const auto& [scenario, map, config, reference, draw] = campaign;
  EXPECT_TRUE(reference.feasible()) << reference.reason;
  const Scenario one = campaign_event_scenario(scenario, draw.events, index, 1, draw.setups);
  LeastHarmPair out;
  for (const bool on : {false, true}) {
    MissionConfig c = config;
    c.seed = one.seed;
    if (on) c.local_replanner = "none", c.global_fallback = false;
    const MissionRun run = fly_reference(one, *map, c, reference);
    EXPECT_TRUE(run.flight.has_value());
    if (!run.flight) return out;
    const SimulationResult& r = *run.flight;
    std::vector<double> t;
    for (std::size_t k = 0; k < r.flown.points.size(); ++k) t.push_back(r.flown.extra(k, 0));
    const double worst = test_support::worst_excess(test_support::judge_independently(one, r.flown.points, t, 0.0));
    (on ? out.flying_on_m : out.ours_m) = worst;
    for (const ContingencyRecord& rec : r.contingencies)
      out.least_harm_taken |= !on && rec.action == ReplanAction::LeastHarm;
  }
  std::printf("event %zu: ours %.1f m, flying on %.1f m\n", index, out.ours_m, out.flying_on_m);
  return out;
}

// Mountain event 100: a threat (alpha 1996) appears 1.4 km from the vehicle, already 460 m
// below h_min over its field. The escapes were ranked by whether they end clear first, and
// the one that got out went deeper than flying on over the escape's own length (691.7 m
// against 679.2), so the vehicle flew on for 16 s, to 676 m, before it turned away: 679.5 m
// by the flown verdict, as deep as flying on. Ranked by the depth first, it turns away at
// once, climbing: 491.3 m by the verdict (the oracle's least is 488.7 m, 476 m already when
// it learnt). Judged here by the independent judge.
TEST(LeastHarm, MountainEvent100TurnsAwayAtOnceAndIsShallowerThanFlyingOn) {
  const LeastHarmPair p = fly_mountain_event(100);
  EXPECT_TRUE(p.least_harm_taken);
  EXPECT_GT(p.flying_on_m, 650.0);  // the event is as deep as it was when pinned
  EXPECT_LT(p.ours_m, 520.0);       // it was as deep as flying on
  EXPECT_LT(p.ours_m, 0.8 * p.flying_on_m);
}

// Never deeper than flying on, on events where the least harm is taken: ones that learn
// deep inside the reach (6, 134, 192), one where it may get to half (28, 139).
TEST(LeastHarm, NeverDeeperThanFlyingOnForFixedMountainEvents) {
  for (const std::size_t i : {6u, 28u, 134u, 139u, 192u}) {
    const LeastHarmPair p = fly_mountain_event(i);
    EXPECT_TRUE(p.least_harm_taken) << "event " << i;
    EXPECT_GT(p.flying_on_m, 0.0) << "event " << i;
    EXPECT_LE(p.ours_m, p.flying_on_m + 0.5) << "event " << i;
  }
}

}  // namespace
}  // namespace uavplan
