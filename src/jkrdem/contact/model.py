"""The contact-model choice: ``model <normal> [tangential <t>] ... [settings] key value ...``.

This is the grammar of LIGGGHTS' ``pair_style gran`` and ``fix wall/gran`` and of Aspherix: model
types in any order, the word ``settings`` optional, keywords in any order. Words are
case-sensitive, as in LIGGGHTS; suggestions are not, so ``breakat`` points to ``breakAt``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from ..core.errors import InputError, did_you_mean, unknown

NORMAL_MODELS = ("hooke", "hertz", "jkr", "jkr/general")
TANGENTIAL_MODELS = ("history", "no_history")
_JKR_MODELS = ("jkr", "jkr/general")
_FRICTION_LIMITS = ("hertz", "thornton")
_BREAK_AT = ("critical", "pulloff")
_ON_OFF = ("off", "on")

# model type -> (names available now, names recognised but coming in a later release)
_MODEL_TYPES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "tangential": (TANGENTIAL_MODELS, ()),
    "cohesion": (("off",), ("bond", "sjkr", "sjkr2")),
    "rolling_friction": (("off",), ("cdt", "epsd2")),
    "surface": (("default",), ()),
}

# keyword -> (allowed values, normal models that accept it). disableTangentialWhenBonded is a
# tangential-model keyword (contact-models.md section 5); every tangential model takes it.
_KEYWORDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "tangential_damping": (_ON_OFF, NORMAL_MODELS),
    "limitForce": (_ON_OFF, ("hooke", "hertz")),
    "frictionLimit": (_FRICTION_LIMITS, _JKR_MODELS),
    "breakAt": (_BREAK_AT, ("jkr/general",)),
    "disableNormalWhenBonded": (_ON_OFF, NORMAL_MODELS),
    "disableTangentialWhenBonded": (_ON_OFF, NORMAL_MODELS),
}

_NEEDS_BOND = "needs the cohesion bond model, which is not available yet in this version"
_CUTS_ADHESION = ("clamping the normal force at zero would cut the adhesive (attractive) part of "
                  "the JKR force")


def _accepted_keywords(normal: str) -> list[str]:
    return sorted(k for k, (_, models) in _KEYWORDS.items() if normal in models)


@dataclass(frozen=True)
class ContactModel:
    """A validated contact-model choice. ``friction_limit=None`` means the normal model's default
    (``thornton`` for jkr/general, ``hertz`` otherwise)."""

    normal: str
    tangential: str = "history"
    tangential_damping: bool = True
    limit_force: bool = False
    friction_limit: str | None = None
    break_at: str = "critical"
    disable_normal_when_bonded: bool = False

    def __post_init__(self) -> None:
        # Also guards direct construction from Python, which bypasses parse_model.
        if self.normal not in NORMAL_MODELS:
            raise unknown("normal model", self.normal, NORMAL_MODELS)
        if self.tangential not in TANGENTIAL_MODELS:
            raise unknown("tangential model", self.tangential, TANGENTIAL_MODELS)
        if self.friction_limit is None:
            default = "thornton" if self.normal == "jkr/general" else "hertz"
            object.__setattr__(self, "friction_limit", default)
        model = f"model {self.normal}"
        if self.friction_limit not in _FRICTION_LIMITS:
            raise InputError(f"bad frictionLimit '{self.friction_limit}'",
                             token=self.friction_limit, allowed=_FRICTION_LIMITS)
        if self.friction_limit != "hertz" and not self.is_jkr:
            raise InputError(f"frictionLimit {self.friction_limit} is for the jkr models, not {model}",
                             token=self.friction_limit)
        if self.break_at not in _BREAK_AT:
            raise InputError(f"bad breakAt '{self.break_at}'", token=self.break_at,
                             allowed=_BREAK_AT)
        if self.break_at != "critical" and self.normal != "jkr/general":
            raise InputError(f"breakAt {self.break_at} is for jkr/general, not {model}",
                             token=self.break_at)
        if self.limit_force and self.is_jkr:
            raise InputError(f"limitForce is refused for {model}: {_CUTS_ADHESION}",
                             token="limitForce")
        if self.disable_normal_when_bonded:
            raise InputError(f"disableNormalWhenBonded on {_NEEDS_BOND}",
                             token="disableNormalWhenBonded")

    @property
    def is_jkr(self) -> bool:
        return self.normal in _JKR_MODELS

    def describe(self) -> str:
        """The canonical model string, every setting spelled out; parse_model reads it back."""
        values = {
            "tangential_damping": _ON_OFF[self.tangential_damping],
            "limitForce": _ON_OFF[self.limit_force],
            "frictionLimit": self.friction_limit,
            "breakAt": self.break_at,
            "disableNormalWhenBonded": _ON_OFF[self.disable_normal_when_bonded],
        }
        settings = [f"{k} {v}" for k, v in values.items() if self.normal in _KEYWORDS[k][1]]
        return f"model {self.normal} tangential {self.tangential} settings " + " ".join(settings)

    def required_properties(self) -> list[tuple[str, str]]:
        """(material property, who needs it). The jkr cohesion input is either of
        :meth:`adhesion_property_names`, so it is not listed here."""
        by_normal = f"normal model {self.normal}"
        needed = [(p, by_normal) for p in
                  ("youngsModulus", "poissonsRatio", "coefficientRestitution")]
        if self.normal == "hooke":
            needed.append(("characteristicVelocity", by_normal))
        needed.append(("coefficientFriction", f"tangential model {self.tangential}"))
        return needed

    def adhesion_property_names(self) -> tuple[str, ...]:
        """Material properties that can carry the JKR adhesion (exactly one must be given)."""
        return ("cohesionEnergyDensity", "workOfAdhesion") if self.is_jkr else ()


def _check_model_type(kind: str, name: str) -> None:
    available, later = _MODEL_TYPES[kind]
    if name in later:
        raise InputError(f"{kind} model '{name}' is not available yet in this version of jkrdem",
                         token=name, allowed=available)
    if name not in available:
        # Suggest among all known names, so a typo of a later model still gets the right hint.
        raise unknown(f"{kind} model", name, available,
                      suggestion=did_you_mean(name, available + later))


def _settings(normal: str, toks: list[str], start: int) -> dict[str, str]:
    """Keyword/value pairs from toks[start:], checked against the normal model's keywords."""
    model, allowed = f"model {normal}", _accepted_keywords(normal)
    given: dict[str, str] = {}
    i = start
    while i < len(toks):
        key = toks[i]
        if key in _MODEL_TYPES:
            raise InputError(f"model type '{key}' must come before the settings of {model}",
                             token=key)
        if key == "settings":
            raise InputError("'settings' may appear only once, right after the model types",
                             token=key)
        if key in NORMAL_MODELS:
            raise InputError(f"a second normal model '{key}' after {model}", token=key)
        if key not in _KEYWORDS:
            raise InputError(f"unknown keyword '{key}' for {model}", token=key, allowed=allowed)
        values, models = _KEYWORDS[key]
        if normal not in models:
            why = (_CUTS_ADHESION if key == "limitForce"
                   else f"it is a setting of {', '.join(models)}")
            # suggestion="" keeps the message from proposing an unrelated keyword.
            raise InputError(f"keyword '{key}' is not accepted by {model}: {why}",
                             token=key, allowed=allowed, suggestion="")
        if key in given:
            raise InputError(f"keyword '{key}' given twice", token=key)
        if i + 1 >= len(toks):
            raise InputError(f"keyword '{key}' needs a value", token=key, allowed=values)
        value = toks[i + 1]
        if value not in values:
            raise InputError(f"bad value '{value}' for keyword '{key}'", token=value,
                             allowed=values)
        if key in ("disableNormalWhenBonded", "disableTangentialWhenBonded") and value == "on":
            raise InputError(f"{key} on {_NEEDS_BOND}", token=key)
        given[key] = value
        i += 2
    return given


def parse_model(tokens: str | Sequence[str]) -> ContactModel:
    """Parse ``model <normal> [<type> <name> ...] [settings] [key value ...]``."""
    toks = tokens.split() if isinstance(tokens, str) else list(tokens)
    if not toks or toks[0] != "model":
        first = toks[0] if toks else None
        raise InputError("the contact model must start with the word 'model'", token=first,
                         suggestion="model" if first and first.lower() == "model" else None)
    if len(toks) < 2:
        raise InputError("'model' needs a normal model name", token="model",
                         allowed=NORMAL_MODELS)
    normal = toks[1]
    if normal not in NORMAL_MODELS:
        raise unknown("normal model", normal, NORMAL_MODELS)
    chosen: dict[str, str] = {}
    i = 2
    while i < len(toks) and toks[i] in _MODEL_TYPES:
        kind = toks[i]
        if kind in chosen:
            raise InputError(f"model type '{kind}' given twice", token=kind)
        if i + 1 >= len(toks):
            raise InputError(f"model type '{kind}' needs a model name", token=kind,
                             allowed=_MODEL_TYPES[kind][0])
        _check_model_type(kind, toks[i + 1])
        chosen[kind] = toks[i + 1]
        i += 2
    if i < len(toks) and toks[i] == "settings":
        i += 1
    given = _settings(normal, toks, i)
    kwargs: dict = {"tangential": chosen.get("tangential", "history")}
    if "tangential_damping" in given:
        kwargs["tangential_damping"] = given["tangential_damping"] == "on"
    if "limitForce" in given:
        kwargs["limit_force"] = given["limitForce"] == "on"
    if "frictionLimit" in given:
        kwargs["friction_limit"] = given["frictionLimit"]
    if "breakAt" in given:
        kwargs["break_at"] = given["breakAt"]
    return ContactModel(normal, **kwargs)
