"""Constants shared by the scene encoder, both renderers and the metrics: object IDs, floor patterns, shading.

Every choice the seed leaves open is fixed here and documented in ``fxray/scenes/README.md``.
"""

from __future__ import annotations

# Object IDs (3-bit hit type in the hardware). 0 is "no hit" (sky, including the sun billboard).
ID_NONE = 0
ID_SPHERE0 = 1
ID_SPHERE1 = 2
ID_CONE = 3
ID_FLOOR = 4
OBJECT_NAMES = {ID_NONE: "sky", ID_SPHERE0: "sphere0", ID_SPHERE1: "sphere1", ID_CONE: "cone", ID_FLOOR: "floor"}

# FL_MODE values.
PATTERNS = {"checker": 0, "sierpinski": 1, "stripe": 2, "fine": 3}

CAM_Y = 1.5  # camera height above the floor (y = 0), fixed by the seed
SCREEN_W = 1.0  # the screen is 1 x 0.75 units, one unit ahead of the camera
SCREEN_H = 0.75
MIN_RES_W = 32
MAX_RES_W = 1920

# Shading: brightness = AMBIENT + DIFFUSE * max(0, n.l), or AMBIENT alone in shadow; always <= 1.
AMBIENT = 5 / 32
DIFFUSE = 27 / 32
SKY_RGB = (120, 170, 235)  # sky: one flat colour
SUN_RGB = (255, 244, 200)  # sun billboard colour
SUN_COS2 = 63 / 64  # sun iff (d.l)^2 >= 63/64 |l|^2 and d.l > 0  (cos >= 0.99216, about 7.2 degrees)

# Floor pattern cell sizes (world units, powers of two so the fixed model reads them from integer bits).
CHECKER_CELL = 1.0
FINE_CELL = 0.25
STRIPE_CELL = 1.0
SIERPINSKI_CELL = 0.25
SIERPINSKI_BITS = 6  # period 2^6 cells = 16 units

T_FAR = 4096.0  # far clip: hits at t >= T_FAR are not hits (both models; Q14.13 cannot hold farther points)
PIX_EXTRA_BITS = 6  # PIX_HALF carries 6 more fraction bits than the unit-vector format
