//! `dynsym latex` and `dynsym text`: the lecture's forms (snapshots), the grouped trees and the
//! printed text evaluate back to the derived expressions, every bundled robot renders in KaTeX,
//! the same robot gives the same bytes, and `-o` never leaves a partial file.

use assert_cmd::Command;
use dynsym_core::expr::{ExprId, Pool, Symbol, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::lagrange::Dynamics;
use dynsym_core::latex::group::{Context, Factor};
use dynsym_core::latex::{self, Equations, Options};
use dynsym_core::robot::{self, Robot};
use dynsym_tests::{Derived, Rng, bundled, derive, formula, load, rel_err, robots_dir};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// `planar_rr.yaml`: bundled robots are named by file (`panda.yaml` and `panda.urdf` both are).
fn file_name(path: &Path) -> String {
    path.file_name().unwrap().to_string_lossy().into_owned()
}

fn load_path(path: &Path) -> Robot {
    robot::load(path).unwrap_or_else(|e| panic!("{e}"))
}

/// A bundled robot by file name.
fn load_file(name: &str) -> Robot {
    load_path(&robots_dir().join(name))
}

/// Every bundled robot derived once (symbolic mode), shared by the tests of this file.
fn shared() -> &'static [(String, String, Derived)] {
    static ALL: OnceLock<Vec<(String, String, Derived)>> = OnceLock::new();
    ALL.get_or_init(|| {
        bundled()
            .iter()
            .map(|path| {
                let robot = load_path(path);
                (
                    file_name(path),
                    robot.name.clone(),
                    derive(&robot, Mode::Symbolic),
                )
            })
            .collect()
    })
}

fn shared_latex(options: &Options) -> Vec<(String, String)> {
    shared()
        .iter()
        .map(|(stem, name, d)| {
            let tex = latex::latex(&d.pool, &d.dynamics, name, options).expect("finite");
            (stem.clone(), tex)
        })
        .collect()
}

fn latex_of(name: &str, options: &Options) -> String {
    let robot = load(name);
    let d = derive(&robot, Mode::Symbolic);
    latex::latex(&d.pool, &d.dynamics, &robot.name, options).expect("finite")
}

fn text_of(name: &str, options: &Options) -> String {
    let robot = load(name);
    let d = derive(&robot, Mode::Symbolic);
    latex::text(&d.pool, &d.dynamics, &robot.name, options).expect("finite")
}

// ----- the lecture's forms -----

#[test]
fn planar_rr_reads_like_maths() {
    let tex = latex_of("planar_rr", &Options::default());
    for line in [
        r"d_{11} &= m_1 a_{c,1}^2 + m_2 (a_1^2 + a_{c,2}^2 + 2 a_1 a_{c,2} c_2) + I_{zz,1} + I_{zz,2}",
        r"d_{12} &= d_{21} = m_2 (a_{c,2}^2 + a_1 a_{c,2} c_2) + I_{zz,2}",
        r"d_{22} &= m_2 a_{c,2}^2 + I_{zz,2}",
        r"c_{121} &= c_{211} = c_{221} = -c_{112} = -m_2 a_1 a_{c,2} s_2",
        r"&\text{all other }c_{ijk} = 0",
        r"g_1 &= (m_1 a_{c,1} + m_2 a_1) g c_1 + m_2 a_{c,2} g c_{12}",
        r"g_2 &= m_2 a_{c,2} g c_{12}",
        r"\tau_1 &= d_{11} \ddot q_1 + d_{12} \ddot q_2 - m_2 a_1 a_{c,2} s_2 (2 \dot q_1 \dot q_2 + \dot q_2^2) + g_1",
        r"\tau_2 &= d_{21} \ddot q_1 + d_{22} \ddot q_2 + m_2 a_1 a_{c,2} s_2 \dot q_1^2 + g_2",
        r"&\text{where } c_1 = \cos q_1,\ c_2 = \cos q_2,\ s_2 = \sin q_2,\ c_{12} = \cos(q_1 + q_2)",
    ] {
        assert!(
            tex.lines().any(|l| l.trim_end_matches(r" \\") == line),
            "missing line\n  {line}\nin\n{tex}"
        );
    }
    insta::assert_snapshot!("planar_rr.tex", tex);
}

#[test]
fn double_pendulum_reads_like_the_first_slide() {
    let tex = latex_of("double_pendulum", &Options::default());
    for line in [
        r"d_{11} &= m_1 l_1^2 + m_2 (l_1^2 + l_2^2 + 2 l_1 l_2 c_2)",
        r"d_{12} &= d_{21} = m_2 (l_2^2 + l_1 l_2 c_2)",
        r"d_{22} &= m_2 l_2^2",
        r"c_{121} &= c_{211} = c_{221} = -c_{112} = -m_2 l_1 l_2 s_2",
        r"g_1 &= (m_1 + m_2) l_1 g c_1 + m_2 l_2 g c_{12}",
        r"\tau_1 &= d_{11} \ddot q_1 + d_{12} \ddot q_2 - m_2 l_1 l_2 s_2 (2 \dot q_1 \dot q_2 + \dot q_2^2) + g_1",
        r"\tau_2 &= d_{21} \ddot q_1 + d_{22} \ddot q_2 + m_2 l_1 l_2 s_2 \dot q_1^2 + g_2",
    ] {
        assert!(
            tex.lines().any(|l| l.trim_end_matches(r" \\") == line),
            "missing line\n  {line}\nin\n{tex}"
        );
    }
    insta::assert_snapshot!("double_pendulum.tex", tex);
}

#[test]
fn plain_text_snapshots() {
    let rr = text_of("planar_rr", &Options::default());
    assert!(rr.contains("  d11 = m1*ac1^2 + m2*(a1^2 + ac2^2 + 2*a1*ac2*c2) + Izz1 + Izz2\n"));
    assert!(rr.contains("  g1 = (m1*ac1 + m2*a1)*g*c1 + m2*ac2*g*c12\n"));
    insta::assert_snapshot!("planar_rr.txt", rr);
    insta::assert_snapshot!(
        "double_pendulum.txt",
        text_of("double_pendulum", &Options::default())
    );
}

#[test]
fn standalone_is_an_article() {
    let options = Options {
        standalone: true,
        ..Options::default()
    };
    let tex = latex_of("planar_rr", &options);
    assert!(tex.starts_with("\\documentclass{article}\n\\usepackage{amsmath}\n"));
    assert!(tex.contains("\\begin{document}\n"));
    assert!(tex.ends_with("\\end{document}\n"));
    // The same equations as the fragment.
    let blocks = |t: &str| -> Vec<String> {
        t.split("\\begin{align*}")
            .skip(1)
            .map(|b| b.split("\\end{align*}").next().unwrap().to_owned())
            .collect()
    };
    assert_eq!(
        blocks(&tex),
        blocks(&latex_of("planar_rr", &Options::default()))
    );
    insta::assert_snapshot!("planar_rr_standalone.tex", tex);
}

// ----- grouping rules, one case a line -----

/// Groups a formula over the planar RR's joint variables and prints it as text.
fn check_group(input: &str, expected: &str) {
    let robot = load("planar_rr");
    let Derived {
        mut pool,
        dynamics: dy,
        ..
    } = derive(&robot, Mode::Symbolic);
    let e = formula(&mut pool, input);
    let e = pool.simplify(e);
    let ctx = Context::with_roots(&pool, &dy, &[e]);
    let sum = ctx.expression(e);
    let got = latex::sum_to_string(&ctx, &sum, false, &Options::default());
    assert_eq!(got, expected, "grouping {input}");
}

#[test]
fn grouping_rules() {
    // By trigonometric factor, common factor in front of the bracket.
    check_group(
        "m1*ac1*g*cos(q1) + a1*m2*g*cos(q1) + m2*ac2*g*cos(q1 + q2)",
        "(m1*ac1 + m2*a1)*g*c1 + m2*ac2*g*c12",
    );
    check_group("2*m1*a1*cos(q1) + 4*m2*a1*cos(q1)", "2*(m1 + 2*m2)*a1*c1");
    check_group("-m1*a1*sin(q2) - m2*a1*sin(q2)", "-(m1 + m2)*a1*s2");
    // By mass: the bracket keeps the rest of each term as it is.
    check_group(
        "Izz1 + m2*ac2^2 + a1*m2*ac2*cos(q2) + Izz2",
        "m2*(ac2^2 + a1*ac2*c2) + Izz1 + Izz2",
    );
    check_group("-m2*a1^2 - m2*ac2^2", "-m2*(a1^2 + ac2^2)");
    // One term of a mass stays a term; numbers first, then masses, lengths, g, trig.
    check_group("g*ac1*m1*cos(q1)*2", "2*m1*ac1*g*c1");
    check_group("1/2*m1*a1^2 + Izz1", "1/2*m1*a1^2 + Izz1");
    // Abbreviations only for sums of joint angles.
    check_group(
        "cos(q1 - q2) + sin(2*q1) + cos(q1 + q2)^2",
        "cos(q1 - q2) + sin(2*q1) + c12^2",
    );
    check_group("0", "0");
}

// ----- the printed forms evaluate back -----

/// Every printed tree of a robot against the derived expressions at random states.
fn check_trees(d: &Derived, eq: &Equations, what: &str) {
    let pool = &d.pool;
    let dy = &d.dynamics;
    let n = dy.dof;
    let mut factors = Vec::new();
    for e in &eq.mass_matrix {
        e.value.factors(&mut factors);
    }
    for g in &eq.christoffel {
        g.value.factors(&mut factors);
    }
    for s in eq.gravity.iter().chain(&eq.tau) {
        s.factors(&mut factors);
    }
    let mut bases: Vec<ExprId> = factors
        .iter()
        .filter_map(|f| match f {
            Factor::Expr(id) => Some(*id),
            _ => None,
        })
        .collect();
    bases.sort();
    bases.dedup();
    let base_tape = Tape::new(pool, &bases);
    let chr: Vec<ExprId> = dy.christoffel.iter().flatten().flatten().copied().collect();
    let chr_tape = Tape::new(pool, &chr);
    let zeros = chr.iter().filter(|c| pool.is_zero(**c)).count();
    assert_eq!(eq.christoffel_zeros, zeros, "{what}: zero count");
    let listed: usize = eq.christoffel.iter().map(|g| g.members.len()).sum();
    assert_eq!(listed + zeros, n * n * n, "{what}: every c_ijk listed once");
    let mut rng = Rng::new(4);
    for _ in 0..10 {
        let q = rng.vector(n, 3.0);
        let qd = rng.vector(n, 2.0);
        let qdd = rng.vector(n, 2.0);
        let values = d.evaluator.symbol_values(&q, &qd, &qdd);
        let ev = d.evaluator.eval(&q, &qd, &qdd);
        let b = base_tape.eval(&values);
        let c = chr_tape.eval(&values);
        let mut value = |f: &Factor| match f {
            Factor::Expr(id) => b[bases.binary_search(id).unwrap()],
            Factor::Qd(j) => qd[j - 1],
            Factor::Qdd(j) => qdd[j - 1],
            Factor::D(i, j) => ev.mass_matrix[i - 1][j - 1],
            Factor::C(i, j, k) => c[(i - 1) * n * n + (j - 1) * n + (k - 1)],
            Factor::G(i) => ev.gravity[i - 1],
        };
        let (mut got, mut want) = (Vec::new(), Vec::new());
        for e in &eq.mass_matrix {
            got.push(e.value.eval(&mut value));
            want.push(ev.mass_matrix[e.i - 1][e.j - 1]);
        }
        assert!(rel_err(&got, &want) < 1e-9, "{what}: D {got:?} vs {want:?}");
        let (mut got, mut want) = (Vec::new(), Vec::new());
        for g in &eq.christoffel {
            let v = g.value.eval(&mut value);
            for &(i, j, k, neg) in &g.members {
                got.push(if neg { -v } else { v });
                want.push(c[(i - 1) * n * n + (j - 1) * n + (k - 1)]);
            }
        }
        assert!(rel_err(&got, &want) < 1e-9, "{what}: c_ijk");
        let got: Vec<f64> = eq.gravity.iter().map(|s| s.eval(&mut value)).collect();
        assert!(rel_err(&got, &ev.gravity) < 1e-9, "{what}: g");
        let got: Vec<f64> = eq.tau.iter().map(|s| s.eval(&mut value)).collect();
        assert!(
            rel_err(&got, &ev.tau) < 1e-9,
            "{what}: tau {got:?} vs {:?}",
            ev.tau
        );
    }
}

#[test]
fn grouped_trees_evaluate_to_the_derived_expressions() {
    for (name, _, d) in shared() {
        let eq = latex::equations(&d.pool, &d.dynamics);
        check_trees(d, &eq, name);
        if !d.dynamics.parameters.is_empty() {
            let d = derive(&load_file(name), Mode::Numeric);
            let eq = latex::equations(&d.pool, &d.dynamics);
            check_trees(&d, &eq, &format!("{name} numeric"));
        }
    }
}

/// The entries of `dynsym text` output: (names on the left, negated, expression text), with
/// the abbreviations spelled out.
fn parse_text(text: &str) -> Vec<(Vec<(String, bool)>, String)> {
    let mut abbrev: HashMap<String, String> = HashMap::new();
    let mut entries: Vec<String> = Vec::new();
    for line in text.lines() {
        if let Some(key) = line.strip_prefix("abbreviations: ") {
            for pair in key.split(", ") {
                let (name, value) = pair.split_once(" = ").unwrap();
                abbrev.insert(name.to_owned(), value.to_owned());
            }
        } else if let Some(entry) = line.strip_prefix("  ") {
            if entry.starts_with(' ') {
                let last = entries.last_mut().unwrap();
                last.push(' ');
                last.push_str(entry.trim_start());
            } else if !entry.starts_with("all ") && !entry.starts_with("no ") {
                entries.push(entry.to_owned());
            }
        }
    }
    entries
        .into_iter()
        .map(|e| {
            let parts: Vec<&str> = e.split(" = ").collect();
            let (value, names) = parts.split_last().unwrap();
            let names = names
                .iter()
                .map(|n| match n.strip_prefix('-') {
                    Some(m) => (m.to_owned(), true),
                    None => ((*n).to_owned(), false),
                })
                .collect();
            (names, spell_out(value, &abbrev))
        })
        .collect()
}

/// Replaces whole-word abbreviations (`c12`) by their meaning (`cos(q1 + q2)`).
fn spell_out(text: &str, abbrev: &HashMap<String, String>) -> String {
    let mut out = String::new();
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        match abbrev.get(word.as_str()) {
            Some(v) => out.push_str(v),
            None => out.push_str(word),
        }
        word.clear();
    };
    for ch in text.chars() {
        if ch.is_ascii_alphanumeric() || ch == '_' || ch == '.' {
            word.push(ch);
        } else {
            flush(&mut word, &mut out);
            out.push(ch);
        }
    }
    flush(&mut word, &mut out);
    out
}

/// What a name on the left of `dynsym text` stands for.
fn derived_of(dy: &Dynamics, name: &str) -> ExprId {
    let digits: Vec<usize> = name
        .trim_start_matches(|c: char| c.is_ascii_alphabetic())
        .chars()
        .map(|c| c.to_digit(10).unwrap() as usize - 1)
        .collect();
    match (
        name.trim_end_matches(|c: char| c.is_ascii_digit()),
        &digits[..],
    ) {
        ("d", [i, j]) => dy.mass_matrix[*i][*j],
        ("c", [i, j, k]) => dy.christoffel[*i][*j][*k],
        ("g", [i]) => dy.gravity[*i],
        ("tau", [k]) => dy.tau[*k],
        _ => panic!("unknown name {name}"),
    }
}

/// Parses `dynsym text` back; each entry with the names `d_ij`, `c_ijk`, `g_i` inside replaced
/// by the derived expressions. Returns (derived, parsed) pairs.
fn parse_back(pool: &mut Pool, dy: &Dynamics, text: &str) -> Vec<(String, ExprId, ExprId)> {
    let entries = parse_text(text);
    let mut names: HashMap<Symbol, ExprId> = HashMap::new();
    let n = dy.dof;
    for i in 0..n {
        for j in 0..n {
            names.insert(
                pool.symbol(&format!("d{}{}", i + 1, j + 1)),
                dy.mass_matrix[i][j],
            );
            for k in 0..n {
                let s = pool.symbol(&format!("c{}{}{}", i + 1, j + 1, k + 1));
                names.insert(s, dy.christoffel[i][j][k]);
            }
        }
        names.insert(pool.symbol(&format!("g{}", i + 1)), dy.gravity[i]);
    }
    let map = names.into_iter().collect();
    let mut out = Vec::new();
    for (lhs, value) in entries {
        let parsed = formula(pool, &value);
        let parsed = pool.substitute(parsed, &map);
        for (name, negated) in lhs {
            let derived = derived_of(dy, &name);
            let p = if negated { pool.neg(parsed) } else { parsed };
            out.push((name, derived, p));
        }
    }
    out
}

#[test]
fn text_parses_back_to_the_canonical_expressions() {
    for name in ["planar_rr", "double_pendulum"] {
        let robot = load(name);
        let Derived {
            mut pool,
            dynamics: dy,
            ..
        } = derive(&robot, Mode::Symbolic);
        let text = latex::text(&pool, &dy, &robot.name, &Options::default()).expect("finite");
        let pairs = parse_back(&mut pool, &dy, &text);
        assert_eq!(pairs.len(), 4 + 4 + 2 + 2, "{name}: every name read");
        for (what, derived, parsed) in pairs {
            let a = pool.simplify(derived);
            let b = pool.simplify(parsed);
            assert_eq!(
                pool.to_text(a),
                pool.to_text(b),
                "{name} {what}: printed form differs"
            );
        }
    }
}

#[test]
fn numeric_text_at_full_precision_parses_back() {
    let options = Options {
        digits: 17,
        ..Options::default()
    };
    for (name, robot_name, d) in shared() {
        let text = latex::text(&d.pool, &d.dynamics, robot_name, &options).expect("finite");
        if text.len() > 400_000 {
            // The test parser adds term by term (quadratic); the grouped trees of the big
            // robots are checked in `grouped_trees_evaluate_to_the_derived_expressions`.
            continue;
        }
        let Derived {
            mut pool,
            dynamics: dy,
            evaluator,
        } = derive(&load_file(name), Mode::Symbolic);
        let pairs = parse_back(&mut pool, &dy, &text);
        let derived: Vec<ExprId> = pairs.iter().map(|p| p.1).collect();
        let parsed: Vec<ExprId> = pairs.iter().map(|p| p.2).collect();
        let (ta, tb) = (Tape::new(&pool, &derived), Tape::new(&pool, &parsed));
        let mut rng = Rng::new(7);
        let n = dy.dof;
        for _ in 0..10 {
            let values = evaluator.symbol_values(
                &rng.vector(n, 3.0),
                &rng.vector(n, 2.0),
                &rng.vector(n, 2.0),
            );
            let (a, b) = (ta.eval(&values), tb.eval(&values));
            assert!(rel_err(&b, &a) < 1e-9, "{name}: parsed text differs");
        }
    }
}

// ----- numeric robots -----

#[test]
fn numeric_robots_round_and_break_lines() {
    let tex = latex_of("puma560", &Options::default());
    let mut decimals = 0;
    for word in tex.split(|c: char| !(c.is_ascii_digit() || c == '.')) {
        if word.contains('.') {
            let significant = word.trim_start_matches(['0', '.']).replace('.', "");
            assert!(significant.len() <= 4, "{word} has more than 4 digits");
            decimals += 1;
        }
    }
    assert!(decimals > 100, "puma560 prints its coefficients");
    // Long entries continue on `&\quad` lines, none much wider than the budget.
    assert!(tex.contains("\\\\\n  &\\quad {}+ ") || tex.contains("\\\\\n  &\\quad {}- "));
    let widest = tex
        .lines()
        .filter(|l| !l.starts_with('%'))
        .map(|l| l.len())
        .max()
        .unwrap();
    assert!(widest < 300, "a line of {widest} bytes");
    // Christoffel symbols of many terms appear by name in the equations of motion.
    assert!(tex.contains(r"2 c_{12"), "tau writes c_ijk by name");
    let two = latex_of(
        "puma560",
        &Options {
            digits: 2,
            ..Options::default()
        },
    );
    assert!(two.len() < tex.len(), "fewer digits, shorter output");
}

#[test]
fn align_blocks_stay_within_katex_limits() {
    for (name, tex) in shared_latex(&Options::default()) {
        for block in tex.split("\\begin{align*}").skip(1) {
            let block = block.split("\\end{align*}").next().unwrap();
            let rows = block.matches("\\\\\n").count() + 1;
            assert!(rows <= latex::ALIGN_ROWS, "{name}: {rows} rows");
        }
    }
}

// ----- determinism -----

#[test]
fn same_robot_same_bytes() {
    let options = [
        Options::default(),
        Options {
            standalone: true,
            digits: 6,
        },
    ];
    for (name, robot_name, a) in shared() {
        // A second derivation in a fresh pool.
        let b = derive(&load_file(name), Mode::Symbolic);
        for o in &options {
            let (x, y) = (
                latex::latex(&a.pool, &a.dynamics, robot_name, o).expect("finite"),
                latex::latex(&b.pool, &b.dynamics, robot_name, o).expect("finite"),
            );
            assert!(x == y, "{name}: two derivations print different LaTeX");
        }
        let (x, y) = (
            latex::text(&a.pool, &a.dynamics, robot_name, &options[0]).expect("finite"),
            latex::text(&b.pool, &b.dynamics, robot_name, &options[0]).expect("finite"),
        );
        assert!(x == y, "{name}: two derivations print different text");
    }
}

// ----- the real renderer -----

fn workspace() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// The `node_modules` folder holding KaTeX (`DYNSYM_KATEX`, else where `.ci/run` installs it).
fn katex_modules() -> Option<PathBuf> {
    let dir = std::env::var_os("DYNSYM_KATEX")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join("target/katex/node_modules"));
    let node = std::process::Command::new("node").arg("--version").output();
    (dir.join("katex/package.json").is_file() && node.is_ok_and(|o| o.status.success()))
        .then_some(dir)
}

#[test]
fn every_bundled_robot_renders_in_katex() {
    let Some(modules) = katex_modules() else {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "KaTeX is missing in CI: .ci/run installs it under target/katex"
        );
        eprintln!("skipped: node or KaTeX missing (npm install --prefix target/katex katex)");
        return;
    };
    let dir = dynsym_tests::scratch("katex");
    let mut files = Vec::new();
    for (name, tex) in shared_latex(&Options::default()) {
        let file = dir.join(format!("{name}.tex"));
        std::fs::write(&file, tex).unwrap();
        files.push(file);
    }
    let standalone = dir.join("planar_rr_standalone.tex");
    let options = Options {
        standalone: true,
        ..Options::default()
    };
    std::fs::write(&standalone, latex_of("planar_rr", &options)).unwrap();
    files.push(standalone);
    let out = std::process::Command::new("node")
        .arg(workspace().join(".ci/katex-check.js"))
        .args(&files)
        .env("NODE_PATH", &modules)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "KaTeX rejects the output:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(stdout.lines().count(), files.len(), "one report per file");
}

/// The KaTeX check itself fails on invalid input (so a passing check means something).
#[test]
fn katex_check_rejects_bad_latex() {
    let Some(modules) = katex_modules() else {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "KaTeX missing"
        );
        return;
    };
    let dir = dynsym_tests::scratch("bad-tex");
    let file = dir.join("bad.tex");
    std::fs::write(&file, "\\begin{align*}\nx &= \\frac{1}{\n\\end{align*}\n").unwrap();
    let out = std::process::Command::new("node")
        .arg(workspace().join(".ci/katex-check.js"))
        .arg(&file)
        .env("NODE_PATH", &modules)
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&file);
    assert!(!out.status.success());
}

// ----- the command -----

fn dynsym() -> Command {
    Command::cargo_bin("dynsym").expect("the dynsym binary is built")
}

#[test]
fn cli_prints_and_writes_the_same_bytes() {
    let rr = robots_dir().join("planar_rr.yaml");
    let printed = dynsym().arg("latex").arg(&rr).output().unwrap();
    assert!(printed.status.success());
    assert_eq!(
        String::from_utf8(printed.stdout.clone()).unwrap(),
        latex_of("planar_rr", &Options::default())
    );
    let dir = dynsym_tests::scratch("cli-latex");
    let out = dir.join("rr.tex");
    let written = dynsym()
        .args(["latex", "--standalone", "--digits", "3", "-o"])
        .arg(&out)
        .arg(&rr)
        .output()
        .unwrap();
    assert!(written.status.success());
    assert!(written.stdout.is_empty(), "-o prints nothing");
    let options = Options {
        standalone: true,
        digits: 3,
    };
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        latex_of("planar_rr", &options)
    );
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(names.len(), 1, "no temporary file left");
    let text = dynsym().arg("text").arg(&rr).output().unwrap();
    assert!(text.status.success());
    assert_eq!(
        String::from_utf8(text.stdout).unwrap(),
        text_of("planar_rr", &Options::default())
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cli_error_leaves_no_file() {
    let dir = dynsym_tests::scratch("cli-latex-err");
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, "name: x\nlinks: []\ngravity: [0, 0, -9.81]\n").unwrap();
    let out = dir.join("out.tex");
    // An existing output stays as it was when the input is invalid.
    std::fs::write(&out, "old").unwrap();
    let r = dynsym()
        .args(["latex", "-o"])
        .arg(&out)
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1));
    assert!(r.stdout.is_empty());
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    // An output in a missing folder is an error, and nothing is created.
    let missing = dir.join("no/such/dir/out.tex");
    let r = dynsym()
        .args(["latex", "-o"])
        .arg(&missing)
        .arg(robots_dir().join("planar_rr.yaml"))
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("cannot create"));
    let mut left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["bad.yaml", "out.tex"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The README's picture is the current output for the planar RR.
#[test]
fn readme_picture_is_current() {
    let svg = std::fs::read_to_string(workspace().join("docs/planar_rr.svg"))
        .expect("docs/planar_rr.svg exists (.ci/readme-picture makes it)");
    let desc = svg
        .split("<desc>")
        .nth(1)
        .and_then(|s| s.split("</desc>").next())
        .expect("the picture carries its LaTeX in <desc>");
    let source = desc
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    assert_eq!(
        source,
        latex_of("planar_rr", &Options::default()),
        "docs/planar_rr.svg is stale: run .ci/readme-picture"
    );
}
