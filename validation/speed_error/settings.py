"""Settings of the speed-against-error study: a few named knobs -> scene overrides.

A setting is a dict of knobs applied to the study's base scene (validation/speed_error/study.yaml):

  dt_fraction              dt = fraction x the scene's tightest leapfrog stability bound
                           (scene.derived.stability_bounds_s, evaluated after the other knobs,
                           since softer springs or other dashpots move the bound)
  stiffness_scale          kn and kt of both contact kinds multiplied by this (ratio kept)
  damping                  "printed_ratio": the base scene's damping ratios kept, i.e. cn and ct
                           scaled by sqrt(stiffness_scale) (restitution unchanged);
                           "printed_coefficient": cn, ct as printed whatever the stiffness (the
                           damping ratio grows as the springs soften);
                           "restitution": cn for the normal restitution `restitution` of the
                           unclipped law (scene.derived.damping_for_restitution_kg_s, mean
                           particle; m_eff = m/2 pair, m wall), ct unchanged
  restitution              the target e for damping "restitution"
  neighbor_skin_diameters  numerics.neighbor_skin_m = this x the largest diameter (None: the
                           engine's own default: ours 0.2, LIGGGHTS 0.25)
  ke_threshold_J           end.kinetic_energy_per_particle_J (None: the scene's)
  dashpot                  numerics.dashpot ("explicit", the scene's default, "implicit" or
                           "implicit_onset":
                           ours only; dt_fraction is then of the implicit scheme's bound)
  dashpot_sweeps           numerics.dashpot_sweeps (None: the engine's default)

Snapshots are switched off in every run (the study reads final states only).
"""
import copy
import math

from scene.derived import (DASHPOTS, damping_for_restitution_kg_s, diameter_range_m,
                           dt_at_bound_fraction_s, mean_diameter_m, sphere_mass_kg,
                           stability_bounds_s)

KNOB_DEFAULTS = {
    "dt_fraction": None,
    "stiffness_scale": 1.0,
    "damping": "printed_ratio",
    "restitution": None,
    "neighbor_skin_diameters": None,
    "ke_threshold_J": None,
    "dashpot": "explicit",
    "dashpot_sweeps": None,
}
DAMPING_MODELS = ("printed_ratio", "printed_coefficient", "restitution")
CONTACT_KINDS = ("particle_particle", "particle_wall")


class SettingError(ValueError):
    """A setting that names an unknown knob or an impossible value."""


def full_knobs(knobs):
    """The knobs with defaults filled in; unknown names refused."""
    unknown = set(knobs) - set(KNOB_DEFAULTS)
    if unknown:
        raise SettingError(f"unknown knobs {sorted(unknown)} (known: {', '.join(KNOB_DEFAULTS)})")
    out = dict(KNOB_DEFAULTS, **knobs)
    if out["dt_fraction"] is None or not 0 < out["dt_fraction"] < 1:
        raise SettingError(f"dt_fraction must be in (0, 1), got {out['dt_fraction']!r}")
    if not out["stiffness_scale"] > 0:
        raise SettingError(f"stiffness_scale must be positive, got {out['stiffness_scale']!r}")
    if out["damping"] not in DAMPING_MODELS:
        raise SettingError(f"damping must be one of {DAMPING_MODELS}, got {out['damping']!r}")
    if out["dashpot"] not in DASHPOTS:
        raise SettingError(f"dashpot must be one of {DASHPOTS}, got {out['dashpot']!r}")
    if out["damping"] == "restitution" and not (out["restitution"] and 0 < out["restitution"] <= 1):
        raise SettingError("damping 'restitution' needs restitution in (0, 1]")
    return out


def scaled_contact(scene, knobs):
    """The contact dict of the scene under the stiffness and damping knobs."""
    contact = copy.deepcopy(scene["contact"])
    s = knobs["stiffness_scale"]
    m = sphere_mass_kg(mean_diameter_m(scene), scene["particles"]["density_kg_m3"])
    for kind, m_eff in zip(CONTACT_KINDS, (m / 2.0, m)):
        law = contact[kind]
        law["kn_N_m"] *= s
        law["kt_N_m"] *= s
        if knobs["damping"] == "printed_ratio":
            # zeta = c / (2 sqrt(k m)): keeping it means c scales with sqrt(k)
            law["cn_kg_s"] *= math.sqrt(s)
            law["ct_kg_s"] *= math.sqrt(s)
        elif knobs["damping"] == "restitution":
            law["cn_kg_s"] = damping_for_restitution_kg_s(knobs["restitution"], law["kn_N_m"],
                                                          m_eff)
    return contact


def setting_overrides(scene, knobs):
    """Dotted overrides (scene.load.apply_overrides) that turn the base scene into the setting."""
    knobs = full_knobs(knobs)
    contact = scaled_contact(scene, knobs)
    over = {}
    for kind in CONTACT_KINDS:
        for field, value in contact[kind].items():
            if value != scene["contact"][kind][field]:
                over[f"contact.{kind}.{field}"] = value
    trial = copy.deepcopy(scene)
    trial["contact"] = contact
    if knobs["dashpot"] != "explicit":
        over["numerics.dashpot"] = knobs["dashpot"]
        trial["numerics"]["dashpot"] = knobs["dashpot"]
    if knobs["dashpot_sweeps"] is not None:
        over["numerics.dashpot_sweeps"] = int(knobs["dashpot_sweeps"])
    over["numerics.dt_s"] = dt_at_bound_fraction_s(trial, knobs["dt_fraction"])
    over["numerics.snapshots"] = False
    if knobs["neighbor_skin_diameters"] is not None:
        over["numerics.neighbor_skin_m"] = knobs["neighbor_skin_diameters"] * \
            diameter_range_m(scene)[1]
    if knobs["ke_threshold_J"] is not None:
        over["end.kinetic_energy_per_particle_J"] = float(knobs["ke_threshold_J"])
    return over


def dt_bound_s(scene):
    """The tightest stability bound of a (resolved) scene."""
    return min(stability_bounds_s(scene).values())
