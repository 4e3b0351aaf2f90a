"""``fix freeze``, ``fix viscous`` and ``fix wall/reflect``; merged into FIX_STYLES."""
from __future__ import annotations

CONSTRAINT_FIX_STYLES: dict = {}
