//! Growth of the expanded derivation: node counts of the outputs, pool size, work units and time,
//! one line per description.
//!
//! `cargo run --release -p dynsym-core --example growth -- [--numeric] [--unbounded] FILE...`

use dynsym_core::expr::{Budget, Pool};
use dynsym_core::kinematics::Mode;
use dynsym_core::lagrange::{self, DERIVE_BUDGET, Options};
use dynsym_core::robot;
use std::time::Instant;

fn main() {
    let mut mode = Mode::Symbolic;
    let mut budget = DERIVE_BUDGET;
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--numeric" => mode = Mode::Numeric,
            "--unbounded" => {
                budget = Budget {
                    max_terms: usize::MAX,
                    max_work: u64::MAX,
                }
            }
            path => run(path, mode, budget),
        }
    }
}

fn run(path: &str, mode: Mode, budget: Budget) {
    let robot = robot::load(path.as_ref()).expect("a valid description");
    let mut pool = Pool::new();
    let start = Instant::now();
    let outer = Budget {
        max_terms: usize::MAX,
        max_work: u64::MAX,
    };
    // The inner budget's work is added to the outer one's when it ends.
    let ((result, work), _) = pool.with_budget(outer, |pool| {
        let r = lagrange::derive_within(pool, &robot, Options { mode }, budget);
        (r, pool.work_spent())
    });
    let seconds = start.elapsed().as_secs_f64();
    let name = std::path::Path::new(path)
        .file_stem()
        .map_or(path.into(), |s| s.to_string_lossy());
    match result {
        Ok(dy) => {
            let count = |v: Vec<_>| pool.count_nodes(&v);
            let d = count(dy.mass_matrix.iter().flatten().copied().collect());
            let chr = count(dy.christoffel.iter().flatten().flatten().copied().collect());
            let c = count(dy.coriolis.iter().flatten().copied().collect());
            let g = count(dy.gravity.clone());
            // Terms of the entries of D (i ≤ j), c_ijk (i ≤ j) and g, as printed.
            let n = dy.dof;
            let terms = |id| pool.terms(id).len();
            let mut td = 0;
            let mut tc = 0;
            for i in 0..n {
                for j in i..n {
                    td += terms(dy.mass_matrix[i][j]);
                    tc += (0..n)
                        .map(|k| terms(dy.christoffel[i][j][k]))
                        .sum::<usize>();
                }
            }
            let tg: usize = dy.gravity.iter().map(|&x| terms(x)).sum();
            println!(
                "{name:>12} {mode:?}: D {d:>8} c_ijk {chr:>8} C {c:>8} g {g:>6} | terms D {td} c_ijk {tc} g {tg} | pool {:>9} work {work:>11} | {seconds:.2} s",
                pool.len()
            );
        }
        Err(e) => println!(
            "{name:>12} {mode:?}: stopped ({e}) | pool {:>9} work {work:>11} | {seconds:.2} s",
            pool.len()
        ),
    }
}
