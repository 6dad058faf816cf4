"""The only unit-conversion constants in skysurf (SI inside, imperial at the JSBSim edge)."""

import math

FT_PER_M = 1.0 / 0.3048
M_PER_FT = 0.3048
KTS_PER_MPS = 3600.0 / 1852.0
MPS_PER_KTS = 1852.0 / 3600.0
RAD_PER_DEG = math.pi / 180.0
DEG_PER_RAD = 180.0 / math.pi
LBF_PER_N = 1.0 / 4.4482216152605
W_PER_HP = 745.7
J_PER_WH = 3600.0
G_MPS2 = 9.80665
KG_PER_SLUG = 14.593902937
