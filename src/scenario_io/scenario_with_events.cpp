#include "uavplan/scenario_io/scenario_with_events.hpp"

#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "uavplan/core/input_error.hpp"
#include "uavplan/core/round_trip_number.hpp"

namespace uavplan {

namespace {

YAML::Node place(const Vec2& p) {
  YAML::Node n;
  n["x_m"] = round_trip_number(p.x());
  n["y_m"] = round_trip_number(p.y());
  return n;
}

YAML::Node threat_node(const Threat& t) {
  YAML::Node n;
  n["name"] = t.name;
  n["x_m"] = round_trip_number(t.x_m);
  n["y_m"] = round_trip_number(t.y_m);
  n["alpha"] = round_trip_number(t.alpha);
  n["b"] = round_trip_number(t.b);
  n["c"] = round_trip_number(t.c);
  n["d"] = round_trip_number(t.d);
  n["n"] = round_trip_number(t.n);
  return n;
}

YAML::Node zone_node(const NoFlyZone& z) {
  YAML::Node n;
  n["name"] = z.name;
  if (z.shape == NoFlyZone::Shape::Circle) {
    YAML::Node c = place(z.centre);
    c["radius_m"] = round_trip_number(z.radius_m);
    n["circle"] = c;
  } else {
    YAML::Node polygon(YAML::NodeType::Sequence);
    for (const Vec2& v : z.polygon) {
      YAML::Node vertex(YAML::NodeType::Sequence);
      vertex.push_back(round_trip_number(v.x()));
      vertex.push_back(round_trip_number(v.y()));
      polygon.push_back(vertex);
    }
    n["polygon"] = polygon;
  }
  // The loader's defaults (ground to infinity) are left out: "inf" is not a number to it.
  if (std::isfinite(z.floor_m)) n["floor_m"] = round_trip_number(z.floor_m);
  if (std::isfinite(z.ceiling_m)) n["ceiling_m"] = round_trip_number(z.ceiling_m);
  return n;
}

YAML::Node event_node(const PopUpEvent& e) {
  YAML::Node n;
  n["name"] = e.name;
  n["appear_time_s"] = round_trip_number(e.appear_time_s);
  n["detection"] = e.detection == PopUpEvent::Detection::Sensor ? "sensor" : "broadcast";
  if (e.threat) n["threat"] = threat_node(*e.threat);
  if (e.no_fly_zone) n["no_fly_zone"] = zone_node(*e.no_fly_zone);
  return n;
}

}  // namespace

std::string scenario_text_with_events(std::string_view text, const std::string& source,
                                      std::span<const PopUpEvent> events, std::uint64_t seed,
                                      std::string_view comment) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) { throw InputError(source, "", std::string("YAML syntax error: ") + e.what()); }
  if (!root.IsMap()) throw InputError(source, "", "a scenario is a YAML mapping");
  root["seed"] = std::to_string(seed);
  YAML::Node list(YAML::NodeType::Sequence);
  for (const PopUpEvent& e : events) list.push_back(event_node(e));
  if (events.empty()) {
    root.remove("events");
  } else {
    root["events"] = list;
  }
  YAML::Emitter out;
  out << root;
  std::ostringstream doc;
  std::istringstream lines{std::string(comment)};
  for (std::string line; std::getline(lines, line);) doc << (line.empty() ? "#" : "# " + line) << '\n';
  doc << out.c_str() << '\n';
  return doc.str();
}

}  // namespace uavplan
