//! What the benchmarks share.

use std::hint::black_box;

/// The number of precomputed states cycled through (a power of two).
pub(crate) const STATES: usize = 64;

/// Benchmarks `f` on the states in turn, one call per iteration, inputs and outputs through
/// `black_box`.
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
            black_box(f(s))
        })
    });
}
