"""Ctrl-C during a long call: KeyboardInterrupt, promptly.

The interrupt is raised by a timer inside the child process (os.kill on itself), as a
terminal's Ctrl-C would be. How long the call takes to give up is printed, not asserted
against a speed: the bound asserted is only that it is far shorter than the call itself,
which is given a budget of minutes. Python calls write files only in export and figures,
through the library's temporary-file-and-rename writer (tests/io/atomic_file_test.cpp).
"""

import os
import subprocess
import sys
import textwrap

import pytest

CHILD = textwrap.dedent("""
    import os, signal, sys, threading, time
    import uavplan
    mission = uavplan.Mission("paper-mountain")
    def interrupt():
        time.sleep(0.5)
        global sent
        sent = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)
    sent = None
    threading.Thread(target=interrupt, daemon=True).start()
    started = time.monotonic()
    try:
        {call}
    except KeyboardInterrupt:
        print("interrupted after %.3f s" % (time.monotonic() - sent))
        sys.exit(0)
    print("finished in %.1f s without an interrupt" % (time.monotonic() - started))
    sys.exit(1)
""")

CALLS = {
    # Grid A* at 25 m cells on the 50 km x 30 km mountain: minutes of search.
    "plan": 'mission.plan("grid-astar", horizontal_cell_m=25, vertical_cell_m=25, time_budget_s=600)',
    "campaign": 'mission.campaign(events=200, seed=1, local="de")',
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_ctrl_c_stops_a_long_call_with_keyboard_interrupt(name):
    code = CHILD.format(call=CALLS[name])
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                            env=dict(os.environ))
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.startswith("interrupted after "), result.stdout
    seconds = float(result.stdout.split()[2])
    print(f"{name}: KeyboardInterrupt {seconds:.3f} s after SIGINT")
    assert seconds < 30.0  # a minutes-long call gave up: the stop reached it
