"""Formulas of ``equal``/``atom`` variables, of ``$(...)`` and of ``if`` conditions.

A small recursive-descent parser (no ``eval``) with the LAMMPS rules:

* numbers ``2``, ``0.5``, ``1e-5``; parentheses; ``PI`` and LAMMPS' other constants
  (``yes no on off true false`` are 1 and 0);
* operators, from loosest to tightest, all left-associative as in LAMMPS:
  ``|| |^`` < ``&&`` < ``== !=`` < ``< <= > >=`` < ``+ -`` < ``* / %`` < ``^`` < unary ``- !``;
  so, as in LAMMPS, ``-2^2`` is 4 and ``2^3^2`` is 64; comparisons and logic give 1 or 0;
* functions ``sqrt exp ln log`` (base 10) ``abs sin cos tan asin acos atan atan2 floor ceil round
  min max``; the LAMMPS group functions ``count mass xcm vcm fcm bound ke gyration`` with word
  arguments (:mod:`.group_functions`), handed to the resolver as their text ``xcm(all,z)``;
* any other name (``step``, ``v_a``, ``c_ke``, ``x[3]``) is looked up by the caller's resolver.

In a *Boolean* formula (the ``if`` command) a bare name that is not a function call is a string,
as LAMMPS has it, so ``"${MODEL} == jkr"`` compares two words; strings allow only ``==``/``!=``.
"""
from __future__ import annotations

import math
import re
from typing import Callable

import numpy as np

from ..core.errors import InputError, did_you_mean
from .group_functions import GROUP_FUNCTIONS, NOT_AVAILABLE, check_call

CONSTANTS = {"PI": math.pi, "yes": 1.0, "no": 0.0, "on": 1.0, "off": 0.0, "true": 1.0,
             "false": 0.0}
FUNCTIONS = {"sqrt": 1, "exp": 1, "ln": 1, "log": 1, "abs": 1, "sin": 1, "cos": 1, "tan": 1,
             "asin": 1, "acos": 1, "atan": 1, "atan2": 2, "floor": 1, "ceil": 1, "round": 1,
             "min": 2, "max": 2}
_LEVELS = (("||", "|^"), ("&&",), ("==", "!="), ("<", "<=", ">", ">="), ("+", "-"),
           ("*", "/", "%"), ("^",))
_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*(?:\[[^\]\s]*\])?)
  | (?P<op>==|!=|<=|>=|&&|\|\||\|\^|[<>!+\-*/%^(),])
""", re.VERBOSE)

Resolver = Callable[[str], "float | np.ndarray"]

# The parser and the evaluator recurse; these keep them far from Python's recursion limit
# (a formula of 3000 parentheses was a RecursionError) with room for chains of variables.
_MAX_NESTING = 64          # parentheses, signs and function calls inside each other
_MAX_TREE_DEPTH = 256      # operations that wait on each other (a + b + c ... is one per term)


class Formula:
    """A parsed formula; :meth:`evaluate` may be called many times (equal variables re-evaluate
    each time they are used). ``boolean=True`` parses an ``if`` condition."""

    def __init__(self, text: str, *, boolean: bool = False):
        self.text = text
        self.boolean = boolean
        self._tokens = _tokenize(text)
        self._pos = 0
        self._nesting = 0
        self.tree = self._level(0)
        kind, value, at = self._tokens[self._pos]
        if kind != "end":
            self._fail(f"unexpected '{value}'", at)
        del self._tokens
        if _tree_depth(self.tree) > _MAX_TREE_DEPTH:
            raise InputError(f"formula '{_shorten(text)}' chains more than {_MAX_TREE_DEPTH} "
                             "operations; split it over several variables", token=_shorten(text))

    # -- parsing ------------------------------------------------------------------------
    def _fail(self, what: str, at: int):
        raise InputError(f"bad formula '{self.text}': {what} at character {at + 1}",
                         token=self.text)

    def _peek(self):
        return self._tokens[self._pos]

    def _take(self):
        tok = self._tokens[self._pos]
        self._pos += 1
        return tok

    def _level(self, k: int):
        if k == len(_LEVELS):
            return self._unary()
        left = self._level(k + 1)
        while True:
            kind, value, _ = self._peek()
            if kind != "op" or value not in _LEVELS[k]:
                return left
            self._take()
            left = ("bin", value, left, self._level(k + 1))

    def _nest(self, at: int) -> None:
        self._nesting += 1
        if self._nesting > _MAX_NESTING:
            raise InputError(f"formula '{_shorten(self.text)}' nests parentheses, signs or "
                             f"functions more than {_MAX_NESTING} deep (at character {at + 1})",
                             token=_shorten(self.text))

    def _unary(self):
        kind, value, at = self._peek()
        if kind == "op" and value in ("-", "+", "!"):
            self._take()
            self._nest(at)
            operand = self._unary()
            self._nesting -= 1
            return ("un", value, operand)
        return self._primary()

    def _primary(self):
        kind, value, at = self._take()
        if kind == "num":
            return ("num", float(value))
        if kind == "op" and value == "(":
            self._nest(at)
            inner = self._level(0)
            self._close(at)
            self._nesting -= 1
            return inner
        if kind == "name":
            nkind, nvalue, _ = self._peek()
            if nkind == "op" and nvalue == "(":
                return self._call(value, at)
            if value in CONSTANTS and not self.boolean:
                return ("num", CONSTANTS[value])
            return ("str" if self.boolean else "name", value)
        found = "the end of the formula" if kind == "end" else f"'{value}'"
        self._fail(f"expected a number, a name or '(' but found {found}", at)

    def _close(self, opened_at: int):
        kind, value, _ = self._take()
        if kind != "op" or value != ")":
            found = "the end of the formula" if kind == "end" else f"'{value}'"
            raise InputError(f"bad formula '{self.text}': missing ')' for the '(' at character "
                             f"{opened_at + 1} (found {found})", token=self.text)

    def _call(self, name: str, at: int):
        if name in GROUP_FUNCTIONS or name in NOT_AVAILABLE:
            return ("name", check_call(name, self._words(name)))
        if name not in FUNCTIONS:
            known = sorted(FUNCTIONS) + sorted(GROUP_FUNCTIONS)
            raise InputError(f"bad formula '{self.text}': unknown function '{name}()'",
                             token=name, allowed=known, suggestion=did_you_mean(name, known))
        _, _, open_at = self._take()
        self._nest(open_at)
        args = [self._level(0)]
        while self._peek()[:2] == ("op", ","):
            self._take()
            args.append(self._level(0))
        self._close(open_at)
        self._nesting -= 1
        if len(args) != FUNCTIONS[name]:
            want = FUNCTIONS[name]
            self._fail(f"{name}() takes {want} argument{'s' * (want != 1)}, got {len(args)}", at)
        return ("call", name, args)

    def _words(self, name: str) -> list[str]:
        """The comma-separated words of a group function's parentheses, as written."""
        _, _, open_at = self._take()
        while True:
            kind, value, at = self._take()
            if kind == "end":
                self._pos -= 1
                self._close(open_at)          # raises: missing ')'
            if kind == "op" and value == "(":
                self._fail(f"the arguments of {name}() are words (IDs, x|y|z ...), not "
                           "formulas", at)
            if kind == "op" and value == ")":
                return [w.strip() for w in self.text[open_at + 1:at].split(",")]

    # -- evaluation -----------------------------------------------------------------------
    def evaluate(self, resolve: Resolver, *, array: bool = False):
        """The value: a float (an ``np.ndarray`` when ``array`` and names give per-particle
        arrays); a Boolean formula may also give a string."""
        try:
            return _Evaluator(self.text, resolve, array).value(self.tree)
        except RecursionError:
            # long formulas inside long chains of variables; each alone is within the limits
            raise InputError(f"formula '{_shorten(self.text)}' is reached through too many "
                             "nested variables and operations to evaluate; evaluate parts of "
                             "it into immediate values $(...)", token=_shorten(self.text)) from None

    def names(self) -> list[str]:
        """Every name the formula looks up (not constants or functions)."""
        out: list[str] = []

        def walk(node):
            if node[0] == "name":
                out.append(node[1])
            elif node[0] == "un":
                walk(node[2])
            elif node[0] == "bin":
                walk(node[2])
                walk(node[3])
            elif node[0] == "call":
                for a in node[2]:
                    walk(a)
        walk(self.tree)
        return out


def _shorten(text: str) -> str:
    return text if len(text) <= 60 else text[:40] + " ... " + text[-15:]


def _tree_depth(tree) -> int:
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        if node[0] == "un":
            stack.append((node[2], depth + 1))
        elif node[0] == "bin":
            stack += [(node[2], depth + 1), (node[3], depth + 1)]
        elif node[0] == "call":
            stack += [(a, depth + 1) for a in node[2]]
    return deepest


def _tokenize(text: str) -> list[tuple[str, str, int]]:
    tokens = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise InputError(f"bad formula '{text}': unexpected character '{text[pos]}' at "
                             f"character {pos + 1}", token=text)
        if m.lastgroup != "space":
            tokens.append((m.lastgroup, m.group(), pos))
        pos = m.end()
    tokens.append(("end", "", len(text)))
    return tokens


class _Evaluator:
    def __init__(self, text: str, resolve: Resolver, array: bool):
        self.text = text
        self.resolve = resolve
        self.array = array

    def fail(self, what: str):
        raise InputError(f"{what} in formula '{self.text}'", token=self.text)

    def check(self, bad, what: str) -> None:
        if np.any(bad):
            self.fail(what)

    def truth(self, cond):
        return cond.astype(np.float64) if isinstance(cond, np.ndarray) else float(bool(cond))

    def number(self, v, op: str):
        if isinstance(v, str):
            self.fail(f"the word '{v}' cannot be used with '{op}' (only numbers can; words "
                      "compare only with == and !=)")
        return v

    def value(self, node):
        kind = node[0]
        if kind == "num" or kind == "str":
            return node[1]
        if kind == "name":
            v = self.resolve(node[1])
            if isinstance(v, np.ndarray) and not self.array:
                self.fail(f"'{node[1]}' is per-particle")
            return v
        if kind == "un":
            v = self.number(self.value(node[2]), node[1])
            if node[1] == "-":
                return -v
            if node[1] == "+":
                return v
            return self.truth(v == 0)
        if kind == "call":
            return self.call(node[1], [self.value(a) for a in node[2]])
        return self.binary(node[1], self.value(node[2]), self.value(node[3]))

    def binary(self, op: str, a, b):
        if op in ("==", "!=") and (isinstance(a, str) or isinstance(b, str)):
            if not (isinstance(a, str) and isinstance(b, str)):
                word, other = (a, b) if isinstance(a, str) else (b, a)
                self.fail(f"the word '{word}' is compared with the number {other:g} (compare "
                          "words with words, numbers with numbers)")
            return float((a == b) == (op == "=="))
        a, b = self.number(a, op), self.number(b, op)
        if op == "+":
            r = a + b
        elif op == "-":
            r = a - b
        elif op == "*":
            r = a * b
        elif op == "/":
            self.check(np.asarray(b) == 0, "divide by 0")
            r = a / b
        elif op == "%":
            self.check(np.asarray(b) == 0, "modulo by 0")
            r = np.fmod(a, b) if self.array else math.fmod(a, b)
        elif op == "^":
            self.check((np.asarray(a) == 0) & (np.asarray(b) < 0), "0 to a negative power")
            with np.errstate(all="ignore"):
                r = np.power(np.asarray(a, dtype=float), b)
            self.check(~np.isfinite(r), "a power that is not a real number")
            r = r if self.array and isinstance(r, np.ndarray) and r.ndim else float(r)
        elif op == "<":
            r = self.truth(a < b)
        elif op == "<=":
            r = self.truth(a <= b)
        elif op == ">":
            r = self.truth(a > b)
        elif op == ">=":
            r = self.truth(a >= b)
        elif op == "==":
            r = self.truth(a == b)
        elif op == "!=":
            r = self.truth(a != b)
        elif op == "&&":
            r = self.truth((np.asarray(a) != 0) & (np.asarray(b) != 0))
        elif op == "||":
            r = self.truth((np.asarray(a) != 0) | (np.asarray(b) != 0))
        else:  # "|^" exclusive or
            r = self.truth((np.asarray(a) != 0) != (np.asarray(b) != 0))
        if isinstance(r, np.ndarray) and r.ndim == 0:
            r = float(r)
        self.check(~np.isfinite(r), f"'{op}' gives a result that is not finite")
        return r

    def call(self, name: str, args):
        args = [self.number(a, name + "()") for a in args]
        x = args[0]
        arr = np.asarray(x)
        if name == "sqrt":
            self.check(arr < 0, "sqrt() of a negative value")
        elif name in ("ln", "log"):
            self.check(arr <= 0, f"{name}() of a value <= 0")
        elif name in ("asin", "acos"):
            self.check(np.abs(arr) > 1, f"{name}() of a value outside -1..1")
        with np.errstate(all="ignore"):
            if name == "round":        # LAMMPS rounds halves up
                r = np.where(arr - np.floor(arr) >= 0.5, np.ceil(arr), np.floor(arr))
            elif name == "ln":
                r = np.log(arr)
            elif name == "log":
                r = np.log10(arr)
            elif name == "atan2":
                r = np.arctan2(arr, args[1])
            elif name in ("min", "max"):
                r = (np.minimum if name == "min" else np.maximum)(arr, args[1])
            else:
                fn = {"asin": np.arcsin, "acos": np.arccos, "atan": np.arctan}.get(name)
                r = (fn or getattr(np, name))(arr)
        self.check(~np.isfinite(r), f"{name}() gives a result that is not finite")
        return r if isinstance(r, np.ndarray) and r.ndim else float(r)
