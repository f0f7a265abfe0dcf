"""Each engine (ours, LIGGGHTS, YADE) on a few verification cases at dt = t_c/50.

Cases 1, 2 (normal impact, e = 0.5, both laws) and 5 (sliding to rolling) are within 1 %.
Stronger damping is not, for a reason tested here: every engine evaluates the dashpot on the
velocity half a step behind the position (velocity Verlet / leapfrog), a first-order error that
is exactly an effective mass m - cn dt / 2 (validation.analytic.lagged_dashpot_mass_kg); at
e = 0.1 (clipped, zeta = 1.2) it costs 5.7 % at t_c/50.  The test checks that the engines' error
is this shift and halves with dt.  A convention an engine lacks (YADE always clips; LIGGGHTS has
no disc inertia) is refused with its reason, also tested.
"""
import pytest

from tests.conftest import require_runner
from validation import analytic as A
from validation import cases as C
from validation import observables as O

TOLERANCE = 0.01


def engine_or_skip(name):
    return require_runner(name)


def scenarios():
    mat = C.base_material()
    out = {
        "pair clipped": C.normal_impact("pair", mat, True, restitution=0.5),
        "pair unclipped": C.normal_impact("pair", mat, False, restitution=0.5),
        "wall clipped": C.normal_impact("wall", mat, True, restitution=0.5),
        "wall unclipped": C.normal_impact("wall", mat, False, restitution=0.5),
        "rolling sphere": C.sliding_to_rolling(mat, "sphere"),
        "rolling disc": C.sliding_to_rolling(mat, "disc"),
        "rolling sphere, pile law": C.sliding_to_rolling(mat, "sphere", "pile"),
        "strong damping t_c/50": C.normal_impact("wall", mat, True, restitution=0.1),
        "strong damping t_c/100": C.normal_impact("wall", mat, True, restitution=0.1,
                                                  dt_fraction=1 / 100),
        "oblique sticking": C.oblique_impact(mat, "matched", 30.0),
        "backspin sliding": C.spinning_impact(mat, 2.0),
        "column": C.settled_column(mat),
    }
    return out


@pytest.fixture(scope="module", params=["ours", "liggghts", "yade"])
def engine_runs(request):
    """One batch per engine: {label: (scenario, result or None, refusal reason or None)}."""
    mod = engine_or_skip(request.param)
    sc = scenarios()
    todo = {k: s for k, s in sc.items() if mod.unsupported(s) is None}
    results = dict(zip(todo, mod.run_batch(list(todo.values()))))
    out = {}
    for k, s in sc.items():
        r = results.get(k)
        if r is not None and "error" in r:
            pytest.fail(f"{request.param} {k}: {r['error']}")
        out[k] = (s, r, mod.unsupported(s))
    return request.param, out


def errors(s, r):
    ref, meas = O.reference(s), O.measured(s, r)
    return {q: O.error(s, q, ref[q][0], meas[q])[0] for q in ref}, ref, meas


@pytest.mark.parametrize("label", ["pair clipped", "pair unclipped", "wall clipped",
                                   "wall unclipped", "rolling sphere", "rolling disc",
                                   "rolling sphere, pile law"])
def test_cases_1_2_5_within_one_percent_at_tc_over_50(engine_runs, label):
    """(The pile law runs at the pile's own dt: its wall dashpot cannot take t_c/50.)"""
    name, runs = engine_runs
    s, r, refusal = runs[label]
    assert s.dt_fraction == pytest.approx(1 / 50) or "pile law" in label
    if refusal:
        # the conventions an engine lacks, and only those: YADE's are its pile adapter's
        if name == "yade":
            from decks.yade.adapter import check
            from scene.load import SceneError
            from validation.runners.yade import scene_like
            with pytest.raises(SceneError):
                check(scene_like(s.contact, s.clip, s.inertia, 2500.0))
            assert s.clip is False or "series" in refusal
        elif name == "liggghts":
            assert s.inertia == "disc" and "sphere inertia only" in refusal
        else:
            pytest.fail(f"ours refused {label}: {refusal}")
        return
    err, _, _ = errors(s, r)
    for q, e in err.items():
        assert e < TOLERANCE, f"{name} {label} {q}: error {e:.3%}"


def test_strong_damping_error_is_the_half_step_lag_of_the_dashpot(engine_runs):
    name, runs = engine_runs
    coarse, r_coarse, _ = runs["strong damping t_c/50"]
    fine, r_fine, _ = runs["strong damping t_c/100"]
    e_coarse = O.measured(coarse, r_coarse)["restitution"]
    e_fine = O.measured(fine, r_fine)["restitution"]
    p = coarse.params
    e_exact = A.clipped_restitution_coefficient(p["kn_N_m"], p["cn_kg_s"], p["m_eff_kg"])
    err_coarse, err_fine = abs(e_coarse / e_exact - 1), abs(e_fine / e_exact - 1)
    assert err_coarse > TOLERANCE                   # why this case is not held to 1 %
    predicted = A.clipped_restitution_coefficient(
        p["kn_N_m"], p["cn_kg_s"], A.lagged_dashpot_mass_kg(p["m_eff_kg"], p["cn_kg_s"],
                                                            coarse.dt_s))
    assert e_coarse / e_exact - 1 == pytest.approx(predicted / e_exact - 1, rel=0.05)
    assert err_coarse / err_fine == pytest.approx(2.0, rel=0.05)      # first order


def test_oblique_and_spin_conventions_match_closed_forms(engine_runs):
    """Sign of omega_y and the contact-point slip: sticking and sliding rebounds to 0.1 % of V."""
    name, runs = engine_runs
    for label in ("oblique sticking", "backspin sliding"):
        s, r, _ = runs[label]
        err, ref, meas = errors(s, r)
        for q in ("vt_out_m_s", "omega_out_rad_s"):
            assert err[q] < 1e-3, f"{name} {label} {q}: {meas[q]} vs {ref[q][0]}"
        assert meas["omega_out_rad_s"] * ref["omega_out_rad_s"][0] > 0


COLUMN_TOLERANCE = 1e-7


def test_settled_column_presses_with_its_weight(engine_runs):
    """At rest the base force is the weight exactly; what is left is the ringing of the last
    landing.  The slowest mode of the 3-particle chain (linearised springs and dashpots of the
    moderate law on the base) decays at 886 /s; the last particle lands within ~3 ms with a
    force transient of ~16 column weights (m v sqrt(k m), v = sqrt(2 g 0.02 d)), so over the
    averaged window (27-30 ms) the ringing is at most 16 exp(-886 x 0.024) = 1e-8 of the weight
    (less once averaged over its 4 periods).  Tolerance 1e-7; measured 1.9e-9 (ours),
    2.3e-9 (LIGGGHTS), 2.2e-9 (YADE)."""
    name, runs = engine_runs
    s, r, _ = runs["column"]
    err, ref, meas = errors(s, r)
    assert err["base_force_N"] < COLUMN_TOLERANCE, \
        f"{name}: {meas['base_force_N']} vs {ref['base_force_N']}"


def test_yade_builds_the_scenarios_contact_values(engine_runs):
    """YADE combines per-material values; the combination must give the scenario's values."""
    name, runs = engine_runs
    if name != "yade":
        pytest.skip("YADE only")
    from validation.runners.yade import pair_value_mismatch
    for label in ("pair clipped", "wall clipped", "column"):
        s, r, _ = runs[label]
        assert r["pair_values"], f"{label}: no contact found"
        assert pair_value_mismatch(s, r["pair_values"]) is None
