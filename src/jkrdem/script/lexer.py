"""Reading an input script the way LAMMPS reads it.

* :func:`logical_lines` joins physical lines: a line whose last non-blank character is ``&``
  continues on the next one (the ``&`` and the line break are removed, nothing is inserted, as
  in LAMMPS), and an odd number of triple quotes keeps the line open until the closing ``\"\"\"``.
  Each logical line keeps the number of its first physical line.
* :func:`strip_comment` cuts a ``#`` comment that is outside single, double and triple quotes.
* :func:`split_words` splits a line into words; a word that starts with a quote runs to the
  matching quote, which is removed.

Variable substitution (``$x``, ``${name}``, ``$(expr)``) sits between the two, in
:meth:`jkrdem.script.variables.Variables.substitute`.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..core.errors import InputError

TRIPLE = '"""'
# LAMMPS separates words with ASCII white space only; Python's str.isspace() would also split
# at a non-breaking space pasted from a web page or a word processor.
_BLANKS = frozenset(" \t\r\n\f\v")
_UNICODE_SPACE_NAMES = {"\u00a0": "non-breaking space", "\u202f": "narrow non-breaking space",
                        "\u200b": "zero-width space", "\ufeff": "zero-width no-break space (BOM)",
                        "\u3000": "ideographic space", "\u2007": "figure space"}
_QUOTE_NAMES = {"'": "single quote (')", '"': 'double quote (")', TRIPLE: 'triple quote (""")'}


@dataclass(frozen=True)
class LogicalLine:
    """One command line of a script: ``line`` is the number of its first physical line."""
    line: int
    text: str


def logical_lines(text: str) -> list[LogicalLine]:
    """The logical lines of a script, continuations joined (LAMMPS ``Input::file``)."""
    physical = text.split("\n")            # as fgets: only newlines end lines (\r is stripped)
    if physical and physical[-1] == "":
        physical.pop()
    out: list[LogicalLine] = []
    i = 0
    while i < len(physical):
        first = i
        parts: list[str] = []
        triples = 0
        while i < len(physical):
            raw = physical[i]
            i += 1
            triples += raw.count(TRIPLE)
            stripped = raw.rstrip()
            if stripped.endswith("&"):
                parts.append(stripped[:-1])
                continue
            if triples % 2:
                parts.append(stripped + "\n")
                continue
            parts.append(stripped)
            break
        out.append(LogicalLine(first + 1, "".join(parts)))
    return out


def quoted_span(text: str, i: int) -> int:
    """Index just past the quoted part that starts at ``text[i]`` (a quote character).

    Raises :class:`InputError` when the quote is not closed.
    """
    quote = TRIPLE if text.startswith(TRIPLE, i) else text[i]
    end = text.find(quote, i + len(quote))
    if end < 0:
        raise InputError(f"unterminated {_QUOTE_NAMES[quote]} in: {text.strip()}", token=quote)
    return end + len(quote)


def strip_comment(text: str) -> str:
    """``text`` without its ``#`` comment; ``#`` inside quotes is kept."""
    i = 0
    while i < len(text):
        ch = text[i]
        if ch == "#":
            return text[:i]
        if ch in "'\"":
            i = quoted_span(text, i)
        else:
            i += 1
    return text


def split_words(text: str) -> list[str]:
    """Words of a (comment-free, substituted) line, quotes removed (LAMMPS ``nextword``).

    A word that starts with ``'``, ``"`` or ``\"\"\"`` runs to the matching quote, which must be
    followed by white space or the end of the line; quotes inside a word are kept as they are.
    """
    refuse_nul(text)
    words: list[str] = []
    i, n = 0, len(text)
    while True:
        while i < n and text[i] in _BLANKS:
            i += 1
        if i >= n:
            return words
        if text[i] in "'\"":
            quote = TRIPLE if text.startswith(TRIPLE, i) else text[i]
            end = quoted_span(text, i)
            words.append(text[i + len(quote):end - len(quote)])
            if end < n and text[end] not in _BLANKS:
                raise InputError(f"a closing {_QUOTE_NAMES[quote]} must be followed by a space: "
                                 f"{text[i:].strip()}", token=text[i:end + 1])
            i = end
        else:
            start = i
            while i < n and text[i] not in _BLANKS:
                _refuse_odd_space(text, i)
                i += 1
            words.append(text[start:i])


def _refuse_odd_space(text: str, i: int) -> None:
    ch = text[i]
    if ch.isascii() or not (ch.isspace() or ch in _UNICODE_SPACE_NAMES):
        return
    what = _UNICODE_SPACE_NAMES.get(ch, "white-space character")
    raise InputError(f"a {what} (U+{ord(ch):04X}) at character {i + 1} of the line: "
                     f"{text[:i].strip()!r} ...; words are separated by spaces and tabs only "
                     "(it often comes from copying a script out of a web page): type a plain "
                     "space there", token=f"U+{ord(ch):04X}")


def refuse_nul(text: str) -> None:
    """A NUL character cannot be part of a word (the operating system refuses it in file
    names, LAMMPS' C strings end at it): an InputError naming where it is."""
    at = text.find("\0")
    if at >= 0:
        raise InputError(f"a NUL character (\\0) at character {at + 1} of the line: "
                         f"{text[:at].strip()!r} ...", token="\\0")


def first_word(text: str) -> str | None:
    """The first blank-separated word of a raw line (for error messages), or None."""
    parts = text.split()
    return parts[0] if parts and not parts[0].startswith("#") else None
