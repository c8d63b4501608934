//! The census of the code generator's forms: over a fixed set of robots (the bundled ones in
//! both modes and with symbolic inertia, and synthetic chains), how often each form of each
//! catalogue entry is the one chosen. A form never chosen is either deleted or listed in
//! [`UNCHOSEN`] with the reason it is kept (cranelift's ISLE makes unreachable rules an error).
//! The first census (issue 23) found 11 of 56 forms never chosen; they were deleted.

use dynsym_core::codegen::{CATALOGUE, Functions, Options, Selection};
use dynsym_core::expr::Pool;
use dynsym_core::kinematics::Mode;
use dynsym_core::robot::Robot;
use std::collections::BTreeMap;

/// Forms the census never sees chosen, each with why it stays.
const UNCHOSEN: &[(&str, &str, &str)] = &[];

/// A spatial DH chain of `n` joints, every fifth prismatic.
fn chain(n: usize, planar: bool) -> Robot {
    let mut s = format!("name: chain{n}\ngravity: [0, 0, -9.81]\nlinks:\n");
    for i in 1..=n {
        let alpha = if planar {
            "0"
        } else {
            ["1.5707963267948966", "-1.5707963267948966", "0"][i % 3]
        };
        let prismatic = !planar && i % 5 == 3;
        s.push_str(&format!(
            "  - name: link{i}\n    joint: {}\n    dh: {{ a: {}, alpha: {alpha}, {}: {} }}\n    mass: {}\n    com: [0.05, -0.01, 0.03]\n    inertia: {{ ixx: 0.02, iyy: 0.025, izz: 0.03, ixy: 0.001, ixz: 0, iyz: 0.0005 }}\n",
            if prismatic { "prismatic" } else { "revolute" },
            0.1 + 0.1 * (i % 4) as f64,
            if prismatic { "theta" } else { "d" },
            0.05 * (i % 3) as f64,
            1.0 + 0.1 * i as f64,
        ));
    }
    dynsym_core::robot::yaml::parse(&s, "chain.yaml").unwrap_or_else(|e| panic!("{e}"))
}

/// How often each (function, form) is chosen.
fn census() -> BTreeMap<(&'static str, &'static str), usize> {
    let mut robots: Vec<(Robot, Mode)> = Vec::new();
    for path in dynsym_tests::bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        if robot.dof() <= 6 {
            robots.push((robot.with_symbolic_inertia(), Mode::Symbolic));
        }
        robots.push((robot.clone(), Mode::Symbolic));
        robots.push((robot, Mode::Numeric));
    }
    for (n, planar) in [(3, false), (10, false), (20, false), (4, true), (20, true)] {
        robots.push((chain(n, planar), Mode::Numeric));
    }
    let mut chosen: BTreeMap<(&'static str, &'static str), usize> = BTreeMap::new();
    for spec in CATALOGUE {
        for form in spec.forms {
            chosen.insert((spec.name, form.name), 0);
        }
    }
    for (robot, mode) in &robots {
        let mut pool = Pool::new();
        let options = Options {
            selection: Selection::all(),
            ..Options::new(*mode)
        };
        let functions = Functions::with(&mut pool, robot, &options)
            .unwrap_or_else(|e| panic!("{} {mode:?}: {e}", robot.name));
        for f in &functions.functions {
            *chosen.entry((f.name, f.form)).or_default() += 1;
        }
    }
    chosen
}

#[test]
fn every_form_is_chosen_somewhere_or_kept_for_a_reason() {
    let chosen = census();
    let table: Vec<String> = chosen
        .iter()
        .map(|((f, form), k)| format!("{k:3}  {f}: {form}"))
        .collect();
    eprintln!("{}", table.join("\n"));
    let mut wrong = Vec::new();
    for ((function, form), count) in &chosen {
        let listed = UNCHOSEN.iter().any(|u| u.0 == *function && u.1 == *form);
        if *count == 0 && !listed {
            wrong.push(format!("`{function}`'s form `{form}` is never chosen: delete it, or list it in UNCHOSEN with why it stays"));
        }
        if *count > 0 && listed {
            wrong.push(format!(
                "`{function}`'s form `{form}` is chosen {count} times: take it off UNCHOSEN"
            ));
        }
    }
    assert!(
        wrong.is_empty(),
        "{}\n\ncensus:\n{}",
        wrong.join("\n"),
        table.join("\n")
    );
}
