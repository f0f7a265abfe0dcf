"""The run-directory contract: written atomically, read back, failed runs refused."""
import json

import pandas as pd
import pytest

from conftest import ROOT
from rundir.contract import (BASE_CONTACT_COLUMNS, PARTICLE_COLUMNS, RUN_JSON_FIELDS,
                             RunDirError, read_run, write_failed_run, write_run)
from scene.load import load_scene, scene_hash


@pytest.fixture
def scene():
    return load_scene(ROOT / "config/scenes/smoke_mono.yaml")


def tables():
    particles = pd.DataFrame({"id": [1, 2], "x_m": [0.0, 1e-3], "z_m": [7e-4, 7e-4],
                              "radius_m": [7e-4, 7e-4], "mass_kg": [1e-6, 1e-6],
                              "vx_m_s": [0.0, 0.0], "vz_m_s": [0.0, 0.0],
                              "omega_y_rad_s": [0.0, 0.0]})
    base = pd.DataFrame({"particle_id": [1, 2], "x_m": [0.0, 1e-3], "fn_N": [9.8e-6, 9.8e-6],
                         "ft_N": [0.0, 0.0], "radius_m": [7e-4, 7e-4]})
    return particles, base


def test_round_trip(scene, tmp_path):
    particles, base = tables()
    out = tmp_path / "run"
    write_run(out, {"engine": {"name": "test", "version": "0"}, "status": "ok", "seed": 1,
                    "dt_s": 1e-6, "steps": 1000, "simulated_time_s": 1e-3, "wall_time_s": 0.5},
              scene, particles, base)
    run = read_run(out)
    assert set(RUN_JSON_FIELDS) <= set(run["info"])
    assert run["info"]["scene_sha256"] == scene_hash(scene)
    assert run["info"]["ns_per_particle_step"] == pytest.approx(0.5e9 / (1000 * 2))
    assert list(run["particles"].columns) == list(PARTICLE_COLUMNS)
    assert list(run["base_contacts"].columns) == list(BASE_CONTACT_COLUMNS)
    assert run["scene"] == scene
    assert [p.name for p in tmp_path.iterdir()] == ["run"]     # no staging dir left behind


def test_missing_column_writes_nothing(scene, tmp_path):
    particles, base = tables()
    with pytest.raises(RunDirError, match="fn_N"):
        write_run(tmp_path / "run", {"status": "ok"}, scene, particles, base.drop(columns="fn_N"))
    assert list(tmp_path.iterdir()) == []


def test_failed_run_is_recorded_and_refused(scene, tmp_path):
    out = write_failed_run(tmp_path / "run", {"engine": {"name": "test"}, "seed": 1}, scene,
                           "blow-up at step 12", {"step": 12, "particle_ids": [3]})
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "failed" and info["diagnostics"]["step"] == 12
    with pytest.raises(RunDirError, match="blow-up at step 12"):
        read_run(out)


def test_write_csv_writes_pandas_bytes(tmp_path):
    """rundir.contract.write_csv's fast path writes what df.to_csv(index=False) writes: floats
    of every size and sign (-0.0, inf, 1e-300), integers, booleans; text and NaN go through
    pandas."""
    import numpy as np
    import pandas as pd
    from rundir.contract import write_csv
    rng = np.random.default_rng(7)
    plain = pd.DataFrame({"id": np.arange(50, dtype=np.int64),
                          "x_m": rng.normal(size=50) * 10.0 ** rng.integers(-300, 300, 50),
                          "flag": rng.random(50) > 0.5, "n": rng.integers(0, 9, 50).astype(np.uint32)})
    plain.loc[0, "x_m"], plain.loc[1, "x_m"], plain.loc[2, "x_m"] = -0.0, np.inf, 0.1 + 0.2
    mixed = pd.DataFrame({"name": ["a,b", 'say "x"', "c"], "v": [1.5, np.nan, 2.0]})
    nullable = pd.DataFrame({"n": pd.array([1, None, 3], dtype="Int64"), "v": [1.0, 2.0, 3.0]})
    for k, df in enumerate((plain, mixed, nullable, plain.iloc[:0])):
        write_csv(df, tmp_path / f"{k}.csv")
        assert (tmp_path / f"{k}.csv").read_text() == df.to_csv(index=False)
