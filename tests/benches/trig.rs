//! Nanoseconds per angle of the generated code's vectorised `sin_cos` kernel
//! (`dynsym_core::codegen::trig`) against `f64::sin_cos` in a loop, for 6 and 7 angles (the
//! UR5's and the Panda's joint counts), in the same run.
//!
//! `cargo bench -p dynsym-tests --bench trig [-- --warm-up-time 1 --measurement-time 2]`, and
//! with `RUSTFLAGS="-C target-cpu=native"` (in its own `CARGO_TARGET_DIR`) for the wider
//! vectors. Before criterion's figures, one line per lane count gives both per angle and their
//! ratio from a plain timing loop (the fastest of 200 rounds). Every call takes the next of 64
//! precomputed random arrays (|x| ≤ π), inputs and outputs through `black_box`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dynsym_core::codegen::trig::compiled::sin_cos;
use dynsym_tests::Rng;
use std::hint::black_box;
use std::time::Instant;

/// The number of precomputed inputs cycled through (a power of two: the index is masked).
const INPUTS: usize = 64;

fn inputs<const K: usize>() -> Vec<[f64; K]> {
    let mut rng = Rng::new(0x7219 ^ K as u64);
    (0..INPUTS)
        .map(|_| std::array::from_fn(|_| rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)))
        .collect()
}

/// `f64::sin_cos` of every angle, as the generated code calls it today.
#[inline(always)]
fn std_sin_cos<const K: usize>(x: &[f64; K]) -> ([f64; K], [f64; K]) {
    let mut s = [0.0; K];
    let mut c = [0.0; K];
    for i in 0..K {
        (s[i], c[i]) = x[i].sin_cos();
    }
    (s, c)
}

/// Nanoseconds per angle of `f` over `calls` calls.
fn per_angle<const K: usize>(
    xs: &[[f64; K]],
    calls: usize,
    f: impl Fn(&[f64; K]) -> ([f64; K], [f64; K]),
) -> f64 {
    let start = Instant::now();
    for i in 0..calls {
        black_box(f(black_box(&xs[i % INPUTS])));
    }
    start.elapsed().as_secs_f64() * 1e9 / (calls * K) as f64
}

/// Benchmarks `f` on the inputs in turn, one call per iteration.
fn one<const K: usize>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    xs: &[[f64; K]],
    f: impl Fn(&[f64; K]) -> ([f64; K], [f64; K]),
) {
    group.bench_function(name, |b| {
        let mut i = 0usize;
        b.iter(|| {
            let x = black_box(&xs[i % INPUTS]);
            i = i.wrapping_add(1);
            black_box(f(x))
        })
    });
}

fn bench_lanes<const K: usize>(c: &mut Criterion) {
    let xs = inputs::<K>();
    // The fastest of 200 alternating rounds of 20 000 calls each: the machine's other load
    // only ever slows a round down.
    let (mut kernel, mut std) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..200 {
        kernel = kernel.min(per_angle(&xs, 20_000, sin_cos));
        std = std.min(per_angle(&xs, 20_000, std_sin_cos));
    }
    eprintln!(
        "K = {K}: kernel {kernel:.2} ns/angle, f64::sin_cos {std:.2} ns/angle, {:.1}× faster",
        std / kernel
    );

    let mut group = c.benchmark_group(format!("sin_cos/{K}"));
    group.throughput(Throughput::Elements(K as u64));
    one(&mut group, "kernel", &xs, sin_cos);
    one(&mut group, "f64::sin_cos", &xs, std_sin_cos);
    group.finish();
}

fn bench(c: &mut Criterion) {
    bench_lanes::<6>(c);
    bench_lanes::<7>(c);
}

criterion_group!(benches, bench);
criterion_main!(benches);
