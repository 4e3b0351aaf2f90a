"""Mesh fix styles (``mesh/surface``, ``mesh/surface/stress``, ``move/mesh``) and the mesh part
of ``wall/gran``; merged into FIX_STYLES. Keywords follow LIGGGHTS 3.8: placement keywords
(``scale``, ``move``, ``rotate``) act in the order they are written."""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from ..walls.mesh import MeshSurface, TriangleMesh
from ..walls.mesh_wall import MeshWall
from ..walls.motion import MoveMesh
from .args import choice, expect, integer, number

_SURFACE_KEYS = ("type", "scale", "move", "rotate", "surface_vel", "surface_ang_vel", "verbose",
                 "heal", "precision", "curvature", "curvature_tolerant", "temperature")
_STRESS_KEYS = _SURFACE_KEYS + ("stress", "reference_point", "wear")


def _vector(args, at, what):
    if at + 3 > len(args):
        raise InputError(f"{what} needs three numbers", token=args[at - 1])
    return [number(a, f"a component of {what}") for a in args[at:at + 3]]


def _word(args, at, word, usage):
    if at >= len(args) or args[at] != word:
        got = args[at] if at < len(args) else "nothing"
        raise InputError(f"expected '{word}' ({usage}), got '{got}'", token=got)


def fix_mesh_surface(runner, fix_id, group, args, *, stress=False):
    style = "mesh/surface/stress" if stress else "mesh/surface"
    usage = f"fix ID group {style} file F.stl type T [scale s] [move dx dy dz] ..."
    if len(args) < 2 or args[0] != "file":
        raise InputError(f"{style} needs 'file F.stl' first ({usage})",
                         token=args[0] if args else style)
    from ..io.stl import read_stl
    triangles, dropped = read_stl(args[1])
    mesh = TriangleMesh(triangles, 1, name=fix_id)
    if dropped:
        runner.sim.warn(f"mesh {fix_id}: {dropped} degenerate triangle(s) of {args[1]} dropped")
    material_type = None
    stress_on = stress
    reference = (0.0, 0.0, 0.0)
    allowed = _STRESS_KEYS if stress else _SURFACE_KEYS
    i = 2
    while i < len(args):
        key = choice(args[i], allowed, f"{style} keyword")
        if key == "type":
            expect(args[i:i + 2], 2, "type T")
            material_type = integer(args[i + 1], "the mesh's material type T")
            i += 2
        elif key == "scale":
            expect(args[i:i + 2], 2, "scale s")
            mesh.scale(number(args[i + 1], "the scale factor"))
            i += 2
        elif key == "move":
            mesh.move(_vector(args, i + 1, "move"))
            i += 4
        elif key == "rotate":
            rot = "rotate axis ax ay az angle θ"
            _word(args, i + 1, "axis", rot)
            axis = _vector(args, i + 2, "the rotation axis")
            _word(args, i + 5, "angle", rot)
            expect(args[i + 6:i + 7], 1, rot)
            mesh.rotate(axis, number(args[i + 6], "the rotation angle in degrees"))
            i += 7
        elif key == "surface_vel":
            mesh.surface_velocity = np.array(_vector(args, i + 1, "surface_vel"))
            i += 4
        elif key == "surface_ang_vel":
            sav = "surface_ang_vel origin x y z axis ax ay az omega w"
            _word(args, i + 1, "origin", sav)
            origin = np.array(_vector(args, i + 2, "the origin"))
            _word(args, i + 5, "axis", sav)
            axis = np.array(_vector(args, i + 6, "the axis"))
            _word(args, i + 9, "omega", sav)
            expect(args[i + 10:i + 11], 1, sav)
            w = number(args[i + 10], "omega")
            if np.linalg.norm(axis) == 0:
                raise InputError("surface_ang_vel: the axis must be nonzero", token=args[i + 6])
            mesh.surface_omega = w * axis / np.linalg.norm(axis)
            mesh.surface_origin = origin
            i += 11
        elif key == "stress":
            expect(args[i:i + 2], 2, "stress on|off")
            stress_on = choice(args[i + 1], ("on", "off"), "stress setting") == "on"
            i += 2
        elif key == "reference_point":
            reference = _vector(args, i + 1, "reference_point")
            i += 4
        elif key in ("temperature", "wear"):
            raise InputError(f"{style} keyword '{key}' is not available in this version (no "
                             "heat transfer or wear model)", token=key, allowed=list(allowed))
        else:
            expect(args[i:i + 2], 2, f"{key} value")
            runner.note(f"mesh-{key}", f"note: {style} keyword '{key}' is accepted and has no "
                        "effect in jkrdem (triangle edges and vertices are always resolved exactly)")
            i += 2
    if material_type is None:
        raise InputError(f"{style} needs 'type T' (the mesh's material type)", token=args[1])
    mesh.material_type = material_type
    runner.sim.add_fix(MeshSurface(fix_id, mesh, group, stress=stress_on,
                                   reference_point=reference))
    runner.sim.log(f"mesh {fix_id}: {mesh.ntri} triangles from {args[1]}, material type "
                   f"{material_type}")


def fix_mesh_surface_stress(runner, fix_id, group, args):
    fix_mesh_surface(runner, fix_id, group, args, stress=True)


def _mesh_fix(sim, mesh_id, what):
    fix = sim.fixes.get(mesh_id)
    if not isinstance(fix, MeshSurface):
        raise unknown(f"mesh for {what}", mesh_id,
                      [k for k, f in sim.fixes.items() if isinstance(f, MeshSurface)])
    return fix


def fix_move_mesh(runner, fix_id, group, args):
    usage = ("fix ID group move/mesh mesh MESHID linear vx vy vz | rotate origin x y z axis "
             "ax ay az period T | wiggle amplitude ax ay az period T")
    if len(args) < 3 or args[0] != "mesh":
        raise InputError(f"move/mesh needs 'mesh MESHID' first ({usage})",
                         token=args[0] if args else "move/mesh")
    mesh = _mesh_fix(runner.sim, args[1], "move/mesh").mesh
    style = args[2]
    if style in ("riggle", "viblin", "vibrot", "variable", "linear/variable"):
        raise InputError(f"move/mesh style '{style}' is not available in this version",
                         token=style, allowed=["linear", "rotate", "wiggle"])
    choice(style, ("linear", "rotate", "wiggle"), "move/mesh style")
    rest = args[3:]
    if style == "linear":
        expect(rest, 3, "linear vx vy vz")
        motion = MoveMesh(fix_id, args[1], mesh, "linear", velocity=_vector(rest, 0, "linear"),
                          group=group)
    elif style == "rotate":
        expect(rest, 10, "rotate origin x y z axis ax ay az period T")
        _word(rest, 0, "origin", usage)
        _word(rest, 4, "axis", usage)
        _word(rest, 8, "period", usage)
        motion = MoveMesh(fix_id, args[1], mesh, "rotate", origin=_vector(rest, 1, "origin"),
                          axis=_vector(rest, 5, "axis"), period=number(rest[9], "the period"),
                          group=group)
    else:
        expect(rest, 6, "wiggle amplitude ax ay az period T")
        _word(rest, 0, "amplitude", usage)
        _word(rest, 4, "period", usage)
        motion = MoveMesh(fix_id, args[1], mesh, "wiggle",
                          amplitude=_vector(rest, 1, "amplitude"),
                          period=number(rest[5], "the period"), group=group)
    runner.sim.add_fix(motion)


def wall_gran_mesh(runner, fix_id, group, model, rest):
    """``... mesh n_meshes N meshes ID1 ... IDN`` (after the model words)."""
    usage = "mesh n_meshes N meshes ID1 ... IDN"
    if len(rest) < 4 or rest[0] != "n_meshes":
        raise InputError(f"mesh wall needs '{usage}'", token=rest[0] if rest else "mesh")
    count = integer(rest[1], "the number of meshes N")
    if rest[2] != "meshes":
        raise InputError(f"expected 'meshes' after n_meshes {count} ({usage})", token=rest[2])
    ids = rest[3:3 + count]
    if count < 1 or len(ids) != count:
        raise InputError(f"n_meshes {count} but {len(ids)} mesh IDs follow 'meshes'",
                         token=rest[1])
    if len(rest) > 3 + count:
        raise InputError(f"unknown keyword '{rest[3 + count]}' after the mesh list",
                         token=rest[3 + count])
    for mid in ids:
        _mesh_fix(runner.sim, mid, f"wall {fix_id}")
    runner.sim.add_fix(MeshWall(fix_id, model, ids, group))


_MASSFLOW_KEYS = ("mesh", "vec_side", "count", "point_at_outlet", "inside_out", "file", "append",
                  "writeTime", "screen", "delete_atoms")


def fix_massflow_mesh(runner, fix_id, group, args):
    """``fix ID group massflow/mesh mesh MESH_ID vec_side vx vy vz [count once|multiple]
    [point_at_outlet px py pz] [inside_out] [file F | append F] [writeTime] [screen yes|no]
    [delete_atoms yes|no]`` (walls/massflow.py)."""
    from ..io.confine import policy_of
    from ..walls.massflow import MassflowMesh
    usage = "massflow/mesh mesh MESH_ID vec_side vx vy vz [count once|multiple] ..."
    kw: dict = {}
    mesh_fix = None
    i = 0
    while i < len(args):
        key = choice(args[i], _MASSFLOW_KEYS, "massflow/mesh keyword")
        if key in ("inside_out", "writeTime"):
            kw["inside_out" if key == "inside_out" else "write_time"] = True
            i += 1
            continue
        if key in ("vec_side", "point_at_outlet"):
            kw[key] = _vector(args, i + 1, key)
            i += 4
            continue
        expect(args[i:i + 2], 2, f"{key} value ({usage})")
        value = args[i + 1]
        if key == "mesh":
            mesh_fix = _mesh_fix(runner.sim, value, f"massflow/mesh {fix_id}")
        elif key == "count":
            kw["once"] = choice(value, ("once", "multiple"), "massflow/mesh count") == "once"
        elif key in ("file", "append"):
            if "file" in kw:
                raise InputError("massflow/mesh takes one of 'file' and 'append'", token=key)
            policy = policy_of(runner.sim)
            (policy.check if runner.sim.check_mode else policy.prepare)(
                value, "massflow/mesh file")
            kw["file"], kw["append"] = value, key == "append"
        elif key == "screen":
            kw["screen"] = choice(value, ("yes", "no"), "massflow/mesh screen") == "yes"
        else:
            kw["delete_atoms"] = choice(value, ("yes", "no"),
                                        "massflow/mesh delete_atoms") == "yes"
        i += 2
    if mesh_fix is None:
        raise InputError(f"massflow/mesh needs 'mesh MESH_ID' ({usage})",
                         token=args[0] if args else "massflow/mesh")
    runner.sim.add_fix(MassflowMesh(fix_id, mesh_fix, group, **kw))


MESH_FIX_STYLES = {
    "mesh/surface": fix_mesh_surface,
    "mesh/surface/stress": fix_mesh_surface_stress,
    "move/mesh": fix_move_mesh,
    "massflow/mesh": fix_massflow_mesh,
}
