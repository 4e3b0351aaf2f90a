"""``fix check/timestep/gran`` and ``fix adapt``; merged into FIX_STYLES."""
from __future__ import annotations

from ..core.errors import InputError
from ..integrate.monitors import AdaptDiameter, CheckTimestep
from .args import choice, expect, integer, number, yes_no


def fix_check_timestep_gran(runner, fix_id, group, args):
    usage = "fix ID group check/timestep/gran N fraction_rayleigh fraction_hertz [warn yes|no]"
    expect(args, (3, 5), usage)
    warn = True
    if len(args) > 3:
        expect(args[3:], 2, "warn yes|no")
        choice(args[3], ("warn",), "check/timestep/gran keyword")
        warn = yes_no(args[4], "warn setting")
    runner.sim.add_fix(CheckTimestep(fix_id, integer(args[0], "the check interval N"),
                                     number(args[1], "the Rayleigh fraction"),
                                     number(args[2], "the Hertz fraction"), warn, group))


def fix_adapt(runner, fix_id, group, args):
    usage = "fix ID group adapt N atom diameter v_name [reset yes|no]"
    expect(args, (4, None), usage)
    every = integer(args[0], "the adapt interval N")
    if args[1] != "atom":
        raise InputError(f"fix adapt '{args[1]}': only per-atom adaptation ('atom diameter "
                         "v_name') is available", token=args[1], allowed=["atom"])
    choice(args[2], ("diameter",), "fix adapt atom attribute")
    if not args[3].startswith("v_"):
        raise InputError(f"fix adapt: the new diameter must be an atom variable v_name, got "
                         f"'{args[3]}'", token=args[3])
    reset = False
    rest = args[4:]
    for i in range(0, len(rest), 2):
        key = choice(rest[i], ("reset", "mass", "scale"), "fix adapt keyword")
        if i + 1 >= len(rest):
            raise InputError(f"fix adapt keyword '{key}' needs a value", token=key)
        if key == "reset":
            reset = yes_no(rest[i + 1], "reset setting")
        elif key == "mass" and not yes_no(rest[i + 1], "mass setting"):
            raise InputError("fix adapt mass no is not available: the mass follows the diameter "
                             "at constant density", token=rest[i + 1])
        elif key == "scale" and yes_no(rest[i + 1], "scale setting"):
            raise InputError("fix adapt scale yes is not available", token=rest[i + 1])
    runner.sim.add_fix(AdaptDiameter(fix_id, every, args[3][2:], reset, group))


MONITOR_FIX_STYLES = {
    "check/timestep/gran": fix_check_timestep_gran,
    "adapt": fix_adapt,
}
