"""``pair_style gran model ...`` and ``pair_coeff * *``."""
from __future__ import annotations

from ..contact.model import parse_model
from ..core.errors import InputError, unknown

PAIR_STYLES = ("gran",)


def cmd_pair_style(runner, args):
    if not args:
        raise InputError("pair_style needs a style: pair_style gran model <normal> ...",
                         allowed=PAIR_STYLES)
    style = args[0]
    if style.startswith("gran/"):
        raise InputError(f"the old pair style '{style}' is not supported; write "
                         "pair_style gran model hertz|hooke|jkr ... (material properties come "
                         "from fix property/global)", token=style, allowed=PAIR_STYLES,
                         suggestion="")
    if style not in PAIR_STYLES:
        raise unknown("pair style", style, PAIR_STYLES)
    if len(args) < 2 or args[1] != "model":
        got = f"'{args[1]}'" if len(args) > 1 else "nothing"
        raise InputError(f"pair_style gran needs the word 'model' next (pair_style gran model "
                         f"<normal> ...), got {got}", token=args[1] if len(args) > 1 else style,
                         suggestion="model" if len(args) > 1 and args[1].lower() == "model"
                         else None)
    runner.sim.set_pair_model(parse_model(args[1:]))


def cmd_pair_coeff(runner, args):
    if args != ["*", "*"]:
        raise InputError(f"LIGGGHTS takes no coefficients here: write 'pair_coeff * *'; the "
                         f"coefficients come from fix property/global (got 'pair_coeff "
                         f"{' '.join(args)}')", token=" ".join(args))
    if runner.sim.pair is None:
        raise InputError("pair_coeff comes after pair_style", token="pair_coeff")
