#include "uavplan/formats/qgc_plan_reader.hpp"

#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "uavplan/core/input_error.hpp"

namespace uavplan {

namespace {

using nlohmann::json;

// QGroundControl writes the SimpleItems of a survey in its TransectStyleComplexItem.Items;
// a ComplexItem inside those is already unusual. The limit keeps the recursion below from
// overflowing the stack: a 1 MB file nesting ComplexItems 16,000 deep did (fuzzing,
// docs/robustness.md).
constexpr int max_complex_item_depth = 16;

class PlanParser {
 public:
  explicit PlanParser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw InputError(source_, field, reason);
  }

  const json& member(const json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object()) fail(path, "must be a JSON object");
    const auto it = object.find(key);
    if (it == object.end()) fail(path.empty() ? key : path + "." + key, "missing");
    return *it;
  }

  double number(const json& object, const std::string& key, const std::string& path) const {
    const json& v = member(object, key, path);
    if (!v.is_number()) fail(path.empty() ? key : path + "." + key, "must be a number");
    return v.get<double>();
  }

  int integer(const json& object, const std::string& key, const std::string& path) const {
    const json& v = member(object, key, path);
    if (!v.is_number_integer()) fail(path.empty() ? key : path + "." + key, "must be an integer");
    return v.get<int>();
  }

  void expect_version(const json& object, const std::string& path, int expected) const {
    const int version = integer(object, "version", path);
    if (version != expected)
      fail(path.empty() ? "version" : path + ".version",
           "unsupported version " + std::to_string(version) + " (expected " + std::to_string(expected) + ")");
  }

  QgcMissionItem simple_item(const json& item, const std::string& path) const {
    QgcMissionItem out;
    out.command = integer(item, "command", path);
    out.frame = integer(item, "frame", path);
    out.do_jump_id = item.contains("doJumpId") ? integer(item, "doJumpId", path) : 0;
    const json& auto_continue = member(item, "autoContinue", path);
    if (!auto_continue.is_boolean()) fail(path + ".autoContinue", "must be true or false");
    out.auto_continue = auto_continue.get<bool>();
    const json& params = member(item, "params", path);
    if (!params.is_array() || params.size() != 7) fail(path + ".params", "must be an array of 7 numbers or nulls");
    for (std::size_t k = 0; k < 7; ++k) {
      if (params[k].is_null()) {
        out.params[k] = std::numeric_limits<double>::quiet_NaN();
      } else if (params[k].is_number()) {
        out.params[k] = params[k].get<double>();
      } else {
        fail(path + ".params[" + std::to_string(k) + "]", "must be a number or null");
      }
    }
    return out;
  }

  void items(const json& list, const std::string& path, std::vector<QgcMissionItem>& out, int depth = 0) const {
    if (!list.is_array()) fail(path, "must be an array");
    if (depth > max_complex_item_depth) {
      fail(path, "ComplexItems nested more than " + std::to_string(max_complex_item_depth) + " deep");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item_path = path + "[" + std::to_string(i) + "]";
      const json& type = member(list[i], "type", item_path);
      if (type == "SimpleItem") {
        out.push_back(simple_item(list[i], item_path));
      } else if (type == "ComplexItem") {
        const json& transect = member(list[i], "TransectStyleComplexItem", item_path);
        items(member(transect, "Items", item_path + ".TransectStyleComplexItem"),
              item_path + ".TransectStyleComplexItem.Items", out, depth + 1);
      } else {
        fail(item_path + ".type", "must be \"SimpleItem\" or \"ComplexItem\"");
      }
    }
  }

  QgcPlan parse(std::string_view text) const {
    json root;
    try {
      root = json::parse(text);
    } catch (const json::parse_error& e) { fail("", std::string("not valid JSON: ") + e.what()); }
    if (!root.is_object()) fail("", "a .plan file must hold a JSON object");
    const json& file_type = member(root, "fileType", "");
    if (file_type != "Plan") fail("fileType", "must be \"Plan\"");
    expect_version(root, "", 1);

    QgcPlan plan;
    const json& mission = member(root, "mission", "");
    expect_version(mission, "mission", 2);
    plan.firmware_type = integer(mission, "firmwareType", "mission");
    plan.vehicle_type = integer(mission, "vehicleType", "mission");
    plan.cruise_speed_mps = number(mission, "cruiseSpeed", "mission");
    plan.hover_speed_mps = number(mission, "hoverSpeed", "mission");
    const json& home = member(mission, "plannedHomePosition", "mission");
    if (!home.is_array() || home.size() != 3 || !home[0].is_number() || !home[1].is_number() || !home[2].is_number())
      fail("mission.plannedHomePosition", "must be [latitude, longitude, altitude]");
    plan.planned_home = {home[0].get<double>(), home[1].get<double>(), home[2].get<double>()};
    items(member(mission, "items", "mission"), "mission.items", plan.items);

    if (root.contains("geoFence")) fence(root["geoFence"], plan);
    return plan;
  }

  void fence(const json& geofence, QgcPlan& plan) const {
    expect_version(geofence, "geoFence", 2);
    const json& polygons = member(geofence, "polygons", "geoFence");
    if (!polygons.is_array()) fail("geoFence.polygons", "must be an array");
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      const std::string path = "geoFence.polygons[" + std::to_string(i) + "]";
      QgcGeofencePolygon polygon;
      polygon.inclusion = member(polygons[i], "inclusion", path).get<bool>();
      for (const json& v : member(polygons[i], "polygon", path)) {
        if (!v.is_array() || v.size() != 2) fail(path + ".polygon", "vertices must be [lat, lon]");
        polygon.vertices.push_back({v[0].get<double>(), v[1].get<double>()});
      }
      plan.fence_polygons.push_back(std::move(polygon));
    }
    const json& circles = member(geofence, "circles", "geoFence");
    if (!circles.is_array()) fail("geoFence.circles", "must be an array");
    for (std::size_t i = 0; i < circles.size(); ++i) {
      const std::string path = "geoFence.circles[" + std::to_string(i) + "]";
      const json& circle = member(circles[i], "circle", path);
      const json& centre = member(circle, "center", path + ".circle");
      if (!centre.is_array() || centre.size() != 2) fail(path + ".circle.center", "must be [lat, lon]");
      QgcGeofenceCircle c;
      c.latitude_deg = centre[0].get<double>();
      c.longitude_deg = centre[1].get<double>();
      c.radius_m = number(circle, "radius", path + ".circle");
      c.inclusion = member(circles[i], "inclusion", path).get<bool>();
      plan.fence_circles.push_back(c);
    }
  }

 private:
  std::string source_;
};

}  // namespace

QgcPlan parse_qgc_plan(std::string_view text, const std::string& source_name) {
  try {
    return PlanParser(source_name).parse(text);
  } catch (const json::exception& e) {
    // Type errors deep inside (a string where a number belongs) end up here.
    throw InputError(source_name, "", std::string("malformed plan: ") + e.what());
  }
}

QgcPlan read_qgc_plan(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the plan file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_qgc_plan(text.str(), path.string());
}

}  // namespace uavplan
