//! Full derivation of D, C and g (numeric mode) for the PUMA 560 and the Panda, with node counts
//! and the peak heap of one derivation.
//!
//! `cargo bench -p dynsym-core --bench derive`

use criterion::{Criterion, criterion_group, criterion_main};
use dynsym_core::expr::Pool;
use dynsym_core::kinematics::Mode;
use dynsym_core::lagrange::{self, Options};
use dynsym_core::robot::{self, Robot};
use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Counts live and peak heap bytes.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn load(name: &str) -> Robot {
    let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    robot::load(path.as_ref()).expect("bundled robot")
}

fn report(name: &str, robot: &Robot, mode: Mode) {
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let mut pool = Pool::new();
    let dy = lagrange::derive(&mut pool, robot, Options { mode }).expect("within the budget");
    let peak = PEAK.load(Ordering::Relaxed) - before;
    let count = |v: Vec<_>| pool.count_nodes(&v);
    let d = count(dy.mass_matrix.iter().flatten().copied().collect());
    let c = count(dy.coriolis.iter().flatten().copied().collect());
    let g = count(dy.gravity.clone());
    eprintln!(
        "{name} ({mode:?}): nodes D {d}, C {c}, g {g}, all {}; pool {}; peak heap {:.1} MB",
        count(dy.roots()),
        pool.len(),
        peak as f64 / 1e6
    );
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive");
    group.sample_size(20);
    for (name, mode) in [
        ("planar_rr", Mode::Symbolic),
        ("puma560", Mode::Numeric),
        ("panda", Mode::Numeric),
    ] {
        let robot = load(name);
        report(name, &robot, mode);
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut pool = Pool::new();
                black_box(
                    lagrange::derive(&mut pool, black_box(&robot), Options { mode })
                        .expect("within the budget"),
                );
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
