"""Column numbers of the engine's packed arrays (shared by engine.kernels and
engine.dashpot_implicit).

P (N, 8): one row of 8 float64 per particle (one cache line) holding everything a contact or
a step reads; F (N, 4): force x, force z, torque y; walls_now (n_walls, 8): segment a-b at its
current place, 1/|b-a|^2, vertical speed, active flag.
"""
X, Z, VX, VZ, W, R, INV_M, INV_I = 0, 1, 2, 3, 4, 5, 6, 7
FX, FZ, TY = 0, 1, 2
AX, AZ, BX, BZ, INV_LEN_SQ, VZ_WALL, ACTIVE = 0, 1, 2, 3, 4, 5, 6
