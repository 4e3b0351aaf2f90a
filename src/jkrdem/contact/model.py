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
COHESION_MODELS = ("off", "sjkr", "sjkr2", "bond")
ROLLING_MODELS = ("off", "cdt", "epsd2")
_JKR_MODELS = ("jkr", "jkr/general")
_SJKR_MODELS = ("sjkr", "sjkr2")
_FRICTION_LIMITS = ("hertz", "thornton")
_BREAK_AT = ("critical", "pulloff")
_ON_OFF = ("off", "on")

# model type -> (names available now, names recognised but coming in a later release)
_MODEL_TYPES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "tangential": (TANGENTIAL_MODELS, ()),
    "cohesion": (COHESION_MODELS, ()),
    "rolling_friction": (ROLLING_MODELS, ()),
    "surface": (("default",), ()),
}
_TYPE_DEFAULTS = {"tangential": "history", "cohesion": "off", "rolling_friction": "off",
                  "surface": "default"}

# keyword -> (allowed values, (model type, names of that type that accept it)).
# disableTangentialWhenBonded is a tangential-model keyword (contact-models.md section 5); every
# tangential model takes it, so it is listed with the normal models like disableNormalWhenBonded.
_KEYWORDS: dict[str, tuple[tuple[str, ...], tuple[str, tuple[str, ...]]]] = {
    "tangential_damping": (_ON_OFF, ("normal", NORMAL_MODELS)),
    "limitForce": (_ON_OFF, ("normal", ("hooke", "hertz"))),
    "frictionLimit": (_FRICTION_LIMITS, ("normal", _JKR_MODELS)),
    "breakAt": (_BREAK_AT, ("normal", ("jkr/general",))),
    "disableNormalWhenBonded": (_ON_OFF, ("normal", NORMAL_MODELS)),
    "disableTangentialWhenBonded": (_ON_OFF, ("normal", NORMAL_MODELS)),
    "tangential_reduce": (_ON_OFF, ("cohesion", _SJKR_MODELS)),
    "stressBreak": (_ON_OFF, ("cohesion", ("bond",))),
    "createBondAlways": (_ON_OFF, ("cohesion", ("bond",))),
    "dampingBond": (_ON_OFF, ("cohesion", ("bond",))),
    "tensionStress": (_ON_OFF, ("cohesion", ("bond",))),
    "compressionStress": (_ON_OFF, ("cohesion", ("bond",))),
    "shearStress": (_ON_OFF, ("cohesion", ("bond",))),
    "normalTorqueStress": (_ON_OFF, ("cohesion", ("bond",))),
    "shearTorqueStress": (_ON_OFF, ("cohesion", ("bond",))),
}
# on/off keyword -> ContactModel field
_FLAGS = {
    "tangential_damping": "tangential_damping", "limitForce": "limit_force",
    "disableNormalWhenBonded": "disable_normal_when_bonded",
    "disableTangentialWhenBonded": "disable_tangential_when_bonded",
    "tangential_reduce": "tangential_reduce", "stressBreak": "stress_break",
    "createBondAlways": "create_bond_always", "dampingBond": "damping_bond",
    "tensionStress": "tension_stress", "compressionStress": "compression_stress",
    "shearStress": "shear_stress", "normalTorqueStress": "normal_torque_stress",
    "shearTorqueStress": "shear_torque_stress",
}
_BOND_FLAGS = ("stressBreak", "createBondAlways", "dampingBond", "tensionStress",
               "compressionStress", "shearStress", "normalTorqueStress", "shearTorqueStress")

_NEEDS_BOND = "needs the cohesion bond model (add 'cohesion bond' to the model)"
_CUTS_ADHESION = ("clamping the normal force at zero would cut the adhesive (attractive) part of "
                  "the JKR force")
_JKR_HAS_COHESION = ("the jkr models carry their own adhesion (there cohesionEnergyDensity is the "
                     "JKR surface energy)")

BOND_DAMPING_PROPERTIES = ("dampingNormalForceBond", "dampingTangentialForceBond",
                           "dampingNormalTorqueBond", "dampingTangentialTorqueBond")


def _accepts(owner: tuple[str, tuple[str, ...]], normal: str, chosen: dict[str, str]) -> bool:
    kind, names = owner
    return (normal if kind == "normal" else chosen.get(kind, _TYPE_DEFAULTS[kind])) in names


def _accepted_keywords(normal: str, chosen: dict[str, str] | None = None) -> list[str]:
    chosen = chosen or {}
    return sorted(k for k, (_, owner) in _KEYWORDS.items() if _accepts(owner, normal, chosen))


def _owner_text(owner: tuple[str, tuple[str, ...]]) -> str:
    kind, names = owner
    if kind == "normal":
        return ", ".join(names)
    return " or ".join(f"{kind} {n}" for n in names)


@dataclass(frozen=True)
class ContactModel:
    """A validated contact-model choice. ``friction_limit=None`` means the normal model's default
    (``thornton`` for jkr/general, ``hertz`` otherwise). ``rolling`` is the rolling_friction model
    (spec §6), ``cohesion`` the cohesion model (spec §7); the bond fields are the settings of
    ``cohesion bond`` (LIGGGHTS-INL defaults)."""

    normal: str
    tangential: str = "history"
    tangential_damping: bool = True
    limit_force: bool = False
    friction_limit: str | None = None
    break_at: str = "critical"
    disable_normal_when_bonded: bool = False
    disable_tangential_when_bonded: bool = False
    rolling: str = "off"
    cohesion: str = "off"
    tangential_reduce: bool = False
    stress_break: bool = False
    create_bond_always: bool = False
    damping_bond: bool = True
    tension_stress: bool = True
    compression_stress: bool = True
    shear_stress: bool = True
    normal_torque_stress: bool = True
    shear_torque_stress: bool = True

    def __post_init__(self) -> None:
        # Also guards direct construction from Python, which bypasses parse_model.
        if self.normal not in NORMAL_MODELS:
            raise unknown("normal model", self.normal, NORMAL_MODELS)
        if self.tangential not in TANGENTIAL_MODELS:
            raise unknown("tangential model", self.tangential, TANGENTIAL_MODELS)
        if self.rolling not in ROLLING_MODELS:
            raise unknown("rolling_friction model", self.rolling, ROLLING_MODELS)
        if self.cohesion not in COHESION_MODELS:
            raise unknown("cohesion model", self.cohesion, COHESION_MODELS)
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
        if self.cohesion in _SJKR_MODELS and self.is_jkr:
            raise InputError(f"cohesion {self.cohesion} cannot be combined with {model}: "
                             f"{_JKR_HAS_COHESION}", token=self.cohesion,
                             allowed=("off", "bond"), suggestion="")
        if self.cohesion != "bond":
            for key in ("disableNormalWhenBonded", "disableTangentialWhenBonded"):
                if getattr(self, _FLAGS[key]):
                    raise InputError(f"{key} on {_NEEDS_BOND}", token=key)
            for key in _BOND_FLAGS:
                if getattr(self, _FLAGS[key]) != getattr(ContactModel, _FLAGS[key]):
                    raise InputError(f"{key} is a setting of cohesion bond, not of "
                                     f"cohesion {self.cohesion}", token=key)
        if self.tangential_reduce and self.cohesion not in _SJKR_MODELS:
            raise InputError("tangential_reduce is a setting of cohesion sjkr and sjkr2",
                             token="tangential_reduce")

    @property
    def is_jkr(self) -> bool:
        return self.normal in _JKR_MODELS

    @property
    def chosen_types(self) -> dict[str, str]:
        return {"tangential": self.tangential, "cohesion": self.cohesion,
                "rolling_friction": self.rolling}

    def describe(self) -> str:
        """The canonical model string, every setting spelled out; parse_model reads it back."""
        values = {
            "tangential_damping": _ON_OFF[self.tangential_damping],
            "limitForce": _ON_OFF[self.limit_force],
            "frictionLimit": self.friction_limit,
            "breakAt": self.break_at,
            "disableNormalWhenBonded": _ON_OFF[self.disable_normal_when_bonded],
        }
        if self.cohesion == "bond":
            values["disableTangentialWhenBonded"] = _ON_OFF[self.disable_tangential_when_bonded]
        for key in ("tangential_reduce",) + _BOND_FLAGS:
            values[key] = _ON_OFF[getattr(self, _FLAGS[key])]
        chosen = self.chosen_types
        settings = [f"{k} {v}" for k, v in values.items()
                    if _accepts(_KEYWORDS[k][1], self.normal, chosen)]
        types = [f"tangential {self.tangential}"]
        if self.cohesion != "off":
            types.append(f"cohesion {self.cohesion}")
        if self.rolling != "off":
            types.append(f"rolling_friction {self.rolling}")
        return f"model {self.normal} {' '.join(types)} settings " + " ".join(settings)

    def bond_properties(self) -> list[str]:
        """Material properties ``cohesion bond`` needs with these settings (spec §7)."""
        if self.cohesion != "bond":
            return []
        names = ["radiusMultiplierBond", "normalBondStiffnessPerUnitArea",
                 "tangentialBondStiffnessPerUnitArea", "createDistanceBond"]
        if not self.create_bond_always:
            names.append("tsCreateBond")
        names += ["maxSigmaBond", "maxTauBond"] if self.stress_break else ["maxDistanceBond"]
        if self.damping_bond:
            names += list(BOND_DAMPING_PROPERTIES)
        return names

    def bond_needed_by(self) -> str:
        """Who needs the bond properties, for error messages."""
        settings = [f"stressBreak {_ON_OFF[self.stress_break]}",
                    f"createBondAlways {_ON_OFF[self.create_bond_always]}",
                    f"dampingBond {_ON_OFF[self.damping_bond]}"]
        return f"cohesion model bond ({', '.join(settings)})"

    def required_properties(self) -> list[tuple[str, str]]:
        """(material property, who needs it). The jkr cohesion input is either of
        :meth:`adhesion_property_names`, so it is not listed here."""
        by_normal = f"normal model {self.normal}"
        needed = [(p, by_normal) for p in
                  ("youngsModulus", "poissonsRatio", "coefficientRestitution")]
        if self.normal == "hooke":
            needed.append(("characteristicVelocity", by_normal))
        needed.append(("coefficientFriction", f"tangential model {self.tangential}"))
        if self.rolling != "off":
            needed.append(("coefficientRollingFriction", f"rolling_friction {self.rolling}"))
        if self.cohesion in _SJKR_MODELS:
            needed.append(("cohesionEnergyDensity", f"cohesion model {self.cohesion}"))
        who = self.bond_needed_by() if self.cohesion == "bond" else ""
        needed += [(p, who) for p in self.bond_properties()]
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


def _settings(normal: str, chosen: dict[str, str], toks: list[str],
              start: int) -> dict[str, str]:
    """Keyword/value pairs from toks[start:], checked against the keywords the chosen models
    accept."""
    model = f"model {normal}"
    allowed = _accepted_keywords(normal, chosen)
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
        values, owner = _KEYWORDS[key]
        if not _accepts(owner, normal, chosen):
            if key == "limitForce":
                why = _CUTS_ADHESION
            elif owner[0] == "normal":
                why = f"it is a setting of {_owner_text(owner)}"
            else:
                why = (f"it is a setting of {_owner_text(owner)} (add '{owner[0]} "
                       f"{owner[1][0]}' to the model)")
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
        if (key in ("disableNormalWhenBonded", "disableTangentialWhenBonded") and value == "on"
                and chosen.get("cohesion") != "bond"):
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
    if chosen.get("cohesion") in _SJKR_MODELS and normal in _JKR_MODELS:
        # refused here, before the settings, so the message names the real conflict
        ContactModel(normal, cohesion=chosen["cohesion"])
    if i < len(toks) and toks[i] == "settings":
        i += 1
    given = _settings(normal, chosen, toks, i)
    kwargs: dict = {"tangential": chosen.get("tangential", "history"),
                    "cohesion": chosen.get("cohesion", "off"),
                    "rolling": chosen.get("rolling_friction", "off")}
    for key, field in _FLAGS.items():
        if key in given:
            kwargs[field] = given[key] == "on"
    if "frictionLimit" in given:
        kwargs["friction_limit"] = given["frictionLimit"]
    if "breakAt" in given:
        kwargs["break_at"] = given["breakAt"]
    return ContactModel(normal, **kwargs)
