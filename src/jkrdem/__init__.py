"""jkrdem — discrete element method for cohesive granular materials (JKR contact model)."""
from .core.errors import InputError, JkrdemError, PhysicsError, SimulationError
from .contact.model import ContactModel, parse_model
from .integrate.fixes import Gravity, NVESphere
from .simulation import Simulation
from .walls.primitive import CylinderWall, PlaneWall

__version__ = "0.1.0"

__all__ = ["Simulation", "ContactModel", "parse_model", "NVESphere", "Gravity", "PlaneWall", "CylinderWall",
           "JkrdemError", "InputError", "PhysicsError", "SimulationError", "__version__"]
