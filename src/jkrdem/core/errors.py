"""One exception family for everything a user can get wrong.

Every error a user can trigger is a :class:`JkrdemError`. Its one-line form follows the
input-script spec: ``file:line: command: what is wrong; allowed: ...; did you mean x?`` where
each part appears only when known. Front ends catch :class:`JkrdemError` and print ``str(err)``;
nothing else should ever reach a user as a traceback.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from typing import Iterable


@dataclass(frozen=True)
class SourceLocation:
    file: str
    line: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}"


class JkrdemError(Exception):
    """Base of all jkrdem errors.

    ``allowed`` lists what would have been accepted; ``suggestion`` is the closest allowed
    word (filled in automatically from ``token`` and ``allowed`` when not given).
    """

    def __init__(self, message: str, *, token: str | None = None,
                 allowed: Iterable[str] | None = None, suggestion: str | None = None,
                 location: SourceLocation | None = None, command: str | None = None):
        self.message = message
        self.token = token
        self.allowed = list(allowed) if allowed is not None else None
        if suggestion is None and token is not None and self.allowed:
            suggestion = did_you_mean(token, self.allowed)
        self.suggestion = suggestion
        self.location = location
        self.command = command
        super().__init__(self.message)

    def located(self, location: SourceLocation | None = None,
                command: str | None = None) -> "JkrdemError":
        """Attach where the error happened (front ends call this); returns self."""
        if location is not None and self.location is None:
            self.location = location
        if command is not None and self.command is None:
            self.command = command
        return self

    def __str__(self) -> str:
        parts = []
        if self.location is not None:
            parts.append(f"{self.location}: ")
        if self.command:
            parts.append(f"{self.command}: ")
        parts.append(self.message)
        if self.allowed:
            parts.append("; allowed: " + ", ".join(self.allowed))
        if self.suggestion:
            parts.append(f"; did you mean {self.suggestion}?")
        return "".join(parts)


class InputError(JkrdemError):
    """Bad input: unknown command/keyword/model/property, wrong count, bad number, missing value."""


class PhysicsError(JkrdemError):
    """Input that parses but is physically invalid (e.g. E below the unit system's limit)."""


class SimulationError(JkrdemError):
    """A run that cannot go on: NaN, a particle leaving a fixed boundary."""

    def __init__(self, message: str, *, step: int | None = None,
                 particle_id: int | None = None, **kw):
        self.step = step
        self.particle_id = particle_id
        super().__init__(message, **kw)


def did_you_mean(token: str, allowed: Iterable[str]) -> str | None:
    """Closest allowed word to ``token`` (case-insensitive), or None if nothing is close."""
    allowed = list(allowed)
    lowered = {a.lower(): a for a in allowed}
    hits = difflib.get_close_matches(token.lower(), list(lowered), n=1, cutoff=0.6)
    return lowered[hits[0]] if hits else None


def unknown(what: str, token: str, allowed: Iterable[str], **kw) -> InputError:
    """The standard 'unknown <what> '<token>'' error with allowed list and suggestion."""
    return InputError(f"unknown {what} '{token}'", token=token, allowed=sorted(allowed), **kw)


def finite_number(value, what: str) -> float:
    """``value`` as a float, refused (InputError) when it is no number or not finite: NaN
    slips through every comparison that would otherwise catch a bad value."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number, got {value!r}", token=str(value)) from None
    if not math.isfinite(number):
        raise InputError(f"{what} must be a finite number, got {number!r}", token=str(value))
    return number
