//! The spatial-vector algorithms of `chain::Chain` (issue 9): the Coriolis matrix of the
//! Christoffel symbols, the articulated-body forward dynamics and the kinetic energy, evaluated
//! at random states and compared with the numeric Newton–Euler on every bundled robot and on
//! random chains; their node counts grow as `n²`, `n` and `n`.

use dynsym_core::chain::Chain;
use dynsym_core::codegen::cost;
use dynsym_core::expr::{ExprId, Pool, Tape};
use dynsym_core::kinematics::{Lowered, Mode};
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{self, Robot, yaml};
use dynsym_tests::{Rng, bundled, planar_chain, random_chain, rel_err};

/// The three algorithms' expressions for one robot, with the symbols to bind.
struct Built {
    pool: Pool,
    low: Lowered,
    tau: Vec<dynsym_core::expr::Symbol>,
    coriolis: Vec<ExprId>,
    forward: Vec<ExprId>,
    kinetic: ExprId,
    /// `Chain::mass_matrix`, row-major.
    mass: Vec<ExprId>,
    /// `Chain::inverse_dynamics` and `inverse_dynamics_kept_sums`.
    inverse: [Vec<ExprId>; 2],
}

fn build(robot: &Robot, mode: Mode) -> Built {
    let mut pool = Pool::new();
    let low = Lowered::new(&mut pool, robot, mode);
    let chain = Chain::new(&mut pool, &low);
    let n = low.dof;
    let tau: Vec<_> = (0..n)
        .map(|i| pool.symbol(&format!("tau{}", i + 1)))
        .collect();
    let qd: Vec<ExprId> = low.qd.iter().map(|s| pool.sym(*s)).collect();
    let tv: Vec<ExprId> = tau.iter().map(|s| pool.sym(*s)).collect();
    let coriolis = chain.coriolis_matrix(&mut pool, &qd);
    // The chain's algorithms are the rigid bodies' with the joints' armatures; the joints'
    // friction (where the description gives some) is added to and taken from the torques
    // around them, as the generated code does.
    let friction = low.friction(&mut pool, &qd);
    let tv = match &friction {
        Some(f) => (0..n).map(|i| pool.sub(tv[i], f[i])).collect(),
        None => tv,
    };
    let forward = chain.forward_dynamics(&mut pool, &qd, &tv, &low.gravity);
    let kinetic = chain.kinetic_energy(&mut pool, &qd);
    let mass = chain.mass_matrix(&mut pool);
    let qdd: Vec<ExprId> = low.qdd.iter().map(|s| pool.sym(*s)).collect();
    let mut inverse = [
        chain.inverse_dynamics(&mut pool, &qd, &qdd, &low.gravity),
        chain.inverse_dynamics_kept_sums(&mut pool, &qd, &qdd, &low.gravity),
    ];
    if let Some(f) = &friction {
        for tau in &mut inverse {
            for i in 0..n {
                tau[i] = pool.add(tau[i], f[i]);
            }
        }
    }
    Built {
        pool,
        low,
        tau,
        coriolis,
        forward,
        kinetic,
        mass,
        inverse,
    }
}

impl Built {
    /// Symbol values at a state (parameters bound to the description's values; `qdd = tau`).
    fn values(&self, robot: &Robot, q: &[f64], qd: &[f64], tau: &[f64]) -> Vec<f64> {
        let mut v = vec![f64::NAN; self.pool.symbol_count()];
        for p in &robot.parameters {
            if let Some(s) = self.pool.find_symbol(&p.name) {
                v[s.index()] = p.value;
            }
        }
        let sets = [
            (&self.low.q, q),
            (&self.low.qd, qd),
            (&self.tau, tau),
            (&self.low.qdd, tau),
        ];
        for (syms, x) in sets {
            for (s, x) in syms.iter().zip(x) {
                v[s.index()] = *x;
            }
        }
        v
    }

    fn eval(&self, roots: &[ExprId], values: &[f64]) -> Vec<f64> {
        Tape::new(&self.pool, roots).eval(values)
    }
}

fn mat_vec(m: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|k| (0..n).map(|j| m[k * n + j] * x[j]).sum())
        .collect()
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Every check at `states` random states.
fn check(robot: &Robot, mode: Mode, seed: u64, states: usize) {
    let b = build(robot, mode);
    let n = robot.dof();
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let mut rng = Rng::new(seed);
    let name = &robot.name;
    for _ in 0..states {
        let (q, qd, tau) = (rng.vector(n, 1.5), rng.vector(n, 1.0), rng.vector(n, 2.0));
        let values = b.values(robot, &q, &qd, &tau);
        let d = rnea.mass_matrix(&q);
        // Forward dynamics: D qdd = tau − h.
        let want = dynsym_tests::forward_dynamics(&rnea, &q, &qd, &tau);
        let got = b.eval(&b.forward, &values);
        let e = rel_err(&got, &want);
        assert!(
            e < 1e-9,
            "{name}: forward dynamics off by {e:e}: {got:?} vs {want:?}"
        );
        // Both forms of the symbolic Newton–Euler (qdd bound to the values of tau).
        let want = rnea.torques(&q, &qd, &tau);
        for (form, roots) in b.inverse.iter().enumerate() {
            let e = rel_err(&b.eval(roots, &values), &want);
            assert!(
                e < 1e-9,
                "{name}: inverse dynamics (form {form}) off by {e:e}"
            );
        }
        // The base-frame composite-rigid-body D is the Newton–Euler's, column by column.
        let e = rel_err(&b.eval(&b.mass, &values), &d.concat());
        assert!(e < 1e-9, "{name}: mass matrix off by {e:e}");
        // C qd is the Coriolis torque.
        let c = b.eval(&b.coriolis, &values);
        let want = rnea.coriolis_torque(&q, &qd);
        let e = rel_err(&mat_vec(&c, &qd), &want);
        assert!(e < 1e-9, "{name}: C·qd off by {e:e}");
        // Kinetic energy ½ qdᵀ D qd.
        let want = dynsym_tests::kinetic_energy(&d, &qd);
        let got = b.eval(&[b.kinetic], &values)[0];
        let e = rel_err(&[got], &[want]);
        assert!(e < 1e-9, "{name}: kinetic energy {got} vs {want}");
        // Christoffel symmetry: C(q, x) y = C(q, y) x.
        let (x, y) = (rng.vector(n, 1.0), rng.vector(n, 1.0));
        let cx = b.eval(&b.coriolis, &b.values(robot, &q, &x, &tau));
        let cy = b.eval(&b.coriolis, &b.values(robot, &q, &y, &tau));
        let e = rel_err(&mat_vec(&cx, &y), &mat_vec(&cy, &x));
        assert!(e < 1e-9, "{name}: C(q, x) y ≠ C(q, y) x by {e:e}");
        // Ḋ − 2C skew, Ḋ by central differences along qd.
        let step = 1e-5;
        let shifted = |s: f64| -> Vec<Vec<f64>> {
            let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, v)| a + s * v).collect();
            rnea.mass_matrix(&qs)
        };
        let (dp, dn) = (shifted(step), shifted(-step));
        let mut n_mat = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                n_mat[i * n + j] = (dp[i][j] - dn[i][j]) / (2.0 * step) - 2.0 * c[i * n + j];
            }
        }
        let scale = max_abs(&c).max(1e-12);
        for i in 0..n {
            for j in 0..n {
                let s = (n_mat[i * n + j] + n_mat[j * n + i]).abs() / scale;
                assert!(s < 1e-6, "{name}: Ḋ − 2C not skew at ({i}, {j}): {s:e}");
            }
        }
    }
}

#[test]
fn every_bundled_robot_agrees_with_newton_euler() {
    for path in bundled() {
        let robot = robot::load(&path).unwrap_or_else(|e| panic!("{e}"));
        check(&robot, Mode::Numeric, 7, 3);
        if !robot.parameters.is_empty() {
            check(&robot, Mode::Symbolic, 8, 2);
        }
    }
}

#[test]
fn random_chains_of_2_to_20_joints_agree_with_newton_euler() {
    for n in (2..=20).step_by(3).chain([20]) {
        let text = random_chain(n, 2026 + n as u64);
        let robot = yaml::parse(&text, "random.yaml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        check(&robot, Mode::Numeric, n as u64, 2);
    }
}

/// [`dynsym_tests::planar_chain`], parsed.
fn planar(n: usize) -> Robot {
    yaml::parse(&planar_chain(n), "planar.yaml").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn node_counts_and_costs_grow_as_n_squared_and_n() {
    // Nodes and operations (`codegen::cost`: a flat sum of k terms is k − 1 additions, so a
    // running sum flattened into the next would show here even with O(n) nodes).
    let counts: Vec<[usize; 7]> = [10, 20, 40]
        .iter()
        .map(|&n| {
            let b = build(&planar(n), Mode::Numeric);
            let p = &b.pool;
            [
                p.count_nodes(&b.coriolis),
                p.count_nodes(&b.forward),
                p.count_nodes(&[b.kinetic]),
                cost(p, &b.coriolis),
                cost(p, &b.forward),
                cost(p, &[b.kinetic]),
                cost(p, &b.inverse[1]),
            ]
        })
        .collect();
    for w in counts.windows(2) {
        // Doubling n: at most ×4.5 for O(n²) (×8 would be O(n³)), ×2.3 for O(n) (×4: O(n²)).
        let r: Vec<f64> = (0..7).map(|i| w[1][i] as f64 / w[0][i] as f64).collect();
        for (i, limit) in [4.5, 2.3, 2.3, 4.5, 2.3, 2.3, 2.3].into_iter().enumerate() {
            assert!(r[i] < limit, "growth {i} ({r:?}) of {counts:?}");
        }
    }
    // And planar 40 stays small in absolute terms (today's forms: 870 k and 73 k).
    assert!(counts[2][3] < 30_000, "{counts:?}");
    assert!(counts[2][4] < 8_000, "{counts:?}");
}
