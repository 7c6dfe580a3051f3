# YADE side of bench/clump_pack.sh: the same clump pack (members written by clump_pack_bench
# after settling), the same linear law, timed over the given steps on one thread.
#   yade -j1 -n -x bench/clump_pack_yade.py PACK.csv TIMED_STEPS
# YADE's FrictPhys has k_n = E r for two spheres of radius r and k_s = ν k_n: E = k_n / r_mean
# and ν = 0.5 give k_n = 4.82e5, k_s = 2.41e5 N/m at the mean member radius (exact only there).
import math
import sys
import time

from yade import O, utils
from yade.wrapper import (Bo1_Sphere_Aabb, Bo1_Wall_Aabb, ForceResetter, FrictMat,
                          Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, InsertionSortCollider,
                          InteractionLoop, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)

path, timed = sys.argv[1], int(sys.argv[2])
rows = [list(map(float, line.split(','))) for line in open(path)]
box_x, box_y, box_z, dt, _ = rows[0]
members = rows[1:]
r_mean = sum(m[3] for m in members) / len(members)
mat = O.materials.append(FrictMat(young=4.82e5 / r_mean, poisson=0.5, density=2100.,
                                  frictionAngle=math.atan(0.69)))
clumps = {}
for x, y, z, r, c in members:
    clumps.setdefault(int(c), []).append(utils.sphere((x, y, z), r, material=mat))
for spheres in clumps.values():
    O.bodies.appendClumped(spheres)
for axis, lo, hi in ((0, 0., box_x), (1, 0., box_y), (2, 0., box_z)):
    O.bodies.append(utils.wall(lo, axis=axis, material=mat))
    O.bodies.append(utils.wall(hi, axis=axis, material=mat))
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_FrictPhys()],
                    [Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(gravity=(0, 0, -9.81), damping=0.),
]
O.dt = dt
O.run(50, True)  # collider and interactions set up outside the timing
start = time.time()
O.run(timed, True)
seconds = time.time() - start
print("yade spheres %d clumps %d seconds %.3f ns_per_sphere_step %.1f"
      % (len(members), len(clumps), seconds, 1e9 * seconds / (len(members) * timed)))
