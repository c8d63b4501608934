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
