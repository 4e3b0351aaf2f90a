"""jkrdem — discrete element method for cohesive granular materials (JKR contact model)."""
from ._lazy import lazy_names

from .core.errors import InputError, JkrdemError, PhysicsError, SimulationError
from .contact.model import ContactModel, parse_model
from .integrate.fixes import Gravity, NVESphere
from .simulation import Simulation

__version__ = "0.1.0"

# imported on first use: a run without insertion or meshes starts without compiling their
# modules' dispatchers (a tenth of the warm start-up)
_LAZY = {"InsertPack": ".insert", "InsertRateRegion": ".insert", "InsertStream": ".insert",
         "ParticleDistributionDiscrete": ".insert", "ParticleTemplateSphere": ".insert",
         "CylinderWall": ".walls", "MeshSurface": ".walls", "MeshWall": ".walls",
         "MoveMesh": ".walls", "PlaneWall": ".walls", "TriangleMesh": ".walls"}

__all__ = ["Simulation", "ContactModel", "parse_model", "NVESphere", "Gravity", "PlaneWall", "CylinderWall",
           "TriangleMesh", "MeshSurface", "MeshWall", "MoveMesh", "ParticleTemplateSphere",
           "ParticleDistributionDiscrete", "InsertPack", "InsertStream", "InsertRateRegion",
           "JkrdemError", "InputError", "PhysicsError", "SimulationError", "__version__"]


__getattr__, __dir__ = lazy_names(globals(), _LAZY)
