import os
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# What a user's studies leave in the tree; tests write only into temporary directories, and
# the session fails when any of these changed while it ran.
USER_OUTPUT_DIRS = ("runs", "results", "logs", ".snakemake")


def user_outputs_state():
    """{path: (size, mtime_ns)} of every file under USER_OUTPUT_DIRS (plus the folders)."""
    state = {}
    for top in USER_OUTPUT_DIRS:
        for dirpath, dirnames, filenames in os.walk(ROOT / top):
            for name in [""] + filenames:
                p = Path(dirpath) / name
                try:
                    st = p.stat()
                except OSError:
                    continue
                state[str(p.relative_to(ROOT))] = (st.st_size if name else -1, st.st_mtime_ns)
    return state


def pytest_sessionstart(session):
    session.config._user_outputs_before = user_outputs_state()


def pytest_sessionfinish(session, exitstatus):
    before = getattr(session.config, "_user_outputs_before", None)
    if before is None:
        return
    after = user_outputs_state()
    changed = sorted(p for p in set(before) | set(after) if before.get(p) != after.get(p))
    if changed:
        tr = session.config.pluginmanager.get_plugin("terminalreporter")
        msg = (f"the tests changed {len(changed)} paths under {', '.join(USER_OUTPUT_DIRS)} of "
               f"the project (tests must write only into temporary directories): "
               f"{', '.join(changed[:10])}")
        if tr is not None:
            tr.write_line(f"FAILED: {msg}", red=True)
        else:
            print(msg, file=sys.stderr)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def require_binary(name):
    """An external engine a test needs: under CI (CI set) its absence fails the test, elsewhere
    it skips it."""
    path = shutil.which(name)
    if path is None:
        msg = f"{name} is not installed (the README's setup command installs it)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    return path


# A funnel that clogs (scene.protocol.funnel_clogged), for every engine on crosscheck_mono: an
# outlet narrower than a particle and a funnel rising at 0.05 m/s, so the 30 particles ride up
# with it (never at rest) and the count in the funnel never changes from the first check on.
CLOGGING_FUNNEL = {"particles.count": 30, "geometry.funnel_outlet_width_m": 1.0e-3,
                   "construction.funnel_rise_speed_m_s": 0.05,
                   "end.min_time_s": 0.1, "end.max_time_s": 1.0}


def clog_step(scene):
    """The step at which a run of CLOGGING_FUNNEL must end "clogged": the first check at least
    clog_window_steps (5 diameters of rise: 0.14 s) after the first check at min_time.  Checks
    at round(min_time/dt) + k round(check_interval/dt) in every engine (scene.protocol)."""
    from scene.protocol import clog_window_steps
    dt, end = scene["numerics"]["dt_s"], scene["end"]
    n_min, n_check = round(end["min_time_s"] / dt), round(end["check_interval_s"] / dt)
    check_steps = lambda k: n_min + k * n_check                          # noqa: E731
    window = clog_window_steps(scene)
    assert window == round(5 * 1.4e-3 / 0.05 / dt)
    k = 0
    while check_steps(k) - check_steps(0) < window:
        k += 1
    return check_steps(k)


def failed_run_info(engine, scene, out, match):
    """Run a scene that must fail on an engine; its run.json (the failure's reason matched)."""
    from rundir.contract import EngineFailure, read_run_info
    from rundir.launch import launch
    with pytest.raises(EngineFailure, match=match):
        launch(engine, scene, out, quiet=True)
    return read_run_info(out)
