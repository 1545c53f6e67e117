#!/usr/bin/env python3
"""scripts/check_layering.py catches what it is for: on a copy of the source tree it
passes, and each planted violation fails it, naming the file and line.

  check_layering_test.py SOURCE_DIR BUILD/uavplan_layering.txt
"""
import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = pathlib.Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else None
TABLE = pathlib.Path(sys.argv[2]).resolve() if len(sys.argv) > 2 else None
CHECKER = pathlib.Path(__file__).resolve().parent.parent.parent / "scripts" / "check_layering.py"


def run_checker(root, table):
    return subprocess.run([sys.executable, str(CHECKER), "--table", str(table), "--root", str(root)],
                          capture_output=True, text=True)


class CheckLayering(unittest.TestCase):
    def setUp(self):
        self.scratch = pathlib.Path(tempfile.mkdtemp(prefix="uavplan_layering_"))
        self.root = self.scratch / "tree"
        for part in ("include", "src"):
            shutil.copytree(SOURCE / part, self.root / part)
        self.table = self.scratch / "uavplan_layering.txt"
        shutil.copy(TABLE, self.table)

    def tearDown(self):
        shutil.rmtree(self.scratch)

    def plant(self, rel, line, at=None):
        """Inserts line into the file (before line `at`, 1-based; default: at the end); returns its number."""
        path = self.root / rel
        lines = path.read_text().splitlines() if path.exists() else []
        path.parent.mkdir(parents=True, exist_ok=True)
        n = len(lines) + 1 if at is None else at
        lines.insert(n - 1, line)
        path.write_text("\n".join(lines) + "\n")
        return n

    def assert_fails_naming(self, *needles):
        r = run_checker(self.root, self.table)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        for needle in needles:
            self.assertIn(needle, r.stdout)
        # One violation planted, one reported.
        self.assertEqual(len(r.stdout.strip().splitlines()), 1, r.stdout)

    def test_the_copy_passes(self):
        r = run_checker(self.root, self.table)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("every include within their declared dependencies", r.stdout)

    def test_a_source_including_a_component_above_it_fails(self):
        n = self.plant("src/map/polygon.cpp", '#include "uavplan/sim/flight_simulator.hpp"', at=3)
        self.assert_fails_naming(f"src/map/polygon.cpp:{n}:", "'map' includes 'sim'")

    def test_a_header_including_a_component_above_it_fails(self):
        n = self.plant("include/uavplan/core/vec.hpp", "#include <uavplan/planners/global_planner.hpp>")
        self.assert_fails_naming(f"include/uavplan/core/vec.hpp:{n}:", "'core' includes 'planners'")

    def test_the_old_map_path_cycle_fails(self):
        n = self.plant("include/uavplan/path/path_piece.hpp", '#include "uavplan/map/map_query.hpp"', at=4)
        self.assert_fails_naming(f"include/uavplan/path/path_piece.hpp:{n}:", "'path' includes 'map'")

    def test_a_public_header_using_a_private_dependency_fails(self):
        # geo's sources use scenario; its public headers may not (consumers of geo do not get it).
        n = self.plant("include/uavplan/geo/airspace_file.hpp", '#include "uavplan/scenario/scenario.hpp"')
        self.assert_fails_naming(f"include/uavplan/geo/airspace_file.hpp:{n}:", "uses only PRIVATE")

    def test_a_private_dependency_in_a_source_passes(self):
        self.plant("src/geo/airspace_file.cpp", '#include "uavplan/scenario/scenario.hpp"')
        self.assertEqual(run_checker(self.root, self.table).returncode, 0)

    def test_a_folder_that_is_no_component_fails(self):
        self.plant("src/io/reader.cpp", '#include "uavplan/core/vec.hpp"')
        self.assert_fails_naming("src/io", "'io' is no component")

    def test_an_include_of_no_component_fails(self):
        n = self.plant("src/core/trajectory.cpp", '#include "uavplan/io/scenario_loader.hpp"')
        self.assert_fails_naming(f"src/core/trajectory.cpp:{n}:", "'io' is no component")

    def test_a_cycle_in_the_table_fails(self):
        lines = self.table.read_text().splitlines()
        self.table.write_text("\n".join("core:sim:" if line.startswith("core:") else line for line in lines) + "\n")
        self.assert_fails_naming("cycle", "core -> sim")


if __name__ == "__main__":
    if SOURCE is None or TABLE is None:
        sys.exit(__doc__)
    unittest.main(argv=sys.argv[:1])
