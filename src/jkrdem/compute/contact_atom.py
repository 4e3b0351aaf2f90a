"""``compute ID group contact/atom [skin 0]`` and ``compute ID group contact/atom/gran``
(LIGGGHTS): per-atom number of particle–particle contacts, a per-atom vector (a count); 0 for
particles outside the group, whose partners may be in any group.

* ``contact/atom``: pairs that touch now: overlapping (|x_i − x_j| ≤ r_i + r_j) or held
  together by a JKR neck at a small negative overlap (jkrdem: the neck is a contact).
* ``contact/atom/gran``: every pair the pair style interacts through now, also bonded pairs
  that are apart (cohesion bond) — the rows of ``compute pair/gran/local``; its sum over all
  particles is twice their number.

Both read the pair style's current contacts (the table ``compute pair/gran/local`` lists); no
pair style, no run yet or particles added since the last run: 0 everywhere. LIGGGHTS' ``skin`` (counting pairs up to that gap
apart) is accepted with the value 0, its default.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, finite_number, unknown
from .base import Compute
from .pair_local import contact_table


class ContactAtom(Compute):
    style = "contact/atom"
    peratom_cols = 0
    reads_contact_table = True      # its kernel is compiled ahead at set-up (``precompile``)
    touching_only = True

    def __init__(self, id: str, group: str, args: list[str]):
        super().__init__(id, group)
        if self.touching_only and args:
            if args[0] != "skin":
                raise unknown(f"compute {self.style} keyword", args[0], ("skin",))
            if len(args) != 2:
                raise InputError(f"usage: compute ID group {self.style} [skin 0], got "
                                 f"{' '.join(args)}", token=args[-1])
            skin = finite_number(args[1], f"compute {self.style} skin")
            if skin != 0.0:
                raise InputError(f"compute {self.style} skin {args[1]}: only skin 0 is available "
                                 "in jkrdem (it counts the pair style's contacts, not pairs a "
                                 "gap apart)", token=args[1])
        elif args:
            raise InputError(f"compute {self.style} takes no arguments, got: {' '.join(args)}",
                             token=args[0])

    def compute_peratom(self, sim) -> np.ndarray:
        s = sim.state
        out = np.zeros(s.n)
        nl = getattr(sim, "neighbor", None)
        if nl is None or nl.start.shape[0] != s.n + 1:
            # no list yet, or particles added since it was built: its kernel would read past it
            return out
        t = contact_table(sim, "all")
        if t["id1"].size:
            keep = (t["delta"] >= 0.0) | t["neck"] if self.touching_only else slice(None)
            rows = s.index_of(np.concatenate([t["id1"][keep], t["id2"][keep]]))
            out += np.bincount(rows, minlength=s.n)
        out[(s.mask & sim.group_bit(self.group)) == 0] = 0.0
        return out


class ContactAtomGran(ContactAtom):
    style = "contact/atom/gran"
    touching_only = False
