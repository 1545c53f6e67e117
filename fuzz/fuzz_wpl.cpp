// libFuzzer target: the "QGC WPL 110" waypoint reader (parse_wpl). It has no size cap of
// its own; fuzz_input.hpp caps the input at 1 MiB.
// Oracles, for every accepted input: the items are numbered 0, 1, 2, ... (the reader's
// documented order check). Values are not required finite: MAVLink uses NaN for unset
// parameters and the reader documents no range. Round trip: the items whose latitude,
// longitude and altitude are finite and within 1 degree of the first such item (the
// exporter writes a mission in the local tangent-plane frame, which only maps back one to
// one near its origin; |latitude| <= 85, |altitude| <= 10^6 m), at most 64, become a
// ExportedMission (origin at the first, acceptance radius p2 when it is finite and in [0, 10^6],
// else 5 m); format_wpl's text must read back as home + one NAV_WAYPOINT per waypoint,
// frame 0, with latitude and longitude within 1e-8 degrees (printed with 8 decimals) and
// altitude and p2 within 1e-6 m (6 decimals).
#include <cmath>
#include <vector>

#include "oracles.hpp"
#include "uavplan/formats/exported_mission.hpp"
#include "uavplan/formats/wpl_export.hpp"
#include "uavplan/formats/wpl_reader.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace {

constexpr std::size_t max_round_trip_waypoints = 64;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavplan::fuzz;
  const auto items =
      accepted(data, size, [](std::string_view text) { return uavplan::parse_wpl(text, "fuzz.waypoints"); });
  if (!items) return 0;
  for (std::size_t i = 0; i < items->size(); ++i) UAVPLAN_ORACLE("wpl: sequence", (*items)[i].seq == int(i));

  std::vector<uavplan::GeodeticPoint> kept;
  std::vector<double> radii;
  for (const auto& item : *items) {
    const double lat = item.params[4], lon = item.params[5], alt = item.params[6];
    if (!finite_in(lat, -85.0, 85.0) || !finite_in(lon, -180.0, 180.0) || !finite_in(alt, -1e6, 1e6)) continue;
    if (!kept.empty() && (!within(lat, kept[0].latitude_deg, 1.0) || !within(lon, kept[0].longitude_deg, 1.0)))
      continue;
    kept.push_back({lat, lon, alt});
    radii.push_back(finite_in(item.params[1], 0.0, 1e6) ? item.params[1] : 5.0);
    if (kept.size() == max_round_trip_waypoints) break;
  }
  if (kept.empty()) return 0;
  uavplan::ExportedMission mission;
  mission.origin = {kept[0].latitude_deg, kept[0].longitude_deg, kept[0].altitude_m};
  const uavplan::LocalGeodeticFrame frame(mission.origin);
  for (const auto& g : kept) mission.waypoints.points.push_back(frame.to_local(g));
  mission.acceptance_radius_m = radii;

  const std::string text = uavplan::format_wpl(mission);
  const auto back = reread("wpl round trip", [&text] { return uavplan::parse_wpl(text, "fuzz-written.waypoints"); });
  UAVPLAN_ORACLE("wpl round trip: items", back.size() == kept.size() + 1);
  for (std::size_t i = 0; i < back.size(); ++i) {
    const auto& item = back[i];
    const auto& g = kept[i == 0 ? 0 : i - 1];
    UAVPLAN_ORACLE("wpl round trip: fields", item.seq == int(i) && item.current == (i == 0 ? 1 : 0) &&
                                                 item.frame == 0 && item.command == 16 && item.auto_continue == 1);
    UAVPLAN_ORACLE("wpl round trip: latitude", within(item.params[4], g.latitude_deg, 1e-8));
    UAVPLAN_ORACLE("wpl round trip: longitude", within(item.params[5], g.longitude_deg, 1e-8));
    UAVPLAN_ORACLE("wpl round trip: altitude", within(item.params[6], g.altitude_m, 1e-6));
    UAVPLAN_ORACLE("wpl round trip: acceptance radius", within(item.params[1], i == 0 ? 0.0 : radii[i - 1], 1e-6));
    UAVPLAN_ORACLE("wpl round trip: p1 p3 p4", item.params[0] == 0.0 && item.params[2] == 0.0 && item.params[3] == 0.0);
  }
  return 0;
}
