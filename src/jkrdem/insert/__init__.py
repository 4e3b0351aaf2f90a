"""Particle insertion, as LIGGGHTS: templates (``particletemplate/sphere``), discrete
distributions of them (``particledistribution/discrete``) and the insertion fixes
``insert/pack``, ``insert/stream``, ``insert/rate/region``."""
from .distribution import ParticleDistributionDiscrete
from .pack import InsertPack
from .pdf import Pdf
from .rate import InsertRateRegion
from .stream import InsertStream
from .templates import ParticleTemplateSphere

__all__ = ["Pdf", "ParticleTemplateSphere", "ParticleDistributionDiscrete", "InsertPack",
           "InsertStream", "InsertRateRegion"]
