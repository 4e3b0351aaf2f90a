"""Writes the STL files the corpus scripts use (run from this folder; output committed)."""
import numpy as np

from jkrdem.io.stl import write_stl
from jkrdem.walls import shapes

# chute in millimetres (the scripts scale by 0.001): 100 x 60 mm, rising 30 mm along x
chute = shapes.rectangle((0.0, 0.0, 10.0), (100.0, 0.0, 30.0), (0.0, 60.0, 0.0), 10, 6)
write_stl("chute.stl", chute, name="chute")
# insertion face in metres, normal down
write_stl("face.stl", shapes.flip(shapes.rectangle((0.06, 0.01, 0.09), (0.03, 0, 0), (0, 0.04, 0))),
          name="face")
# a cup (open box) in millimetres, centred on the origin after 'move -20 -20 0'
write_stl("cup.stl", shapes.box((0.0, 0.0, 0.0), (40.0, 40.0, 30.0), 4, open_top=True), name="cup")
np.set_printoptions(precision=3)
# a hopper in metres: funnel from radius 14 mm (z = 20 mm) to a 6 mm outlet at z = 0, and the
# outlet disc (the same 16-gon) that fix massflow/mesh counts through
write_stl("hopper.stl", shapes.cone_frustum(0.006, 0.014, 0.0, 0.02, 16), name="hopper")
write_stl("outlet.stl", shapes.disc(0.006, 0.0, 16), name="outlet")
