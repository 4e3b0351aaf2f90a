"""Script variables (the LAMMPS ``variable`` command) and ``$`` substitution.

Styles and the LAMMPS rules they follow:

* ``index v1 v2 ...`` — the current value; ``next`` moves on; when exhausted the variable is
  deleted and the next ``jump`` is skipped. Defining it again is ignored.
* ``loop N`` / ``loop N1 N2`` [``pad``] — the integers N1..N (from 1); like ``index`` otherwise.
* ``string text`` — ``$`` references in the text are substituted when it is defined; a later
  ``string`` definition replaces it.
* ``equal formula`` — re-evaluated every time it is used; a later definition replaces it.
* ``atom formula`` — per-particle, evaluated over the particles by :meth:`Variables.evaluate_atom`
  (``x y z vx vy vz fx fy fz radius mass type id``); ``${name}`` and ``v_name`` in an equal
  formula are refused, as in LAMMPS.
* ``getenv NAME`` — the environment variable (empty when unset).
* ``name delete`` — removes it (no error if it does not exist).

Re-defining a variable with a different style is an error, as in LAMMPS ("cannot redefine"),
except for variables given on the command line (``-var NAME v1 ...``): those are ``index``
variables and every definition the script makes for the same name is ignored, so the command
line always wins (LAMMPS would refuse a different style; jkrdem keeps the command-line value and
says so once).
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import InputError, did_you_mean, unknown
from . import group_functions
from .formula import CONSTANTS, Formula
from .lexer import quoted_span

STYLES = ("index", "loop", "string", "equal", "atom", "getenv", "delete")
_UNSUPPORTED = ("world", "universe", "uloop", "file", "atomfile", "format", "python", "timer",
                "internal", "vector")
# LAMMPS "atom value" references: x[5] is the x coordinate of the particle with id 5
_ATOM_VALUE = re.compile(r"^(id|type|mass|radius|x|y|z|vx|vy|vz|fx|fy|fz|omegax|omegay|omegaz)"
                         r"\[(\d+)\]$")
_PER_ATOM = ("id", "type", "mass", "radius", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz",
             "omegax", "omegay", "omegaz")
_FALLBACK_THERMO = ("step", "atoms", "time", "dt")
_IMMEDIATE_FORMAT = re.compile(r"^%[0-9 ]*\.[0-9]+[efgEFG]$")
_NAME = re.compile(r"^[A-Za-z0-9_]+$")
# Chains of variables are ordinary in parameter studies; the limit only keeps Python's own
# recursion (several frames per level) clear of the interpreter's limit.
_MAX_NESTING = 100


@dataclass
class Variable:
    style: str
    values: list[str]            # index: the values; string/equal/atom: [text]; getenv: [name]
    which: int = 0               # index/loop: position (loop: the current value - 1)
    last: int = 0                # loop: the last value
    pad: int = 0                 # loop pad width (0 = no padding)
    command_line: bool = False
    _formula: Formula | None = field(default=None, repr=False)


class Variables:
    """The variables of one script run (``sim.variables``).

    ``command_line`` maps names to the values of ``-var NAME v1 v2 ...``.
    """

    def __init__(self, sim=None, command_line: dict[str, list[str]] | None = None):
        self.sim = sim
        self._vars: dict[str, Variable] = {}
        self._evaluating: list[str] = []     # the chain of variables now being evaluated
        self._kept_notes: set[str] = set()
        self.notes: list[str] = []     # said once each (the script runner logs them)
        for name, values in (command_line or {}).items():
            values = [str(v) for v in ([values] if isinstance(values, str) else values)]
            if not values:
                raise InputError(f"-var {name} needs at least one value", token=name)
            self._check_name(name)
            self._vars[name] = Variable("index", values, command_line=True)

    # -- the variable command -------------------------------------------------------------
    def __contains__(self, name: str) -> bool:
        return name in self._vars

    def names(self) -> list[str]:
        return list(self._vars)

    def style(self, name: str) -> str:
        return self._get(name).style

    def define(self, args: list[str]) -> None:
        """``variable NAME STYLE args...`` (``args`` without the word ``variable``)."""
        if len(args) < 2:
            raise InputError("expected at least 2 arguments (variable NAME STYLE args...), got "
                             f"{len(args)}", token=args[-1] if args else None)
        name, style, rest = args[0], args[1], args[2:]
        if style == "delete":
            if rest:
                raise InputError(f"'variable {name} delete' takes no more arguments, got "
                                 f"'{rest[0]}'", token=rest[0])
            self._vars.pop(name, None)
            return
        if style in _UNSUPPORTED:
            raise InputError(f"variable style '{style}' is not supported in jkrdem",
                             token=style, allowed=STYLES, suggestion="")
        if style not in STYLES:
            raise unknown("variable style", style, STYLES)
        self._check_name(name)
        old = self._vars.get(name)
        if old is not None and old.command_line:
            if style != "index" and name not in self._kept_notes:
                self._kept_notes.add(name)
                self.notes.append(f"note: variable {name} was given on the command line (-var); "
                                  f"its value '{self.value(name)}' is kept and this '{style}' "
                                  "definition is ignored")
            return
        if style in ("index", "loop") and old is not None:
            return                   # LAMMPS: an existing index/loop variable is kept
        if old is not None and old.style != style:
            raise InputError(f"cannot redefine variable '{name}' ({old.style}) as {style}; "
                             f"delete it first: variable {name} delete", token=name)
        if style == "index":
            if not rest:
                raise InputError(f"variable {name} index needs at least one value", token=style)
            var = Variable("index", list(rest))
        elif style == "loop":
            var = self._loop(name, rest)
        else:
            if len(rest) != 1:
                what = {"getenv": "the name of an environment variable"}.get(style, "one word")
                hint = (f"; put it in quotes: variable {name} {style} \"{' '.join(rest)}\""
                        if len(rest) > 1 and style != "getenv" else "")
                raise InputError(f"variable {name} {style} takes {what}, got {len(rest)} "
                                 f"argument{'s' * (len(rest) != 1)}{hint}",
                                 token=rest[-1] if rest else style)
            text = rest[0]
            if style == "string":
                text = self.substitute(text)
            var = Variable(style, [text])
            if style in ("equal", "atom"):
                var._formula = Formula(text)          # syntax is checked where it is defined
        self._vars[name] = var

    def _loop(self, name: str, rest: list[str]) -> Variable:
        usage = f"variable {name} loop N | N1 N2 [pad]"
        pad = bool(rest) and rest[-1] == "pad"
        nums = rest[:-1] if pad else rest
        if len(nums) not in (1, 2):
            raise InputError(f"expected 1 or 2 numbers ({usage}), got {len(nums)}",
                             token=rest[-1] if rest else "loop")
        ints = []
        for tok in nums:
            try:
                ints.append(int(tok))
            except ValueError:
                raise InputError(f"bad integer '{tok}' in {usage}", token=tok) from None
        first, last = (1, ints[0]) if len(ints) == 1 else ints
        if last < 1 or first > last or first < 0 or last >= 2 ** 63:
            raise InputError(f"bad loop range {first}..{last} ({usage}: 1 <= N < 2^63, "
                             "N1 <= N2)",
                             token=nums[-1])
        return Variable("loop", [], which=first - 1, last=last, pad=len(str(last)) if pad else 0)

    @staticmethod
    def _check_name(name: str) -> None:
        if not _NAME.match(name):
            raise InputError(f"variable name '{name}' may contain only letters, digits and "
                             "underscores", token=name)

    def delete(self, name: str) -> None:
        self._vars.pop(name, None)

    def next(self, names: list[str]) -> bool:
        """``next NAME ...``: advance each; True if one was exhausted (and so deleted)."""
        if not names:
            raise InputError("next needs at least one variable name", token="next")
        styles = set()
        for k, name in enumerate(names):
            if name in names[:k]:
                raise InputError(f"variable '{name}' is named twice in next", token=name)
            var = self._get(name)
            if var.style not in ("index", "loop"):
                raise InputError(f"next works on index and loop variables; '{name}' is "
                                 f"{var.style}", token=name)
            styles.add(var.style)
        if len(styles) > 1:
            raise InputError("all variables of one next command must have the same style",
                             token=names[-1])
        exhausted = False
        for name in names:
            var = self._vars[name]
            var.which += 1
            if var.which >= (var.last if var.style == "loop" else len(var.values)):
                exhausted = True
                del self._vars[name]
        return exhausted

    # -- values ----------------------------------------------------------------------------
    def _get(self, name: str) -> Variable:
        var = self._vars.get(name)
        if var is None:
            raise InputError(f"undefined variable '{name}'", token=name,
                             suggestion=did_you_mean(name, self._vars))
        return var

    def value(self, name: str) -> str:
        """The text ``${name}`` stands for (equal variables: ``%.15g`` of the value)."""
        var = self._get(name)
        if var.style == "index":
            return var.values[var.which]
        if var.style == "loop":
            return str(var.which + 1).zfill(var.pad)
        if var.style == "string":
            return var.values[0]
        if var.style == "getenv":
            return os.environ.get(var.values[0], "")
        if var.style == "equal":
            return "%.15g" % self.number(name)
        raise InputError(f"atom-style variable '{name}' has one value per particle and cannot be "
                         "substituted with $", token=name)

    def number(self, name: str) -> float:
        """The numeric value of a variable, as ``v_name`` in a formula: equal variables are
        evaluated; index, loop, string and getenv values are read as formulas."""
        var = self._get(name)
        if var.style == "atom":
            raise InputError(f"atom-style variable '{name}' has one value per particle; it "
                             "cannot be used where one number is needed", token=name)
        self._enter(name)
        try:
            if var.style == "equal":
                return float(var._formula.evaluate(self._resolve_scalar))
            text = self.value(name)
            try:
                return float(Formula(text).evaluate(self._resolve_scalar))
            except InputError:
                raise InputError(f"variable '{name}' ({var.style}) is '{text}', which is not a "
                                 "number", token=name) from None
        finally:
            self._evaluating.pop()

    def _enter(self, name: str) -> None:
        if name in self._evaluating:
            cycle = self._evaluating[self._evaluating.index(name):] + [name]
            raise InputError(f"variable '{name}' refers to itself: " + " -> ".join(cycle),
                             token=name)
        if len(self._evaluating) >= _MAX_NESTING:
            raise InputError(f"variable '{name}' is reached through more than {_MAX_NESTING} "
                             "nested variables (" + " -> ".join(self._evaluating[:3]) + " -> ...); "
                             "evaluate part of the chain into an immediate value $(...)",
                             token=name)
        self._evaluating.append(name)

    def evaluate(self, text: str) -> float:
        """An equal-style formula, now (``$(...)``; ``v_name`` for variables)."""
        return float(Formula(text).evaluate(self._resolve_scalar))

    def evaluate_boolean(self, text: str) -> float:
        """An ``if`` condition: 1.0 or 0.0 (any nonzero number counts as true)."""
        value = Formula(text, boolean=True).evaluate(self._resolve_scalar)
        if isinstance(value, str):
            raise InputError(f"the condition '{text}' is the word '{value}', not a comparison",
                             token=value)
        return value

    def formula(self, name: str) -> str:
        """The stored formula of an equal or atom variable."""
        var = self._get(name)
        if var.style not in ("equal", "atom"):
            raise InputError(f"variable '{name}' is {var.style}, not equal or atom", token=name)
        return var.values[0]

    def evaluate_atom(self, name: str) -> np.ndarray:
        """An atom-style (or equal-style) variable over the particles, one value per particle
        row of ``sim.state`` (rows, not id order)."""
        var = self._get(name)
        if var.style not in ("atom", "equal"):
            raise InputError(f"variable '{name}' is {var.style}; a per-particle value needs an "
                             "atom or equal variable", token=name)
        n = self.sim.state.n if self.sim is not None else 0
        value = var._formula.evaluate(self._resolve_atom, array=True)
        return np.broadcast_to(np.asarray(value, dtype=np.float64), (n,)).copy()

    # -- names in formulas -----------------------------------------------------------------
    def _resolve_scalar(self, word: str) -> float:
        if "(" in word and group_functions.parse(word):   # handed over as 'xcm(all,z)'
            return group_functions.evaluate(self.sim, word)
        if word.startswith("v_"):
            name = word[2:]
            if name not in self._vars:
                raise InputError(f"undefined variable '{name}' (as '{word}' in a formula)",
                                 token=name, suggestion=_prefixed(did_you_mean(name, self._vars)))
            return self.number(name)
        m = _ATOM_VALUE.match(word)
        if m:
            return self._atom_value(m.group(1), int(m.group(2)))
        if word in self._vars:
            raise InputError(f"'{word}' in a formula: a variable is written v_{word} there (or "
                             f"${{{word}}})", token=word, suggestion=f"v_{word}")
        return self._thermo(word)

    def _thermo(self, word: str) -> float:
        sim = self.sim
        if sim is None:
            raise InputError(f"'{word}' in a formula needs a simulation", token=word)
        try:
            from ..io.thermo import thermo_keyword
        except ImportError:
            thermo_keyword = None
        if thermo_keyword is not None:
            return float(thermo_keyword(sim, word))
        if word == "step":
            return float(sim.step)
        if word == "atoms":
            return float(sim.state.n)
        if word == "time":
            return float(sim.time)
        if word == "dt":
            return float(sim.dt)
        allowed = list(_FALLBACK_THERMO) + ["PI"] + [f"v_{n}" for n in self._vars]
        raise unknown("name in formula", word, allowed)

    def _atom_value(self, key: str, pid: int) -> float:
        s = self._state()
        rows = np.flatnonzero(s.id == pid)
        if rows.size == 0:
            raise InputError(f"no particle has id {pid} (in '{key}[{pid}]')", token=f"{key}[{pid}]")
        return float(self._per_atom(key)[rows[0]])

    def _state(self):
        if self.sim is None:
            raise InputError("particle values in a formula need a simulation")
        return self.sim.state

    def _per_atom(self, key: str) -> np.ndarray:
        s = self._state()
        if key in ("x", "y", "z"):
            return s.x[:, "xyz".index(key)]
        if key in ("vx", "vy", "vz"):
            return s.v[:, "xyz".index(key[1])]
        if key in ("fx", "fy", "fz"):
            return s.f[:, "xyz".index(key[1])]
        if key.startswith("omega"):
            return s.omega[:, "xyz".index(key[-1])]
        return getattr(s, key).astype(np.float64)

    def _resolve_atom(self, word: str):
        if word in _PER_ATOM:
            return self._per_atom(word).copy()
        if word.startswith("v_") and word[2:] in self._vars \
                and self._vars[word[2:]].style == "atom":
            self._enter(word[2:])
            try:
                return self._vars[word[2:]]._formula.evaluate(self._resolve_atom, array=True)
            finally:
                self._evaluating.pop()
        if word.startswith(("c_", "f_")):
            from ..compute.base import column, parse_reference, peratom_source
            ref = parse_reference(word)
            source = None
            if ref is not None:
                table = self.sim.computes if ref.kind == "c" else self.sim.fixes
                source = table.get(ref.name)
                if ref.kind == "c" and source is None:
                    from ..compute.base import get_compute
                    get_compute(self.sim, ref.name, word)
            if getattr(source, "peratom_cols", None) is not None:
                return np.asarray(column(np.asarray(peratom_source(self.sim, ref, word)
                                                    .compute_peratom(self.sim)), ref),
                                  dtype=np.float64)
        return self._resolve_scalar(word)

    # -- substitution ----------------------------------------------------------------------
    def substitute(self, text: str) -> str:
        """Replace ``$x``, ``${name}`` and ``$(formula[:format])`` outside quotes (LAMMPS
        ``Input::substitute``; the text that is put in is not scanned again)."""
        out: list[str] = []
        i, n = 0, len(text)
        while i < n:
            ch = text[i]
            if ch in "'\"":
                end = quoted_span(text, i)
                out.append(text[i:end])
                i = end
            elif ch != "$":
                j = i
                while j < n and text[j] not in "$'\"":
                    j += 1
                out.append(text[i:j])
                i = j
            elif i + 1 >= n:
                raise InputError("'$' at the end of the line: write $x, ${name} or $(formula)",
                                 token="$")
            elif text[i + 1] == "{":
                end = text.find("}", i + 2)
                if end < 0:
                    raise InputError(f"missing '}}' after '{text[i:].strip()}'", token=text[i:])
                out.append(self.value(text[i + 2:end]))
                i = end + 1
            elif text[i + 1] == "(":
                end = _matching_paren(text, i + 1)
                out.append(self._immediate(text[i + 2:end]))
                i = end + 1
            else:
                name = text[i + 1]
                if not (name.isalnum() or name == "_"):
                    raise InputError(f"'${name}' is not a variable reference: write $x, ${{name}} "
                                     "or $(formula)", token="$" + name)
                out.append(self.value(name))
                i += 2
        return "".join(out)

    def _immediate(self, body: str) -> str:
        fmt = "%.20g"
        colon = body.rfind(":")
        if colon >= 0 and body[colon + 1:colon + 2] == "%":
            fmt = body[colon + 1:]
            body = body[:colon]
            if not _IMMEDIATE_FORMAT.match(fmt):
                raise InputError(f"bad format '{fmt}' in $({body}:{fmt}): use one like %.6g, "
                                 "%10.3f or %.4e", token=fmt)
        try:
            value = self.evaluate(body)
        except InputError as err:
            if not (self._lenient() and _RUN_DEPENDENT.search(err.message)):
                raise
            value = math.nan
        if not math.isfinite(value):
            if self._lenient():
                # jkrdem check runs nothing: a value that needs particles or a run is unknown
                self.notes.append(f"note: check: $({body}) depends on the run; not evaluated")
                return "0"
            raise InputError(f"$({body}) is not a finite number", token=body)
        return fmt % value

    def _lenient(self) -> bool:
        return self.sim is not None and getattr(self.sim, "check_mode", False)


# evaluation errors that only say the run has not happened (check mode): not script mistakes
_RUN_DEPENDENT = re.compile(r"divide by 0|no particle has id|not a finite number")


def _matching_paren(text: str, open_at: int) -> int:
    depth = 0
    for j in range(open_at, len(text)):
        if text[j] == "(":
            depth += 1
        elif text[j] == ")":
            depth -= 1
            if depth == 0:
                return j
    raise InputError(f"missing ')' in '{text[open_at - 1:].strip()}'", token=text[open_at - 1:])


def _prefixed(name: str | None) -> str | None:
    return f"v_{name}" if name else None


__all__ = ["Variables", "Variable", "STYLES", "CONSTANTS"]
