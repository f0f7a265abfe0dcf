"""The onset scheme of the implicit dashpot (numerics.dashpot: implicit_onset,
engine.kernels.onset_damping_impulse): the dashpot acts only while the surfaces overlap within
the step, so an impact no longer sinks dt v into its partner.  Hand-computed impulses, the
equation they solve, and a landing particle's overlap against the explicit reference."""
import numpy as np
import pytest

from engine import kernels as K
from engine.api import run_particles, stability_bounds_s

from test_engine_implicit import BASE, EXPLICIT_BOUND_S, MASS_KG, PAPER, RADIUS_M, particles


# cn tau = 2, 1/m_eff = 1 (a = 2, 1/(1+a) = 1/3), drift dt = 1: every branch by hand
@pytest.mark.parametrize("v0, delta0, expected", [
    (-3.0, 0.5, 2.0),            # overlapping all the drift: -cn tau v', v' = -3/3 = -1
    (3.0, 0.5, -1.0),            # opening within it (v' = 2 > delta0 / dt): -cn tau delta0 / dt
    (-3.0, -0.5, 5.0 / 3.0),     # closing within it: cn tau (delta0 / dt - v'), v' = -4/3
    (-0.2, -0.5, 0.0),           # apart all the drift (v' dt > -gap): no impulse
    (0.0, 0.0, 0.0),             # touching, at rest
])
def test_onset_impulse_by_hand(v0, delta0, expected):
    assert K.onset_damping_impulse(v0, delta0, 2.0, 1.0, 1.0 / 3.0) == pytest.approx(
        expected, rel=1e-15, abs=1e-15)


def test_onset_impulse_solves_its_equation():
    """p = cn (tau / dt) (max(delta0 - v' dt, 0) - max(delta0, 0)) at v' = v0 + p / m_eff,
    for random contacts (tau = dt and tau = dt / 2, the call's half kicks); and the impulse
    never speeds the relative normal motion up nor reverses it (energy only leaves)."""
    rng = np.random.default_rng(7)
    for _ in range(2000):
        cn, w, dt = rng.uniform(0.1, 5.0), rng.uniform(1e5, 1e6), 10.0 ** rng.uniform(-7, -4)
        tau = dt * rng.choice([0.5, 1.0])
        v0, delta0 = rng.normal(0, 0.3), rng.normal(0, 3e-6)
        p = K.onset_damping_impulse(v0, delta0, cn * tau, 1.0 / dt, 1.0 / (1.0 + cn * tau * w))
        v1 = v0 + p * w
        rhs = cn * tau / dt * (max(delta0 - v1 * dt, 0.0) - max(delta0, 0.0))
        assert p == pytest.approx(rhs, rel=1e-9, abs=1e-12 * cn * tau * (abs(v0) + 1e-3))
        assert abs(v1) <= abs(v0) * (1 + 1e-12) and v1 * v0 >= 0.0


def landing_overlap_m(dashpot, dt_s, gap_m, v_m_s=0.6, outputs_every=8):
    """Deepest overlap of a particle flying at v onto the base from gap_m above it."""
    p = particles([0.0], [RADIUS_M + gap_m], vz=[-v_m_s])
    out = run_particles(p, [BASE], PAPER, "sphere", (0.0, 0.0), dt_s, 2e-4,
                        outputs_every * dt_s, clip_attractive_normal=False, dashpot=dashpot)
    return float(np.max(RADIUS_M - out["z_m"][:, 0]))


@pytest.mark.parametrize("fraction", [0.2, 0.4])
@pytest.mark.parametrize("gap_m", [0.3e-6, 2.1e-6])
def test_an_impact_overlaps_as_deep_as_the_explicit_reference(fraction, gap_m):
    """A 0.6 m/s impact on the base (the overdamped wall dashpot stops it in m / cn = 0.7 us,
    far below dt): the explicit scheme at 1/20 of its bound sinks 0.39-0.41 um in; the plain
    implicit scheme at 0.2-0.4 of its bound v dt, 4-12 um (10-30x); the onset scheme
    0.54-0.79 um (measured: up to 2.03x)."""
    bound = min(stability_bounds_s(np.array([MASS_KG]), "sphere", PAPER, True, True,
                                   "implicit").values())
    dt = fraction * bound
    reference = landing_overlap_m("explicit", 0.05 * EXPLICIT_BOUND_S, gap_m)
    assert reference == pytest.approx(0.4e-6, rel=0.05)
    assert landing_overlap_m("implicit", dt, gap_m) > 8 * reference
    assert landing_overlap_m("implicit_onset", dt, gap_m) < 2.2 * reference
