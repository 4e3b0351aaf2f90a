"""Mesh fix styles (``mesh/surface``, ``mesh/surface/stress``, ``move/mesh``); merged into
FIX_STYLES. ``wall/gran ... mesh`` is parsed in fixes.py with the primitive walls."""
from __future__ import annotations

MESH_FIX_STYLES: dict = {}
