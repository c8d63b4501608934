//! Code generation against the joint count (issue 9): the time and peak heap of generating every
//! function of planar chains of 10–100 links, random spatial chains of 12 joints and the Gen3,
//! three ways — the functions' expressions (`Functions::with`, what `eval` evaluates), the Rust
//! module's text (`dynsym rust`) and the derive's expansion — with, as the baseline of the same
//! run, the expanded closed forms (`lagrange::derive`, what `dynsym derive` prints) where they fit
//! their budget.
//!
//! `cargo bench -p dynsym-tests --bench scale [-- --warm-up-time 1 --measurement-time 3]`
//!
//! The 100-link chain is timed once (a criterion sample would take minutes); its figures are
//! printed with the peak heaps, before the benchmarks.

use criterion::{Criterion, criterion_group, criterion_main};
use dynsym_core::codegen::{Functions, Options, derive, rust};
use dynsym_core::expr::Pool;
use dynsym_core::kinematics::Mode;
use dynsym_core::lagrange;
use dynsym_core::robot::{Robot, yaml};
use dynsym_tests::{planar_chain, random_chain, robots_dir};
use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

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

/// Seconds and peak heap (MB) of one run of `f`.
fn measure<T>(f: impl FnOnce() -> T) -> (f64, f64) {
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let start = Instant::now();
    black_box(f());
    let seconds = start.elapsed().as_secs_f64();
    (
        seconds,
        (PEAK.load(Ordering::Relaxed) - before) as f64 / 1e6,
    )
}

fn functions(robot: &Robot) -> (Pool, Functions) {
    let mut pool = Pool::new();
    let f = Functions::with(&mut pool, robot, &Options::new(Mode::Numeric)).expect("generates");
    (pool, f)
}

fn module(robot: &Robot) -> String {
    let (pool, f) = functions(robot);
    rust::module_source(&pool, &f, &rust::Options::default()).expect("emits")
}

/// The expanded closed forms (`dynsym derive`), or `false` where they pass the budget.
fn closed_forms(robot: &Robot) -> bool {
    let mut pool = Pool::new();
    let options = lagrange::Options {
        mode: Mode::Numeric,
    };
    lagrange::derive(&mut pool, robot, options).is_ok()
}

/// The derive's expansion on a description written to `dir`.
fn expand(dir: &Path, file: &str) -> proc_macro2::TokenStream {
    let input: proc_macro2::TokenStream =
        format!("#[dynsym(path = {file:?}, numeric)] struct Robot;")
            .parse()
            .expect("tokens");
    derive::expand(input, dir)
}

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("dynsym-scale-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let mut chains: Vec<(String, String)> = [10, 20, 40]
        .iter()
        .map(|n| (format!("planar{n}"), planar_chain(*n)))
        .collect();
    chains.push(("random12".into(), random_chain(12, 12)));
    chains.push((
        "gen3".into(),
        std::fs::read_to_string(robots_dir().join("gen3.yaml")).expect("bundled"),
    ));
    let hundred = ("planar100".to_owned(), planar_chain(100));
    for (name, text) in chains.iter().chain([&hundred]) {
        let file = format!("{name}.yaml");
        std::fs::write(dir.join(&file), text).expect("written");
        let robot = yaml::parse(text, &file).expect("valid");
        let (t_f, m_f) = measure(|| functions(&robot));
        let (t_r, m_r) = measure(|| module(&robot));
        let (t_d, m_d) = measure(|| expand(&dir, &file));
        let closed = measure(|| closed_forms(&robot));
        eprintln!(
            "{name}: functions {t_f:.3} s {m_f:.0} MB; rust {t_r:.3} s {m_r:.0} MB; derive {t_d:.3} s {m_d:.0} MB; closed forms (baseline) {:.3} s {:.0} MB",
            closed.0, closed.1
        );
    }
    let mut group = c.benchmark_group("scale");
    group.sample_size(10);
    for (name, text) in &chains {
        let file = format!("{name}.yaml");
        let robot = yaml::parse(text, &file).expect("valid");
        group.bench_function(format!("{name}/functions"), |b| {
            b.iter(|| functions(black_box(&robot)))
        });
        group.bench_function(format!("{name}/rust"), |b| {
            b.iter(|| module(black_box(&robot)))
        });
        group.bench_function(format!("{name}/derive"), |b| b.iter(|| expand(&dir, &file)));
        if name == "planar10" || name == "random12" {
            group.bench_function(format!("{name}/closed_forms_baseline"), |b| {
                b.iter(|| closed_forms(black_box(&robot)))
            });
        }
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
