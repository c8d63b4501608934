//! On every bundled robot, in both modes, at 100 random states: D, C·qd, g and tau from the
//! Euler–Lagrange derivation equal the numeric Newton–Euler's (relative error ≤ 1e-9).

use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_tests::{Rng, bundled, derive, rel_err, rel_err_mat};

const TOLERANCE: f64 = 1e-9;
const STATES: usize = 100;

fn check(mode: Mode) {
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        let derived = derive(&robot, mode);
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        let n = robot.dof();
        let mut rng = Rng::new(0x5eed ^ n as u64);
        let mut worst = [0.0f64; 4];
        for _ in 0..STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            let qd = rng.vector(n, 2.0);
            let qdd = rng.vector(n, 3.0);
            let e = derived.evaluator.eval(&q, &qd, &qdd);
            let errs = [
                rel_err_mat(&e.mass_matrix, &rnea.mass_matrix(&q)),
                rel_err(&e.coriolis_torque, &rnea.coriolis_torque(&q, &qd)),
                rel_err(&e.gravity, &rnea.gravity_torque(&q)),
                rel_err(&e.tau, &rnea.torques(&q, &qd, &qdd)),
            ];
            for (w, e) in worst.iter_mut().zip(errs) {
                *w = w.max(e);
            }
        }
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        for (what, w) in ["D", "C qd", "g", "tau"].iter().zip(worst) {
            assert!(
                w <= TOLERANCE,
                "{name} ({mode:?}): {what} differs from RNEA by {w:e} (relative)"
            );
        }
        println!(
            "{name} {mode:?}: worst relative errors D {:.1e}, Cqd {:.1e}, g {:.1e}, tau {:.1e}",
            worst[0], worst[1], worst[2], worst[3]
        );
    }
}

#[test]
fn numeric_mode_matches_newton_euler() {
    check(Mode::Numeric);
}

#[test]
fn symbolic_mode_matches_newton_euler() {
    check(Mode::Symbolic);
}
