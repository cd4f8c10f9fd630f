#!/usr/bin/python3
"""Writes the LAMMPS and LIGGGHTS inputs of the cross-code comparison (bench/compare.sh, RESULTS.md).

    make_inputs.py OUTDIR SHAPE_FILE SETTLE_STEPS TIMED_STEPS REPEATS

SHAPE_FILE is the output of `sheetflow_compare_bed --shape composites_2000.toml`: the mass, principal inertia
and ball offsets from the centre of mass of the composite exactly as sheetflow builds it. The beds are the
ones of spheres_4000.toml / composites_2000.toml: same box, same lattice rule (spacing 1.01 * 2 rho / (1 - jitter),
rho the bounding radius, stretched to tile x and y; offsets uniform in +- jitter * spacing / 2), their own
random numbers. Writes in OUTDIR: params.in (shared variables), spheres.data, composites.data + composites.rigid
(LAMMPS), composite.multisphere (LIGGGHTS template) and params.txt (the numbers for the table header).
"""
import math
import random
import sys

out, shape_file, settle, timed, repeats = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])

# ---- material and numerics: the values of PERFORMANCE.md "The beds" ----
RHO = 2650.0           # kg/m3
D = 1.1e-3             # sphere diameter / composite volume-equivalent diameter, m
KN = 8000.0            # N/m
KT = 2.0 / 7.0 * KN    # N/m
E = 0.8                # normal restitution
MU = 0.5
GT_RATIO = 0.5         # gamma_t / gamma_n
DT = 1.69e-6           # s, the same in every code
SKIN = 0.22e-3         # m, Verlet skin (LAMMPS/LIGGGHTS `neighbor`), = sheetflow's skin in both cases
G = 9.81


def repulsive_restitution(zeta):
    """Restitution of F_n = max(0, k d + gamma v) (force-limited, no attraction) at damping ratio zeta
    (Schwager & Poeschel 2007); the same relation sheetflow uses (src/sheetflow/dynamics/time_step.cpp)."""
    if zeta == 1.0:
        return math.exp(-2.0)
    if zeta < 1.0:
        return math.exp(-2.0 * zeta * math.acos(zeta) / math.sqrt(1.0 - zeta * zeta))
    return math.exp(-2.0 * zeta * math.acosh(zeta) / math.sqrt(zeta * zeta - 1.0))


def damping_ratio(e):
    lo, hi = 0.0, 1.0
    while repulsive_restitution(hi) > e:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if repulsive_restitution(mid) > e:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


# ---- the composite as sheetflow builds it ----
shape = {}
with open(shape_file) as f:
    for line in f:
        k, v = line.strip().split("=", 1)
        shape[k] = [float(x) for x in v.split()]
M = shape["mass_kg"][0]                       # body mass (union of the two balls, no double counting)
I1, I2, I3 = shape["inertia_kg_m2"]           # principal moments about the CM, I3 about the symmetry axis z
R1, _, _, Z1 = shape["ball0"]                 # big ball: radius, offset (0, 0, Z1) from the CM (body frame)
R2, _, _, Z2 = shape["ball1"]                 # small ball
M_SPHERE = RHO * math.pi / 6.0 * D ** 3       # = M (volume-equivalent diameter)
# Per-atom masses of the composite's two spheres (LAMMPS): fix gravity and the atom-based thermo act on
# per-atom masses, so they are chosen to sum to M and to put the atoms' mass centre on the true CM:
# m1 + m2 = M, m1 Z1 + m2 Z2 = 0. (fix rigid/small would sum them into a mass M and would place the CM right;
# the inertia tensor, which they cannot reproduce, is given in the infile.) The same weights give a body's
# CM height from its atoms' heights: z_cm = W1 z_big + W2 z_small.
W1 = Z2 / (Z2 - Z1)
W2 = -Z1 / (Z2 - Z1)
assert W1 > 0 and W2 > 0
RHO1 = W1 * M / (4.0 / 3.0 * math.pi * R1 ** 3)
RHO2 = W2 * M / (4.0 / 3.0 * math.pi * R2 ** 3)

# ---- damping: sheetflow gamma_n = 2 beta sqrt(m* k_n), m* the reduced mass, beta from e for the
# force-limited law; gamma_t = 0.5 gamma_n. LAMMPS gran/hooke/history and LIGGGHTS hooke/stiffness (absolute_damping
# off) multiply their gamma by m*, so they take gamma / m* = 2 beta sqrt(k_n / m*), which depends on m*:
#   grain-grain (equal masses): m* = M/2  ->  gamma_n = 2 beta sqrt(2 k_n / M)
#   grain-wall (wall infinitely heavy): m* = M -> gamma_n = 2 beta sqrt(k_n / M)
# Both LAMMPS (fix wall/gran has its own coefficients) and LIGGGHTS (the wall has its own atom type) take the
# wall values separately, so every contact has the same damping as in sheetflow. For a rigid body both codes
# use the body mass in m* (LAMMPS: the fix rigid/small mass; LIGGGHTS: the multisphere body mass).
BETA = damping_ratio(E)
GN_PP = 2.0 * BETA * math.sqrt(KN / (0.5 * M))
GN_PW = 2.0 * BETA * math.sqrt(KN / M)
GT_PP, GT_PW = GT_RATIO * GN_PP, GT_RATIO * GN_PW


def lattice(n, lx, ly, rho, jitter, rng):
    """sheetflow's lattice rule (src/sheetflow/scene/scene_builder.cpp place_lattice), own random numbers."""
    spacing = 1.01 * 2.0 * rho / (1.0 - jitter)
    nx, ny = int(lx // spacing), int(ly // spacing)
    sx, sy = lx / nx, ly / ny
    a = 0.5 * jitter * spacing
    pts = []
    for k in range(n):
        ix, iy, iz = k % nx, (k // nx) % ny, k // (nx * ny)
        pts.append([((ix + 0.5) * sx + rng.uniform(-a, a)) % lx, ((iy + 0.5) * sy + rng.uniform(-a, a)) % ly,
                    (iz + 0.5) * spacing + rng.uniform(-a, a)])
    return pts, spacing, nx * ny


def random_rotation(rng):
    """Uniformly random rotation matrix (columns: body axes in the world frame), from a unit quaternion."""
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    w = math.sqrt(1 - u1) * math.sin(2 * math.pi * u2)
    x = math.sqrt(1 - u1) * math.cos(2 * math.pi * u2)
    y = math.sqrt(u1) * math.sin(2 * math.pi * u3)
    z = math.sqrt(u1) * math.cos(2 * math.pi * u3)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def write_params(name, n, lx, ly, lz, extra):
    with open(f"{out}/params_{name}.in", "w") as f:
        f.write(f"# generated by bench/compare/make_inputs.py\n")
        for k, v in [("n_bodies", n), ("lx", lx), ("ly", ly), ("lz", lz), ("dt", DT), ("kn", KN), ("kt", KT),
                     ("gn_pp", GN_PP), ("gt_pp", GT_PP), ("gn_pw", GN_PW), ("gt_pw", GT_PW), ("mu", MU),
                     ("skin", SKIN), ("settle_steps", settle), ("timed_steps", timed), ("repeats", repeats),
                     ("mass", M), ("grav", G), ("diam", D)] + extra:
            f.write(f"variable {k} equal {v!r}\n")


rng = random.Random(7)

# ---- (a) 4000 spheres, 20 x 20 mm, lattice up to z = 20 mm (as spheres_4000.toml) ----
NS, LXS, LYS, LZS = 4000, 0.02, 0.02, 0.03
pts, sp, per_layer = lattice(NS, LXS, LYS, 0.5 * D, 0.1, rng)
# type 2 is unused by the spheres; LIGGGHTS gives the floor wall atom type 2 (its own damping coefficients)
with open(f"{out}/spheres.data", "w") as f:
    f.write(f"# {NS} spheres d = {D} m on a jittered lattice (spacing {sp:.6g} m), bench/compare/make_inputs.py\n\n")
    f.write(f"{NS} atoms\n2 atom types\n\n0 {LXS!r} xlo xhi\n0 {LYS!r} ylo yhi\n0 {LZS!r} zlo zhi\n\nAtoms\n\n")
    for i, p in enumerate(pts):
        f.write(f"{i + 1} 1 {D!r} {RHO!r} {p[0]!r} {p[1]!r} {p[2]!r}\n")
write_params("spheres", NS, LXS, LYS, LZS, [("top", max(p[2] for p in pts) + D)])

# ---- (b) 2000 composites, 20 x 10 mm, lattice up to z ~ 46 mm (as composites_2000.toml) ----
NC, LXC, LYC, LZC = 2000, 0.02, 0.01, 0.05
rho_b = max(abs(Z1) + R1, abs(Z2) + R2)          # bounding radius about the CM (scene_builder bounding_radius)
pts, spc, per_layer_c = lattice(NC, LXC, LYC, rho_b, 0.02, rng)
atoms, mols, rigid = [], [], []
for b, p in enumerate(pts):
    R = random_rotation(rng)
    ax = [R[0][2], R[1][2], R[2][2]]              # world direction of the body z (symmetry) axis
    for (r, z, dens, t) in ((R1, Z1, RHO1, 1), (R2, Z2, RHO2, 2)):
        atoms.append((t, 2 * r, dens, [p[k] + z * ax[k] for k in range(3)]))
        mols.append(b + 1)
    # space-frame inertia tensor about the CM: R diag(I1, I2, I3) R^T
    Ib = (I1, I2, I3)
    I = [[sum(R[i][k] * Ib[k] * R[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
    rigid.append((b + 1, M, p, I))
with open(f"{out}/composites.data", "w") as f:
    f.write(f"# {NC} two-ball composites (R1 = {R1:.6g}, R2 = {R2:.6g} m), bench/compare/make_inputs.py\n\n")
    f.write(f"{len(atoms)} atoms\n2 atom types\n\n0 {LXC!r} xlo xhi\n0 {LYC!r} ylo yhi\n0 {LZC!r} zlo zhi\n\nAtoms\n\n")
    for i, (t, d, dens, x) in enumerate(atoms):
        f.write(f"{i + 1} {t} {d!r} {dens!r} {x[0]!r} {x[1]!r} {x[2]!r}\n")
    f.write("\nMolecules\n\n")
    for i, m in enumerate(mols):
        f.write(f"{i + 1} {m}\n")
for cols in (20, 11):   # fix rigid/small infile: 20 columns (LAMMPS >= 2021) or 11 (older)
    with open(f"{out}/composites.rigid{cols}", "w") as f:
        f.write(f"# mass, CM, inertia tensor about the CM (ixx iyy izz ixy ixz iyz) of each body, from sheetflow\n")
        f.write(f"{NC}\n")
        for (i, m, p, I) in rigid:
            row = [i, m, p[0], p[1], p[2], I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]]
            if cols == 20:
                row += [0.0] * 6 + [0, 0, 0]
            f.write(" ".join(repr(v) for v in row) + "\n")
# LIGGGHTS template: sphere centres relative to the CM (the CM is the template origin with `use_density`),
# the symmetry axis along z, exact mass and inertia tensor.
with open(f"{out}/composite.multisphere", "w") as f:
    f.write(f"# x y z r of the composite's balls relative to its CM (bench/compare/make_inputs.py)\n")
    f.write(f"0 0 {Z1!r} {R1!r}\n0 0 {Z2!r} {R2!r}\n")
write_params("composites", NC, LXC, LYC, LZC,
             [("top", max(p[2] for p in pts) + rho_b), ("r1", R1), ("r2", R2), ("rho_big", RHO1), ("rho_small", RHO2),
              ("w_big", W1), ("w_small", W2), ("i1", I1), ("i2", I2), ("i3", I3), ("density", RHO), ("rcut", 0.5 * (R1 + R2)),
              ("rho_bound", rho_b), ("n_per_layer", per_layer_c)])

with open(f"{out}/params.txt", "w") as f:
    f.write(f"beta={BETA!r}\ngn_pp={GN_PP!r}\ngn_pw={GN_PW!r}\ngt_pp={GT_PP!r}\ngt_pw={GT_PW!r}\n")
    f.write(f"mass={M!r}\nmass_sphere={M_SPHERE!r}\ni_composite={I1!r} {I2!r} {I3!r}\nr1={R1!r}\nr2={R2!r}\n")
    f.write(f"z1={Z1!r}\nz2={Z2!r}\nw_big={W1!r}\nw_small={W2!r}\n")
print(f"beta = {BETA:.6f}, gamma_n/m* grain-grain = {GN_PP:.6g} 1/s, grain-wall = {GN_PW:.6g} 1/s")
