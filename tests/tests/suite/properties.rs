//! Structural properties of the derived equations on every bundled robot, at 100 random states:
//! D symmetric (against the Newton–Euler's transposed columns) and positive definite, Ḋ − 2C skew-symmetric, and the energy balance
//! d(K + P)/dt = qdᵀ tau.

use dynsym_core::expr::{ExprId, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_tests::{Rng, bundled, derive};

const STATES: usize = 100;

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        let d = derive(&robot, Mode::Numeric);
        let n = robot.dof();
        let rnea = dynsym_core::rnea::Rnea::new(&robot, &robot.parameter_values());
        let mut rng = Rng::new(7);
        for _ in 0..STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            let e = d.evaluator.eval(&q, &vec![0.0; n], &vec![0.0; n]);
            // Symmetric against an independent computation: d_ij of the derivation (which
            // writes one expression into both triangles) is d_ji of the Newton–Euler, whose
            // column j is the inverse dynamics of e_j: two different computations per pair.
            let columns = rnea.mass_matrix(&q);
            let transposed: Vec<Vec<f64>> = (0..n)
                .map(|i| (0..n).map(|j| columns[j][i]).collect())
                .collect();
            let err = dynsym_tests::entry_err_mat(&e.mass_matrix, &transposed);
            assert!(err <= 1e-9, "{path:?}: D not symmetric: {err:e}");
            // Cholesky: every pivot positive.
            let mut l = vec![vec![0.0; n]; n];
            for j in 0..n {
                let s: f64 = (0..j).map(|k| l[j][k] * l[j][k]).sum();
                let pivot = e.mass_matrix[j][j] - s;
                assert!(
                    pivot > 0.0,
                    "{path:?}: D not positive definite at q = {q:?} (pivot {j} = {pivot})"
                );
                l[j][j] = pivot.sqrt();
                for i in j + 1..n {
                    let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
                    l[i][j] = (e.mass_matrix[i][j] - s) / l[j][j];
                }
            }
        }
    }
}

#[test]
fn d_dot_minus_two_c_is_skew_and_energy_balances() {
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        let mut d = derive(&robot, Mode::Numeric);
        let n = robot.dof();
        let pool = &mut d.pool;
        let dy = &d.dynamics;
        let qd: Vec<ExprId> = dy.qd.iter().map(|s| pool.sym(*s)).collect();
        let qdd: Vec<ExprId> = dy.qdd.iter().map(|s| pool.sym(*s)).collect();
        // Ḋ_ij = Σ_k ∂d_ij/∂q_k qd_k, exactly.
        let mut roots = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let terms: Vec<ExprId> = (0..n)
                    .map(|k| {
                        let dd = pool.diff(dy.mass_matrix[i][j], dy.q[k]);
                        pool.mul(dd, qd[k])
                    })
                    .collect();
                roots.push(pool.add_all(&terms));
            }
        }
        // dE/dt = Σ_k ∂E/∂q_k qd_k + ∂E/∂qd_k qdd_k.
        let energy = pool.add(dy.kinetic_energy, dy.potential_energy);
        let mut power = Vec::new();
        for k in 0..n {
            let a = pool.diff(energy, dy.q[k]);
            power.push(pool.mul(a, qd[k]));
            let b = pool.diff(energy, dy.qd[k]);
            power.push(pool.mul(b, qdd[k]));
        }
        roots.push(pool.add_all(&power));
        // The joints' friction, a loss of power qd · friction (none for a rigid body).
        let zero = pool.zero();
        roots.extend(dy.friction.clone().unwrap_or_else(|| vec![zero; n]));
        let tape = Tape::new(pool, &roots);
        let mut rng = Rng::new(11);
        for _ in 0..STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            let v = rng.vector(n, 2.0);
            let a = rng.vector(n, 3.0);
            let e = d.evaluator.eval(&q, &v, &a);
            let values = d.evaluator.symbol_values(&q, &v, &a);
            let got = tape.eval(&values);
            let scale = got[..n * n]
                .iter()
                .chain(e.coriolis.iter().flatten())
                .fold(1e-12f64, |m, x| m.max(x.abs()));
            for i in 0..n {
                for j in 0..n {
                    let nij = got[i * n + j] - 2.0 * e.coriolis[i][j];
                    let nji = got[j * n + i] - 2.0 * e.coriolis[j][i];
                    assert!(
                        (nij + nji).abs() <= 1e-10 * scale,
                        "{path:?}: (Ḋ − 2C) not skew at ({i}, {j}): {nij} vs {nji}"
                    );
                }
            }
            let de_dt = got[n * n];
            let friction = &got[n * n + 1..];
            let loss: f64 = v.iter().zip(friction).map(|(x, f)| x * f).sum();
            assert!(loss >= 0.0, "{path:?}: friction puts power in ({loss})");
            // dE/dt = qd · (tau − friction): the torques' power less the friction's loss.
            let qd_tau: f64 = v.iter().zip(&e.tau).map(|(x, t)| x * t).sum::<f64>() - loss;
            let scale = v
                .iter()
                .zip(&e.tau)
                .fold(1e-12f64, |m, (x, t)| m.max((x * t).abs()));
            assert!(
                (de_dt - qd_tau).abs() <= 1e-10 * scale,
                "{path:?}: dE/dt = {de_dt} but qd·tau = {qd_tau}"
            );
        }
    }
}
