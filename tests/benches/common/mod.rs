//! What the benchmarks share.

use std::hint::black_box;

/// The number of precomputed states cycled through (a power of two).
pub(crate) const STATES: usize = 64;

/// Benchmarks `f` on the states in turn, one call per iteration, inputs and outputs through
/// `black_box` (the result by reference: it is written once where the call returns it, as an
/// in-place library writes its outputs, and not copied again).
pub(crate) fn cycle<S, T>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: &str,
    states: &[S],
    mut f: impl FnMut(&S) -> T,
) {
    group.bench_function(id, |b| {
        let mut k = 0usize;
        b.iter(|| {
            let s = black_box(&states[k % states.len()]);
            k = k.wrapping_add(1);
            let out = f(s);
            black_box(&out);
        })
    });
}

/// A state of positions, velocities and accelerations (the regressor and derivative benches').
#[allow(dead_code)] // not every bench uses it
pub(crate) struct State<const N: usize> {
    pub(crate) q: [f64; N],
    pub(crate) qd: [f64; N],
    pub(crate) qdd: [f64; N],
}

/// [`STATES`] pseudo-random states from `seed`: `q` in ±π, `qd` in ±2, `qdd` in ±3.
#[allow(dead_code)] // not every bench uses it
pub(crate) fn states<const N: usize>(seed: u64) -> Vec<State<N>> {
    let mut rng = dynsym_tests::Rng::new(seed ^ N as u64);
    (0..STATES)
        .map(|_| State {
            q: rng.vector(N, std::f64::consts::PI).try_into().unwrap(),
            qd: rng.vector(N, 2.0).try_into().unwrap(),
            qdd: rng.vector(N, 3.0).try_into().unwrap(),
        })
        .collect()
}
