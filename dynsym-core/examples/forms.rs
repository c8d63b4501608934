//! Growth of the code generator's forms: per catalogue form, the pool nodes it builds, the nodes
//! and operands of its expressions, its cost and time, one line per form.
//!
//! `cargo run --release -p dynsym-core --example forms -- [--symbolic] [--all] FILE...`

use dynsym_core::codegen::catalogue::{Builder, CATALOGUE};
use dynsym_core::codegen::{ClosedForms, Frame, cost};
use dynsym_core::expr::{Node, Pool};
use dynsym_core::kinematics::Mode;
use dynsym_core::robot;
use std::time::Instant;

fn main() {
    let mut mode = Mode::Numeric;
    let mut all = false;
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--symbolic" => mode = Mode::Symbolic,
            "--all" => all = true,
            path => run(path, mode, all),
        }
    }
}

fn operands(pool: &Pool, roots: &[dynsym_core::expr::ExprId]) -> usize {
    pool.reachable(roots)
        .iter()
        .map(|id| match pool.node(*id) {
            Node::Add(_, ts) => ts.len(),
            Node::Mul(fs) => fs.len(),
            _ => 0,
        })
        .sum()
}

fn run(path: &str, mode: Mode, all: bool) {
    let robot = robot::load(path.as_ref()).expect("a valid description");
    let mut pool = Pool::new();
    let frame = Frame::tip(&robot);
    let start = Instant::now();
    let mut b = Builder::new(&mut pool, &robot, mode, ClosedForms::Never, frame);
    println!(
        "{path}: lowered, pool {} ({:.2} s)",
        b.pool.len(),
        start.elapsed().as_secs_f64()
    );
    for spec in CATALOGUE {
        if !all && spec.opt_in {
            continue;
        }
        for form in spec.forms {
            let before = b.pool.len();
            let t = Instant::now();
            let Some(roots) = form.build_with(&mut b) else {
                continue;
            };
            let s = t.elapsed().as_secs_f64();
            let nodes = b.pool.count_nodes(&roots);
            let ops = operands(b.pool, &roots);
            let c = cost(b.pool, &roots);
            println!(
                "{:>28} | {:<60} | new {:>9} nodes {:>9} operands {:>10} cost {:>10} | {s:.2} s",
                spec.name,
                form.name.chars().take(60).collect::<String>(),
                b.pool.len() - before,
                nodes,
                ops,
                c
            );
        }
        b.build(spec);
    }
    println!(
        "total pool {} ({:.2} s)",
        b.pool.len(),
        start.elapsed().as_secs_f64()
    );
}
