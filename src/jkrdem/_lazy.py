"""Names a package resolves on first use (PEP 562), so that importing it does not import (and
compile the dispatchers of) the modules a run may never need."""
from importlib import import_module


def lazy_names(namespace: dict, table: dict[str, str]):
    """Module ``__getattr__`` and ``__dir__`` for the package whose globals are ``namespace``:
    ``table`` maps a name to the module (relative to the package) that defines it."""
    package = namespace["__name__"]

    def __getattr__(name: str):
        if name in table:
            value = getattr(import_module(table[name], package), name)
            namespace[name] = value          # found directly from now on
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return sorted(set(namespace) | set(table))

    return __getattr__, __dir__
