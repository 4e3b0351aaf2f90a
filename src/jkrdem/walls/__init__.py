"""Walls: primitive planes and cylinders, triangle meshes (STL) and their prescribed motion."""
from importlib import import_module

# imported on first use: a run with primitive walls only never loads the mesh modules
_LAZY = {"MeshSurface": ".mesh", "TriangleMesh": ".mesh", "MeshWall": ".mesh_wall",
         "MoveMesh": ".motion", "CylinderWall": ".primitive", "PlaneWall": ".primitive"}

__all__ = ["PlaneWall", "CylinderWall", "TriangleMesh", "MeshSurface", "MeshWall", "MoveMesh"]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'jkrdem.walls' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
