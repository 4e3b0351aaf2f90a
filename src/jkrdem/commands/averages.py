"""``fix print``, ``fix ave/time`` and ``fix ave/atom``; merged into FIX_STYLES."""
from __future__ import annotations

AVERAGE_FIX_STYLES: dict = {}
