"""``fix print``, ``fix ave/time`` and ``fix ave/atom``; merged into FIX_STYLES."""
from __future__ import annotations

from ..core.errors import InputError
from ..integrate.ave_atom import AveAtom
from ..integrate.averages import GLOBAL_FORMS, PER_ATOM_FORMS, AveTime
from ..integrate.fix_print import FixPrint
from ..io.confine import policy_of
from .args import choice, expect, integer, keyword_pairs, yes_no

_PRINT_KEYS = ("file", "append", "screen", "title")
_AVE_TIME_KEYS = ("mode", "ave", "start", "off", "file", "append", "format", "title1", "title2",
                  "title3")
_NOT_AVAILABLE = {"overwrite": "the file grows by whole lines",
                  "colname": "the header names the values as written"}


def _every(tok: str, style: str, what: str) -> int:
    if tok.startswith("v_"):
        raise InputError(f"fix {style}: a variable {what} ('{tok}') is not available: give a "
                         "number of steps", token=tok)
    n = integer(tok, f"the {what} of fix {style}")
    if n < 1:
        raise InputError(f"fix {style}: {what} must be >= 1, got {n}", token=tok)
    return n


def fix_print(runner, fix_id, group, args):
    usage = 'fix ID group print N "text" [file F | append F] [screen yes|no] [title T]'
    expect(args, (2, None), usage)
    every = _every(args[0], "print", "N")
    path, append, screen, title = None, False, True, None
    for key, value in keyword_pairs(args[2:], _PRINT_KEYS, "fix print keyword"):
        if key in ("file", "append"):
            if path is not None:
                raise InputError("fix print takes one of 'file F' and 'append F'", token=key)
            path, append = value, key == "append"
        elif key == "screen":
            screen = yes_no(value, "fix print screen setting")
        else:
            title = value
    if path is not None:
        policy_of(runner.sim).check(path, f"fix print {'append' if append else 'file'}")
    runner.sim.add_fix(FixPrint(fix_id, every, args[1], path=path, append=append,
                                screen=screen, title=title, group=group))


def _values(args: list[str], style: str, forms, is_value) -> tuple[list[str], list[str]]:
    """The value words after Nfreq, and what follows them."""
    k = 0
    while k < len(args) and is_value(args[k]):
        k += 1
    if k == 0:
        got = f"'{args[0]}'" if args else "nothing"
        raise InputError(f"fix {style} needs at least one value after Nfreq, got {got}",
                         token=args[0] if args else style, allowed=forms)
    return args[:k], args[k:]


def _is_reference(word: str) -> bool:
    return word[:2] in ("c_", "f_", "v_")


def fix_ave_time(runner, fix_id, group, args):
    usage = ("fix ID group ave/time Nevery Nrepeat Nfreq value1 ... [mode scalar|vector] "
             "[ave one|running|window M] [start S] [off M] [file F | append F] [format F] "
             "[title1 T] ...")
    expect(args, (4, None), usage)
    nevery = _every(args[0], "ave/time", "Nevery")
    nrepeat = _every(args[1], "ave/time", "Nrepeat")
    nfreq = _every(args[2], "ave/time", "Nfreq")
    values, rest = _values(args[3:], "ave/time", GLOBAL_FORMS, _is_reference)
    opts = {"mode": "scalar", "ave": "one", "window": 0, "start": 0, "off": [], "file": None,
            "append": False, "format": None, "titles": [None, None, None]}
    i = 0
    while i < len(rest):
        key = rest[i]
        if key in _NOT_AVAILABLE:
            raise InputError(f"fix ave/time keyword '{key}' is not available "
                             f"({_NOT_AVAILABLE[key]})", token=key, allowed=_AVE_TIME_KEYS,
                             suggestion="")
        choice(key, _AVE_TIME_KEYS, "fix ave/time keyword")
        if i + 1 >= len(rest):
            raise InputError(f"fix ave/time keyword '{key}' needs a value", token=key)
        value = rest[i + 1]
        i += 2
        if key == "mode":
            opts["mode"] = choice(value, ("scalar", "vector"), "fix ave/time mode")
        elif key == "ave":
            opts["ave"] = choice(value, ("one", "running", "window"), "fix ave/time ave setting")
            if value == "window":
                if i >= len(rest):
                    raise InputError("fix ave/time 'ave window' needs the number of averages M",
                                     token="window")
                opts["window"] = integer(rest[i], "the window size M of fix ave/time")
                i += 1
        elif key == "start":
            opts["start"] = integer(value, "the start step of fix ave/time")
        elif key == "off":
            opts["off"].append(integer(value, "the value number M of fix ave/time off"))
        elif key in ("file", "append"):
            if opts["file"] is not None:
                raise InputError("fix ave/time takes one of 'file F' and 'append F'", token=key)
            opts["file"], opts["append"] = value, key == "append"
        elif key == "format":
            opts[key] = value
        else:
            opts["titles"][int(key[-1]) - 1] = value
    if opts["file"] is not None:
        policy_of(runner.sim).check(opts["file"], f"fix ave/time "
                                    f"{'append' if opts['append'] else 'file'}")
    fix = AveTime(fix_id, nevery, nrepeat, nfreq, values, group=group, **opts)
    fix.check(runner.sim, defined_only=True)
    runner.sim.add_fix(fix)


def fix_ave_atom(runner, fix_id, group, args):
    usage = "fix ID group ave/atom Nevery Nrepeat Nfreq value1 value2 ..."
    expect(args, (4, None), usage)
    nevery = _every(args[0], "ave/atom", "Nevery")
    nrepeat = _every(args[1], "ave/atom", "Nrepeat")
    nfreq = _every(args[2], "ave/atom", "Nfreq")
    values = args[3:]
    for word in values:
        if not (_is_reference(word) or word in PER_ATOM_FORMS):
            choice(word, PER_ATOM_FORMS, "fix ave/atom value")
    fix = AveAtom(fix_id, group, nevery, nrepeat, nfreq, values)
    fix.check(runner.sim, defined_only=True)
    runner.sim.add_fix(fix)


AVERAGE_FIX_STYLES = {
    "print": fix_print,
    "ave/time": fix_ave_time,
    "ave/atom": fix_ave_atom,
}
