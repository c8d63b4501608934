//! On every bundled robot and the synthetic ones (`tests/data/synthetic`), in both modes, at 100
//! random states: D (per entry), C·qd, g and tau from the Euler–Lagrange derivation equal the
//! numeric Newton–Euler's (relative error ≤ 1e-9), K is ½ qdᵀ D qd and P the forward
//! kinematics' −Σ m g⃗·r_c over that robot, and the whole C (on a tenth of the states) the
//! Christoffel definition over finite differences of the Newton–Euler's D (≤ 1e-8 per entry).

use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_tests::{Rng, bundled, derive, entry_err_mat, rel_err};

const TOLERANCE: f64 = 1e-9;
const STATES: usize = 100;

fn check(mode: Mode) {
    let synthetic = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic");
    let none = dynsym_core::robot::LoadOptions::default();
    let locked = dynsym_core::robot::LoadOptions {
        lock: vec![("side_joint".into(), 0.7)],
        ..Default::default()
    };
    let mut paths: Vec<_> = bundled().into_iter().map(|p| (p, &none)).collect();
    paths.push((synthetic.join("hard.yaml"), &none));
    paths.push((synthetic.join("hard.urdf"), &locked));
    for (path, options) in paths {
        let robot = dynsym_core::robot::load_with(&path, options).unwrap();
        let derived = derive(&robot, mode);
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        let n = robot.dof();
        let mut rng = Rng::new(0x5eed ^ n as u64);
        let mut worst = [0.0f64; 7];
        for state in 0..STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            let qd = rng.vector(n, 2.0);
            let qdd = rng.vector(n, 3.0);
            let e = derived.evaluator.eval(&q, &qd, &qdd);
            let d = rnea.mass_matrix(&q);
            let kinetic = dynsym_tests::kinetic_energy(&d, &qd);
            let terms = rnea.potential_energy_terms(&q);
            let scale: f64 = terms.iter().map(|t| t.abs()).sum();
            let potential: f64 = terms.iter().sum();
            let errs = [
                entry_err_mat(&e.mass_matrix, &d),
                rel_err(&e.coriolis_torque, &rnea.coriolis_torque(&q, &qd)),
                rel_err(&e.gravity, &rnea.gravity_torque(&q)),
                rel_err(&e.tau, &rnea.torques(&q, &qd, &qdd)),
                rel_err(&[e.kinetic_energy], &[kinetic]),
                (e.potential_energy - potential).abs() / scale.max(1e-300),
            ];
            for (w, e) in worst.iter_mut().zip(errs) {
                *w = w.max(e);
            }
            if state % 10 == 0 {
                let c = entry_err_mat(&e.coriolis, &rnea.christoffel_matrix(&q, &qd));
                worst[6] = worst[6].max(c / 10.0);
            }
        }
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        // (C's entry in `worst` is a tenth of its error: the differences are good to ~1e-11.)
        let what = ["D", "C qd", "g", "tau", "K", "P", "C (×1/10)"];
        for (what, w) in what.iter().zip(worst) {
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
