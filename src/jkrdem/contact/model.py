"""The contact-model choice: ``model <normal> [tangential <t>] ... [settings] key value ...``.

This is the grammar of LIGGGHTS' ``pair_style gran`` and ``fix wall/gran`` and of Aspherix: model
types in any order, the word ``settings`` optional, keywords in any order. Words are
case-sensitive, as in LIGGGHTS; suggestions are not, so ``breakat`` points to ``breakAt``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from ..core.errors import InputError, did_you_mean, unknown
from . import registry

# the names of each slot's models come from the registry (``registry.names``); these tuples are
# the models known at import, kept for callers that list them
NORMAL_MODELS = registry.names("normal")
TANGENTIAL_MODELS = registry.names("tangential")
COHESION_MODELS = registry.names("cohesion")
ROLLING_MODELS = registry.names("rolling_friction")
_FRICTION_LIMITS = ("hertz", "thornton")
_BREAK_AT = ("critical", "pulloff")
_ON_OFF = ("off", "on")
# what a normal-model setting means for a normal model that does not declare it
_NEUTRAL = {"frictionLimit": "hertz", "breakAt": "critical", "limitForce": "off"}
_TYPE_DEFAULTS = {"tangential": "history", "cohesion": "off", "rolling_friction": "off",
                  "surface": "default"}
_SLOT_OF = {"tangential": "tangential", "cohesion": "cohesion",
            "rolling_friction": "rolling_friction"}


def _model_types() -> dict[str, tuple[tuple[str, ...], tuple[str, ...]]]:
    """model type -> (names available now, names recognised but coming in a later release)."""
    types = {kind: (registry.names(slot), ()) for kind, slot in _SLOT_OF.items()}
    types["surface"] = (("default",), ())
    return types


def _keywords() -> dict[str, tuple[tuple[str, ...], tuple[str, tuple[str, ...]], str]]:
    """keyword -> (allowed values, (model type, names of that type that accept it), field),
    from the declarations (a keyword several models declare is accepted by each of them)."""
    out: dict = {}
    for decl in registry.all_models():
        for kw in decl.keywords:
            values, (kind, names), fld = out.get(kw.name, (kw.values, (decl.slot, ()), kw.field))
            out[kw.name] = (values, (kind, names + (decl.name,)), fld)
    return out


# on/off keyword -> ContactModel field (the built-in models' keywords)
_FLAGS = {k: fld for k, (values, _, fld) in _keywords().items()
          if fld and values == _ON_OFF}
_BOND_FLAGS = ("stressBreak", "createBondAlways", "dampingBond", "tensionStress",
               "compressionStress", "shearStress", "normalTorqueStress", "shearTorqueStress")

_NEEDS_BOND = "needs the cohesion bond model (add 'cohesion bond' to the model)"
_CUTS_ADHESION = ("clamping the normal force at zero would cut the adhesive (attractive) part of "
                  "the JKR force")




def _accepts(owner: tuple[str, tuple[str, ...]], normal: str, chosen: dict[str, str]) -> bool:
    """Whether the chosen models include one that declares the keyword of ``owner``."""
    kind, names = owner
    return (normal if kind == "normal" else chosen.get(kind, _TYPE_DEFAULTS[kind])) in names


def _accepted_keywords(normal: str, chosen: dict[str, str] | None = None) -> list[str]:
    chosen = chosen or {}
    return sorted(k for k, (_, owner, _f) in _keywords().items()
                  if _accepts(owner, normal, chosen))


def _owner_text(owner: tuple[str, tuple[str, ...]]) -> str:
    kind, names = owner
    if kind == "normal":
        return ", ".join(names)
    return " or ".join(f"{kind} {n}" for n in names)


@dataclass(frozen=True)
class ContactModel:
    """A validated contact-model choice. ``friction_limit=None`` means the normal model's default
    (``thornton`` for jkr/general, ``hertz`` otherwise). ``rolling`` is the rolling_friction model
    (docs/spec.md §6), ``cohesion`` the cohesion model (docs/spec.md §7); the bond fields are the
    settings of ``cohesion bond`` (LIGGGHTS-INL defaults)."""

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
    # (keyword, value) of settings declared by models without a field here (declare.Keyword)
    options: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        # Also guards direct construction from Python, which bypasses parse_model.
        for decl_slot, name in (("normal", self.normal), ("tangential", self.tangential),
                                ("rolling_friction", self.rolling), ("cohesion", self.cohesion)):
            registry.get(decl_slot, name)
        keywords = _keywords()
        for key, value in self.options:
            if key not in keywords or keywords[key][2]:
                raise InputError(f"'{key}' is not a setting of a model without its own field",
                                 token=key)
            values, owner, _ = keywords[key]
            if not _accepts(owner, self.normal, self.chosen_types):
                raise InputError(f"keyword '{key}' is not accepted by model {self.normal}: it is "
                                 f"a setting of {_owner_text(owner)}", token=key, suggestion="")
            if value not in values:
                raise InputError(f"bad value '{value}' for keyword '{key}'", token=value,
                                 allowed=values)
        if self.friction_limit is None:
            # the normal model's declared default (thornton for jkr/general), else hertz
            default = next((kw.default for kw in registry.get("normal", self.normal).keywords
                            if kw.name == "frictionLimit"), "hertz")
            object.__setattr__(self, "friction_limit", default)
        model = f"model {self.normal}"
        if self.friction_limit not in _FRICTION_LIMITS:
            raise InputError(f"bad frictionLimit '{self.friction_limit}'",
                             token=self.friction_limit, allowed=_FRICTION_LIMITS)
        if self.break_at not in _BREAK_AT:
            raise InputError(f"bad breakAt '{self.break_at}'", token=self.break_at,
                             allowed=_BREAK_AT)
        # a normal-model setting the chosen normal model does not declare keeps the value every
        # model means by it (frictionLimit hertz, breakAt critical, limitForce off)
        for key, (_, owner, fld) in keywords.items():
            if fld and owner[0] == "normal" and not _accepts(owner, self.normal, {}):
                value = getattr(self, fld)
                if (_ON_OFF[value] if isinstance(value, bool) else value) != _NEUTRAL.get(
                        key, _declared_default(key)):
                    why = (_CUTS_ADHESION if key == "limitForce" and self.is_jkr
                           else f"it is a setting of {_owner_text(owner)}")
                    raise InputError(f"{key} {value} is refused for {model}: {why}", token=key,
                                     suggestion="")
        _check_refusals(self.normal, self.chosen_types)
        if self.cohesion != "bond":
            for key in ("disableNormalWhenBonded", "disableTangentialWhenBonded"):
                if getattr(self, _FLAGS[key]):
                    raise InputError(f"{key} on {_NEEDS_BOND}", token=key)
        # a setting of a model type not chosen must keep its declared default
        chosen = self.chosen_types
        for key, (_, owner, fld) in keywords.items():
            if fld and owner[0] != "normal" and not _accepts(owner, self.normal, chosen):
                default = _declared_default(key)
                value = getattr(self, fld)
                if (_ON_OFF[value] if isinstance(value, bool) else value) != default:
                    raise InputError(f"{key} is a setting of {_owner_text(owner)}, not of "
                                     f"{owner[0]} {chosen[owner[0]]}", token=key)

    @property
    def is_jkr(self) -> bool:
        """A normal model carrying JKR adhesion (it declares the adhesion properties)."""
        return bool(self.adhesion_property_names())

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
        keywords = _keywords()
        settings = [f"{k} {v}" for k, v in values.items()
                    if _accepts(keywords[k][1], self.normal, chosen)]
        settings += [f"{k} {v}" for k, v in self.option_values().items()]
        types = [f"tangential {self.tangential}"]
        if self.cohesion != "off":
            types.append(f"cohesion {self.cohesion}")
        if self.rolling != "off":
            types.append(f"rolling_friction {self.rolling}")
        return f"model {self.normal} {' '.join(types)} settings " + " ".join(settings)

    def option_values(self) -> dict[str, str]:
        """The settings of the chosen models declared without a field: given or default."""
        given = dict(self.options)
        return {kw.name: given.get(kw.name, kw.default) for decl in registry.chosen(self)
                for kw in decl.keywords if not kw.field}

    def option(self, key: str) -> str:
        return self.option_values()[key]

    def required_properties(self) -> list[tuple[str, str]]:
        """(material property, who needs it). The jkr cohesion input is either of
        :meth:`adhesion_property_names`, so it is not listed here."""
        needed = []
        for decl in registry.chosen(self):
            who = (f"{decl.slot} {decl.name}" if decl.slot == "rolling_friction"
                   else f"{decl.slot} model {decl.name}")
            needed += [(p.name, who) for p in decl.properties if p.required]
            if decl.requires is not None:
                needed += decl.requires(self)
        return needed

    def adhesion_property_names(self) -> tuple[str, ...]:
        """Material properties that can carry the JKR adhesion (exactly one must be given)."""
        return registry.get("normal", self.normal).one_of


def _declared_default(key: str) -> str:
    return next(kw.default for d in registry.all_models() for kw in d.keywords if kw.name == key)


def _check_refusals(normal: str, chosen: dict[str, str]) -> None:
    """The combinations a chosen model's declaration refuses (``SubModel.refuses``)."""
    picked = dict(chosen, normal=normal)
    for slot in ("normal", "tangential", "rolling_friction", "cohesion"):
        decl = registry.get(slot, picked.get(slot, _TYPE_DEFAULTS.get(slot, normal)))
        for other, names, why in decl.refuses:
            if picked.get(other, _TYPE_DEFAULTS.get(other)) in names:
                allowed = [n for n in registry.names(slot)
                           if not any(o == other and picked.get(o) in ns
                                      for o, ns, _ in registry.get(slot, n).refuses)]
                raise InputError(f"{slot} {decl.name} cannot be combined with model {normal}: "
                                 f"{why}", token=decl.name, allowed=allowed, suggestion="")


def _check_model_type(kind: str, name: str) -> None:
    available, later = _model_types()[kind]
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
    keywords = _keywords()
    types = _model_types()
    given: dict[str, str] = {}
    i = start
    while i < len(toks):
        key = toks[i]
        if key in types:
            raise InputError(f"model type '{key}' must come before the settings of {model}",
                             token=key)
        if key == "settings":
            raise InputError("'settings' may appear only once, right after the model types",
                             token=key)
        if key in registry.names("normal"):
            raise InputError(f"a second normal model '{key}' after {model}", token=key)
        if key not in keywords:
            raise InputError(f"unknown keyword '{key}' for {model}", token=key, allowed=allowed)
        values, owner, _ = keywords[key]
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
    normals = registry.names("normal")
    if len(toks) < 2:
        raise InputError("'model' needs a normal model name", token="model", allowed=normals)
    normal = toks[1]
    if normal not in normals:
        raise unknown("normal model", normal, normals)
    types = _model_types()
    chosen: dict[str, str] = {}
    i = 2
    while i < len(toks) and toks[i] in types:
        kind = toks[i]
        if kind in chosen:
            raise InputError(f"model type '{kind}' given twice", token=kind)
        if i + 1 >= len(toks):
            raise InputError(f"model type '{kind}' needs a model name", token=kind,
                             allowed=types[kind][0])
        _check_model_type(kind, toks[i + 1])
        chosen[kind] = toks[i + 1]
        i += 2
    # refused here, before the settings, so the message names the real conflict
    _check_refusals(normal, chosen)
    if i < len(toks) and toks[i] == "settings":
        i += 1
    given = _settings(normal, chosen, toks, i)
    kwargs: dict = {"tangential": chosen.get("tangential", "history"),
                    "cohesion": chosen.get("cohesion", "off"),
                    "rolling": chosen.get("rolling_friction", "off")}
    keywords = _keywords()
    options = []
    for key, value in given.items():
        fld = keywords[key][2]
        if not fld:
            options.append((key, value))
        elif key in _FLAGS:
            kwargs[fld] = value == "on"
        else:
            kwargs[fld] = value
    return ContactModel(normal, options=tuple(options), **kwargs)
