"""Walls: primitive planes and cylinders, triangle meshes (STL) and their prescribed motion."""
from .._lazy import lazy_names

# imported on first use: a run with primitive walls only never loads the mesh modules
_LAZY = {"MeshSurface": ".mesh", "TriangleMesh": ".mesh", "MeshWall": ".mesh_wall",
         "MoveMesh": ".motion", "CylinderWall": ".primitive", "PlaneWall": ".primitive"}

__all__ = ["PlaneWall", "CylinderWall", "TriangleMesh", "MeshSurface", "MeshWall", "MoveMesh"]


__getattr__, __dir__ = lazy_names(globals(), _LAZY)
