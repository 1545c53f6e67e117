"""uavplan: UAV 3D trajectory planning over terrain, buildings and threats.

The improved sparse A* plans a global reference trajectory, the simulator flies it, and
differential evolution repairs it locally when a pop-up threat appears. Every trajectory
is judged by one validator (the paper's constraints and the flyable-path model).

    import uavplan
    mission = uavplan.Mission(uavplan.load_scenario())      # the paper's mountain scene
    plan = mission.plan()                                    # improved sparse A*
    plan.waypoints, plan.cost, plan.feasible, plan.violations
    flight = mission.fly(seed=1, local="de")
    flight.trajectory[:, flight.trajectory_columns.index("t")]

See docs/python.md for the tutorial.
"""

from __future__ import annotations

import os
from typing import Iterable, Optional, Sequence, Tuple, Union

import numpy as np

from . import _uavplan
from ._errors import InputError
from ._scenario_dict import emit_value as _emit_value, scenario_yaml

__all__ = [
    "InputError", "Scenario", "Mission", "PlanResult", "CheckResult", "FlightResult", "Violation",
    "load_scenario", "builtin_scenes", "planners", "local_replanners",
]

Scenario = _uavplan.Scenario
PlanResult = _uavplan.PlanResult
CheckResult = _uavplan.CheckResult
FlightResult = _uavplan.FlightResult
Violation = _uavplan.Violation

ScenarioSource = Union[None, str, "os.PathLike[str]", dict, Scenario]
#: A 2D array (rows along y, columns along x) with its geotransform (x_min, y_min, spacing),
#: metres in the local frame: node (j, i) is at (x_min + i * spacing, y_min + j * spacing).
GridLayer = Tuple[np.ndarray, Tuple[float, float, float]]


def builtin_scenes() -> list:
    """Names of the scenes compiled into the package ("paper-mountain", "paper-urban")."""
    return list(_uavplan.builtin_names())


def planners() -> list:
    """Names of the global planners ``Mission.plan`` accepts."""
    return list(_uavplan.planner_names())


def local_replanners() -> list:
    """Names of the local replanners ``Mission.fly`` accepts ("none" never replans)."""
    return list(_uavplan.local_replanner_names())


def load_scenario(source: ScenarioSource = None, *, base_dir: Optional[str] = None,
                  overrides: Optional[dict] = None) -> Scenario:
    """A scenario from a file path, YAML text, a dict, or a built-in scene's name.

    ``None`` is the built-in paper mountain. A string is a file when such a file exists,
    a built-in scene when it is one's name, and YAML text when it holds a newline or a
    colon. Relative file names inside YAML text or a dict (an elevation raster, airspace
    files) start at ``base_dir`` (default: the current directory; a file's own directory
    for a file). ``overrides`` sets fields by their dotted paths before the scenario is
    read, for sweeps: ``{"cost.w_exposure": 5, "map.peaks[0].height_m": 2500}``. Every
    problem raises InputError naming the file, the field and the reason.
    """
    if isinstance(source, Scenario):
        if overrides:
            raise InputError(source.source, "overrides", "apply overrides to a scenario's source, not to a loaded one")
        return source
    base = os.fspath(base_dir) if base_dir is not None else os.getcwd()
    if source is None:
        text, name = _uavplan.builtin_text("paper-mountain"), "<built-in paper-mountain>"
    elif isinstance(source, dict):
        text, name = scenario_yaml(source), "<dict>"
    elif isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        if isinstance(source, os.PathLike) or os.path.isfile(path):
            if not overrides:
                return _uavplan.load_file(path)
            try:
                with open(path, encoding="utf-8") as f:
                    text = f.read()
            except (OSError, UnicodeDecodeError) as e:
                raise InputError(path, "", f"cannot read scenario file: {e}") from None
            name, base = path, os.path.dirname(os.path.abspath(path))
        elif path in _uavplan.builtin_names():
            text, name = _uavplan.builtin_text(path), f"<built-in {path}>"
        elif "\n" in path or ":" in path:
            text, name = path, "<text>"
        else:
            return _uavplan.load_file(path)  # the loader's message names the missing file
    else:
        raise InputError("", "source", f"a scenario is a path, YAML text, a dict or None, got {type(source).__name__}")
    if overrides:
        if not isinstance(overrides, dict):
            raise InputError(name, "overrides", "must be a dict of dotted field paths to values")
        pairs = []
        for key, value in overrides.items():
            if not isinstance(key, str):
                raise InputError(name, "overrides", f"has a key of type {type(key).__name__}; keys are field paths")
            pairs.append((key, _emit_value(value, key)))
        text = _uavplan.with_overrides(text, name, pairs)
    return _uavplan.load_text(text, name, base)


def _grid_argument(value, source: str, field: str, values_name: str):
    """``(values, (x_min, y_min, spacing))`` unpacked, or InputError naming ``field``."""
    try:
        values, (x_min, y_min, spacing) = value
        x_min, y_min, spacing = float(x_min), float(y_min), float(spacing)
    except (TypeError, ValueError):
        raise InputError(source, field, f"must be ({values_name}, (x_min, y_min, spacing))") from None
    return values, (x_min, y_min, spacing)


class Mission:
    """A scenario with the map, validator and cost it is planned and judged on.

    Building it builds the planning map once; plan, check, fly, campaign, export and
    figures all use that map. Long calls release the GIL and stop on Ctrl-C
    (KeyboardInterrupt) within a second.
    """

    def __init__(self, scenario: ScenarioSource = None, *, terrain: Optional[GridLayer] = None,
                 threat_grid: Optional[GridLayer] = None) -> None:
        """``scenario``: anything load_scenario takes. ``terrain``: optionally
        ``(heights, (x_min, y_min, spacing))``, a 2D numpy array of ground heights
        (rows along y, columns along x) that replaces the scenario's ground; the map's
        extent becomes the grid's and the start and goal are checked over it.
        ``threat_grid``: optionally ``(probabilities, (x_min, y_min, spacing))``, a 2D
        array of threat probabilities in [0, 1] on the same kind of grid, bilinear
        between its nodes and 0 outside them, combined with the scenario's threats as
        1 - (1 - p_grid) * prod(1 - p_k): it adds to the cost's exposure, never to the
        obstacles."""
        base = load_scenario(scenario)
        if terrain is not None:
            heights, (x_min, y_min, spacing) = _grid_argument(terrain, "<terrain array>", "terrain", "heights")
            base = base.with_terrain(heights, x_min, y_min, spacing)
        if threat_grid is not None:
            probabilities, (x_min, y_min, spacing) = _grid_argument(threat_grid, "<threat grid array>", "threat_grid",
                                                                    "probabilities")
            base = base.with_threat_grid(probabilities, x_min, y_min, spacing)
        self._core = _uavplan.Mission(base, True) if terrain is not None else _uavplan.Mission(base)

    @property
    def scenario(self) -> Scenario:
        """The scenario as loaded."""
        return self._core.scenario

    @property
    def max_range_m(self) -> float:
        """l_max of the start-goal query (eq. 4), metres."""
        return self._core.max_range_m

    def plan(self, planner: str = "improved-sparse-astar", *, time_budget_s: float = 30.0,
             node_budget: int = 20_000_000, start: Optional[Sequence[float]] = None,
             goal: Optional[Sequence[float]] = None, **parameters) -> PlanResult:
        """Plans a global trajectory with a planner by name (``uavplan.planners()``).

        Keyword parameters override the planner's defaults by the names its
        ``metrics["planner"]`` parameters list (``heading_branches=9``,
        ``shortcut=True``, ...). ``start``/``goal`` plan another query on the same map.
        The result is the validator's: check ``.feasible`` and ``.violations``.
        """
        return self._core.plan(planner, float(time_budget_s), int(node_budget), dict(parameters),
                               None if start is None else np.asarray(start, dtype=float),
                               None if goal is None else np.asarray(goal, dtype=float))

    def check(self, points, *, model: str = "plan", times=None, followed_plan=None,
              with_events: bool = False) -> CheckResult:
        """Judges any (n, 3) array of points with the one validator.

        ``model="plan"``: waypoints, certified as the flyable path along them.
        ``model="flown"``: samples of a flown track with the bare limits; with ``times``
        (seconds per sample) speed and turn rates are checked too, with
        ``followed_plan`` the distance from the plan it followed.
        """
        return self._core.check(np.asarray(points, dtype=float), model,
                                None if times is None else np.asarray(times, dtype=float),
                                None if followed_plan is None else np.asarray(followed_plan, dtype=float),
                                bool(with_events))

    def fly(self, seed: Optional[int] = None, local: str = "de", *,
            global_planner: str = "improved-sparse-astar", reference: Optional[PlanResult] = None,
            time_step_s: float = 0.5, local_budget_s: float = 1.0, decision_budget_s: float = 0.0,
            decision_time_s: float = 1.0, decision_fraction: float = 0.1, decision_clock: str = "simulated",
            global_fallback: bool = True) -> FlightResult:
        """Plans the reference (or flies ``reference``) and flies it with the scenario's
        pop-up events, replanning locally with ``local`` (``uavplan.local_replanners()``).
        The same seed flies the same track, as ``uavplan run --seed`` does. A replan
        decision is given min(``decision_time_s``, ``decision_fraction`` x the time to
        contact) of simulated time, flown on the plan first (``decision_clock="measured"``
        makes it the wall-clock deadline too: not reproducible)."""
        return self._core.fly(seed, local, global_planner, float(time_step_s), float(local_budget_s),
                              float(decision_budget_s), float(decision_time_s), float(decision_fraction),
                              str(decision_clock), bool(global_fallback), reference)

    def campaign(self, events: int = 20, seed: int = 1, local: Union[str, Iterable[str]] = ("de", "sparse-astar"),
                 *, mix: str = "single", jobs: int = 1) -> dict:
        """Random pop-up events along the reference, each flown with each local replanner
        (``uavplan campaign``). Returns a dict with every flight's outcome."""
        return self._core.campaign(int(events), int(seed), local if isinstance(local, str) else list(local),
                                   mix, int(jobs))

    def export(self, waypoints, out_dir: str, format: str = "all") -> list:
        """Mission files (qgc-plan, wpl, kml, geojson, csv or all) for these waypoints
        (a result's ``.waypoints`` or ``.final_waypoints``). Returns the paths written."""
        if isinstance(waypoints, PlanResult):
            waypoints = waypoints.waypoints
        elif isinstance(waypoints, FlightResult):
            waypoints = waypoints.final_waypoints
        return [str(p) for p in self._core.export(np.asarray(waypoints, dtype=float), format, os.fspath(out_dir))]

    def figures(self, result: Union[PlanResult, FlightResult], out_dir: str,
                formats: Union[str, Iterable[str]] = "png") -> list:
        """The perspective, top and profile figures of a plan or flight. Returns the paths."""
        fmts = [formats] if isinstance(formats, str) else list(formats)
        return [str(p) for p in self._core.figures(result, os.fspath(out_dir), fmts)]

    def layer(self, name: str = "ground") -> np.ndarray:
        """A layer of the planning map at its grid's nodes, (rows along y, columns along
        x): "ground", "obstacles" (terrain and buildings), "floor" (what clearance is
        measured from, within the lateral margin), "threat" (eq. 11's threat heights) or
        "threat_probability" (the combined probability the cost integrates, a threat grid's
        included).
        Node (j, i) is at ``geotransform``'s (x_min + i * spacing, y_min + j * spacing)."""
        return self._core.layer(name)

    @property
    def geotransform(self) -> tuple:
        """(x_min, y_min, spacing) of ``layer()``'s grid, metres in the local frame."""
        return self._core.geotransform

    def __repr__(self) -> str:
        return f"<uavplan.Mission '{self.scenario.name}'>"
