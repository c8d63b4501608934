#!/usr/bin/env python3
"""Reference values of a random kinematic tree from Pinocchio, for the numeric Newton-Euler's
tests on trees (dynsym-core/src/rnea/tests.rs).

Writes tests/data/trees/random_tree.urdf (a deterministic random tree: 14 movable joints,
revolute, continuous-free revolute and prismatic, on general axes and general origins, with fixed
joints between moving links, sibling joints named out of file order so that Pinocchio's order
(depth first, siblings by joint name) differs from the file's) and
tests/data/reference/random_tree_pinocchio.json (Pinocchio's joint order, and M, nle, g, tau at 6
random states). Needs `pip install pin` (Pinocchio 4.1); run from the repository root:

    python3 tests/survey/tree_reference.py
"""
import json
import math
import random

import numpy as np
import pinocchio as pin

rng = random.Random(20261221)


def vec(scale):
    return [round(rng.uniform(-scale, scale), 4) for _ in range(3)]


def unit():
    while True:
        v = [rng.gauss(0, 1) for _ in range(3)]
        n = math.sqrt(sum(x * x for x in v))
        if n > 0.3:
            return [round(x / n, 6) for x in v]


def inertial():
    # A box-like body: positive principal moments obeying the triangle inequality, rotated.
    m = round(rng.uniform(0.2, 3.0), 4)
    a, b, c = (rng.uniform(0.05, 0.4) for _ in range(3))
    principal = [m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12]
    rpy = vec(math.pi)
    r = pin.rpy.rpyToMatrix(*rpy)
    tensor = r @ np.diag(principal) @ r.T
    com = vec(0.1)
    return m, com, tensor


# Parent of each link (link 0 the root); links 1.. carry one joint each.
parents = [None, 0, 1, 2, 0, 4, 5, 4, 7, 0, 9, 10, 10, 12, 3, 13, 8]
kinds = [None, "revolute", "revolute", "fixed", "prismatic", "revolute", "revolute", "revolute",
         "prismatic", "revolute", "fixed", "revolute", "revolute", "revolute", "revolute",
         "prismatic", "revolute"]
# Joint names chosen so that siblings sort differently from their file order.
names = [None, "z_trunk", "m_a2", "fixed_a3", "b_leg", "k_b2", "c_b3", "a_b4", "p_b5", "y_arm",
         "fixed_y2", "w_y3", "d_y4", "e_y5", "n_a4", "s_y6", "q_b6"]

lines = ['<?xml version="1.0"?>', '<robot name="random_tree">']
for i in range(len(parents)):
    lines.append(f'  <link name="l{i}">')
    m, com, t = inertial()
    lines.append('    <inertial>')
    lines.append(f'      <origin xyz="{com[0]} {com[1]} {com[2]}" rpy="0 0 0"/>')
    lines.append(f'      <mass value="{m}"/>')
    lines.append(
        f'      <inertia ixx="{t[0, 0]:.10g}" ixy="{t[0, 1]:.10g}" ixz="{t[0, 2]:.10g}" '
        f'iyy="{t[1, 1]:.10g}" iyz="{t[1, 2]:.10g}" izz="{t[2, 2]:.10g}"/>')
    lines.append('    </inertial>')
    lines.append('  </link>')
for i in range(1, len(parents)):
    xyz, rpy = vec(0.3), vec(math.pi)
    lines.append(f'  <joint name="{names[i]}" type="{kinds[i]}">')
    lines.append(f'    <parent link="l{parents[i]}"/>')
    lines.append(f'    <child link="l{i}"/>')
    lines.append(f'    <origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/>')
    if kinds[i] != "fixed":
        a = unit()
        lines.append(f'    <axis xyz="{a[0]} {a[1]} {a[2]}"/>')
        lines.append('    <limit effort="10" velocity="1" lower="-3" upper="3"/>')
    lines.append('  </joint>')
lines.append('</robot>')
urdf = "\n".join(lines) + "\n"
with open("tests/data/trees/random_tree.urdf", "w") as f:
    f.write(urdf)

model = pin.buildModelFromXML(urdf)
data = model.createData()
np.random.seed(7)
states = []
for _ in range(6):
    q = np.random.uniform(-math.pi, math.pi, model.nq)
    v = np.random.uniform(-2, 2, model.nv)
    a = np.random.uniform(-3, 3, model.nv)
    m = pin.crba(model, data, q)
    m = np.triu(m) + np.triu(m, 1).T
    states.append({
        "q": q.tolist(), "qd": v.tolist(), "qdd": a.tolist(), "M": m.tolist(),
        "nle": pin.nonLinearEffects(model, data, q, v).tolist(),
        "g": pin.computeGeneralizedGravity(model, data, q).tolist(),
        "tau": pin.rnea(model, data, q, v, a).tolist(),
    })
out = {
    "generator": "tests/survey/tree_reference.py",
    "pinocchio_version": pin.__version__,
    "urdf": "tests/data/trees/random_tree.urdf",
    "nq": model.nq,
    "joint_names": [model.names[i] for i in range(1, model.njoints)],
    "parents": [int(model.parents[i]) for i in range(1, model.njoints)],
    "conventions": "q, qd, qdd in joint_names order (Pinocchio's); M = crba (upper triangle mirrored); nle = C(q, qd) qd + g(q); g = computeGeneralizedGravity; tau = rnea(q, qd, qdd); gravity (0, 0, -9.81)",
    "states": states,
}
with open("tests/data/reference/random_tree_pinocchio.json", "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")
print(out["joint_names"], out["parents"])

# The number of base parameters of each tree (fixed base): the rank of Pinocchio's joint-torque
# regressor stacked over 200 random states.
ranks = {}
for name in ["solo12.urdf", "random_tree.urdf"]:
    m = pin.buildModelFromUrdf(f"tests/data/trees/{name}")
    d = m.createData()
    rows = []
    for _ in range(200):
        q = np.random.uniform(-math.pi, math.pi, m.nq)
        v = np.random.uniform(-2, 2, m.nv)
        a = np.random.uniform(-3, 3, m.nv)
        rows.append(pin.computeJointTorqueRegressor(m, d, q, v, a).copy())
    y = np.vstack(rows)
    s = np.linalg.svd(y, compute_uv=False)
    ranks[name] = int(np.sum(s > s[0] * 1e-10))
with open("tests/data/reference/tree_base_parameters.json", "w") as f:
    json.dump({"generator": "tests/survey/tree_reference.py", "pinocchio_version": pin.__version__,
               "conventions": "the rank of computeJointTorqueRegressor stacked over 200 random states (singular values above 1e-10 of the largest), fixed base",
               "base_parameters": ranks}, f, indent=1)
    f.write("\n")
print(ranks)
