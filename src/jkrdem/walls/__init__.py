from .primitive import PlaneWall

__all__ = ["PlaneWall"]
