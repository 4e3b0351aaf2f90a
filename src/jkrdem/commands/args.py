"""Shared helpers of the command translators: splitting a line, numbers, argument counts."""
from __future__ import annotations

import math
import os

from ..core.errors import InputError, unknown
from ..script.lexer import split_words, strip_comment


def split_line(line: str) -> list[str]:
    """Words of one command line, as the script front end splits them: ``#`` starts a comment
    outside quotes, a word that starts with a quote runs to the matching quote."""
    return split_words(strip_comment(line))


def number(tok: str, what: str) -> float:
    """A finite float, or InputError naming the token and what was expected."""
    try:
        value = float(tok)
    except ValueError:
        raise InputError(f"bad number '{tok}': expected {what}", token=tok) from None
    if not math.isfinite(value):
        raise InputError(f"bad number '{tok}': expected {what} (a finite number)", token=tok)
    return value


INT64_MAX = 2 ** 63 - 1      # counts, steps, seeds and ids end up in int64 arrays


def integer(tok: str, what: str) -> int:
    try:
        value = int(tok)
    except ValueError:
        raise InputError(f"bad integer '{tok}': expected {what}", token=tok) from None
    if abs(value) > INT64_MAX:
        raise InputError(f"integer '{tok}' is out of range: expected {what} of at most "
                         f"{INT64_MAX} in size", token=tok)
    return value


# what one particle costs, roughly: its state arrays, neighbour list entries and contact
# history (a measured 3000-sphere bed uses ~0.6 KiB each; doubled for the peaks of a rebuild)
BYTES_PER_PARTICLE = 1200


def memory_bytes() -> int:
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 16 * 2 ** 30


def check_particle_count(n: float, what: str, token: str) -> None:
    """Refuse, before anything is allocated, a command that would make more particles than
    the machine's memory holds (a lattice of 1e-6 spacing in a 1 cm box: 1e12 particles)."""
    mem = memory_bytes()
    if not n * BYTES_PER_PARTICLE <= mem:
        need = n * BYTES_PER_PARTICLE / 2 ** 30
        raise InputError(f"{what} makes about {n:.3g} particles, which need about {need:.3g} "
                         f"GiB of memory; this machine has {mem / 2 ** 30:.0f} GiB", token=token)


def expect(args: list[str], count: int | tuple[int, int | None], usage: str) -> None:
    """Exactly ``count`` arguments, or a (min, max) range with max None for "at least min";
    else InputError showing ``usage``."""
    lo, hi = (count, count) if isinstance(count, int) else count
    if len(args) < lo or (hi is not None and len(args) > hi):
        want = (str(lo) if lo == hi else f"at least {lo}" if hi is None else f"{lo} to {hi}")
        got = ": " + " ".join(args) if args else ""
        raise InputError(f"expected {want} argument{'s' * (hi != 1)} ({usage}), got "
                         f"{len(args)}{got}", token=args[-1] if args else None)


def choice(tok: str, allowed, what: str) -> str:
    if tok not in allowed:
        raise unknown(what, tok, allowed)
    return tok


def yes_no(tok: str, what: str) -> bool:
    return choice(tok, ("yes", "no"), what) == "yes"


def keyword_pairs(args: list[str], allowed, what: str) -> list[tuple[str, str]]:
    """``key value key value ...`` with every key in ``allowed``."""
    pairs = []
    for i in range(0, len(args), 2):
        key = choice(args[i], allowed, what)
        if i + 1 >= len(args):
            raise InputError(f"keyword '{key}' needs a value", token=key)
        pairs.append((key, args[i + 1]))
    return pairs


def options(runner, command: str, opts: list[str], allowed, lengths: bool = True) -> dict[str, str]:
    """Trailing ``key value`` options. ``units box|lattice`` is checked here. jkrdem reads the
    lengths a command gives in box units; LAMMPS reads them in lattice spacings unless
    ``units box`` is given, which is said once per command. ``lengths=False``: the command
    gives no lengths here (``create_atoms T box``), so the units change nothing."""
    given = dict(keyword_pairs(opts, allowed, f"{command} keyword"))
    if "units" in allowed:
        units = choice(given.get("units", "box"), ("box", "lattice"), f"{command} units")
        if lengths and ("units" not in given or units == "lattice"):
            why = "'units lattice'" if "units" in given else "no 'units box'"
            lattice = getattr(runner, "lattice", None)
            if lattice is None:
                lammps = ("LAMMPS would read its lengths in lattice spacings and, with no "
                          "'lattice' defined, refuse them")
            else:
                lammps = ("LAMMPS would read its lengths in spacings of the lattice "
                          f"(a = {lattice.spacing:g})")
            runner.note(f"{command}-units", f"note: '{command}' with {why}: {lammps}; jkrdem "
                        "reads them in box units (add 'units box' to say so)")
    return given
