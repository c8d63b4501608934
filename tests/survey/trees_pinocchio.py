#!/usr/bin/env python3
"""Survey: every URDF of the `example-robot-data` 6.0.0 pip package as its whole kinematic tree
(fixed base), dynsym's numeric Newton-Euler against Pinocchio's.

For each `.urdf` file under the package's `robots` folder:

1. Pinocchio: `buildModelFromUrdf(path)` (fixed base; a mimic joint taken as an independent
   joint, Pinocchio's default).
2. dynsym: `dynsym eval --rnea --exact-angles FILE --q ...` without `--tip` (the whole tree, its
   angles as written, as Pinocchio reads them; again with `--lenient-inertia` if a moving body's
   inertia is refused, marked `lenient`). A refusal (a
   mimic joint, no movable joint) is printed as it is.
3. The joint order: dynsym's `joints` must be Pinocchio's `model.names` (depth first, sibling
   joints by name).
4. At 3 random states (seeded; q in [-pi, pi], qd and qdd in [-2, 2]; a continuous joint's angle
   is Pinocchio's (cos, sin) pair): D, C qd + g (Pinocchio's nonLinearEffects), g and tau, entry
   by entry: |a - b| <= 1e-9 * max(|a|, |b|, 1e-2 * S), S the quantity's largest magnitude.

Prints one line per file and the counts. Usage:

    python3 tests/survey/trees_pinocchio.py [ROBOTS_DIR] [--dynsym PATH]

`pip install pin example-robot-data==6.0.0` first (Pinocchio 4.1); `--dynsym` defaults to
`target/release/dynsym`. Exit status 1 if a loaded tree disagrees.
"""

import json
import math
import os
import random
import site
import subprocess
import sys

import numpy as np
import pinocchio as pin


def robots_dir(argv):
    for a in argv:
        if not a.startswith("--") and os.path.isdir(a):
            return a
    for base in site.getsitepackages() + [site.getusersitepackages()]:
        d = os.path.join(base, "cmeel.prefix", "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return d
    sys.exit("example-robot-data is not installed: pip install example-robot-data==6.0.0")


def dynsym_path(argv):
    if "--dynsym" in argv:
        return argv[argv.index("--dynsym") + 1]
    return "target/release/dynsym"


def run(dynsym, path, flags, q, qd, qdd):
    args = [dynsym, "eval", path, "--rnea", "-q", "--q", ",".join(map(repr, q)),
            "--qd", ",".join(map(repr, qd)), "--qdd", ",".join(map(repr, qdd))] + flags
    p = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        return None, p.stderr.strip() or f"status {p.returncode}"
    return json.loads(p.stdout), None


def agree(a, b):
    a, b = np.ravel(a), np.ravel(b)
    s = max(np.max(np.abs(a)), np.max(np.abs(b)), 1e-300)
    worst = 0.0
    for x, y in zip(a, b):
        bound = 1e-9 * max(abs(x), abs(y), 1e-2 * s)
        worst = max(worst, abs(x - y) / bound)
    return worst


def main(argv):
    root = robots_dir(argv)
    dynsym = dynsym_path(argv)
    files = sorted(
        os.path.join(d, f) for d, _, fs in os.walk(root) for f in fs if f.endswith(".urdf"))
    counts = {"ok": 0, "fail": 0, "refused": 0, "skipped": 0}
    trees = 0
    for path in files:
        name = os.path.relpath(path, root)
        try:
            model = pin.buildModelFromUrdf(path)
        except Exception as e:  # noqa: BLE001 (Pinocchio refuses some files)
            print(f"{name}: Pinocchio refuses it ({e})")
            counts["skipped"] += 1
            continue
        if model.nv == 0:
            print(f"{name}: no movable joint")
            counts["skipped"] += 1
            continue
        names = [model.names[i] for i in range(1, model.njoints)]
        parents = list(model.parents)[1:]
        branching = len(parents) != len(set(parents))
        trees += branching
        data = model.createData()
        rng = random.Random(name)
        # The file's angles bit for bit, as Pinocchio reads them (dynsym takes the decimals of
        # pi/2 within 1e-9 rad as exact by default).
        flags, note, worst, why = ["--exact-angles"], "", 0.0, None
        for k in range(3):
            theta = [rng.uniform(-math.pi, math.pi) for _ in range(model.nv)]
            qd = [rng.uniform(-2, 2) for _ in range(model.nv)]
            qdd = [rng.uniform(-2, 2) for _ in range(model.nv)]
            qp = np.zeros(model.nq)
            for j in range(1, model.njoints):
                jm = model.joints[j]
                if jm.nq == 2:  # continuous: (cos, sin)
                    qp[jm.idx_q], qp[jm.idx_q + 1] = math.cos(theta[jm.idx_v]), math.sin(theta[jm.idx_v])
                elif jm.nq == 1:
                    qp[jm.idx_q] = theta[jm.idx_v]
            out, err = run(dynsym, path, flags, theta, qd, qdd)
            if err and "--lenient-inertia" in err and "--lenient-inertia" not in flags:
                flags, note = flags + ["--lenient-inertia"], note + " (lenient)"
                out, err = run(dynsym, path, flags, theta, qd, qdd)
            if err:
                why = err
                break
            if out["joints"] != names:
                why = f"joint order {out['joints']} vs Pinocchio's {names}"
                break
            v, a = np.array(qd), np.array(qdd)
            m = pin.crba(model, data, qp)
            m = np.triu(m) + np.triu(m, 1).T
            nle = pin.nonLinearEffects(model, data, qp, v)
            g = pin.computeGeneralizedGravity(model, data, qp)
            tau = pin.rnea(model, data, qp, v, a)
            cqd_g = np.array(out["Cqd"]) + np.array(out["g"])
            for got, want in [(out["D"], m), (cqd_g, nle), (out["g"], g), (out["tau"], tau)]:
                worst = max(worst, agree(got, want))
        shape = "tree" if branching else "chain"
        if why:
            print(f"{name} ({shape}, {model.nv} joints): refused: {why.splitlines()[0]}")
            counts["refused"] += 1
        elif worst <= 1.0:
            print(f"{name} ({shape}, {model.nv} joints){note}: ok (worst {worst:.2g} of the bound)")
            counts["ok"] += 1
        else:
            print(f"{name} ({shape}, {model.nv} joints){note}: FAIL ({worst:.3g} times the bound)")
            counts["fail"] += 1
    print(f"{len(files)} files, {trees} trees: {counts}")
    return 1 if counts["fail"] else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
