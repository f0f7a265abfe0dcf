"""A fresh `python -m rundir.launch` of a pile by our engine loads only what the pile needs."""
import json
import os
import subprocess
import sys

# what a pile of ours never needs: tables are written without pandas, a valid scene is told
# without jsonschema (scene.schema_check), numba's BLAS probe and its compiler's registries
# stay unloaded (engine.numba_cache), and nothing of the analysis or the workflow
NOT_LOADED = ("pandas", "matplotlib", "scipy.linalg", "jsonschema", "snakemake", "postprocess",
              "numba.np.arraymath", "numba.np.npyimpl", "numba.typed.typeddict")

RUN_AS_MAIN = """
import atexit, gc, json, os, runpy, sys
sys.argv = ["rundir.launch", *sys.argv[1:]]
atexit.register(lambda: print(json.dumps({
    "modules": sorted(sys.modules), "gc_enabled": gc.isenabled(),
    "frozen": gc.get_freeze_count(), "blas_variable_left": "OPENBLAS_NUM_THREADS" in os.environ})))
runpy.run_module("rundir.launch", run_name="__main__")
"""


def test_a_fresh_pile_of_ours_loads_nothing_it_does_not_need(tmp_path):
    from engine.adapter import warm_up
    warm_up(1)          # the kernels compiled and cached (a compile loads numba's compiler)
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    proc = subprocess.run([sys.executable, "-c", RUN_AS_MAIN, "--engine", "ours", "--scene",
                           "config/scenes/fast_smoke.yaml", "--out", str(tmp_path / "run"),
                           "--quiet"], capture_output=True, text=True, timeout=600, env=env)
    assert proc.returncode == 0, proc.stderr
    # the exit handlers ran (exit_without_teardown): they printed the state at the end
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert (tmp_path / "run" / "run.json").is_file()
    loaded = [m for m in out["modules"]
              if any(m == name or m.startswith(name + ".") for name in NOT_LOADED)]
    assert loaded == []
    assert "numpy" in out["modules"] and "engine.team" in out["modules"]
    # the start-up ran without collections; the pile and the exit with them again, over the
    # objects made since (the start-up's are frozen)
    assert out["gc_enabled"] and out["frozen"] > 10000
    assert not out["blas_variable_left"]
