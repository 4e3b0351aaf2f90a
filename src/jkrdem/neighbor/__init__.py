from .verlet import NeighborList

__all__ = ["NeighborList"]
