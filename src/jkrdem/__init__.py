"""jkrdem — discrete element method for cohesive granular materials (JKR contact model)."""
from .core.errors import InputError, JkrdemError, PhysicsError, SimulationError
from .contact.model import ContactModel, parse_model
from .integrate.fixes import Gravity, NVESphere
from .simulation import Simulation
from .insert import (InsertPack, InsertRateRegion, InsertStream, ParticleDistributionDiscrete,
                     ParticleTemplateSphere)
from .walls import CylinderWall, MeshSurface, MeshWall, MoveMesh, PlaneWall, TriangleMesh

__version__ = "0.1.0"

__all__ = ["Simulation", "ContactModel", "parse_model", "NVESphere", "Gravity", "PlaneWall", "CylinderWall",
           "TriangleMesh", "MeshSurface", "MeshWall", "MoveMesh", "ParticleTemplateSphere",
           "ParticleDistributionDiscrete", "InsertPack", "InsertStream", "InsertRateRegion",
           "JkrdemError", "InputError", "PhysicsError", "SimulationError", "__version__"]
