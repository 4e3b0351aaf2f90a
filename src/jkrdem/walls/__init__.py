"""Walls: primitive planes and cylinders, triangle meshes (STL) and their prescribed motion."""
from .mesh import MeshSurface, TriangleMesh
from .mesh_wall import MeshWall
from .motion import MoveMesh
from .primitive import CylinderWall, PlaneWall

__all__ = ["PlaneWall", "CylinderWall", "TriangleMesh", "MeshSurface", "MeshWall", "MoveMesh"]
