"""Insertion fix styles (``particletemplate/sphere``, ``particledistribution/discrete``,
``insert/pack``, ``insert/stream``, ``insert/rate/region``); merged into FIX_STYLES."""
from __future__ import annotations

INSERT_FIX_STYLES: dict = {}
