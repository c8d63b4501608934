//! The emitted Rust: a snapshot of the planar RR's module (review with `cargo insta review`),
//! byte-for-byte determinism, straight-line bodies, and the split of large bodies.

use dynsym_core::codegen::{Functions, rust};
use dynsym_core::expr::Pool;
use dynsym_core::kinematics::Mode;
use dynsym_tests::{bundled, load};

fn module(robot: &dynsym_core::robot::Robot, mode: Mode) -> String {
    let mut pool = Pool::new();
    let f = Functions::new(&mut pool, robot, mode).expect("generates");
    let options = rust::Options {
        source: Some("`planar_rr.yaml`".into()),
    };
    rust::module_source(&pool, &f, &options).expect("finite")
}

#[test]
fn planar_rr_module() {
    insta::assert_snapshot!(module(&load("planar_rr"), Mode::Symbolic));
}

#[test]
fn emission_is_byte_identical() {
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        for mode in [Mode::Symbolic, Mode::Numeric] {
            assert_eq!(
                module(&robot, mode),
                module(&robot, mode),
                "{path:?} {mode:?}"
            );
        }
    }
}

/// The bodies of the emitted functions: name and lines, from `fn name(` to the closing `}`.
fn bodies(source: &str) -> Vec<(String, Vec<&str>)> {
    let mut out = Vec::new();
    let mut current: Option<(String, Vec<&str>)> = None;
    for line in source.lines() {
        if let Some(rest) = line
            .strip_prefix("pub fn ")
            .or_else(|| line.strip_prefix("fn "))
        {
            let name = rest.split('(').next().unwrap_or_default().to_owned();
            current = Some((name, Vec::new()));
        } else if line == "}" {
            if let Some(c) = current.take() {
                out.push(c);
            }
        } else if let Some((_, lines)) = &mut current {
            lines.push(line);
        }
    }
    out
}

#[test]
fn bodies_are_straight_line() {
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        let source = module(&robot, Mode::Numeric);
        let fns = bodies(&source);
        assert!(fns.len() >= 8, "{path:?}: {} functions", fns.len());
        for (name, lines) in fns {
            if name == "sin_cos" {
                // The one call into the platform.
                assert_eq!(
                    lines.iter().map(|l| l.trim()).collect::<Vec<_>>(),
                    ["x.sin_cos()"]
                );
                continue;
            }
            for line in lines {
                let code = line.trim();
                for banned in [
                    "if ", "for ", "while ", "loop ", "match ", "Vec", "Box", "panic", "unwrap",
                    "expect", "unsafe", ".powi", ".powf", ".sqrt", ".mul_add",
                ] {
                    assert!(
                        !code.contains(banned),
                        "{path:?} {name}: `{banned}` in `{code}`"
                    );
                }
                // The only calls: sin_cos (and sin/cos of a lone angle), and the chained parts.
                for (i, _) in code.match_indices('(') {
                    let before = &code[..i];
                    let callee = before
                        .rsplit(|c: char| !(c.is_alphanumeric() || c == '_' || c == '.'))
                        .next()
                        .unwrap_or("");
                    assert!(
                        callee.is_empty()
                            || callee == "sin_cos"
                            || callee.ends_with(".sin")
                            || callee.ends_with(".cos")
                            || callee.contains("_part")
                            || callee == "Self",
                        "{path:?} {name}: call of `{callee}` in `{code}`"
                    );
                }
            }
        }
    }
}

#[test]
fn large_bodies_are_split_into_chained_functions() {
    let source = module(&load("panda"), Mode::Numeric);
    let fns = bodies(&source);
    let mut split = 0;
    for (name, lines) in &fns {
        let lets = lines
            .iter()
            .filter(|l| l.trim_start().starts_with("let "))
            .count();
        assert!(
            lets <= rust::MAX_STATEMENTS + 64,
            "{name}: {lets} statements in one body"
        );
        if name.contains("_part") {
            split += 1;
        }
    }
    assert!(
        split > 0,
        "the Panda's Coriolis matrix is over {} statements and must be split",
        rust::MAX_STATEMENTS
    );
}
