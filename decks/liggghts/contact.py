"""The LIGGGHTS contact mapping, in one place: a scene's contact dict -> the variables of
decks/liggghts/contact_law.liggghts, which both LIGGGHTS decks include (pile.liggghts and
verify/contact.liggghts), and that file itself copied into the work directory.

Materials: type 1 = particles, type 2 = walls; the property/global peratomtypepair matrices
carry particle-particle (1-1) and particle-wall (1-2, 2-1) coefficients.  The law:
`hooke/stiffness` with absolute damping (the dashpot force is cn v itself), `tangential
history` with tangential damping, limitForce = the scene's clip_attractive_normal, and
`rolling_friction epsd2` with coefficientRollingFriction = the scene's rolling_friction when
either contact kind has mu_r > 0 (left out otherwise: the deck is then the one before rolling
friction, line for line in its effect).  Measured: with `rolling_friction epsd2` forced on at
mu_r = 0 the quick LIGGGHTS verification (cases 1-7, 112 readings, every trajectory) is
bit-identical too, so leaving it out is caution, not a need.
"""
import shutil
from pathlib import Path

from scene.derived import rolling_friction

CONTACT_LAW_DECK = Path(__file__).resolve().parent / "contact_law.liggghts"
LAW_FIELDS = {"kn": "kn_N_m", "kt": "kt_N_m", "cn": "cn_kg_s", "ct": "ct_kg_s",
              "friction": "friction"}


def number(value):
    """A float as LIGGGHTS reads it back exactly (repr round-trips a Python float)."""
    return repr(float(value))


def uses_rolling(contact):
    return any(rolling_friction(contact[k]) > 0 for k in ("particle_particle", "particle_wall"))


def contact_variables(contact, clip_attractive_normal):
    """{variable name: value text} of contact_law.liggghts (strings quoted where they hold
    spaces, as an index variable needs)."""
    v = {}
    for kind, tag in (("particle_particle", "pp"), ("particle_wall", "pw")):
        law = contact[kind]
        for short, field in LAW_FIELDS.items():
            unit = field[len(short):] if field != "friction" else ""
            v[f"{short}_{tag}{unit}"] = number(law[field])
        v[f"rolling_friction_{tag}"] = number(rolling_friction(law))
    model = "model hooke/stiffness tangential history"
    if uses_rolling(contact):
        model += " rolling_friction epsd2"
    v["contact_model"] = f'"{model}"'
    v["contact_options"] = ('"absolute_damping on tangential_damping on limitForce '
                            f'{"on" if clip_attractive_normal else "off"}"')
    return v


def copy_contact_law(work_dir):
    """Put contact_law.liggghts into the work directory, where the decks include it."""
    return shutil.copyfile(CONTACT_LAW_DECK, Path(work_dir) / CONTACT_LAW_DECK.name)
