"""Threaded stepping (numerics.threads, engine.team): reruns at a fixed thread count are
bit-identical, two threads agree with the serial kernels to round-off, momentum is conserved,
failures are found as serially, bad input is refused before any work."""
import math

import numpy as np
import pytest

from engine import kernels as K
from engine.api import InputError, run_particles
from engine.system import ContactLaw, System, WallSchedule, resolved_threads
from geometry.pile import Segment
from scene.load import SceneError, load_scene

# the paper's law (smoke_mono.yaml) and its grain, as the implicit dashpot's tests use them;
# with rolling friction so that the rolling pass runs too
from test_engine_implicit import G, MASS_KG, PAPER, RADIUS_M  # noqa: E402

ROLLING = {k: dict(v, rolling_friction=0.1) for k, v in PAPER.items()}
EXPLICIT_DT_S = 1.0e-6
IMPLICIT_DT_S = 2.0e-5
KEYS = ("x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s", "wall_fn_N", "wall_force_N")


def heap_block(n=180, seed=5):
    """n particles on a jittered, slightly overlapping lattice on a base between two walls,
    with random velocities: contacts open and close, stick and slide from the first step."""
    rng = np.random.default_rng(seed)
    cols = 15
    s = 1.998 * RADIUS_M
    k = np.arange(n)
    x = (k % cols - (cols - 1) / 2) * s + rng.uniform(-0.005, 0.005, n) * RADIUS_M
    z = RADIUS_M + (k // cols) * s
    half = (cols / 2 + 1) * s
    walls = [Segment("base", -half, 0.0, half, 0.0, (0.0, 1.0), False),
             Segment("left", -half, 0.0, -half, 0.05, (1.0, 0.0), False),
             Segment("right", half, 0.0, half, 0.05, (-1.0, 0.0), False)]
    p = dict(x_m=x, z_m=z, vx_m_s=rng.uniform(-0.05, 0.05, n),
             vz_m_s=rng.uniform(-0.05, 0.05, n),
             omega_y_rad_s=np.zeros(n), radius_m=np.full(n, RADIUS_M),
             mass_kg=np.full(n, MASS_KG))
    return p, walls


def run_block(threads, dashpot, contact=ROLLING, steps=300):
    p, walls = heap_block()
    dt = EXPLICIT_DT_S if dashpot == "explicit" else IMPLICIT_DT_S
    return run_particles(p, walls, contact, "sphere", G, dt, steps * dt, 50 * dt,
                         clip_attractive_normal=False, dashpot=dashpot, threads=threads)


@pytest.mark.parametrize("dashpot", ["explicit", "implicit", "implicit_onset"])
def test_reruns_at_two_threads_are_bit_identical(dashpot):
    a = run_block(2, dashpot)
    b = run_block(2, dashpot)
    for key in KEYS:
        assert np.array_equal(a[key], b[key]), key


def system(threads, dashpot, contact=ROLLING, dt=EXPLICIT_DT_S, sweeps=1):
    p, walls = heap_block()
    pp, pw = (ContactLaw.from_scene(contact[k]) for k in ("particle_particle", "particle_wall"))
    return System(p["x_m"], p["z_m"], p["vx_m_s"], p["vz_m_s"], p["omega_y_rad_s"],
                  p["radius_m"], p["mass_kg"], np.arange(1, len(p["x_m"]) + 1), 0.4, walls,
                  WallSchedule.static(len(walls)), pp, pw, False, (0.0, -G), dt,
                  dashpot=dashpot, dashpot_sweeps=sweeps, threads=threads)


# The block is chaotic: a change of one velocity by 2e-16 (relative) grows to 1e-13 in 0.2 ms
# and 1e-10 in 1 ms (measured, either dashpot, dt 1e-6 to 2e-5 s); so the schemes are compared
# over 0.3 ms (300 steps of 1e-6 s), where the two thread counts were measured 1e-16..4e-14
# apart in force (of the largest force) and 1e-15..3e-14 in position and velocity.  The
# implicit dashpot's team sweep visits the contacts in another order than the serial sweep
# (engine/team.py), so it is compared where that order cannot matter: sweeps converged.
@pytest.mark.parametrize("dashpot", ["explicit", "implicit", "implicit_onset"])
def test_two_threads_agree_with_the_serial_kernels_to_round_off(dashpot):
    sweeps = 1 if dashpot == "explicit" else 40
    one, two = system(1, dashpot, sweeps=sweeps), system(2, dashpot, sweeps=sweeps)
    # the onset scheme's branches (a contact opening or closing within the step, or not) make
    # the block more sensitive still: 6e-16 apart after 1 step, 3e-13 after 100, 1e-11 after
    # 300 (measured, velocities): compared over 100 steps
    calls = 1 if dashpot == "implicit_onset" else 3
    for s in (one, two):
        for _ in range(calls):
            s.advance(100)
    assert two.threads == 2 and one.threads == 1
    assert np.count_nonzero(one.F[:, K.TY]) > 0.5 * one.n         # touching, sticking, rolling
    scale = np.abs(one.F[:, :3]).max()
    assert np.abs(two.F[:, :3] - one.F[:, :3]).max() < 1e-11 * scale
    for col in (K.X, K.Z, K.VX, K.VZ, K.W):
        assert np.abs(two.P[:, col] - one.P[:, col]).max() < 1e-11 * np.abs(one.P[:, col]).max()
    assert np.array_equal(one.pair_i[:one.n_pairs], two.pair_i[:two.n_pairs])
    h = slice(0, one.n_pairs)
    assert np.abs(two.pair_h[h] - one.pair_h[h]).max() <= 1e-11 * np.abs(one.pair_h[h]).max()
    assert one.stats[1] == pytest.approx(two.stats[1], rel=1e-11, abs=1e-30)


def test_one_team_sweep_is_as_close_to_the_implicit_solution_as_one_serial_sweep():
    """With one sweep per step (the default), the team's contact order changes the step by
    less than what one sweep leaves of the backward-Euler solution (40 sweeps) in either
    order: a different Gauss-Seidel order, not a different scheme."""
    def one_step(threads, sweeps):
        s = system(threads, "implicit", dt=IMPLICIT_DT_S, sweeps=sweeps)
        s.advance(1)
        return s.P[:, [K.VX, K.VZ]].copy()
    exact = one_step(1, 40)
    assert np.abs(one_step(2, 40) - exact).max() < 1e-9 * np.abs(exact).max()
    serial, team = one_step(1, 1), one_step(2, 1)
    apart = np.abs(team - serial).max()
    assert 0 < apart < max(np.abs(serial - exact).max(), np.abs(team - exact).max())


@pytest.mark.parametrize("dashpot", ["explicit", "implicit", "implicit_onset"])
def test_free_cluster_conserves_momentum_at_two_threads(dashpot):
    rng = np.random.default_rng(3)
    n, cols = 24, 6
    s = 2 * RADIUS_M * 0.9995
    row = np.arange(n) // cols
    p = dict(x_m=(np.arange(n) % cols) * s + 0.5 * s * (row % 2),
             z_m=RADIUS_M + row * s * math.sqrt(3) / 2, vx_m_s=rng.uniform(-0.05, 0.05, n),
             vz_m_s=rng.uniform(-0.05, 0.05, n), omega_y_rad_s=np.zeros(n),
             radius_m=np.full(n, RADIUS_M), mass_kg=np.full(n, MASS_KG))
    dt = EXPLICIT_DT_S if dashpot == "explicit" else IMPLICIT_DT_S
    out = run_particles(p, [], PAPER, "sphere", (0.0, 0.0), dt, 200 * dt, 20 * dt,
                        clip_attractive_normal=False, dashpot=dashpot, threads=2)
    scale = MASS_KG * np.sum(np.hypot(p["vx_m_s"], p["vz_m_s"]))
    for key in ("vx_m_s", "vz_m_s"):
        drift = np.abs(MASS_KG * (out[key].sum(axis=1) - p[key].sum()))
        assert drift.max() < 1e-13 * scale, key
    ke = 0.5 * MASS_KG * (out["vx_m_s"] ** 2 + out["vz_m_s"] ** 2).sum(axis=1)
    assert ke[-1] < 0.9 * ke[0]                            # contacts were active


def test_an_overlap_blow_up_names_the_same_particles_as_serially():
    """Two particles fired into each other: the threaded pass finds the failing pair the serial
    one finds (the deepest), at the same step."""
    law = dict(kn_N_m=1.0, kt_N_m=0.5, cn_kg_s=0.0, ct_kg_s=0.0, friction=0.5)
    contact = {"particle_particle": law, "particle_wall": law}
    n = 8
    x = np.arange(n) * 3.0 * RADIUS_M
    vx = np.zeros(n)
    vx[4], vx[5] = 30.0, -30.0                 # the pair (5, 6) meets head on
    p = dict(x_m=x, z_m=np.full(n, 0.01), vx_m_s=vx, vz_m_s=np.zeros(n),
             omega_y_rad_s=np.zeros(n), radius_m=np.full(n, RADIUS_M),
             mass_kg=np.full(n, MASS_KG))
    found = []
    for threads in (1, 2, 3):
        with pytest.raises(Exception) as info:
            run_particles(p, [], contact, "sphere", 0.0, 1e-6, 1e-4, 1e-4, threads=threads)
        d = info.value.diagnostics
        found.append((d["kind"], sorted(d["particle_ids"]), d["step"]))
    assert found[0][0] == "overlap" and found[0][1] == [5, 6]
    assert found[1] == found[0] and found[2] == found[0]


def test_the_scene_sets_the_thread_count():
    from engine import adapter
    scene = load_scene("config/scenes/smoke_mono.yaml", {"numerics.threads": 2})
    assert adapter.build_system(scene).threads == 2
    scene = load_scene("config/scenes/smoke_mono.yaml")          # absent: serial
    assert adapter.build_system(scene).threads == 1
    scene = load_scene("config/scenes/smoke_mono.yaml", {"numerics.threads": 0})
    assert adapter.build_system(scene).threads == resolved_threads(0)


@pytest.mark.parametrize("bad", [-1, 1.5, "two", True])
def test_bad_thread_count_is_a_one_line_scene_error(bad):
    with pytest.raises(SceneError, match="numerics.threads") as info:
        load_scene("config/scenes/smoke_mono.yaml", {"numerics.threads": bad})
    assert "\n" not in str(info.value)


def test_bad_thread_count_is_refused_by_the_api():
    p, walls = heap_block(4)
    for bad in (-1, 2.0, "2", None):
        with pytest.raises(InputError, match="threads"):
            run_particles(p, walls, PAPER, "sphere", G, 1e-6, 1e-5, 1e-5, threads=bad)


def test_zero_threads_means_the_cores_the_process_may_use():
    import os
    assert resolved_threads(0) == len(os.sched_getaffinity(0))
    assert resolved_threads(3) == 3
    with pytest.raises(ValueError):
        resolved_threads(-2)


def test_a_member_that_raises_stops_the_team_instead_of_hanging_it(monkeypatch):
    """Member 1 fails in Python before its first barrier: member 0, spinning there, sees the
    abort flag and leaves; the call raises the member's error."""
    from engine import team
    real = team.member_advance

    def member_1_fails(tid, *args):
        if tid == 1:
            raise MemoryError("member 1 could not start")
        return real(tid, *args)
    monkeypatch.setattr(team, "member_advance", member_1_fails)
    s = system(2, "implicit", dt=IMPLICIT_DT_S)
    with pytest.raises(MemoryError, match="member 1"):
        s.advance(10)


def team_threads():
    import threading
    return [t for t in threading.enumerate() if t.name.startswith("stressdip-team-")]


def test_a_system_keeps_one_team_for_all_its_calls_and_stops_it_when_collected():
    """The helpers start at the first step and serve every later call (a team per call cost
    about 1 ms a call); the same bits as a team started for each call; a collected System's
    helpers stop, and a deep copy makes a team of its own."""
    import copy
    import gc

    from engine import team
    gc.collect()                                    # earlier tests' systems
    before = len(team_threads())
    kept = system(2, "implicit", dt=IMPLICIT_DT_S)
    fresh = system(2, "implicit", dt=IMPLICIT_DT_S)
    first = None
    for _ in range(4):
        kept.advance(25)
        first = first or kept._team
        assert kept._team is first
        args = (25, fresh.step, fresh.dt, fresh.gx, fresh.gz, fresh.P, fresh.F, fresh.REF,
                fresh.lift_ref, fresh.skin, fresh.r_max, fresh.pair_i, fresh.pair_j,
                fresh.pair_h, fresh.n_pairs, fresh.touch_k, fresh.touch_inv, fresh.wall_mask,
                fresh.cand, fresh.n_cand, fresh.wall_touch, fresh.wall_geom, fresh.wall_h,
                fresh.wall_f, fresh.walls0, fresh.wall_moves, fresh.wall_off,
                fresh.schedule.gate_open_s, fresh.schedule.rise_m_s, fresh.walls_now,
                fresh.law_pp, fresh.law_pw, fresh.max_overlap_fraction, fresh.dashpot_sweeps,
                fresh.fail, fresh.stats)
        out = team.advance_team(2, *args)           # no team given: one for this call
        (done, fresh.pair_i, fresh.pair_j, fresh.pair_h, fresh.n_pairs, fresh.touch_k,
         fresh.touch_inv, fresh.cand, fresh.n_cand, fresh.wall_touch, fresh.wall_geom,
         fresh.lift_ref) = out
        fresh.step += done
    assert np.array_equal(kept.P, fresh.P) and np.array_equal(kept.F, fresh.F)
    assert len(team_threads()) == before + 1        # kept's helper; the per-call ones stopped
    twin = copy.deepcopy(kept)
    assert twin._team is None
    twin.advance(25)
    kept.advance(25)
    assert twin._team is not kept._team and np.array_equal(twin.P, kept.P)
    del kept, twin, first
    gc.collect()
    assert len(team_threads()) == before


def test_member_slabs_split_a_step_s_cost_evenly():
    """Hand-computed with the cost model's weights (engine.team.COST_*: 14 ns a particle, 1.3
    a pair of the list, 19 more a touching pair, 27 a touching wall contact)."""
    from engine.team import member_bounds
    pair_i = np.zeros(5, np.uint32)             # particle 0 starts 5 pairs
    # weights 20.5, 14, 14, 14, 14, 14 (total 90.5): cumulative 20.5, 34.5 <= 45.25 < 48.5
    assert member_bounds(2, 6, pair_i, 5).tolist() == [0, 2, 6]
    # the 5 pairs touching: 115.5, 14, ... (total 185.5): half (92.75) inside particle 0's
    assert member_bounds(2, 6, pair_i, 5, np.ones(5, bool)).tolist() == [0, 1, 6]
    # no pairs, particle 5 on four walls: 14 x 5, 122 (total 192, half 96 reached at 5)
    walls = np.array([0, 0, 0, 0, 0, 4])
    assert member_bounds(2, 6, pair_i, 0, None, walls).tolist() == [0, 5, 6]
    # no pairs: equal particle counts; more members than a split allows: one particle each
    assert member_bounds(2, 6, pair_i, 0).tolist() == [0, 3, 6]
    assert member_bounds(3, 3, pair_i, 5).tolist() == [0, 1, 2, 3]


def test_pair_capacity_bounds_the_partners_a_particle_can_have():
    from engine.team import pair_capacity
    # r = 1, skin 0.4, no overlap: cores of radius 1 within 2 + 0.4 + 1 = 3.4: 3.4^2 -> 12 each
    assert pair_capacity(10, np.ones(3), 0.4, 0.0) == 10 * 12 + 16
    # a hexagonal packing with its skin has 6 partners each, all of them after a bottom row's
    # particle in the sorted order: the bound holds them
    assert pair_capacity(1, np.ones(1), 0.4, 0.1) >= 6 + 16


def test_the_last_member_s_early_sweep_shares_no_particle_with_the_cross_slab_pairs():
    """What team_sweeps relies on to sweep the last member's tail during the cross-slab sweep:
    the tail's contacts (from first_contact_from(reach) and the cross-slab count on) share no
    particle with any cross-slab pair, on the block's touching contacts cut into 2 and 3
    slabs; and first_contact_from is a lower bound search (hand-checked)."""
    from engine.team import first_contact_from, member_bounds
    s = system(1, "implicit", dt=IMPLICIT_DT_S)
    s.advance(50)
    i, j = s.pair_i[:s.n_pairs].astype(np.int64), s.pair_j[:s.n_pairs].astype(np.int64)
    dist = np.hypot(s.P[i, K.X] - s.P[j, K.X], s.P[i, K.Z] - s.P[j, K.Z])
    touching = dist < s.P[i, K.R] + s.P[j, K.R]
    for n_team in (2, 3):
        b = member_bounds(n_team, s.n, s.pair_i, s.n_pairs, touching)
        owner = np.searchsorted(b, np.arange(s.n), side="right") - 1
        last = n_team - 1
        earlier = owner[i] < last
        reach = max(max(int(j[earlier & (owner[i] == u)].max(initial=b[u + 1] - 1)) + 1,
                        int(b[u + 1])) for u in range(last))
        cross = touching & (owner[i] != owner[j])
        interior = np.flatnonzero(touching & (owner[i] == last))     # the last member's
        n_int = len(interior)
        q = first_contact_from(n_int, interior.astype(np.uint32), s.pair_i, reach)
        assert q == np.count_nonzero(i[interior] < reach)
        q_tail = max(q, n_int - int(np.count_nonzero(cross)))
        tail = interior[q_tail:]
        assert len(tail) > 0, "the block gives the last member no early sweep: a weak test"
        shared = set(i[tail]) | set(j[tail])
        assert not shared & (set(i[cross]) | set(j[cross]))
    idx = np.array([0, 1, 2, 3], np.uint32)
    first = np.array([2, 2, 5, 7], np.uint32)
    assert [first_contact_from(4, idx, first, v) for v in (0, 2, 3, 5, 6, 8)] == [0, 0, 2, 2, 3, 4]


def test_team_caches_older_than_the_kernels_are_dropped(tmp_path):
    """numba checks a cached function against its own file only: the team's caches must go
    when engine/kernels.py is newer than them (they inline its functions)."""
    import os
    from engine.team import drop_stale_caches
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    module, dependency = tmp_path / "team.py", tmp_path / "kernels.py"
    module.write_text("")
    old = [cache / "team.member_advance-390.py311.nbi",
           cache / "team.member_advance-390.py311.1.nbc"]
    new = cache / "team.barrier-118.py311.nbi"
    other = cache / "kernels.advance-859.py311.nbi"
    for f in old + [new, other]:
        f.write_text("x")
    for f in old + [other]:
        os.utime(f, (1000.0, 1000.0))
    dependency.write_text("")
    os.utime(dependency, (2000.0, 2000.0))
    os.utime(new, (3000.0, 3000.0))
    assert sorted(drop_stale_caches(module, dependency)) == sorted(old)
    assert new.exists() and other.exists() and not any(f.exists() for f in old)
    assert drop_stale_caches(module, tmp_path / "missing.py") == []
