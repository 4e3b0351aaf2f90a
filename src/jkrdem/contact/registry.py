"""The registry of contact sub-models: every model the parser, the composer and the tables know.

A model is added by its own module (with a ``DECLARATION``, see ``declare.py``) and one line:
an entry in ``BUILTIN`` below for a model shipped with jkrdem, or ``register(module)`` from any
other code (a user's module, a test). Registration checks the declaration against its module
and declares its material properties (``core.materials.declare_property``).
"""
from __future__ import annotations

import importlib
from types import ModuleType

from ..core.errors import unknown
from ..core.materials import declare_property, forget_property
from .declare import SLOTS, DeclarationError, SubModel, check_module

BUILTIN = (
    "jkrdem.contact.normal.hooke",
    "jkrdem.contact.normal.hertz",
    "jkrdem.contact.normal.jkr",
    "jkrdem.contact.normal.jkr_general",
    "jkrdem.contact.tangential.history",
    "jkrdem.contact.tangential.no_history",
    "jkrdem.contact.rolling.off",
    "jkrdem.contact.rolling.cdt",
    "jkrdem.contact.rolling.epsd2",
    "jkrdem.contact.cohesion.off",
    "jkrdem.contact.cohesion.sjkr",
    "jkrdem.contact.cohesion.sjkr2",
    "jkrdem.contact.cohesion.bond",
    "jkrdem.contact.cohesion.easo_capillary_viscous",
)
# the words of the model grammar for each slot (``model hertz rolling_friction cdt ...``)
SLOT_WORDS = {"normal": "normal", "tangential": "tangential",
              "rolling_friction": "rolling_friction", "cohesion": "cohesion"}

_MODELS: dict[str, dict[str, SubModel]] = {slot: {} for slot in SLOTS}


def register(module: ModuleType | str, *, read_source: bool = True) -> SubModel:
    """Add the sub-model of ``module`` (a module or its import name); returns its declaration.
    Registering the same declaration twice is a no-op; another model of the same name is an
    error. ``read_source``: also parse the module's source for history columns it writes but
    did not declare (the shipped models are checked so by the tests instead, which keeps that
    parse out of every start-up)."""
    if isinstance(module, str):
        module = importlib.import_module(module)
    decl = getattr(module, "DECLARATION", None)
    if not isinstance(decl, SubModel):
        raise DeclarationError(f"module {module.__name__} has no DECLARATION = SubModel(...)")
    if decl.module != module.__name__:
        raise DeclarationError(f"{module.__name__}: DECLARATION names module {decl.module!r}")
    old = _MODELS[decl.slot].get(decl.name)
    if old is not None:
        if old is decl:
            return decl
        raise DeclarationError(f"{decl.slot} model {decl.name!r} is registered already "
                               f"(by {old.module})")
    check_module(decl, module, read_source=read_source)
    _check_coefficient_names(decl)
    for prop in decl.properties:
        declare_property(prop.name, prop.kind, prop.range,
                         f"{SLOT_WORDS[decl.slot]} {decl.name}")
    _MODELS[decl.slot][decl.name] = decl
    return decl


def unregister(decl: SubModel) -> None:
    """Remove a registered model and the material properties only it declared (for tests and
    interactive work; kernels composed with it stay cached in this process)."""
    if _MODELS[decl.slot].get(decl.name) is not decl:
        return
    del _MODELS[decl.slot][decl.name]
    still = {p.name for d in all_models() for p in d.properties}
    for prop in decl.properties:
        if prop.name not in still:
            forget_property(prop.name)


def _check_coefficient_names(decl: SubModel) -> None:
    # one table per combination: a name used by two models of different slots would be ambiguous
    for slot, models in _MODELS.items():
        for other in models.values():
            if slot != decl.slot:
                clash = set(other.coef_columns) & set(decl.coef_columns)
                if clash:
                    raise DeclarationError(f"{decl.slot} {decl.name}: coefficient "
                                           f"{sorted(clash)[0]!r} is declared by {slot} "
                                           f"{other.name} already")


def names(slot: str) -> tuple[str, ...]:
    return tuple(_MODELS[slot])


def get(slot: str, name: str) -> SubModel:
    try:
        return _MODELS[slot][name]
    except KeyError:
        raise unknown(f"{SLOT_WORDS[slot]} model", name, names(slot)) from None


def all_models():
    for models in _MODELS.values():
        yield from models.values()


def chosen(model) -> list[SubModel]:
    """The declarations of a ContactModel's four sub-models, slot order."""
    return [get("normal", model.normal), get("tangential", model.tangential),
            get("rolling_friction", model.rolling), get("cohesion", model.cohesion)]


for _name in BUILTIN:
    register(_name, read_source=False)     # tests/contact/test_declared_submodel.py reads them
