// The C++ side of the Python package (python/uavplan): the facade (uavplan::Mission) and
// its results as Python objects with numpy arrays. The pure-Python layer in
// python/uavplan/__init__.py adds scenarios from dicts, keyword options and docs.
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "interruptible_call.hpp"
#include "uavplan/map/grid_terrain.hpp"
#include "uavplan/vehicle/point_refusal.hpp"
#include "uavplan/reports/report_json.hpp"
#include "uavplan/reports/simulation_json.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/scenario_io/scenario_overrides.hpp"
#include "uavplan/uavplan.hpp"

namespace py = pybind11;
using namespace uavplan;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::object json_to_python(const nlohmann::json& doc) { return py::module_::import("json").attr("loads")(doc.dump()); }

Array points_array(std::span<const Vec3> points) {
  Array a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) m(py::ssize_t(i), k) = points[i][k];
  }
  return a;
}

/// An (n, 3) array of metres, or InputError naming `field`.
std::vector<Vec3> points_from(const py::handle& object, const char* field) {
  Array a;
  try {
    a = py::cast<Array>(object);
  } catch (const py::cast_error&) {
    throw InputError("", field, "must be an (n, 3) array of numbers (x, y, z metres)");
  }
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    throw InputError("", field, "must be an (n, 3) array (x, y, z metres), got shape " + shape + ")");
  }
  auto r = a.unchecked<2>();
  std::vector<Vec3> points(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i] = Vec3(r(py::ssize_t(i), 0), r(py::ssize_t(i), 1), r(py::ssize_t(i), 2));
  return points;
}

Vec3 point_from(const py::handle& object, const char* field) {
  Array a;
  try {
    a = py::cast<Array>(object);
  } catch (const py::cast_error&) { throw InputError("", field, "must be 3 numbers (x, y, z metres)"); }
  if (a.size() != 3) throw InputError("", field, "must be 3 numbers (x, y, z metres), got " + std::to_string(a.size()));
  const double* d = a.data();
  return Vec3(d[0], d[1], d[2]);
}

py::dict cost_dict(const CostBreakdown& c) {
  py::dict d;
  d["J"] = c.total;
  d["length_m"] = c.length_m;
  d["exposure_m"] = c.exposure_m;
  return d;
}

/// One broken constraint, as Python sees it.
struct PyViolation {
  std::string kind;
  std::size_t segment;
  Vec3 where;
  double amount;
};

std::vector<PyViolation> violations_of(const ValidationReport& report) {
  std::vector<PyViolation> out;
  out.reserve(report.violations.size());
  for (const Violation& v : report.violations)
    out.push_back({std::string(to_string(v.kind)), v.segment, v.where, v.amount});
  return out;
}

/// The names of trajectory_array's columns: x, y, z, then the track's own.
std::vector<std::string> trajectory_columns(const Trajectory& t) {
  std::vector<std::string> columns{"x", "y", "z"};
  columns.insert(columns.end(), t.extra_columns.begin(), t.extra_columns.end());
  return columns;
}

/// A flown track's states as one (n, 3 + k) array.
Array trajectory_array(const Trajectory& t) {
  const std::size_t k = 3 + t.extra_columns.size();
  Array a({static_cast<py::ssize_t>(t.size()), static_cast<py::ssize_t>(k)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (int c = 0; c < 3; ++c) m(py::ssize_t(i), c) = t.points[i][c];
    for (std::size_t c = 3; c < k; ++c) m(py::ssize_t(i), py::ssize_t(c)) = t.extra(i, c - 3);
  }
  return a;
}

/// A library field and the Python keyword that sets it.
struct FieldKeyword {
  std::string_view field;
  std::string_view keyword;
};

/// Runs f(); an InputError naming one of the library's fields is thrown again naming the
/// keyword a Python caller wrote (the library says "local_replanner", the caller wrote
/// `local=`), as the command line does for its options (apps/uavplan/option_errors.hpp).
template <class F>
decltype(auto) naming_keywords(std::initializer_list<FieldKeyword> fields, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    for (const FieldKeyword& fk : fields) {
      if (e.field() == fk.field) throw InputError(e.file(), std::string(fk.keyword), e.reason());
    }
    throw;
  }
}

std::vector<std::string> strings_from(const py::handle& object, const char* field) {
  if (object.is_none()) return {};
  if (py::isinstance<py::str>(object)) return {py::cast<std::string>(object)};
  try {
    return py::cast<std::vector<std::string>>(object);
  } catch (const py::cast_error&) { throw InputError("", field, "must be a string or a list of strings"); }
}

std::vector<PlannerParameter> parameters_from(const py::dict& parameters) {
  std::vector<PlannerParameter> out;
  for (const auto& [key, value] : parameters) {
    const std::string name = py::cast<std::string>(py::str(key));
    double v = 0.0;
    if (py::isinstance<py::bool_>(value)) {
      v = py::cast<bool>(value) ? 1.0 : 0.0;
    } else {
      try {
        v = py::cast<double>(value);
      } catch (const py::cast_error&) { throw InputError("planner parameters", name, "must be a number or a bool"); }
    }
    out.emplace_back(name, v);
  }
  return out;
}

/// The scenario with its ground replaced by a user's grid of heights (rows along y from
/// y_min, columns along x from x_min, `spacing` metres apart): the map's horizontal extent
/// and resolution become the grid's, and the start and goal are checked again over it.
Scenario with_terrain(const Scenario& base, const py::handle& heights_object, double x_min, double y_min,
                      double spacing) {
  const char* source = "<terrain array>";
  Array heights;
  try {
    heights = py::cast<Array>(heights_object);
  } catch (const py::cast_error&) {
    throw InputError(source, "heights", "must be a 2D array of numbers (metres)");
  } catch (const py::error_already_set&) {  // numpy's own refusal (a string that is no number)
    throw InputError(source, "heights", "must be a 2D array of numbers (metres)");
  }
  if (heights.ndim() != 2 || heights.shape(0) < 2 || heights.shape(1) < 2) {
    throw InputError(source, "heights", "must be a 2D array (rows along y, columns along x) of at least 2 x 2");
  }
  if (!std::isfinite(x_min) || !std::isfinite(y_min)) throw InputError(source, "x_min/y_min", "must be finite");
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw InputError(source, "spacing", "must be a positive number of metres");
  const auto rows = static_cast<std::size_t>(heights.shape(0)), cols = static_cast<std::size_t>(heights.shape(1));
  // The map's memory budget (map_memory_budget.hpp) bounds the nodes, checked before a copy.
  const double most_nodes = base.map.memory_budget_bytes / plainest_map_bytes_per_node();
  if (double(rows) * double(cols) > most_nodes) {
    throw InputError(source, "heights",
                     "has more nodes than the map's memory budget admits (" +
                         std::to_string(static_cast<long long>(most_nodes)) + ")");
  }
  Scenario s = base;
  s.checked_map.reset();
  s.map.bounds.x_min_m = x_min;
  s.map.bounds.x_max_m = x_min + double(cols - 1) * spacing;
  s.map.bounds.y_min_m = y_min;
  s.map.bounds.y_max_m = y_min + double(rows - 1) * spacing;
  s.map.resolution_m = spacing;
  HeightGrid grid(s.map.bounds, spacing);
  if (grid.columns() != cols || grid.rows() != rows) {
    throw InputError(source, "spacing", "does not divide the grid's extent evenly (rounding); use a spacing that does");
  }
  auto r = heights.unchecked<2>();
  for (std::size_t j = 0; j < rows; ++j) {
    for (std::size_t i = 0; i < cols; ++i) {
      const double h = r(py::ssize_t(j), py::ssize_t(i));
      if (!std::isfinite(h) || std::abs(h) > 1.0e5) {
        throw InputError(source, "heights[" + std::to_string(j) + "][" + std::to_string(i) + "]",
                         "must be a finite height within +-100 km");
      }
      grid.at(i, j) = h;
    }
  }
  grid.rebuild_summary();
  s.map.elevation = std::make_shared<const GridTerrain>(std::move(grid), "numpy array");
  s.map.elevation_file.clear();
  s.map.base_terrain.reset();
  s.map.peaks.clear();
  return s;
}

/// The scenario with a user's threat-probability grid (rows along y from y_min, columns
/// along x from x_min, `spacing` metres apart) combined with its threats (map/threat_grid.hpp).
Scenario with_threat_grid(const Scenario& base, const py::handle& probabilities_object, double x_min, double y_min,
                          double spacing) {
  const char* source = "<threat grid array>";
  Array probabilities;
  try {
    probabilities = py::cast<Array>(probabilities_object);
  } catch (const py::cast_error&) {
    throw InputError(source, "probabilities", "must be a 2D array of numbers (probabilities in [0, 1])");
  } catch (const py::error_already_set&) {  // numpy's own refusal (a string that is no number)
    throw InputError(source, "probabilities", "must be a 2D array of numbers (probabilities in [0, 1])");
  }
  if (probabilities.ndim() != 2) {
    throw InputError(source, "probabilities", "must be a 2D array (rows along y, columns along x)");
  }
  const auto rows = static_cast<std::size_t>(probabilities.shape(0));
  const auto cols = static_cast<std::size_t>(probabilities.shape(1));
  if (double(rows) * double(cols) > ThreatGrid::max_nodes) {
    throw InputError(
        source, "probabilities",
        "has more nodes than a map layer may (" + std::to_string(static_cast<long long>(ThreatGrid::max_nodes)) + ")");
  }
  const double* data = probabilities.data();
  auto grid = std::make_shared<const ThreatGrid>(x_min, y_min, spacing, cols, rows,
                                                 std::vector<double>(data, data + rows * cols), source);
  const MapBounds g = grid->bounds();
  const MapBounds& b = base.map.bounds;
  if (g.x_max_m < b.x_min_m || g.x_min_m > b.x_max_m || g.y_max_m < b.y_min_m || g.y_min_m > b.y_max_m) {
    throw InputError(source, "x_min/y_min", "puts the grid wholly outside the map bounds");
  }
  Scenario s = base;
  s.map.threat_grid = std::move(grid);
  return s;
}

void check_endpoints_over(const Mission& m) {
  for (const auto& [field, p] : {std::pair{"start", m.scenario().start}, std::pair{"goal", m.scenario().goal}}) {
    if (const std::string why = explain_point_infeasible(m.validator(), p); !why.empty()) {
      throw InputError("<terrain array>", field, why);
    }
  }
}

/// A layer of the planning map sampled at its grid's nodes: (rows, columns) along (y, x).
Array map_layer(const Mission& m, const std::string& layer) {
  const EquivalentDigitalMap& map = m.map();
  const MapBounds& b = map.bounds();
  const HeightGrid shape(b, map.resolution_m());
  Array a({static_cast<py::ssize_t>(shape.rows()), static_cast<py::ssize_t>(shape.columns())});
  auto out = a.mutable_unchecked<2>();
  auto sample = [&](auto&& f) {
    for (std::size_t j = 0; j < shape.rows(); ++j) {
      for (std::size_t i = 0; i < shape.columns(); ++i)
        out(py::ssize_t(j), py::ssize_t(i)) = f(shape.node_x_m(i), shape.node_y_m(j));
    }
  };
  if (layer == "ground")
    sample([&](double x, double y) { return map.ground_height_m(x, y); });
  else if (layer == "obstacles")
    sample([&](double x, double y) { return map.obstacle_height_m(x, y); });
  else if (layer == "floor")
    sample([&](double x, double y) { return map.clearance_floor_m(x, y); });
  else if (layer == "threat")
    sample([&](double x, double y) { return map.threat_height_m(x, y); });
  else if (layer == "threat_probability")
    sample([&](double x, double y) { return map.threat_probability(Vec3(x, y, map.obstacle_height_m(x, y))); });
  else
    throw InputError("", "layer",
                     "unknown map layer '" + layer + "' (valid: ground, obstacles, floor, threat, threat_probability)");
  return a;
}

py::dict campaign_dict(const CampaignResult& r) {
  py::list flights;
  for (const CampaignFlight& f : r.flights) {
    py::dict d;
    d["event"] = f.event_index;
    d["local"] = f.local_replanner;
    d["event_name"] = f.event.name;
    d["outcome"] = std::string(to_string(f.outcome));
    d["status"] = std::string(to_string(f.status));
    d["reason"] = f.reason;
    d["contingency"] = f.contingency;
    d["replans"] = f.replans;
    d["accepted_replans"] = f.accepted_replans;
    d["latency_max_s"] = f.latency_max_s;
    d["decision_max_s"] = f.decision_max_s;
    d["replan_decision_max_s"] = f.replan_decision_max_s;
    d["hold_retry_decision_max_s"] = f.hold_retry_decision_max_s;
    d["late_decisions"] = f.late_decisions;
    d["detour_cost"] = f.detour_cost;
    d["affected"] = f.affected;
    d["detection_distance_m"] = f.detection_distance_m;
    d["no_reaction_distance"] = f.no_reaction_distance;
    d["flown_violations"] = f.flown_violations;
    d["first_violation"] = f.first_violation;
    d["flown_cost"] = f.flown_cost;
    d["max_cross_track_m"] = f.max_cross_track_m;
    flights.append(std::move(d));
  }
  py::dict out;
  out["scenario"] = r.scenario;
  out["mix"] = std::string(to_string(r.mix));
  out["reference_J"] = r.reference.cost.total;
  out["reference_feasible"] = r.reference.feasible();
  out["flights"] = std::move(flights);
  return out;
}

}  // namespace

PYBIND11_MODULE(_uavplan, m) {
  m.doc() = "uavplan's C++ core (use the uavplan package, not this module)";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const py::object cls = py::module_::import("uavplan._errors").attr("InputError");
      const py::object error = cls(e.file(), e.field(), e.reason());
      PyErr_SetObject(cls.ptr(), error.ptr());
    }
  });

  py::class_<Scenario>(m, "Scenario", "A scenario as the loader read it (docs/scenario-format.md).")
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("source", &Scenario::source)
      .def_readonly("seed", &Scenario::seed)
      .def_readonly("notes", &Scenario::notes)
      .def_property_readonly("start",
                             [](const Scenario& s) {
                               return points_array({&s.start, 1}).attr("reshape")(3);
                             })
      .def_property_readonly("goal",
                             [](const Scenario& s) {
                               return points_array({&s.goal, 1}).attr("reshape")(3);
                             })
      .def_property_readonly(
          "bounds",
          [](const Scenario& s) {
            const MapBounds& b = s.map.bounds;
            return py::make_tuple(b.x_min_m, b.x_max_m, b.y_min_m, b.y_max_m);
          },
          "(x_min, x_max, y_min, y_max) in metres, the local frame")
      .def_property_readonly("resolution_m", [](const Scenario& s) { return s.map.resolution_m; })
      .def_property_readonly("event_count", [](const Scenario& s) { return s.events.size(); })
      .def("with_threat_grid", &with_threat_grid, py::arg("probabilities"), py::arg("x_min"), py::arg("y_min"),
           py::arg("spacing"),
           "This scenario with a grid of threat probabilities (rows along y, columns along x) combined with "
           "its threats.")
      .def("with_terrain", &with_terrain, py::arg("heights"), py::arg("x_min"), py::arg("y_min"), py::arg("spacing"),
           "This scenario over a grid of ground heights (rows along y, columns along x).")
      .def("__repr__", [](const Scenario& s) { return "<uavplan.Scenario '" + s.name + "' from " + s.source + ">"; });

  m.def(
      "load_file", [](const std::filesystem::path& p) { return load_scenario_file(p); }, py::arg("path"));
  m.def(
      "load_text",
      [](const std::string& text, const std::string& source, const std::filesystem::path& base_dir) {
        return load_scenario_text(text, source, base_dir);
      },
      py::arg("text"), py::arg("source"), py::arg("base_dir"));
  m.def(
      "builtin", [](const std::string& name) { return builtin_scenario(name); }, py::arg("name"));
  m.def("builtin_names", &builtin_scenario_names);
  m.def(
      "builtin_text", [](const std::string& name) { return std::string(builtin_scenario_yaml(name)); },
      py::arg("name"));
  m.def(
      "with_overrides",
      [](const std::string& text, const std::string& source, const std::vector<ScenarioOverride>& overrides) {
        return scenario_text_with_overrides(text, source, overrides);
      },
      py::arg("text"), py::arg("source"), py::arg("overrides"));
  m.def("planner_names", &global_planner_names);
  m.def("local_replanner_names", &local_replanner_names);

  py::class_<PyViolation>(m, "Violation",
                          "One broken constraint (SPEC §4): which, on which segment, where, by how much.")
      .def_readonly("kind", &PyViolation::kind)
      .def_readonly("segment", &PyViolation::segment)
      .def_property_readonly("where",
                             [](const PyViolation& v) { return py::make_tuple(v.where.x(), v.where.y(), v.where.z()); })
      .def_readonly("amount", &PyViolation::amount)
      .def("__repr__", [](const PyViolation& v) {
        return "<Violation " + v.kind + " on segment " + std::to_string(v.segment) + " by " + std::to_string(v.amount) +
               ">";
      });

  py::class_<PlanResult>(m, "PlanResult", "A planner's result, judged by the one validator.")
      .def_property_readonly("status", [](const PlanResult& r) { return std::string(to_string(r.status)); })
      .def_readonly("reason", &PlanResult::reason)
      .def_property_readonly("waypoints", [](const PlanResult& r) { return points_array(r.trajectory.points); })
      .def_property_readonly(
          "path", [](const PlanResult& r) { return points_array(r.path.densify(10.0)); },
          "the flyable path the verdict is about (fillets, pitch transitions), every 10 m")
      .def_property_readonly(
          "cost", [](const PlanResult& r) { return r.cost.total; }, "J (eq. 13)")
      .def_property_readonly("cost_terms", [](const PlanResult& r) { return cost_dict(r.cost); })
      .def_property_readonly("feasible", &PlanResult::feasible)
      .def_property_readonly("found", &PlanResult::found)
      .def_property_readonly("violations", [](const PlanResult& r) { return violations_of(r.verdict); })
      .def_property_readonly("min_clearance_m", [](const PlanResult& r) { return r.verdict.min_clearance_m; })
      .def_property_readonly("metrics", [](const PlanResult& r) { return json_to_python(to_json(r)); })
      .def("__repr__", [](const PlanResult& r) {
        return "<PlanResult " + std::string(to_string(r.status)) + (r.feasible() ? ", feasible" : ", INFEASIBLE") +
               ", J " + std::to_string(r.cost.total) + ">";
      });

  py::class_<CheckResult>(m, "CheckResult", "The validator's verdict on a list of points.")
      .def_property_readonly("feasible", [](const CheckResult& r) { return r.verdict.feasible(); })
      .def_property_readonly("violations", [](const CheckResult& r) { return violations_of(r.verdict); })
      .def_property_readonly("cost", [](const CheckResult& r) { return r.cost.total; })
      .def_property_readonly("cost_terms", [](const CheckResult& r) { return cost_dict(r.cost); })
      .def_property_readonly("length_m", [](const CheckResult& r) { return r.verdict.length_m; })
      .def_readonly("max_range_m", &CheckResult::max_range_m)
      .def_property_readonly("min_clearance_m", [](const CheckResult& r) { return r.verdict.min_clearance_m; })
      .def_property_readonly("metrics", [](const CheckResult& r) {
        nlohmann::json d = to_json(r.verdict, r.verdict.violations.size());
        d["cost"] = to_json(r.cost);
        return json_to_python(d);
      });

  py::class_<MissionRun>(m, "FlightResult", "A planned and flown mission (SPEC §8).")
      .def_property_readonly("reference", [](const MissionRun& r) { return r.global; })
      .def_property_readonly("flown", [](const MissionRun& r) { return r.flight.has_value(); })
      .def_property_readonly(
          "trajectory", [](const MissionRun& r) { return trajectory_array(r.flight ? r.flight->flown : Trajectory{}); })
      .def_property_readonly(
          "trajectory_columns",
          [](const MissionRun& r) { return trajectory_columns(r.flight ? r.flight->flown : Trajectory{}); })
      .def_property_readonly(
          "final_waypoints",
          [](const MissionRun& r) {
            return points_array(r.flight ? std::span<const Vec3>(r.flight->final_waypoints) : std::span<const Vec3>());
          })
      .def_property_readonly("status",
                             [](const MissionRun& r) {
                               return r.flight ? std::string(to_string(r.flight->status)) : std::string("not-flown");
                             })
      .def_property_readonly(
          "outcome",
          [](const MissionRun& r) {
            return r.flight ? std::string(to_string(classify_flight(*r.flight))) : std::string("not-flown");
          },
          "safe, unavoidable or unsafe (docs/safety.md), not-flown when no reference was found")
      .def_property_readonly("reason",
                             [](const MissionRun& r) { return r.flight ? r.flight->reason : r.global.reason; })
      .def_property_readonly("success", &MissionRun::success)
      .def_property_readonly("safe", [](const MissionRun& r) { return r.flight && r.flight->safe(); })
      .def_property_readonly(
          "feasible", [](const MissionRun& r) { return r.flight && r.flight->flown_verdict.feasible(); },
          "the flown track passes the validator")
      .def_property_readonly("violations",
                             [](const MissionRun& r) {
                               return r.flight ? violations_of(r.flight->flown_verdict) : std::vector<PyViolation>{};
                             })
      .def_property_readonly("cost", [](const MissionRun& r) { return r.flight ? r.flight->flown_cost.total : 0.0; })
      .def_readonly("seed", &MissionRun::seed)
      .def_property_readonly("metrics",
                             [](const MissionRun& r) {
                               return r.flight ? json_to_python(simulation_summary_json(*r.flight)) : py::dict();
                             })
      .def_property_readonly("events", [](const MissionRun& r) {
        return r.flight ? json_to_python(simulation_events_json(*r.flight)) : py::dict();
      });

  py::class_<Mission>(m, "Mission", "A scenario with the map, validator and cost it is planned and judged on.")
      .def(py::init([](const Scenario& s) { return Mission(s); }), py::arg("scenario"))
      .def(py::init([](const Scenario& s, bool check_endpoints) {
             Mission mission(s);
             if (check_endpoints) check_endpoints_over(mission);
             return mission;
           }),
           py::arg("scenario"), py::arg("check_endpoints"))
      .def_property_readonly("scenario", &Mission::scenario)
      .def_property_readonly("max_range_m", &Mission::max_range_m)
      .def(
          "plan",
          [](const Mission& self, const std::string& planner, double time_budget_s, std::size_t node_budget,
             const py::dict& parameters, const py::object& start, const py::object& goal) {
            PlanRequest request;
            request.planner = planner;
            if (!(time_budget_s > 0.0) || !std::isfinite(time_budget_s)) {
              throw InputError("", "time_budget_s", "must be a positive number of seconds");
            }
            if (node_budget == 0) throw InputError("", "node_budget", "must be positive");
            request.budgets.time_budget_s = time_budget_s;
            request.budgets.node_budget = node_budget;
            request.parameters = parameters_from(parameters);
            if (!start.is_none()) request.start = point_from(start, "start");
            if (!goal.is_none()) request.goal = point_from(goal, "goal");
            return python::interruptible_call([&](StopToken stop) {
              PlanRequest r = request;
              r.budgets.stop = stop;
              return self.plan(r);
            });
          },
          py::arg("planner"), py::arg("time_budget_s"), py::arg("node_budget"), py::arg("parameters"), py::arg("start"),
          py::arg("goal"))
      .def(
          "check",
          [](const Mission& self, const py::object& points, const std::string& model, const py::object& times,
             const py::object& followed_plan, bool with_events) {
            CheckRequest request;
            if (model == "flown")
              request.model = PathModel::Polyline;
            else if (model != "plan")
              throw InputError("", "model", "must be 'plan' or 'flown', got '" + model + "'");
            if (!times.is_none()) {
              const Array t = py::cast<Array>(times);
              request.times_s.assign(t.data(), t.data() + t.size());
            }
            if (!followed_plan.is_none()) request.followed_plan = points_from(followed_plan, "followed_plan");
            request.with_events = with_events;
            const std::vector<Vec3> p = points_from(points, "points");
            return python::interruptible_call([&](StopToken) { return self.check(p, request); });
          },
          py::arg("points"), py::arg("model"), py::arg("times"), py::arg("followed_plan"), py::arg("with_events"))
      .def(
          "fly",
          [](const Mission& self, const py::object& seed, const std::string& local, const std::string& global,
             double time_step_s, double local_budget_s, double decision_budget_s, double decision_time_s,
             double decision_fraction, const std::string& decision_clock, bool global_fallback,
             const py::object& reference) {
            MissionConfig config;
            config.global_planner = global;
            config.local_replanner = local;
            if (!seed.is_none()) config.seed = py::cast<std::uint64_t>(seed);
            if (!(time_step_s >= 0.01) || time_step_s > 10.0)
              throw InputError("", "time_step_s", "must be in [0.01, 10] seconds");
            if (!(local_budget_s > 0.0)) throw InputError("", "local_budget_s", "must be positive");
            if (!(decision_budget_s >= 0.0 && decision_budget_s <= 600.0)) {
              throw InputError("", "decision_budget_s", "must be in [0, 600] s (0: none)");
            }
            config.simulation.time_step_s = time_step_s;
            config.simulation.local_time_budget_s = local_budget_s;
            config.simulation.decision_budget_s = decision_budget_s;
            if (!(decision_time_s >= 0.0 && decision_time_s <= 600.0)) {
              throw InputError("", "decision_time_s", "must be in [0, 600] s");
            }
            if (!(decision_fraction >= 0.0 && decision_fraction <= 1.0)) {
              throw InputError("", "decision_fraction", "must be in [0, 1]");
            }
            const auto clock = decision_clock_named(decision_clock);
            if (!clock) {
              throw InputError("", "decision_clock", "must be simulated or measured, not '" + decision_clock + "'");
            }
            config.simulation.decision_time_cap_s = decision_time_s;
            config.simulation.decision_time_fraction = decision_fraction;
            config.simulation.decision_clock = *clock;
            config.global_fallback = global_fallback;
            std::optional<PlanResult> ref;
            if (!reference.is_none()) ref = py::cast<PlanResult>(reference);
            return naming_keywords({{"local_replanner", "local"}, {"planner", "global_planner"}}, [&] {
              return python::interruptible_call([&](StopToken stop) {
                MissionConfig c = config;
                c.stop = stop;
                return ref ? self.fly(*ref, c) : self.fly(c);
              });
            });
          },
          py::arg("seed"), py::arg("local"), py::arg("global_planner"), py::arg("time_step_s"),
          py::arg("local_budget_s"), py::arg("decision_budget_s"), py::arg("decision_time_s"),
          py::arg("decision_fraction"), py::arg("decision_clock"), py::arg("global_fallback"), py::arg("reference"))
      .def(
          "campaign",
          [](const Mission& self, std::size_t events, std::uint64_t seed, const py::object& local,
             const std::string& mix, std::size_t jobs) {
            CampaignOptions options;
            if (events == 0 || events > 100000) throw InputError("", "events", "must be in [1, 100000]");
            options.events = events;
            options.seed = seed;
            options.local_replanners = strings_from(local, "local");
            for (const std::string& name : options.local_replanners) {
              if (name == "none") throw InputError("", "local", "'none' never replans: a campaign compares replanners");
            }
            const auto named = campaign_mix_named(mix);
            if (!named) throw InputError("", "mix", "must be single, hold, way-back or wide, got '" + mix + "'");
            options.mix = *named;
            options.jobs = std::max<std::size_t>(1, jobs);
            const CampaignResult result = naming_keywords({{"local_replanner", "local"}}, [&] {
              return python::interruptible_call([&](StopToken stop) {
                CampaignOptions o = options;
                o.mission.stop = stop;
                return self.campaign(o);
              });
            });
            return campaign_dict(result);
          },
          py::arg("events"), py::arg("seed"), py::arg("local"), py::arg("mix"), py::arg("jobs"))
      .def(
          "export",
          [](const Mission& self, const py::object& waypoints, const std::string& format,
             const std::filesystem::path& out_dir) {
            Trajectory t;
            t.points = points_from(waypoints, "waypoints");
            return self.export_files(t, format, out_dir);
          },
          py::arg("waypoints"), py::arg("format"), py::arg("out_dir"))
      .def(
          "figures",
          [](const Mission& self, const py::object& result, const std::filesystem::path& out_dir,
             const py::object& formats) {
            const std::vector<std::string> f = strings_from(formats, "formats");
            if (py::isinstance<MissionRun>(result)) {
              const MissionRun run = py::cast<MissionRun>(result);
              return python::interruptible_call([&](StopToken) { return self.figures(run, out_dir, f); });
            }
            const PlanResult plan = py::cast<PlanResult>(result);
            return python::interruptible_call([&](StopToken) { return self.figures(plan, out_dir, f); });
          },
          py::arg("result"), py::arg("out_dir"), py::arg("formats"))
      .def("layer", &map_layer, py::arg("layer"))
      .def_property_readonly(
          "geotransform",
          [](const Mission& self) {
            const MapBounds& b = self.map().bounds();
            return py::make_tuple(b.x_min_m, b.y_min_m, self.map().resolution_m());
          },
          "(x_min, y_min, spacing) of layer()'s grid: node (j, i) is at (x_min + i spacing, y_min + j spacing)");
}
