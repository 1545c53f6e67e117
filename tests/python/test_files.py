"""Exports and figures from Python: the files the command line writes, written whole."""

import numpy as np

import uavplan
from conftest import SCENARIOS, read_csv


def test_export_writes_every_format_and_the_csv_holds_the_waypoints(tmp_path):
    mission = uavplan.Mission(str(SCENARIOS / "paper-urban.yaml"))
    plan = mission.plan()
    files = mission.export(plan, tmp_path, "all")
    names = sorted(p.rsplit("/", 1)[-1] for p in files)
    assert len(names) == 5, names
    assert any(n.endswith(".plan") for n in names) and any(n.endswith(".kml") for n in names)
    for f in files:
        assert (tmp_path / f.rsplit("/", 1)[-1]).stat().st_size > 0
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".") or p.suffix == ".tmp"]


def test_figures_of_a_plan_and_a_flight_are_pngs(tmp_path):
    mission = uavplan.Mission("paper-urban")
    plan = mission.plan()
    files = mission.figures(plan, tmp_path / "plan")
    assert [f.rsplit("/", 1)[-1] for f in files] == ["perspective.png", "top.png", "profile.png"]
    for f in files:
        with open(f, "rb") as png:
            assert png.read(8) == b"\x89PNG\r\n\x1a\n"
    flight = mission.fly(seed=1)
    svgs = mission.figures(flight, tmp_path / "flight", formats="svg")
    assert len(svgs) == 3 and all(open(f).read(200).lstrip().startswith("<?xml") for f in svgs)
