#include "uavplan/io/scenario_with_events.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "uavplan/core/input_error.hpp"

namespace uavplan {

namespace {

/// As a YAML scalar that reads back to the same double (17 significant digits).
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

YAML::Node place(const Vec2& p) {
  YAML::Node n;
  n["x_m"] = exact(p.x());
  n["y_m"] = exact(p.y());
  return n;
}

YAML::Node threat_node(const Threat& t) {
  YAML::Node n;
  n["name"] = t.name;
  n["x_m"] = exact(t.x_m);
  n["y_m"] = exact(t.y_m);
  n["alpha"] = exact(t.alpha);
  n["b"] = exact(t.b);
  n["c"] = exact(t.c);
  n["d"] = exact(t.d);
  n["n"] = exact(t.n);
  return n;
}

YAML::Node zone_node(const NoFlyZone& z) {
  YAML::Node n;
  n["name"] = z.name;
  if (z.shape == NoFlyZone::Shape::Circle) {
    YAML::Node c = place(z.centre);
    c["radius_m"] = exact(z.radius_m);
    n["circle"] = c;
  } else {
    YAML::Node polygon(YAML::NodeType::Sequence);
    for (const Vec2& v : z.polygon) {
      YAML::Node vertex(YAML::NodeType::Sequence);
      vertex.push_back(exact(v.x()));
      vertex.push_back(exact(v.y()));
      polygon.push_back(vertex);
    }
    n["polygon"] = polygon;
  }
  // The loader's defaults (ground to infinity) are left out: "inf" is not a number to it.
  if (std::isfinite(z.floor_m)) n["floor_m"] = exact(z.floor_m);
  if (std::isfinite(z.ceiling_m)) n["ceiling_m"] = exact(z.ceiling_m);
  return n;
}

YAML::Node event_node(const PopUpEvent& e) {
  YAML::Node n;
  n["name"] = e.name;
  n["appear_time_s"] = exact(e.appear_time_s);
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
  } catch (const YAML::Exception& e) {
    throw InputError(source, "", std::string("YAML syntax error: ") + e.what());
  }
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
