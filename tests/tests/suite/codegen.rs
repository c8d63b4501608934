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

/// The module of the functions of `list`, its documentation line naming `source`.
fn module_of(
    robot: &dynsym_core::robot::Robot,
    mode: Mode,
    list: &str,
    source: Option<&str>,
) -> String {
    let mut pool = Pool::new();
    let options = dynsym_core::codegen::Options {
        selection: dynsym_core::codegen::select(list).expect("catalogue names"),
        ..dynsym_core::codegen::Options::new(mode)
    };
    let f = Functions::with(&mut pool, robot, &options).expect("generates");
    let options = rust::Options {
        source: source.map(str::to_owned),
    };
    rust::module_source(&pool, &f, &options).expect("finite")
}

/// The module of the dynamics functions only (the kinematics have their own snapshot).
#[test]
fn planar_rr_module() {
    let source = module_of(
        &load("planar_rr"),
        Mode::Symbolic,
        "mass_matrix, coriolis_matrix, coriolis_torque, gravity, nonlinear_effects, inverse_dynamics, forward_dynamics, kinetic_energy, potential_energy",
        Some("`planar_rr.yaml`"),
    );
    insta::assert_snapshot!(source);
}

/// The emitted module of every bundled robot, in both modes, against digests committed in
/// `tests/tests/suite/digests/modules.txt`: output is deterministic across processes and
/// machines (an iteration order that varied would change it), and a change to the generated
/// code is a decision (after one, `DYNSYM_UPDATE_DIGESTS=1 cargo test -p dynsym-tests --test
/// suite codegen::emission` rewrites the file; review its diff).
#[test]
fn emission_matches_the_committed_digests() {
    let mut lines = Vec::new();
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        for mode in [Mode::Symbolic, Mode::Numeric] {
            let name = path.file_name().unwrap().to_string_lossy();
            lines.push(format!(
                "{name} {mode:?} {:016x}",
                dynsym_tests::digest(module(&robot, mode).as_bytes())
            ));
        }
    }
    dynsym_tests::check_digests("modules.txt", &lines);
}

/// The bodies of the emitted functions: name and lines, from `fn name(` to the closing `}`.
fn bodies(source: &str) -> Vec<(String, Vec<&str>)> {
    bodies_in(source, false)
}

/// The bodies of the functions the dev profile compiles (`release`: false) or release does:
/// a body over `rust::MAX_STATEMENTS` statements with at most `rust::MAX_WHOLE_LETS` `let`s is emitted split
/// under `cfg(debug_assertions)` and whole under `cfg(not(debug_assertions))`.
fn bodies_in(source: &str, release: bool) -> Vec<(String, Vec<&str>)> {
    let mut out = Vec::new();
    let mut current: Option<(String, Vec<&str>)> = None;
    let mut cfg: Option<bool> = None; // Some(true): release only; Some(false): dev only
    for line in source.lines() {
        if line == "#[cfg(not(debug_assertions))]" {
            cfg = Some(true);
        } else if line == "#[cfg(debug_assertions)]" {
            cfg = Some(false);
        }
        if let Some(rest) = line
            .strip_prefix("pub fn ")
            .or_else(|| line.strip_prefix("fn "))
        {
            let name = rest.split('(').next().unwrap_or_default().to_owned();
            let skip = cfg.is_some_and(|c| c != release);
            cfg = None;
            current = (!skip).then(|| (name, Vec::new()));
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
            if name == "sgn" {
                // The sign of a velocity (Coulomb friction), branch-free.
                assert_eq!(
                    lines.iter().map(|l| l.trim()).collect::<Vec<_>>(),
                    ["f64::from(u8::from(x > 0.0)) - f64::from(u8::from(x < 0.0))"]
                );
                continue;
            }
            if name == "fma" {
                // The multiply–add: fused where the target has the instruction.
                assert_eq!(
                    lines.iter().map(|l| l.trim()).collect::<Vec<_>>(),
                    [
                        "#[cfg(target_feature = \"fma\")] { a.mul_add(b, c) }",
                        "#[cfg(not(target_feature = \"fma\"))] { a * b + c }"
                    ]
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
                            || callee == "fma"
                            || callee == "sgn"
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
    // Release compiles it whole: one body, no parts, the same names.
    let release = bodies_in(&source, true);
    assert!(release.iter().all(|(name, _)| !name.contains("_part")));
    let names = |fns: &[(String, Vec<&str>)]| {
        let mut v: Vec<String> = fns
            .iter()
            .map(|f| f.0.clone())
            .filter(|n| !n.contains("_part"))
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(&release), names(&fns));
    let whole = release
        .iter()
        .find(|(n, _)| n == "coriolis_matrix")
        .expect("coriolis_matrix");
    assert!(
        whole.1.len() > rust::MAX_STATEMENTS,
        "{} lines",
        whole.1.len()
    );
}

/// A body with more `let`s than `rust::MAX_WHOLE_LETS` is split in every build (whole, LLVM's
/// debug-information writer overflows rustc's stack, in release with `debug = true` too); one
/// under it is emitted whole for release as well.
#[test]
fn bodies_with_too_many_lets_are_split_in_every_build() {
    let robot = dynsym_core::robot::yaml::parse(&dynsym_tests::random_chain(10, 7), "chain10")
        .expect("a valid chain");
    let source = module_of(
        &robot,
        Mode::Numeric,
        "inverse_dynamics, inverse_dynamics_derivatives, forward_dynamics_derivatives",
        None,
    );
    let lets = |lines: &[&str]| {
        lines
            .iter()
            .filter(|l| l.trim_start().starts_with("let "))
            .count()
    };
    for release in [false, true] {
        let fns = bodies_in(&source, release);
        let limit = if release {
            rust::MAX_WHOLE_LETS
        } else {
            rust::MAX_STATEMENTS
        };
        for (name, lines) in &fns {
            assert!(
                lets(lines) <= limit + 64,
                "{name} (release: {release}): {} lets in one body",
                lets(lines)
            );
        }
        // The forward-dynamics derivatives of ten joints are over the limit: split in both,
        // the parts inlined back into one body in release.
        assert!(
            fns.iter()
                .any(|(n, _)| n == "forward_dynamics_derivatives_part1"),
            "release: {release}"
        );
    }
    let part = source
        .find("fn forward_dynamics_derivatives_part1(")
        .expect("split");
    let attributes = &source[source[..part].rfind("\n}\n").unwrap_or(0)..part];
    assert!(
        attributes.contains("#[cfg_attr(not(debug_assertions), inline(always))]")
            && attributes.contains("#[cfg_attr(debug_assertions, inline(never))]"),
        "{attributes}"
    );
}

// ----- issue 8: no panic, no partial output, escaped text -----

/// A two-link arm whose last link has no mass and no inertia (allowed, like a URDF link
/// without `<inertial>`): its `D` is singular.
const MASSLESS_TIP: &str = "\
name: massless_tip
gravity: [0, -9.81, 0]
links:
  - name: arm
    joint: revolute
    dh: { a: 1 }
    mass: 1
    com: [-0.5, 0, 0]
    inertia: { iyy: 0.1, izz: 0.1 }
  - name: tool
    joint: revolute
    dh: { a: 0.2 }
    mass: 0
    com: [0, 0, 0]
";

#[test]
fn a_singular_mass_matrix_refuses_forward_dynamics() {
    let robot = dynsym_core::robot::yaml::parse(MASSLESS_TIP, "tip.yaml").unwrap();
    for mode in [Mode::Symbolic, Mode::Numeric] {
        let mut pool = Pool::new();
        let err = Functions::new(&mut pool, &robot, mode).expect_err("D is singular");
        match &err {
            dynsym_core::codegen::Error::SingularMassMatrix { joint, link, .. } => {
                assert_eq!((*joint, link.as_str()), (1, "tool"), "{mode:?}");
            }
            other => panic!("{mode:?}: {other}"),
        }
        let text = err.to_string();
        for part in [
            "mass matrix D is singular",
            "joint 2 (q2, moving link `tool`)",
            "`forward_dynamics`",
            "give link `tool` (or a link after it) a mass and an inertia",
            "`--lock`",
            "`--tip`",
        ] {
            assert!(text.contains(part), "`{part}` missing: {text}");
        }
        // D, C and g are defined: the derivation and the LaTeX still work.
        let d = dynsym_tests::derive(&robot, mode);
        let tex = dynsym_core::latex::latex(&d.pool, &d.dynamics, &robot.name, &Default::default());
        assert!(tex.expect("finite").contains("d_{22}"));
    }
    // Giving the tool an inertia makes D positive definite again.
    let fixed = MASSLESS_TIP.replace(
        "    mass: 0\n    com: [0, 0, 0]\n",
        "    mass: 0\n    com: [0, 0, 0]\n    inertia: { iyy: 1e-4, izz: 1e-4 }\n",
    );
    let robot = dynsym_core::robot::yaml::parse(&fixed, "tip.yaml").unwrap();
    Functions::new(&mut Pool::new(), &robot, Mode::Numeric).expect("D is positive definite");
    // A massless link in the middle moves the links after it: not singular.
    let middle = MASSLESS_TIP.replace("mass: 1\n", "mass: 0\n").replace(
        "    mass: 0\n    com: [0, 0, 0]\n",
        "    mass: 1\n    com: [0, 0, 0]\n",
    );
    let robot = dynsym_core::robot::yaml::parse(&middle, "mid.yaml").unwrap();
    Functions::new(&mut Pool::new(), &robot, Mode::Numeric).expect("a massless middle link");
}

#[test]
fn overflowing_constants_are_errors_not_panics() {
    // The loaders refuse a centre of mass at 1e200 m; a `Robot` built in code can still have
    // one. Every stage returns an error instead of panicking or printing `inf`.
    let mut robot = load("planar_rr");
    robot.links[1].com[0] = dynsym_core::robot::Quantity::Number(1e200);
    for mode in [Mode::Symbolic, Mode::Numeric] {
        let mut pool = Pool::new();
        let err = Functions::new(&mut pool, &robot, mode).expect_err("overflows");
        assert!(
            matches!(err, dynsym_core::codegen::Error::NonFinite { .. }),
            "{mode:?}: {err}"
        );
        assert!(err.to_string().contains("overflows f64"), "{err}");
        let d = dynsym_tests::derive(&robot, mode);
        let options = dynsym_core::latex::Options::default();
        let tex = dynsym_core::latex::latex(&d.pool, &d.dynamics, &robot.name, &options);
        let text = dynsym_core::latex::text(&d.pool, &d.dynamics, &robot.name, &options);
        if mode == Mode::Numeric {
            // Folded, the coefficients overflow (symbolically they stay `ac2 − a2` etc.).
            let e = tex.expect_err("a non-finite coefficient");
            assert!(e.to_string().contains("overflows f64"), "{e}");
            assert!(e.entry.starts_with('d') || e.entry.starts_with('g'), "{e}");
            text.expect_err("a non-finite coefficient");
        }
    }
    // The emitter itself refuses a non-finite constant, whatever produced it.
    let good = load("planar_rr");
    let mut pool = Pool::new();
    let mut functions = Functions::new(&mut pool, &good, Mode::Numeric).unwrap();
    let inf = pool.num(dynsym_core::expr::Number::float(f64::INFINITY));
    let q1 = pool.sym(functions.symbols[0].1[0]);
    let bad = pool.mul(inf, q1);
    functions.functions[3].roots[0] = bad;
    let err = rust::module_tokens(&pool, &functions).expect_err("inf constant");
    assert_eq!(
        err.to_string().split(':').next(),
        Some("a constant of `gravity` overflows f64")
    );
    let err = rust::module_source(&pool, &functions, &rust::Options::default()).unwrap_err();
    assert!(err.to_string().contains("`gravity`"), "{err}");
}

/// A robot name with every character that means something in one of the output formats.
const HOSTILE: &str =
    "evil \"quote\" back\\slash `tick` {brace} ~^ %\n\\end{document} $x$ [link]\u{1}";

fn hostile_robot() -> dynsym_core::robot::Robot {
    let mut robot = load("planar_rr");
    robot.name = HOSTILE.to_owned();
    robot
}

#[test]
fn a_hostile_robot_name_is_escaped_in_every_generated_file() {
    use dynsym_core::codegen::krate;
    let robot = hostile_robot();
    let mut pool = Pool::new();
    let functions = Functions::new(&mut pool, &robot, Mode::Symbolic).unwrap();
    let files = krate::files(&pool, &functions, &robot, "`hostile.yaml`").unwrap();
    let file = |name: &str| {
        files
            .iter()
            .find(|(p, _)| p.to_str() == Some(name))
            .map(|(_, t)| t.as_str())
            .unwrap()
    };
    // Cargo.toml: a valid package name, and the description one TOML basic string.
    let cargo = file("Cargo.toml");
    let package = krate::package_name(HOSTILE);
    assert_eq!(
        package,
        "evil-quote-back-slash-tick-brace-end-document-x-link-dynamics"
    );
    assert!(
        cargo.contains(&format!("name = \"{package}\"\n")),
        "{cargo}"
    );
    assert!(
        cargo.contains(
            "\ndescription = \"Equations of motion of evil \\\"quote\\\" back\\\\slash `tick` {brace} ~^ %\\u000A\\\\end{document} $x$ [link]\\u0001, generated by dynsym\"\npublish = false\n"
        ),
        "{cargo}"
    );
    assert_eq!(
        cargo.lines().count(),
        14,
        "no line of its own for the name: {cargo}"
    );
    // README and the crate's documentation: one Markdown code span on one line.
    let span = "``evil \"quote\" back\\slash `tick` {brace} ~^ % \\end{document} $x$ [link] ``";
    let readme = file("README.md");
    assert!(
        readme.contains(&format!(" of {span} (2 joints)")),
        "{readme}"
    );
    let lib = file("src/lib.rs");
    let first = lib.lines().next().unwrap();
    assert_eq!(
        first,
        format!(
            "//! Equations of motion of {span}, generated by dynsym from `hostile.yaml`. Do not edit."
        )
    );
    assert!(lib.contains("//! # Where the results are finite"), "{lib}");
    assert!(
        readme.contains("## Where the results are finite"),
        "{readme}"
    );
    // The package names the rule gives are always valid: letters, digits, single dashes.
    for name in ["", "---", "7dof", "UR5e", "ü", &"x".repeat(200), "a__b"] {
        let p = krate::package_name(name);
        assert!(p.len() <= krate::MAX_PACKAGE_NAME, "{p}");
        assert!(p.starts_with(|c: char| c.is_ascii_lowercase()), "{p}");
        assert!(!p.contains("--") && p.ends_with("-dynamics"), "{p}");
        assert!(
            p.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
            "{p}"
        );
    }
}

#[test]
fn a_hostile_robot_name_is_escaped_in_latex_text_and_yaml() {
    let robot = hostile_robot();
    let d = dynsym_tests::derive(&robot, Mode::Symbolic);
    let mut options = dynsym_core::latex::Options::default();
    // The fragment's comment stays one line: the name's newline cannot start live TeX.
    let tex = dynsym_core::latex::latex(&d.pool, &d.dynamics, &robot.name, &options).unwrap();
    let mut lines = tex.lines();
    let first = lines.next().unwrap();
    assert!(
        first.starts_with("% dynsym latex: evil \"quote\""),
        "{first}"
    );
    assert!(
        first.contains("% \\end{document} $x$ [link] : 2 joints"),
        "{first}"
    );
    assert!(lines.next().unwrap().starts_with("% "), "{tex}");
    assert!(!tex.contains('\u{1}'));
    // The document's heading escapes every special character.
    options.standalone = true;
    let doc = dynsym_core::latex::latex(&d.pool, &d.dynamics, &robot.name, &options).unwrap();
    assert!(
        doc.contains(
            r#"\section*{Equations of motion of \texttt{evil "quote" back\textbackslash{}slash `tick` \{brace\} \textasciitilde{}\textasciicircum{} \% \textbackslash{}end\{document\} \$x\$ [link] }}"#
        ),
        "{doc}"
    );
    assert_eq!(doc.matches(r"\end{document}").count(), 1);
    // Plain text: one line.
    let text = dynsym_core::latex::text(&d.pool, &d.dynamics, &robot.name, &Default::default());
    let text = text.unwrap();
    assert!(
        text.lines()
            .next()
            .unwrap()
            .ends_with("[link] : 2 joints, parameters m1, m2, a1, a2, ac1, ac2, Izz1, Izz2, g"),
        "{text}"
    );
    // `dynsym convert`'s YAML reads back as the same name.
    let yaml = dynsym_core::robot::yaml_write::to_yaml(&robot, &Default::default());
    let back = dynsym_core::robot::yaml::parse(&yaml, "back.yaml").unwrap();
    assert_eq!(back.name, HOSTILE.trim());
    assert_eq!(back, robot);
}

/// The recorded `forward_tolerance`s of a crate's `tests/reference.rs`.
fn forward_tolerances(robot: &dynsym_core::robot::Robot, mode: Mode) -> Vec<f64> {
    let mut pool = Pool::new();
    let functions = Functions::new(&mut pool, robot, mode).unwrap();
    let files = dynsym_core::codegen::krate::files(&pool, &functions, robot, "`x.yaml`").unwrap();
    let tests = &files
        .iter()
        .find(|(p, _)| p.ends_with("reference.rs"))
        .unwrap()
        .1;
    tests
        .lines()
        .filter_map(|l| l.trim().strip_prefix("forward_tolerance: "))
        .filter_map(|v| v.trim_end_matches(',').parse().ok())
        .collect()
}

#[test]
fn an_ill_conditioned_robot_gets_a_forward_tolerance_its_code_meets() {
    use dynsym_core::codegen::{Arg, krate};
    // Valid, but a wrist of 1e-9 kg·m² makes D's condition number about 1e9: the crate's own
    // `cargo test` once failed on `forward_dynamics` for such robots.
    let yaml = MASSLESS_TIP.replace(
        "    mass: 0\n    com: [0, 0, 0]\n",
        "    mass: 0\n    com: [0, 0, 0]\n    inertia: { ixx: 1e-9, iyy: 1e-9, izz: 1e-9 }\n",
    );
    let robot = dynsym_core::robot::yaml::parse(&yaml, "wrist.yaml").unwrap();
    let tolerances = forward_tolerances(&robot, Mode::Numeric);
    assert_eq!(tolerances.len(), krate::RECORDED_STATES);
    assert!(tolerances.iter().all(|t| *t > 1e-6), "{tolerances:?}");
    // The generated expressions, evaluated, meet the recorded tolerances.
    let mut pool = Pool::new();
    let functions = Functions::new(&mut pool, &robot, Mode::Numeric).unwrap();
    let tape =
        dynsym_core::expr::Tape::new(&pool, &functions.get("forward_dynamics").unwrap().roots);
    let rnea = dynsym_core::rnea::Rnea::new(&robot, &robot.parameter_values());
    for (state, tolerance) in krate::states(2).into_iter().zip(&tolerances) {
        let tau = rnea.torques(&state.q, &state.qd, &state.qdd);
        let values = functions.inputs(
            &pool,
            &[
                (Arg::Q, &state.q),
                (Arg::Qd, &state.qd),
                (Arg::Qdd, &state.qdd),
                (Arg::Tau, &tau),
            ],
        );
        let qdd = tape.eval(&values);
        let err = dynsym_tests::rel_err(&qdd, &state.qdd);
        assert!(err <= *tolerance, "{err:e} > {tolerance:e}");
    }
    // A well-conditioned robot keeps the strict 1e-9.
    let tolerances = forward_tolerances(&load("planar_rr"), Mode::Symbolic);
    assert!(tolerances.iter().all(|t| *t == 1e-9), "{tolerances:?}");
}

/// The arithmetic per call of every function of `robot`, by name.
fn arithmetic(robot: &dynsym_core::robot::Robot, mode: Mode) -> Vec<(&'static str, usize)> {
    let mut pool = Pool::new();
    let functions = Functions::new(&mut pool, robot, mode).unwrap();
    functions
        .programs(&pool)
        .iter()
        .map(|p| (p.name, p.counts().arithmetic()))
        .collect()
}

#[test]
fn symbolic_parameters_cost_almost_nothing_per_call() {
    // What depends on the parameters alone is computed by `Params::new`: with every inertial
    // field of the Panda a parameter (70; its inertias are full, so numeric mode folds no
    // zeros), each function's arithmetic per call is within 8 % of the numeric mode's.
    let panda = load("panda");
    let numeric = arithmetic(&panda, Mode::Numeric);
    let symbolic = arithmetic(&panda.with_symbolic_inertia(), Mode::Symbolic);
    for ((name, n), (_, s)) in numeric.iter().zip(&symbolic) {
        assert!(
            *s as f64 <= 1.08 * *n as f64,
            "{name}: {s} operations symbolic, {n} numeric"
        );
    }
    // The lecture's planar RR: g = (k₁ c₁ + k₂ c₁₂, k₂ c₁₂), two multiplications and two
    // additions a call (the angle sum one of them), its coefficients prepared.
    let mut pool = Pool::new();
    let rr = load("planar_rr");
    let functions = Functions::new(&mut pool, &rr, Mode::Symbolic).unwrap();
    let gravity = functions
        .programs(&pool)
        .into_iter()
        .find(|p| p.name == "gravity")
        .unwrap();
    let c = gravity.counts();
    assert_eq!((c.mul, c.add, c.div), (2, 2, 0), "{gravity}");
    let prepare = functions.prepare_program(&pool).expect("prepared slots");
    assert!(prepare.outputs.len() >= 5, "{prepare}");
    // Numeric mode has nothing to prepare.
    let mut pool = Pool::new();
    let numeric = Functions::new(&mut pool, &rr, Mode::Numeric).unwrap();
    assert!(numeric.prepare_program(&pool).is_none());
}
