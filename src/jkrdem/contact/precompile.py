"""Compile a new model combination's wall kernels in a second process, beside the first.

The first run of a model combination compiles its pair chunk function and each wall chunk
function it uses (``drivers`` holds the parallel loops, compiled once for all combinations),
one after the other (numba holds the interpreter while it compiles): about 2.6 s and 3.2 s
for ``jkr/general`` with a plane wall. The kernels are cached on disk (``cache=True``), so a second process can
compile the wall kernels for the exact argument types of the coming calls while this one
compiles the pair kernel; this process then loads them from the cache. The start-up of a new
combination becomes the longer of the two instead of their sum.

Nothing here changes results: a kernel the helper could not compile in time (or at all) is
compiled here as before. ``JKRDEM_NO_PRECOMPILE=1`` switches it off.
"""
from __future__ import annotations

import os
import pickle
import subprocess
import sys
import tempfile

import numba

_pending: dict[tuple[str, str], subprocess.Popen] = {}


def _dispatcher(module, name):
    return getattr(module, name)


def is_cached(dispatcher, sig) -> bool:
    """Whether the on-disk cache holds ``sig`` (numba's cache index, read without loading)."""
    cache = dispatcher._cache
    key = cache._index_key(sig, dispatcher.targetctx.codegen())
    return key in cache._cache_file._load_index()


def signature(args) -> tuple:
    return tuple(numba.typeof(a) for a in args)


def compile_ahead(requests) -> None:
    """``requests``: (kernel module, function name, call arguments) of calls this run will
    make. Those not in the disk cache yet are compiled by one background process."""
    if os.environ.get("JKRDEM_NO_PRECOMPILE") == "1":
        return
    todo = []
    for module, name, args in requests:
        key = (module.__file__, name)
        if key in _pending:
            continue
        try:
            sig = signature(args)
            if is_cached(_dispatcher(module, name), sig):
                continue
        except Exception:       # numba internals changed: compile in this process as before
            return
        todo.append((module.__name__, module.__file__, name, sig))
    if not todo:
        return
    fd, path = tempfile.mkstemp(prefix="jkrdem-precompile-", suffix=".pkl")
    with os.fdopen(fd, "wb") as fh:
        pickle.dump(todo, fh)
    proc = subprocess.Popen([sys.executable, "-c",
                             "from jkrdem.contact.precompile import _child; _child()", path],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _, file, name, _ in todo:
        _pending[(file, name)] = proc


def wait_for(module, name) -> None:
    """Before the first call of a kernel: let the helper finish it (then it loads from disk)."""
    proc = _pending.pop((module.__file__, name), None)
    if proc is not None:
        proc.wait()


def _child() -> None:
    import importlib.util
    path = sys.argv[1]
    try:
        with open(path, "rb") as fh:
            todo = pickle.load(fh)
    finally:
        os.unlink(path)
    modules = {}
    for mod_name, file, name, sig in todo:
        if mod_name not in modules:
            spec = importlib.util.spec_from_file_location(mod_name, file)
            module = importlib.util.module_from_spec(spec)
            sys.modules[mod_name] = module
            spec.loader.exec_module(module)
            modules[mod_name] = module
        getattr(modules[mod_name], name).compile(sig)
