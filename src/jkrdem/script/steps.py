"""How many time steps a script will run, read from its text without running it: the whole
script's progress bar and ETA need it before the first run starts.

Only what the text alone decides is counted: ``run N``, ``run N upto`` and ``reset_timestep N``
with literal numbers, outside loops. Anything that makes the count depend on the run —
``jump``/``label``/``next`` (loops), ``if``, ``include``, a variable in a run line,
``read_restart`` followed by ``run ... upto`` — gives None: each run then shows its own
progress only.
"""
from __future__ import annotations

from ..core.errors import JkrdemError
from .lexer import logical_lines, split_words, strip_comment

_UNCOUNTABLE = frozenset(("jump", "label", "next", "if", "include", "python", "loop"))


def script_steps(text: str) -> int | None:
    """The total number of steps the runs of ``text`` make, or None when the text alone
    does not decide it."""
    total, step = 0, 0
    for line in logical_lines(text):
        try:
            words = split_words(strip_comment(line.text))
        except JkrdemError:
            return None
        if not words:
            continue
        if words[0] in _UNCOUNTABLE:
            return None
        if words[0] == "read_restart":
            step = None
        elif words[0] == "reset_timestep" and len(words) >= 2:
            step = _whole(words[1])
        elif words[0] == "run" and len(words) >= 2:
            n = _whole(words[1])
            if n is None:
                return None
            if len(words) >= 3 and words[2] == "upto":
                if step is None:
                    return None
                n = max(n - step, 0)
            total += n
            if step is not None:
                step += n
    return total


def _whole(word: str) -> int | None:
    if "$" in word or "v_" in word:
        return None
    try:
        value = float(word)
    except ValueError:
        return None
    return int(value) if value.is_integer() and value >= 0 else None
