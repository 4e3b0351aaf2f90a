from .primitive import CylinderWall, PlaneWall

__all__ = ["PlaneWall", "CylinderWall"]
