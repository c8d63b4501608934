#!/usr/bin/env bash
# What a user pays to compile (docs/development.md, "Build cost"): cold `cargo build`s, in one run
# and interleaved (so that the machine's load falls on all of them alike), of
#   derive: a new crate with one `#[derive(Dynamics)]` (the UR5, `numeric`) on this checkout's `dynsym`,
#   serde:  a new crate with one `#[derive(serde::Deserialize)]`, the yardstick,
# and with `--readme`, the README's first command on a fresh clone of this checkout's HEAD
# (`cargo run -p dynsym-cli -- derive robots/planar_rr.yaml`, cold target).
#
# Usage: tests/benches/build_cost.sh [--readme] [ROUNDS]   (ROUNDS defaults to 2)
# Prints one line per build (wall-clock and user CPU seconds, load average) and, per round, the
# derive/serde ratio of wall-clock times. Each build's `cargo build --timings` report (which
# crates took the time, and how long the derive's own expansion took, in the crate's unit) is kept
# under the scratch folder, which is printed first. Needs the registry (or Cargo's cache: set
# CARGO_NET_OFFLINE=true) for serde and the dependencies.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
readme=false
if [[ "${1:-}" == "--readme" ]]; then
    readme=true
    shift
fi
rounds="${1:-2}"
scratch="$(mktemp -d "${TMPDIR:-/tmp}/dynsym-build-cost.XXXXXX")"
echo "scratch: $scratch"

mkdir -p "$scratch/derive/src" "$scratch/derive/robots" "$scratch/serde/src"
cp "$repo/robots/ur5.urdf" "$scratch/derive/robots/"
cat >"$scratch/derive/Cargo.toml" <<EOF
[package]
name = "one-derive"
version = "0.1.0"
edition = "2024"
publish = false

[dependencies]
dynsym = { path = "$repo/dynsym" }

[workspace]
EOF
cat >"$scratch/derive/src/main.rs" <<'EOF'
use dynsym::Dynamics;

#[derive(Dynamics)]
#[dynsym(path = "robots/ur5.urdf", numeric)]
struct Ur5;

fn main() {
    println!("{:?}", Ur5::gravity(&[0.1; 6], &Ur5Params::default()));
}
EOF
cat >"$scratch/serde/Cargo.toml" <<'EOF'
[package]
name = "one-serde"
version = "0.1.0"
edition = "2024"
publish = false

[dependencies]
serde = { version = "1", features = ["derive"] }

[workspace]
EOF
cat >"$scratch/serde/src/main.rs" <<'EOF'
#[derive(serde::Deserialize, Debug)]
#[allow(dead_code)]
struct Config {
    name: String,
    value: f64,
}

fn main() {
    println!("{}", std::mem::size_of::<Config>());
}
EOF
# Resolve and download once, outside the timed builds.
(cd "$scratch/derive" && cargo fetch -q)
(cd "$scratch/serde" && cargo fetch -q)

# time_build LABEL DIR COMMAND…: a cold build in DIR; prints LABEL, wall-clock and user seconds,
# and leaves the wall-clock seconds in $wall.
time_build() {
    local label="$1" dir="$2"
    shift 2
    rm -rf "$dir/target"
    local times="$scratch/$label.time"
    (cd "$dir" && /usr/bin/time -f "%e %U" -o "$times" "$@" >"$scratch/$label.log" 2>&1)
    read -r wall user <"$times"
    printf '%-8s real %7.1f s  user %7.1f s  load %s\n' "$label" "$wall" "$user" \
        "$(cut -d' ' -f1 /proc/loadavg)"
}

for round in $(seq 1 "$rounds"); do
    echo "round $round"
    time_build serde "$scratch/serde" cargo build --timings
    serde_wall=$wall
    time_build derive "$scratch/derive" cargo build --timings
    cp -r "$scratch/derive/target/cargo-timings" "$scratch/derive-timings-$round"
    printf '  derive / serde: %.2f\n' "$(echo "$wall / $serde_wall" | bc -l)"
    if $readme; then
        rm -rf "$scratch/clone"
        git clone -q "$repo" "$scratch/clone"
        time_build readme "$scratch/clone" \
            cargo run -p dynsym-cli -- derive robots/planar_rr.yaml
    fi
done
