"""Layout of the per-contact history row (one row per neighbour-list entry or per
particle and wall). Vector columns change sign when the pair is stored the other way round
(j, i), which ``FLIP_ON_SWAP`` tells the neighbour layer when it carries history over.

Two blocks. The *contact* block (columns ``[0, CONTACT_END)``) belongs to the normal, tangential
and rolling models and is cleared when the contact ends. The *bond* block (``[CONTACT_END,
HIST_LEN)``, docs/spec.md §7) belongs to ``cohesion bond`` and lives as long as the bond,
whether or not the spheres touch; only pair contacts use it (walls hold no bonds).

A row only needs the columns its model combination touches (``row_length``, from the
sub-models' declared history columns): the neighbour list of a plain hertz/jkr model keeps 5
columns, as before rolling and bonds existed, so the common case pays nothing for them. Another
cohesion model owns the bond block's columns from ``BOND`` on; its first column marks a live
state that the neighbour layer carries over a rebuild (as it does a bond).
"""
import numpy as np

# -- contact block -------------------------------------------------------------------------
XI0, XI1, XI2 = 0, 1, 2   # tangential spring ξ, i-side (flips on swap)
ACTIVE = 3                # 1.0 while in contact (for jkr/general: the "in JKR contact" flag)
RADIUS = 4                # contact radius a at the last step (warm start for the JKR solve)
MR0, MR1, MR2 = 5, 6, 7   # rolling_friction epsd2: spring torque on i (flips on swap)
SUPPRESS = 8              # 1.0: a bond broke while the spheres touched; disableNormalWhenBonded
                          # keeps the normal force off until this contact ends (docs/spec.md §7)
CONTACT_END = 9
# -- bond block (cohesion bond, docs/spec.md §7) ---------------------------------------------
BOND = 9                  # 1.0 while the pair holds an intact bond
BOND_L0 = 10              # centre distance when the bond was created
BFT0, BFT1, BFT2 = 11, 12, 13   # shear force on i, built up incrementally (flips on swap)
BTN0, BTN1, BTN2 = 14, 15, 16   # twisting moment on i, along n (flips on swap)
BTT0, BTT1, BTT2 = 17, 18, 19   # bending moment on i, ⊥ n (flips on swap)
HIST_LEN = 20

BASE_LEN = 5              # ξ, active flag and contact radius: every model
ROLLING_LEN = 8           # + the epsd2 spring torque

FLIP_ON_SWAP = np.zeros(HIST_LEN, dtype=np.bool_)
FLIP_ON_SWAP[[XI0, XI1, XI2, MR0, MR1, MR2, BFT0, BFT1, BFT2, BTN0, BTN1, BTN2,
              BTT0, BTT1, BTT2]] = True


def row_length(model) -> int:
    """History columns a row needs for ``model`` (a ContactModel): the contact block and every
    column the chosen sub-models declare (``declare.py``), so the composed kernel of that model
    touches no column at or beyond this."""
    from .registry import chosen    # the registry imports the sub-models, which import this
    return max([BASE_LEN] + [d.row_length for d in chosen(model)])
