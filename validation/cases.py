"""The verification cases, defined once as data and run unchanged on every engine.

After Chung & Ooi, Granular Matter 13 (2011) 643, rewritten for the linear spring-dashpot with a
Coulomb-capped linear tangential spring (validation.analytic) so that each has a closed form, or,
where the linear tangential spring has none (partial slip), the high-accuracy ODE reference of
validation.reference_ode.

Every case is a `Scenario`: particle states, walls, contact coefficients, inertia, gravity,
whether the normal force is clipped, dt as a fraction of the undamped contact time t_c of the
contact under test, and the duration.  The particle, spring and friction values are those of
the pile preset BASE_SCENE; "the pile law" is that preset's whole contact law (dashpots, clip)
at its own dt, the paper's overdamped dashpots and timestep are PAPER_SCENE's.  Where a case
needs a dt of t_c/50, which the paper's wall dashpot cannot take (leapfrog bound t_c/107), it
uses "the moderate law": the preset's springs and friction with dashpots for a restitution of
MODERATE_RESTITUTION (clipped).  Only what a case varies (damping for a target restitution,
incidence angle, spin, friction of the oblique cases) is set here.

  case 1  normal impact of two identical particles: restitution and contact time, e = 0.1..0.9
          for the clipped and the unclipped law, and the paper's overdamped dashpot clipped
          (it rebounds) and unclipped (the pile presets' law: it never separates, the overlap
          decays as the closed form says)
  case 2  the same against the base
  case 3  oblique impact on the base, incidence swept from near normal to grazing: matched
          tangential stiffness (closed-form sticking and gross sliding), and the pile's
          stiffness ratio (gross sliding closed form, partial slip by ODE)
  case 4  a spinning particle falling normally onto the base (Chung & Ooi test 6, linear)
  case 5  sliding to rolling on the base under gravity, sphere and disc inertia, moderate law
          at t_c/50 and the pile law at the pile's dt
  case 6  a settled column presses on the base with its weight (both laws); grazing impacts
          with the moderate law never gain energy
  case 7  convergence in dt of a damped normal wall impact and a partial-slip oblique impact
  case 8  rolling resistance (LIGGGHTS epsd2: rolling spring kt r^2, torque capped at
          mu_r r |Fn|), sphere and disc, moderate law at t_c/50 and t_c/100: rolling on the
          base decelerates at mu_r g / (1 + kappa) and stops after v0^2 (1 + kappa) / (2 mu_r g);
          on an incline with tan(theta) = mu_r / 2 it stays, at tan(theta) = 2 mu_r it rolls at
          g (sin - mu_r cos) / (1 + kappa); below the cap, the rolling spring and the tangential
          spring oscillate at the slow mode's period (validation.analytic.rolling_spring_mode)
  case 9  rigid clumps (validation/clumps.py): the union's mass and inertia, free flight and
          an elastic collision conserving energy and angular momentum, a dimer on an incline
          below and above the friction angle, a tall clump tipping above tan(theta) = b / h,
          a tilted dimer dropped onto the base
"""
import math
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path

from geometry.pile import Segment
from scene.derived import INERTIA_FACTOR, contact_time_s, sphere_mass_kg
from scene.load import load_scene
from validation import analytic as A
from validation.clumps import clump_cases

ROOT = Path(__file__).resolve().parent.parent
BASE_SCENE = ROOT / "config" / "scenes" / "smoke_mono.yaml"
PAPER_SCENE = ROOT / "config" / "scenes" / "paper_mono.yaml"

# ---------------------------------------------------------------- what the cases vary
IMPACT_SPEED_M_S = 0.02          # keeps the peak overlap below 0.3 % of the radius
DT_FRACTION = 1.0 / 50.0         # dt = t_c / 50 unless a case sweeps it
# The particles start this many steps of free flight before first touch; the half step puts
# touch mid-step for every dt, so errors do not jump with the touch phase.
APPROACH_STEPS = 5.5
# After the contact ends (analytic separation), free flight for max(this fraction of t_c,
# FREE_FLIGHT_STEPS) so the rebound is read on a straight line.
FREE_FLIGHT_TC = 0.25
FREE_FLIGHT_STEPS = 5
RESTITUTION_SWEEP = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
RESTITUTION_SWEEP_QUICK = (0.1, 0.5, 0.9)
# Friction of the oblique and spin cases: Chung & Ooi's low friction, so the stick/slide
# transition (|u0| / v_n0 = 3.5 mu for spheres) falls mid-sweep; the pile's mu = 1 puts it at 74 deg.
OBLIQUE_FRICTION = 0.3
INCIDENCE_SWEEP_DEG = (2.0, 10.0, 20.0, 30.0, 40.0, 45.0, 50.0, 55.0, 60.0, 70.0, 80.0, 88.0)
INCIDENCE_SWEEP_QUICK_DEG = (10.0, 45.0, 60.0, 80.0)
SPIN_SWEEP = (0.2, 0.5, 0.9, 1.2, 2.0, 4.0, 8.0)     # R |omega0| / v_n0
SPIN_SWEEP_QUICK = (0.5, 2.0)
GRAZING_SWEEP_DEG = (60.0, 70.0, 80.0, 85.0, 88.0, 89.5)
GRAZING_SWEEP_QUICK_DEG = (80.0, 89.5)
ROLLING_SPEED_M_S = 0.05
ROLLING_AFTER_ONSET_S = 4.0e-3   # rolling time after the analytic onset, averaged over
ROLLING_WINDOW_FRACTION = 0.75   # ... its last 75 %
COLUMN_PARTICLES = 3
COLUMN_GAP_DIAMETERS = 0.02
COLUMN_TIME_S = 0.03
COLUMN_AVERAGE_FRACTION = 0.1    # base force averaged over the last 10 % of the run
CONVERGENCE_DT_FRACTIONS = (1 / 10, 1 / 20, 1 / 50, 1 / 100, 1 / 200, 1 / 400)
CONVERGENCE_DT_FRACTIONS_QUICK = (1 / 10, 1 / 20, 1 / 50, 1 / 100)
CONVERGENCE_RESTITUTION = 0.5
CONVERGENCE_INCIDENCE_DEG = 30.0
# case 8: rolling resistance
ROLLING_FRICTION = 0.1
ROLLING_RESISTANCE_SPEED_M_S = 0.05
ROLLING_RESISTANCE_DT_FRACTIONS = (1 / 50, 1 / 100)
INCLINE_TAN_OVER_MU_R = (0.5, 2.0)        # stays, rolls
INCLINE_TIME_S = 0.02
INCLINE_FIT_FROM_S = 0.002                # the ringing of the springs at release settles
OSCILLATION_FRICTION = 0.3                # the cap well above the spring torque reached
OSCILLATION_SPEED_M_S = 5.0e-5            # spring torque ~0.2 of the cap
OSCILLATION_PERIODS = 8
# half length of the base under the cases
BASE_HALF_LENGTH_M = 0.01
# restitution of the moderate law (the earlier smoke preset's calibrated alternative)
MODERATE_RESTITUTION = 0.5
# the unclipped overdamped impact is read this long after first touch, in undamped t_c
OVERDAMPED_HOLD_TC = 3.0
# about 2000 records per run at most
MAX_RECORDS = 2000


@dataclass(frozen=True)
class Material:
    """The particle and contact values every case starts from (one place: BASE_SCENE)."""
    diameter_m: float
    density_kg_m3: float
    gravity_m_s2: float
    pp: dict                  # moderate law, particle-particle (clipped)
    pw: dict                  # moderate law, particle-wall (clipped)
    pile_pp: dict             # BASE_SCENE's contact law as it is
    pile_pw: dict
    pile_clip: bool
    pile_dt_s: float
    paper_cn_pp_kg_s: float
    paper_cn_pw_kg_s: float
    paper_dt_s: float

    @property
    def radius_m(self):
        return 0.5 * self.diameter_m

    @property
    def mass_kg(self):
        return sphere_mass_kg(self.diameter_m, self.density_kg_m3)


def moderate_law(law, m_eff_kg):
    """The preset's springs and friction, dashpot for MODERATE_RESTITUTION (clipped), no ct."""
    out = dict(law)
    out["cn_kg_s"] = A.damping_for_clipped_restitution_kg_s(MODERATE_RESTITUTION, law["kn_N_m"],
                                                            m_eff_kg)
    out["ct_kg_s"] = 0.0
    return out


def base_material():
    base, paper = load_scene(BASE_SCENE), load_scene(PAPER_SCENE)
    d = base["particles"]["diameter"]
    if d["distribution"] != "mono":
        raise ValueError(f"{BASE_SCENE} must be mono-sized for the verification cases")
    m = sphere_mass_kg(d["value_m"], base["particles"]["density_kg_m3"])
    c = base["contact"]
    return Material(
        diameter_m=d["value_m"], density_kg_m3=base["particles"]["density_kg_m3"],
        gravity_m_s2=base["gravity_m_s2"],
        pp=moderate_law(c["particle_particle"], m / 2.0),
        pw=moderate_law(c["particle_wall"], m),
        pile_pp=dict(c["particle_particle"]), pile_pw=dict(c["particle_wall"]),
        pile_clip=c["clip_attractive_normal"], pile_dt_s=base["numerics"]["dt_s"],
        paper_cn_pp_kg_s=paper["contact"]["particle_particle"]["cn_kg_s"],
        paper_cn_pw_kg_s=paper["contact"]["particle_wall"]["cn_kg_s"],
        paper_dt_s=paper["numerics"]["dt_s"])


def law_for(mat, kind, which):
    """(particle-particle or particle-wall law, clip, dt or None) of 'moderate' or 'pile'."""
    if which == "pile":
        return dict(mat.pile_pp if kind == "pp" else mat.pile_pw), mat.pile_clip, mat.pile_dt_s
    if which == "moderate":
        return dict(mat.pp if kind == "pp" else mat.pw), True, None
    raise ValueError(f"unknown law {which!r}")


@dataclass(frozen=True)
class Scenario:
    """One engine-independent run and what its references need (params)."""
    case: str                 # "1" .. "7"
    name: str                 # unique label
    kind: str                 # pair_normal | wall_normal | wall_oblique | rolling | column
    variant: str
    sweep_name: str
    sweep_value: float
    particles: dict           # x_m, z_m, vx_m_s, vz_m_s, omega_y_rad_s, radius_m, mass_kg
    walls: tuple              # geometry.pile.Segment
    contact: dict             # {particle_particle: {...}, particle_wall: {...}}
    inertia: str              # sphere | disc
    gravity_m_s2: float
    clip: bool
    tc_s: float               # undamped contact time of the contact under test
    dt_s: float
    t_end_s: float
    record_steps: int
    params: dict = field(default_factory=dict)
    dashpot: str = "explicit"   # ours' numerics.dashpot (the other engines: explicit only)

    @property
    def dt_fraction(self):
        return self.dt_s / self.tc_s

    @property
    def record_interval_s(self):
        return self.record_steps * self.dt_s

    @property
    def n_steps(self):
        return int(round(self.t_end_s / self.dt_s))

    def run_kwargs(self):
        """Arguments of engine.api.run_particles (and of every runner)."""
        return dict(particles={k: list(v) for k, v in self.particles.items()},
                    walls=list(self.walls), contact=self.contact, inertia=self.inertia,
                    gravity_m_s2=self.gravity_m_s2, dt_s=self.dt_s, t_end_s=self.t_end_s,
                    record_interval_s=self.record_interval_s,
                    clip_attractive_normal=self.clip)

    def with_dashpot(self, dashpot, dt_s=None):
        """The same scenario under another dashpot scheme, and at dt_s if given (records
        re-spaced; the end time kept)."""
        dt = self.dt_s if dt_s is None else float(dt_s)
        return replace(self, dashpot=dashpot, dt_s=dt,
                       record_steps=record_steps_for(int(round(self.t_end_s / dt))))


def base_wall():
    return Segment("base", -BASE_HALF_LENGTH_M, 0.0, BASE_HALF_LENGTH_M, 0.0, (0.0, 1.0), False)


def contact_pair(pp, pw):
    return {"particle_particle": dict(pp), "particle_wall": dict(pw)}


def single_law(law):
    """Contact values of a case with one kind of contact only: the unused kind gets the same
    law (YADE's per-material series rule can then reach it, see decks/yade/adapter.py)."""
    return contact_pair(law, law)


def particles(states, mat):
    """states: list of (x, z, vx, vz, omega_y) -> the particles dict of identical particles."""
    keys = ("x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s")
    out = {k: [float(s[i]) for s in states] for i, k in enumerate(keys)}
    out["radius_m"] = [mat.radius_m] * len(states)
    out["mass_kg"] = [mat.mass_kg] * len(states)
    return out


def record_steps_for(n_steps):
    return max(1, -(-n_steps // MAX_RECORDS))


def free_flight_s(tc_s, dt_s):
    return max(FREE_FLIGHT_TC * tc_s, FREE_FLIGHT_STEPS * dt_s)


def _finish(case, name, kind, variant, sweep_name, sweep_value, parts, walls, contact, inertia,
            gravity, clip, tc, dt, t_end, params):
    n_steps = int(round(t_end / dt))
    return Scenario(case, f"{case}:{name}", kind, variant, sweep_name, float(sweep_value), parts,
                    tuple(walls), contact, inertia, float(gravity), clip, tc, dt, t_end,
                    record_steps_for(n_steps), params)


# ---------------------------------------------------------------- cases 1 and 2: normal impact

def normal_impact(target, mat, clip, restitution=None, cn_kg_s=None, dt_fraction=DT_FRACTION,
                  dt_s=None, case=None, variant=None):
    """Head-on impact of two identical particles (target "pair") or of one on the base
    ("wall") at IMPACT_SPEED_M_S, no gravity.  Damping from a target restitution of the law
    (clipped or not), or a given cn (the paper's); dt = dt_fraction t_c unless dt_s is given."""
    m = mat.mass_kg
    law = dict(mat.pp if target == "pair" else mat.pw)
    m_eff = A.effective_mass_kg(m, m) if target == "pair" else m
    if cn_kg_s is None:
        cn_kg_s = A.damping_for_restitution_kg_s(restitution, law["kn_N_m"], m_eff, clip)
    law["cn_kg_s"] = cn_kg_s
    tc = contact_time_s(law["kn_N_m"], m_eff)
    dt = dt_s if dt_s is not None else dt_fraction * tc
    v0 = IMPACT_SPEED_M_S
    gap = v0 * dt * APPROACH_STEPS
    r = mat.radius_m
    if target == "pair":
        states = [(-(r + 0.5 * gap), 0.0, 0.5 * v0, 0.0, 0.0),
                  (r + 0.5 * gap, 0.0, -0.5 * v0, 0.0, 0.0)]
        walls = []
    else:
        states = [(0.0, r + gap, 0.0, -v0, 0.0)]
        walls = [base_wall()]
    contact = single_law(law)
    t_touch = gap / v0
    zeta = cn_kg_s / (2.0 * math.sqrt(law["kn_N_m"] * m_eff))
    if not clip and zeta >= 1.0:
        # never separates: read the overlap a fixed time after touch
        t_end = t_touch + OVERDAMPED_HOLD_TC * tc
    else:
        t_end = t_touch + A.separation_time_s(law["kn_N_m"], cn_kg_s, m_eff, clip) + \
            free_flight_s(tc, dt)
    law_name = "clipped" if clip else "unclipped"
    variant = variant or law_name
    sweep = restitution if restitution is not None else zeta
    label = (f"e={restitution:.2f}" if restitution is not None else f"zeta={zeta:.3g}")
    name = f"{target}_normal/{variant}/{label}/dt=tc/{1.0 / (dt / tc):.4g}"
    return _finish(case or ("1" if target == "pair" else "2"), name, f"{target}_normal", variant,
                   "restitution" if restitution is not None else "damping_ratio", sweep,
                   particles(states, mat), walls, contact, "sphere", 0.0, clip, tc, dt, t_end,
                   {"m_eff_kg": m_eff, "kn_N_m": law["kn_N_m"], "cn_kg_s": cn_kg_s,
                    "impact_speed_m_s": v0, "damping_ratio": zeta,
                    "restitution_target": restitution, "touch_s": t_touch})


def normal_impact_sweep(target, mat, quick):
    es = RESTITUTION_SWEEP_QUICK if quick else RESTITUTION_SWEEP
    out = [normal_impact(target, mat, clip, restitution=e) for clip in (True, False)
           for e in es]
    # the paper's dashpot (strongly overdamped): clipped, at the paper's dt and at t_c / 50
    # (refused where the leapfrog bound forbids it); unclipped (the pile presets' law) at the
    # paper's dt
    cn = mat.paper_cn_pp_kg_s if target == "pair" else mat.paper_cn_pw_kg_s
    out.append(normal_impact(target, mat, True, cn_kg_s=cn, dt_s=mat.paper_dt_s,
                             variant="paper overdamped clipped"))
    out.append(normal_impact(target, mat, True, cn_kg_s=cn, variant="paper overdamped clipped"))
    out.append(normal_impact(target, mat, False, cn_kg_s=cn, dt_s=mat.paper_dt_s,
                             variant="paper overdamped unclipped"))
    return out


# ---------------------------------------------------------------- cases 3 and 4: oblique impact

def wall_contact(mat, variant, inertia):
    """Particle-wall coefficients of an oblique case variant.

    matched: elastic normal spring, kt = kn kappa / (1 + kappa) (closed forms in both regimes);
    pile ratio: elastic normal spring, the pile's kt (partial slip by ODE);
    moderate: the moderate particle-wall law (damped, clipped, the pile's kt and mu)."""
    law = dict(mat.pw)
    if variant == "moderate":
        return law
    law["cn_kg_s"] = 0.0
    law["ct_kg_s"] = 0.0
    law["friction"] = OBLIQUE_FRICTION
    if variant == "matched":
        law["kt_N_m"] = A.matched_tangential_stiffness_N_m(law["kn_N_m"], INERTIA_FACTOR[inertia])
    elif variant != "pile ratio":
        raise ValueError(f"unknown oblique variant {variant!r}")
    return law


def wall_impact(mat, variant, vn0, vt0, omega0, case, sweep_name, sweep_value,
                dt_fraction=DT_FRACTION, inertia="sphere"):
    """One particle onto the base with normal speed vn0, tangential vt0 and spin omega0."""
    law = wall_contact(mat, variant, inertia)
    m, r = mat.mass_kg, mat.radius_m
    tc = contact_time_s(law["kn_N_m"], m)
    dt = dt_fraction * tc
    gap = vn0 * dt * APPROACH_STEPS
    t_end = gap / vn0 + A.separation_time_s(law["kn_N_m"], law["cn_kg_s"], m, True) + \
        free_flight_s(tc, dt)
    name = f"wall_oblique/{variant}/{sweep_name}={sweep_value:g}/dt=tc/{1.0 / dt_fraction:.4g}"
    kappa = INERTIA_FACTOR[inertia]
    return _finish(case, name, "wall_oblique", variant, sweep_name, sweep_value,
                   particles([(0.0, r + gap, vt0, -vn0, omega0)], mat), [base_wall()],
                   single_law(law), inertia, 0.0, True, tc, dt, t_end,
                   {"law": law, "mass_kg": m, "radius_m": r, "kappa": kappa,
                    "inertia_kg_m2": kappa * m * r * r, "vn0_m_s": vn0, "vt0_m_s": vt0,
                    "omega0_rad_s": omega0})


def oblique_impact(mat, variant, angle_deg, case="3", dt_fraction=DT_FRACTION):
    """Impact at IMPACT_SPEED_M_S, angle_deg from the normal, no spin."""
    a = math.radians(angle_deg)
    v = IMPACT_SPEED_M_S
    return wall_impact(mat, variant, v * math.cos(a), v * math.sin(a), 0.0, case,
                       "incidence_deg", angle_deg, dt_fraction)


def spinning_impact(mat, spin_ratio, variant="matched"):
    """Normal impact at IMPACT_SPEED_M_S with backspin omega0 = -spin_ratio v_n0 / R, i.e. a
    contact-point slip u0 = +spin_ratio v_n0 (Chung & Ooi test 6 in linear form)."""
    v = IMPACT_SPEED_M_S
    return wall_impact(mat, variant, v, 0.0, -spin_ratio * v / mat.radius_m, "4",
                       "spin_ratio", spin_ratio)


# ---------------------------------------------------------------- case 5: sliding to rolling

def sliding_to_rolling(mat, inertia, which="moderate"):
    """A particle resting on the base at its weight overlap, launched at ROLLING_SPEED_M_S
    without spin, under gravity and the moderate law at t_c/50 or the pile law at its dt."""
    g = mat.gravity_m_s2
    law, clip, dt = law_for(mat, "pw", which)
    m, r = mat.mass_kg, mat.radius_m
    kappa = INERTIA_FACTOR[inertia]
    tc = contact_time_s(law["kn_N_m"], m)
    dt = dt or DT_FRACTION * tc
    z0 = r - A.weight_overlap_m(m * g, law["kn_N_m"])
    t_roll = A.time_to_rolling_s(ROLLING_SPEED_M_S, 0.0, r, kappa, law["friction"], g)
    t_end = t_roll + ROLLING_AFTER_ONSET_S
    return _finish("5", f"rolling/{inertia}/{which} law/dt=tc/{tc / dt:.4g}", "rolling",
                   f"{inertia}, {which} law", "kappa", kappa,
                   particles([(0.0, z0, ROLLING_SPEED_M_S, 0.0, 0.0)], mat),
                   [base_wall()], single_law(law), inertia, g, clip, tc, dt, t_end,
                   {"law": law, "mass_kg": m, "radius_m": r, "kappa": kappa,
                    "gravity_m_s2": g, "v0_m_s": ROLLING_SPEED_M_S, "t_roll_s": t_roll,
                    "kt_N_m": law["kt_N_m"]})


# ---------------------------------------------------------------- case 6: statics, passivity

def settled_column(mat, which="moderate", n=COLUMN_PARTICLES):
    """n particles stacked on the base with small gaps, falling and settling under the moderate
    law at t_c/50 or the pile law at its dt; the base force at the end is the column's weight."""
    g = mat.gravity_m_s2
    pp, clip, dt = law_for(mat, "pp", which)
    pw, _, _ = law_for(mat, "pw", which)
    m, r = mat.mass_kg, mat.radius_m
    gap = COLUMN_GAP_DIAMETERS * mat.diameter_m
    states = [(0.0, r + gap + k * (2.0 * r + gap), 0.0, 0.0, 0.0) for k in range(n)]
    tc = contact_time_s(pp["kn_N_m"], m / 2.0)
    dt = dt or DT_FRACTION * tc
    return _finish("6", f"column/n={n}/{which} law/dt=tc/{tc / dt:.4g}", "column",
                   f"settled column, {which} law", "n_particles", n, particles(states, mat),
                   [base_wall()], contact_pair(pp, pw), "sphere", g, clip, tc, dt,
                   COLUMN_TIME_S, {"n": n, "mass_kg": m, "gravity_m_s2": g})


def grazing_impact(mat, angle_deg):
    return oblique_impact(mat, "moderate", angle_deg, case="6")


# ---------------------------------------------------------------- case 7: convergence

def convergence(mat, quick):
    fr = CONVERGENCE_DT_FRACTIONS_QUICK if quick else CONVERGENCE_DT_FRACTIONS
    out = []
    for f in fr:
        s = normal_impact("wall", mat, True, restitution=CONVERGENCE_RESTITUTION, dt_fraction=f,
                          case="7", variant="clipped")
        out.append(s)
        out.append(oblique_impact(mat, "pile ratio", CONVERGENCE_INCIDENCE_DEG, case="7",
                                  dt_fraction=f))
    return out


# ---------------------------------------------------------------- case 8: rolling resistance

def rolling_law(mat, rolling_friction):
    law = dict(mat.pw)
    law["rolling_friction"] = rolling_friction
    return law


def on_wall_start(wall, mat, law, angle_rad):
    """(x, z) of a particle resting at its weight overlap on the wall's midpoint."""
    m, r = mat.mass_kg, mat.radius_m
    d = r - A.weight_overlap_m(m * mat.gravity_m_s2 * math.cos(angle_rad), law["kn_N_m"])
    x_mid, z_mid = 0.5 * (wall.x0_m + wall.x1_m), 0.5 * (wall.z0_m + wall.z1_m)
    return x_mid + d * math.sin(angle_rad), z_mid + d * math.cos(angle_rad)


def incline_wall(angle_rad):
    """The base tilted by angle (down towards +x), through the origin."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    L = BASE_HALF_LENGTH_M
    return Segment("base", -L * c, L * s, L * c, -L * s, (s, c), False)


def rolling_resistance(mat, inertia, test, dt_fraction, tan_over_mu_r=None):
    """One case-8 scenario: test 'decel' (rolling on the base until it stops), 'incline' (at
    rest on an incline of tan(theta) = tan_over_mu_r mu_r) or 'oscillation' (a small push
    along the slow spring mode)."""
    g = mat.gravity_m_s2
    m, r = mat.mass_kg, mat.radius_m
    kappa = INERTIA_FACTOR[inertia]
    mu_r = OSCILLATION_FRICTION if test == "oscillation" else ROLLING_FRICTION
    law = rolling_law(mat, mu_r)
    tc = contact_time_s(law["kn_N_m"], m)
    dt = dt_fraction * tc
    params = {"law": law, "mass_kg": m, "radius_m": r, "kappa": kappa, "gravity_m_s2": g,
              "rolling_friction": mu_r, "test": test}
    if test == "decel":
        wall = base_wall()
        v0 = ROLLING_RESISTANCE_SPEED_M_S
        x0, z0 = on_wall_start(wall, mat, law, 0.0)
        state = (x0, z0, v0, 0.0, v0 / r)
        t_stop = v0 / A.rolling_resistance_deceleration_m_s2(mu_r, g, kappa)
        t_end = 1.1 * t_stop
        params.update(v0_m_s=v0, t_stop_s=t_stop)
        name, sweep = f"rolling resistance/{inertia}/decel", ("mu_r", mu_r)
    elif test == "incline":
        angle = math.atan(tan_over_mu_r * mu_r)
        wall = incline_wall(angle)
        state = (*on_wall_start(wall, mat, law, angle), 0.0, 0.0, 0.0)
        t_end = INCLINE_TIME_S
        params.update(angle_rad=angle, t_from_s=INCLINE_FIT_FROM_S)
        name = f"rolling resistance/{inertia}/incline tan={tan_over_mu_r:g} mu_r"
        sweep = ("tan_over_mu_r", tan_over_mu_r)
    elif test == "oscillation":
        wall = base_wall()
        w, ratio = A.rolling_spring_mode(law["kt_N_m"], m, kappa)
        v0 = OSCILLATION_SPEED_M_S
        x0, z0 = on_wall_start(wall, mat, law, 0.0)
        state = (x0, z0, v0, 0.0, ratio * v0 / r)
        t_end = OSCILLATION_PERIODS * 2.0 * math.pi / w
        name, sweep = f"rolling resistance/{inertia}/oscillation", ("mu_r", mu_r)
    else:
        raise ValueError(f"unknown rolling-resistance test {test!r}")
    # a whole number of record intervals: every engine then records the last step (a runner
    # that records only every record_steps would otherwise miss it)
    n = int(round(t_end / dt))
    rec = record_steps_for(n)
    t_end = -(-n // rec) * rec * dt
    return _finish("8", f"{name}/dt=tc/{tc / dt:.4g}", "rolling_resistance",
                   f"{inertia}, {test}", *sweep, particles([state], mat), [wall],
                   single_law(law), inertia, g, True, tc, dt, t_end, params)


def rolling_resistance_cases(mat):
    out = []
    for f in ROLLING_RESISTANCE_DT_FRACTIONS:
        for inertia in ("sphere", "disc"):
            out.append(rolling_resistance(mat, inertia, "decel", f))
            out += [rolling_resistance(mat, inertia, "incline", f, q)
                    for q in INCLINE_TAN_OVER_MU_R]
            out.append(rolling_resistance(mat, inertia, "oscillation", f))
    return out


# ---------------------------------------------------------------- the suite

CASE_TITLES = {
    "1": "normal impact, two particles",
    "2": "normal impact on the base",
    "3": "oblique impact on the base",
    "4": "spinning particle onto the base",
    "5": "sliding to rolling",
    "6": "settled column; grazing impacts gain no energy",
    "7": "convergence in dt",
    "8": "rolling resistance",
    "9": "rigid clumps",
}


def suite(quick=False):
    """Every scenario of the suite, case by case (quick: the reduced sweeps)."""
    mat = base_material()
    angles = INCIDENCE_SWEEP_QUICK_DEG if quick else INCIDENCE_SWEEP_DEG
    spins = SPIN_SWEEP_QUICK if quick else SPIN_SWEEP
    grazing = GRAZING_SWEEP_QUICK_DEG if quick else GRAZING_SWEEP_DEG
    out = []
    out += normal_impact_sweep("pair", mat, quick)
    out += normal_impact_sweep("wall", mat, quick)
    out += [oblique_impact(mat, v, a) for v in ("matched", "pile ratio") for a in angles]
    out += [spinning_impact(mat, s) for s in spins]
    out += [sliding_to_rolling(mat, i, w) for w in ("moderate", "pile")
            for i in ("sphere", "disc")]
    out += [settled_column(mat, w) for w in ("moderate", "pile")]
    out += [grazing_impact(mat, a) for a in grazing]
    out += convergence(mat, quick)
    out += rolling_resistance_cases(mat)
    out += clump_cases(sys.modules[__name__])
    names = [s.name for s in out]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise RuntimeError(f"duplicate scenario names {sorted(dup)}")
    return out

