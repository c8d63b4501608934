//! The same description gives the same expressions, in every process: the derivations of the
//! bundled robots against committed digests of their text.

use dynsym_core::kinematics::Mode;
use dynsym_tests::{bundled, derive};

#[test]
fn derivations_match_the_committed_digests() {
    let mut lines = Vec::new();
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        for mode in [Mode::Symbolic, Mode::Numeric] {
            if mode == Mode::Numeric && robot.parameter_values().is_empty() {
                // No parameter to fold (a URDF): the same derivation as the symbolic one.
                continue;
            }
            let d = derive(&robot, mode);
            let mut text = format!("{} nodes\n", d.pool.len());
            for root in d.dynamics.roots() {
                text.push_str(&d.pool.to_text(root));
                text.push('\n');
            }
            let name = path.file_name().unwrap().to_string_lossy();
            lines.push(format!(
                "{name} {mode:?} {:016x}",
                dynsym_tests::digest(text.as_bytes())
            ));
        }
    }
    dynsym_tests::check_digests("derivations.txt", &lines);
}
