"""Shape codes of the primitive walls, shared by the wall fixes and the wall kernel template
(a module of its own so that the fixes do not import the template's dispatchers)."""
PLANE, CYLINDER = 0, 1
