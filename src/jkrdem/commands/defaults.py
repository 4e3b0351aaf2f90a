"""LAMMPS atom_style sphere's defaults for a particle created without a size, so that a later
``set ... diameter/density`` makes sense. ``create_atoms single`` (particles.py) and the lattice
styles (lattice.py) both give them: a module of their own, so that particles.py can import
lattice.py without a circle."""
DEFAULT_DIAMETER = 1.0
DEFAULT_DENSITY = 1.0
