#!/usr/bin/env python3
"""Survey: every URDF of the `example-robot-data` 6.0.0 pip package through dynsym.

For each `.urdf` file under the package's `robots` folder:

1. Load it: `dynsym eval --rnea FILE --q 0` (the answer's error tells the joint count). A serial
   chain loads without flags. A tree (refused as branching) gets `--tip LEAF`, by this rule:
   among the leaf links whose path from the root holds no mimic joint and at most 7 movable
   joints (an arm or a leg; longer chains take minutes to derive), LEAF has the most movable
   joints on its path (the first such leaf in file order on a tie).
   A file refused over a moving body's inertia (the error names `--lenient-inertia`) is loaded
   again with `--lenient-inertia`, and marked `lenient`.
2. Evaluate: at 3 random states (seeded; q in [-pi, pi], qd and qdd in [-2, 2]), run
   `dynsym eval --numeric` (the closed form) and `dynsym eval --rnea` (numeric Newton-Euler),
   and compare D, Cqd, g and tau entry by entry: |a - b| <= 1e-9 * max(|a|, |b|, 1e-2 * S),
   S the largest magnitude of that quantity's entries (the absolute floor: entries below 1 %
   of the largest, where both methods' rounding of the large terms dominates, are held to
   1e-11 of the largest).
3. Print one line per file (`ok`, `FAIL` with the worst difference, or the refusal) and a total.

Usage: python3 tests/survey/example_robot_data.py [ROBOTS_DIR] [--dynsym PATH]

ROBOTS_DIR defaults to the installed package's folder
(`<site-packages>/cmeel.prefix/share/example-robot-data/robots`). If it is missing, the script
asks pip for `example-robot-data==6.0.0` (it installs nothing else). `--dynsym` defaults to
`target/release/dynsym` (build it with `cargo build --release -p dynsym-cli`). Run time: about a
minute on two cores. Exit status 1 if any loaded chain disagrees.
"""

import json
import math
import os
import random
import re
import site
import subprocess
import sys
import xml.etree.ElementTree as ET

TIMEOUT = 120  # seconds per dynsym run


def robots_dir(argv):
    for a in argv:
        if not a.startswith("--") and os.path.isdir(a):
            return a
    for base in site.getsitepackages() + [site.getusersitepackages()]:
        d = os.path.join(base, "cmeel.prefix", "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return d
    print("example-robot-data is not installed: pip install example-robot-data==6.0.0", file=sys.stderr)
    subprocess.run([sys.executable, "-m", "pip", "install", "example-robot-data==6.0.0"], check=True)
    site.main()
    for base in site.getsitepackages():
        d = os.path.join(base, "cmeel.prefix", "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return d
    sys.exit("cannot find the example-robot-data robots folder after installing it")


def run(dynsym, args):
    p = subprocess.run([dynsym] + args, capture_output=True, text=True, timeout=TIMEOUT)
    return p.returncode, p.stdout, p.stderr


MAX_JOINTS = 7


def longest_leaf(path):
    """The leaf by the rule of the module's doc."""
    robot = ET.parse(path).getroot()
    links = [l.get("name") for l in robot.findall("link")]
    parent = {}
    children = {}
    for j in robot.findall("joint"):
        p, c = j.find("parent").get("link"), j.find("child").get("link")
        mimic = j.find("mimic") is not None
        parent[c] = (p, j.get("type") != "fixed", mimic)
        children.setdefault(p, []).append(c)
    best, best_n = None, -1
    for l in links:
        if children.get(l):
            continue
        n, x, any_mimic = 0, l, False
        while x in parent:
            x, movable, mimic = parent[x]
            n += movable
            any_mimic |= mimic
        if not any_mimic and n <= MAX_JOINTS and n > best_n:
            best, best_n = l, n
    return best


def state(rng, n):
    return (
        [rng.uniform(-math.pi, math.pi) for _ in range(n)],
        [rng.uniform(-2, 2) for _ in range(n)],
        [rng.uniform(-2, 2) for _ in range(n)],
    )


def flat(x):
    if isinstance(x, list):
        return [v for e in x for v in flat(e)]
    return [x]


def worst(a, b):
    """The largest |a - b| / max(|a|, |b|, 1e-2 S) over the entries."""
    a, b = flat(a), flat(b)
    scale = max([abs(v) for v in a + b] + [0.0])
    w = 0.0
    for x, y in zip(a, b):
        d = abs(x - y)
        if d == 0:
            continue
        w = max(w, d / max(abs(x), abs(y), 1e-2 * scale))
    return w


def survey_one(dynsym, path, rng):
    flags = []
    mark = []
    for _ in range(3):
        code, out, err = run(dynsym, ["eval", "--rnea", path, "--q", "0"] + flags)
        m = re.search(r"the robot has (\d+) joints", err)
        if code == 0:
            n = 1
            break
        if m:
            n = int(m.group(1))
            break
        if "branches at link" in err and "--tip" not in flags:
            leaf = longest_leaf(path)
            flags += ["--tip", leaf]
            mark.append("tip " + leaf)
            continue
        if "--lenient-inertia" in err and "--lenient-inertia" not in flags:
            flags.append("--lenient-inertia")
            mark.append("lenient")
            continue
        first = err.strip().splitlines()[0].removeprefix("error: ").replace(path, "", 1)
        return False, "refused: " + first.lstrip(":")[:200]
    else:
        return False, "refused after " + " ".join(flags)
    w = 0.0
    for _ in range(3):
        q, qd, qdd = state(rng, n)
        s = ["--q", ",".join(map(repr, q)), "--qd", ",".join(map(repr, qd)), "--qdd", ",".join(map(repr, qdd))]
        c1, o1, e1 = run(dynsym, ["eval", "--numeric", path] + flags + s)
        c2, o2, e2 = run(dynsym, ["eval", "--rnea", path] + flags + s)
        if c1 or c2:
            return True, "FAIL: eval failed: " + (e1 or e2).strip()[:160]
        a, b = json.loads(o1), json.loads(o2)
        for key in ["D", "Cqd", "g", "tau"]:
            w = max(w, worst(a[key], b[key]))
    verdict = "ok" if w <= 1e-9 else "FAIL"
    extra = (" (" + ", ".join(mark) + ")") if mark else ""
    return True, f"{verdict}: {n} joints{extra}, worst relative difference {w:.1e}"


def main():
    argv = sys.argv[1:]
    dynsym = "target/release/dynsym"
    if "--dynsym" in argv:
        dynsym = argv[argv.index("--dynsym") + 1]
    if not os.path.exists(dynsym):
        sys.exit(f"{dynsym} not found: cargo build --release -p dynsym-cli, or pass --dynsym PATH")
    root = robots_dir(argv)
    files = sorted(
        os.path.join(d, f) for d, _, fs in os.walk(root) for f in fs if f.endswith(".urdf")
    )
    rng = random.Random(8)
    loaded = agree = 0
    for path in files:
        try:
            ok, line = survey_one(dynsym, path, rng)
        except subprocess.TimeoutExpired:
            ok, line = True, f"FAIL: dynsym took more than {TIMEOUT} s"
        loaded += ok
        agree += line.startswith("ok")
        print(f"{os.path.relpath(path, root)}: {line}", flush=True)
    print(f"total: {loaded}/{len(files)} load, {agree}/{loaded} agree with the Newton-Euler")
    sys.exit(0 if agree == loaded else 1)


if __name__ == "__main__":
    main()
