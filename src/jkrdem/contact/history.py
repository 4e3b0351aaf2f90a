"""Layout of the per-contact history row (one row per neighbour-list entry or per
particle and wall). Vector columns change sign when the pair is stored the other way round
(j, i), which ``FLIP_ON_SWAP`` tells the neighbour layer when it carries history over."""
import numpy as np

XI0, XI1, XI2 = 0, 1, 2   # tangential spring ξ, i-side
ACTIVE = 3                # 1.0 while in contact (for jkr/general: the "in JKR contact" flag)
RADIUS = 4                # contact radius a at the last step (warm start for the JKR solve)
HIST_LEN = 5

FLIP_ON_SWAP = np.array([True, True, True, False, False])
