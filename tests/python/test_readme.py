"""The README's Python tour runs as written: its >>> lines are a doctest."""

import doctest

from conftest import SOURCE_DIR


def test_the_readmes_python_tour_runs_as_written():
    result = doctest.testfile(str(SOURCE_DIR / "README.md"), module_relative=False,
                              optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 6, "the README's tour lost its examples"
    assert result.failed == 0
