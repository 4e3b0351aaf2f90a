"""The parallel loops of the contact kernels, compiled once for every model combination.

A parallel loop costs numba 2–3 s to compile however small its body (the parfor passes, the
gufunc and its launch code), and a loop that calls a model combination's chunk function by
name is part of that combination: each new combination paid it again for the pairs, the
primitive walls and the meshes. Here the loops call the chunk through its address instead
(an int64 argument), so they are compiled and cached once with the package, and a new
combination compiles only its serial chunk functions (``kernel_template._pair_chunk``,
``walls_template._primitive_chunk``, ``walls_template._mesh_chunk``). The indirect call is made
once per chunk, not per particle.

The address is that of the chunk compiled for exactly the argument types the loop passes it
(``chunk_address``, from the same objects the loop is called with); a call with other types
would read its arguments wrongly, so the callers check the types whenever they make new
argument arrays (a list build, rows moved; ``ChunkAddress``), and the ``*_chunk_args``
functions give the tuple each loop passes.
"""
from __future__ import annotations

import numba
import numpy as np
from numba import njit, prange, types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def _call(typingctx, address, args):
    """Call the function at ``address`` (numba's calling convention, an int64 result) with the
    tuple ``args``; an exception it raises propagates as from a direct call."""
    if not isinstance(address, types.Integer) or not isinstance(args, types.BaseTuple):
        return None
    sig = types.int64(address, args)

    def codegen(context, builder, signature, llargs):
        argtys = tuple(args.types)
        values = cgutils.unpack_tuple(builder, llargs[1], len(argtys))
        fnty = context.call_conv.get_function_type(types.int64, argtys)
        fn = builder.inttoptr(llargs[0], fnty.as_pointer())
        status, result = context.call_conv.call_function(builder, fn, types.int64, argtys,
                                                         values)
        with cgutils.if_unlikely(builder, status.is_error):
            context.call_conv.return_status_propagate(builder, status)
        return result

    return sig, codegen


def chunk_address(chunk, args) -> int:
    """Address of ``chunk`` (a jitted function returning int64) compiled — or loaded from the
    disk cache — for the types of ``args``."""
    sig = tuple(numba.typeof(a) for a in args)
    if sig not in chunk.overloads:
        chunk.compile(sig)
    cres = chunk.overloads[sig]
    if cres.signature.return_type != types.int64:
        raise TypeError(f"{chunk.py_func.__name__} must return int64, "
                        f"returns {cres.signature.return_type}")
    return cres.library.get_pointer_to_function(cres.fndesc.llvm_func_name)


def _type_key(arg):
    """What decides numba's type of an argument here (dtype, dimensions, layout, flags),
    read in a fraction of the time ``numba.typeof`` takes (~5 µs an array)."""
    if isinstance(arg, np.ndarray):
        flags = arg.flags
        return (arg.dtype.str, arg.ndim, flags.c_contiguous, flags.f_contiguous,
                flags.writeable, flags.aligned)
    if isinstance(arg, tuple):
        return tuple(_type_key(a) for a in arg)
    return type(arg)


class ChunkAddress:
    """A chunk function's address for the argument types of its calls, looked up again only
    when a function or an argument's type changes (a new model, arrays made again)."""

    def __init__(self) -> None:
        self._key = None
        self.value = 0

    def get(self, chunk, args) -> int:
        key = (chunk,) + tuple(_type_key(a) for a in args)
        if key != self._key:
            self.value = chunk_address(chunk, args)
            self._key = key
        return self.value


def pair_chunk_args(x, v, omega, radius, mass, ptype, nl_start, nl_j, nl_image, shifts, hist,
                    coef, dt, update, create, bounds, side_j, side_ft, f, torque) -> tuple:
    """The arguments ``pair_forces`` passes ``_pair_chunk`` (for ``chunk_address``)."""
    i = bounds[0]
    return (i, i, x, v, omega, radius, mass, ptype, nl_start, nl_j, nl_image, shifts, hist,
            coef, dt, update, create, side_j[0], side_ft[0], f, torque)


@njit(cache=True, parallel=True)
def pair_forces(chunk, x, v, omega, radius, mass, ptype, nl_start, nl_j, nl_image, shifts,
                hist, coef, dt, update, create, bounds, side_j, side_ft, f, torque):
    """Overwrite f and torque with the pair forces and torques.

    Rows are split into chunks (``bounds``), one per thread. A chunk owns its rows: it zeroes
    them and adds straight into them, for i and for a partner j among its own rows; a partner
    in another chunk's rows gets its force and torque written to the chunk's side buffer
    (``side_j``, ``side_ft``, sized by ``side_capacity`` for the list), which is added once all
    chunks are done. Rows are sorted in space, so few pairs cross a chunk border: no per-thread
    copy of f to zero and reduce. ``create``: bonds may form in this step (``cohesion bond``).
    ``chunk``: address of the combination's ``_pair_chunk``; the parallel loop only hands out
    chunks, so numba's parfor passes never see the contact law."""
    nchunks = bounds.shape[0] - 1
    used = np.zeros(nchunks, dtype=np.int64)
    for ch in prange(nchunks):
        used[ch] = _call(chunk, (bounds[ch], bounds[ch + 1], x, v, omega, radius, mass, ptype,
                                 nl_start, nl_j, nl_image, shifts, hist, coef, dt, update,
                                 create, side_j[ch], side_ft[ch], f, torque))
    for ch in range(nchunks):
        for m in range(used[ch]):
            j = side_j[ch, m]
            f[j, 0] += side_ft[ch, m, 0]
            f[j, 1] += side_ft[ch, m, 1]
            f[j, 2] += side_ft[ch, m, 2]
            torque[j, 0] += side_ft[ch, m, 3]
            torque[j, 1] += side_ft[ch, m, 4]
            torque[j, 2] += side_ft[ch, m, 5]


def primitive_chunk_args(*args) -> tuple:
    """The arguments ``primitive_walls_forces`` passes ``_primitive_chunk``: its own, less
    ``nthreads``, after the row range."""
    return (0, 0) + args[:15] + args[16:]


@njit(cache=True, parallel=True)
def primitive_walls_forces(chunk, x, v, omega, radius, mass, ptype, shape, axis, params,
                           wall_type, wall_v, hists, coef, dt, update, nthreads, f, torque):
    """Primitive walls of one contact model in one pass over the particles, wall after wall
    for each particle in the order given (``walls_template._primitive_chunk``, at address
    ``chunk``). Chunks are dealt out to the threads in turn: the particles near a wall are a
    few contiguous stretches of the spatially sorted rows."""
    n = x.shape[0]
    nch = 64 if n > 4096 else 1
    nthreads = max(1, min(nthreads, nch))
    for t in prange(nthreads):
        for ch in range(t, nch, nthreads):
            _call(chunk, ((ch * n) // nch, ((ch + 1) * n) // nch, x, v, omega, radius, mass,
                          ptype, shape, axis, params, wall_type, wall_v, hists, coef, dt,
                          update, f, torque))


def mesh_chunk_args(*args) -> tuple:
    """The arguments ``mesh_wall_forces`` passes ``_mesh_chunk``: its own, less ``nchunks`` and
    ``nthreads``, after the row range."""
    return (0, 0) + args[:23] + args[25:]


@njit(cache=True, parallel=True)
def mesh_wall_forces(chunk, x, v, omega, radius, mass, ptype, cand_start, cand_tri, tris,
                     tri_normal, tri_type, tri_vel_a, tri_vel_w, reach, slot_tri, slot_hist,
                     slot_n, force_tri, slot_f, slot_q, coef, dt, update, nchunks, nthreads, f,
                     torque):
    """Contacts of the particles with triangle meshes (``walls_template._mesh_chunk`` at
    address ``chunk``, which says what they are), chunks dealt out to the threads in turn:
    walls touch a few stretches of the rows."""
    n = x.shape[0]
    nthreads = max(1, min(nthreads, nchunks))
    for t in prange(nthreads):
        for ch in range(t, nchunks, nthreads):
            _call(chunk, ((ch * n) // nchunks, ((ch + 1) * n) // nchunks, x, v, omega, radius,
                          mass, ptype, cand_start, cand_tri, tris, tri_normal, tri_type,
                          tri_vel_a, tri_vel_w, reach, slot_tri, slot_hist, slot_n, force_tri,
                          slot_f, slot_q, coef, dt, update, f, torque))
