//! The same description gives the same expressions: two derivations in fresh pools print
//! identically, node for node.

use dynsym_core::kinematics::Mode;
use dynsym_tests::{bundled, derive};

#[test]
fn two_derivations_are_identical() {
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        for mode in [Mode::Symbolic, Mode::Numeric] {
            if mode == Mode::Numeric && robot.parameter_values().is_empty() {
                // No parameter to fold (a URDF): the same derivation as the symbolic one.
                continue;
            }
            let a = derive(&robot, mode);
            let b = derive(&robot, mode);
            assert_eq!(
                a.pool.len(),
                b.pool.len(),
                "{path:?} {mode:?}: pool sizes differ"
            );
            let (ra, rb) = (a.dynamics.roots(), b.dynamics.roots());
            assert_eq!(ra, rb, "{path:?} {mode:?}: root ids differ");
            for (x, y) in ra.iter().zip(&rb) {
                assert_eq!(a.pool.to_text(*x), b.pool.to_text(*y), "{path:?} {mode:?}");
            }
        }
    }
}
