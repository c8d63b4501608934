//! The lecture's planar RR and point-mass double pendulum give exactly `MATH.md`'s closed forms:
//! as canonical expressions, and numerically at 100 random parameter points.

use dynsym_core::expr::{ExprId, Pool, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_tests::{Derived, Rng, derive, formula, load};

/// Asserts that a derived expression is the canonical form of a formula.
fn assert_canonical(pool: &mut Pool, derived: ExprId, expected: &str, what: &str) {
    let want = formula(pool, expected);
    let want = pool.simplify(want);
    assert_eq!(
        pool.to_text(derived),
        pool.to_text(want),
        "{what}: derived (left) differs from MATH.md's form {expected}"
    );
    assert_eq!(derived, want, "{what}");
}

const RR_D: [(usize, usize, &str); 3] = [
    (
        0,
        0,
        "m1*ac1^2 + m2*(a1^2 + ac2^2 + 2*a1*ac2*cos(q2)) + Izz1 + Izz2",
    ),
    (0, 1, "m2*(ac2^2 + a1*ac2*cos(q2)) + Izz2"),
    (1, 1, "m2*ac2^2 + Izz2"),
];

const RR_G: [&str; 2] = [
    "(m1*ac1 + m2*a1)*g*cos(q1) + m2*ac2*g*cos(q1 + q2)",
    "m2*ac2*g*cos(q1 + q2)",
];

/// c121 = c211 = c221 = −c112 = −m2 a1 ac2 s2, every other c_ijk = 0 (1-based).
fn rr_christoffel(i: usize, j: usize, k: usize) -> &'static str {
    match (i + 1, j + 1, k + 1) {
        (1, 2, 1) | (2, 1, 1) | (2, 2, 1) => "-m2*a1*ac2*sin(q2)",
        (1, 1, 2) => "m2*a1*ac2*sin(q2)",
        _ => "0",
    }
}

#[test]
fn planar_rr_is_maths_closed_form() {
    let robot = load("planar_rr");
    let Derived {
        mut pool,
        dynamics: dy,
        ..
    } = derive(&robot, Mode::Symbolic);
    for (i, j, text) in RR_D {
        assert_canonical(
            &mut pool,
            dy.mass_matrix[i][j],
            text,
            &format!("d{}{}", i + 1, j + 1),
        );
        assert_eq!(dy.mass_matrix[i][j], dy.mass_matrix[j][i]);
    }
    for i in 0..2 {
        for j in 0..2 {
            for k in 0..2 {
                let what = format!("c{}{}{}", i + 1, j + 1, k + 1);
                assert_canonical(
                    &mut pool,
                    dy.christoffel[i][j][k],
                    rr_christoffel(i, j, k),
                    &what,
                );
            }
        }
    }
    for (i, text) in RR_G.iter().enumerate() {
        assert_canonical(&mut pool, dy.gravity[i], text, &format!("g{}", i + 1));
    }
    // The EOM slide: tau1 = d11 qdd1 + d12 qdd2 − m2 a1 ac2 s2 (2 qd1 qd2 + qd2²) + g1, and
    // tau2 = d21 qdd1 + d22 qdd2 + m2 a1 ac2 s2 qd1² + g2.
    let cqd = [
        "-m2*a1*ac2*sin(q2)*(2*qd1*qd2 + qd2^2)",
        "m2*a1*ac2*sin(q2)*qd1^2",
    ];
    for (k, text) in cqd.iter().enumerate() {
        let derived = pool.simplify(dy.coriolis_torque[k]);
        assert_canonical(&mut pool, derived, text, &format!("(C qd){}", k + 1));
    }
}

#[test]
fn double_pendulum_is_the_lectures_first_slide() {
    let robot = load("double_pendulum");
    let Derived {
        mut pool,
        dynamics: dy,
        ..
    } = derive(&robot, Mode::Symbolic);
    let d = [
        (0, 0, "m1*l1^2 + m2*(l1^2 + l2^2 + 2*l1*l2*cos(q2))"),
        (0, 1, "m2*(l2^2 + l1*l2*cos(q2))"),
        (1, 1, "m2*l2^2"),
    ];
    for (i, j, text) in d {
        assert_canonical(
            &mut pool,
            dy.mass_matrix[i][j],
            text,
            &format!("d{}{}", i + 1, j + 1),
        );
    }
    let g = [
        "m1*g*l1*cos(q1) + m2*g*(l1*cos(q1) + l2*cos(q1 + q2))",
        "m2*g*l2*cos(q1 + q2)",
    ];
    for (i, text) in g.iter().enumerate() {
        assert_canonical(&mut pool, dy.gravity[i], text, &format!("g{}", i + 1));
    }
    let tau = [
        "(m1*l1^2 + m2*(l1^2 + l2^2 + 2*l1*l2*cos(q2)))*qdd1 + m2*(l2^2 + l1*l2*cos(q2))*qdd2 \
         - m2*l1*l2*sin(q2)*(2*qd1*qd2 + qd2^2) + m1*g*l1*cos(q1) + m2*g*(l1*cos(q1) + l2*cos(q1 + q2))",
        "m2*(l2^2 + l1*l2*cos(q2))*qdd1 + m2*l2^2*qdd2 + m2*l1*l2*sin(q2)*qd1^2 + m2*g*l2*cos(q1 + q2)",
    ];
    for (k, text) in tau.iter().enumerate() {
        let derived = pool.simplify(dy.tau[k]);
        assert_canonical(&mut pool, derived, text, &format!("tau{}", k + 1));
    }
}

/// The closed forms in plain floating point, independent of the algebra.
struct Rr {
    m1: f64,
    m2: f64,
    a1: f64,
    ac1: f64,
    ac2: f64,
    izz1: f64,
    izz2: f64,
    g: f64,
}

impl Rr {
    fn d(&self, q2: f64) -> [[f64; 2]; 2] {
        let c2 = q2.cos();
        let d11 = self.m1 * self.ac1.powi(2)
            + self.m2 * (self.a1.powi(2) + self.ac2.powi(2) + 2.0 * self.a1 * self.ac2 * c2)
            + self.izz1
            + self.izz2;
        let d12 = self.m2 * (self.ac2.powi(2) + self.a1 * self.ac2 * c2) + self.izz2;
        let d22 = self.m2 * self.ac2.powi(2) + self.izz2;
        [[d11, d12], [d12, d22]]
    }

    fn c121(&self, q2: f64) -> f64 {
        -self.m2 * self.a1 * self.ac2 * q2.sin()
    }

    fn gravity(&self, q1: f64, q2: f64) -> [f64; 2] {
        let g2 = self.m2 * self.ac2 * self.g * (q1 + q2).cos();
        [
            (self.m1 * self.ac1 + self.m2 * self.a1) * self.g * q1.cos() + g2,
            g2,
        ]
    }
}

#[test]
fn planar_rr_matches_closed_form_at_random_parameters() {
    let robot = load("planar_rr");
    let Derived {
        mut pool,
        dynamics: dy,
        ..
    } = derive(&robot, Mode::Symbolic);
    let mut roots: Vec<ExprId> = dy.mass_matrix.iter().flatten().copied().collect();
    roots.extend(dy.christoffel.iter().flatten().flatten());
    roots.extend(&dy.gravity);
    let tape = Tape::new(&pool, &roots);
    let names = [
        "m1", "m2", "a1", "a2", "ac1", "ac2", "Izz1", "Izz2", "g", "q1", "q2",
    ];
    let symbols: Vec<usize> = names.iter().map(|n| pool.symbol(n).index()).collect();
    let mut rng = Rng::new(2024);
    for _ in 0..100 {
        let v: Vec<f64> = (0..names.len()).map(|_| rng.uniform(0.1, 3.0)).collect();
        let mut values = vec![f64::NAN; pool.symbol_count()];
        for (s, x) in symbols.iter().zip(&v) {
            values[*s] = *x;
        }
        let (q1, q2) = (v[9] * 2.0 - 3.0, v[10] * 2.0 - 3.0);
        values[symbols[9]] = q1;
        values[symbols[10]] = q2;
        let rr = Rr {
            m1: v[0],
            m2: v[1],
            a1: v[2],
            ac1: v[4],
            ac2: v[5],
            izz1: v[6],
            izz2: v[7],
            g: v[8],
        };
        let got = tape.eval(&values);
        let d = rr.d(q2);
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                "{what}: {a} vs closed form {b}"
            );
        };
        for i in 0..2 {
            for j in 0..2 {
                close(got[2 * i + j], d[i][j], "D");
            }
        }
        for i in 0..2 {
            for j in 0..2 {
                for k in 0..2 {
                    let want = match (i + 1, j + 1, k + 1) {
                        (1, 2, 1) | (2, 1, 1) | (2, 2, 1) => rr.c121(q2),
                        (1, 1, 2) => -rr.c121(q2),
                        _ => 0.0,
                    };
                    close(got[4 + 4 * i + 2 * j + k], want, "c_ijk");
                }
            }
        }
        let g = rr.gravity(q1, q2);
        close(got[12], g[0], "g1");
        close(got[13], g[1], "g2");
    }
}
