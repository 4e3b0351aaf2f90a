from .fixes import Fix, Gravity, NVESphere

__all__ = ["Fix", "Gravity", "NVESphere"]
