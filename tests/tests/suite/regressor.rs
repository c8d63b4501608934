//! The joint-torque regressor (issue 13): `Y(q, qd, qdd) π = tau` on every bundled robot
//! against the numeric Newton–Euler, with `π` the description's standard parameters; and the
//! rank of `Y` stacked over random states (the number of base parameters), the UR5's against
//! Pinocchio's.

use dynsym_core::codegen::{Arg, Functions, Options, select};
use dynsym_core::expr::{Pool, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::Robot;
use dynsym_tests::{Rng, bundled, rel_err};

/// The regressor and the standard parameters of `robot` as evaluators, and a call of the
/// regressor at one state.
struct Regressor {
    pool: Pool,
    functions: Functions,
    y: Tape,
    pi: Vec<f64>,
}

impl Regressor {
    fn new(robot: &Robot, mode: Mode) -> Regressor {
        let mut pool = Pool::new();
        let options = Options {
            selection: select("regressor, standard_parameters").unwrap(),
            ..Options::new(mode)
        };
        let functions = Functions::with(&mut pool, robot, &options).unwrap();
        let get = |name: &str| functions.get(name).unwrap().roots.clone();
        let y = Tape::new(&pool, &get("regressor"));
        let values = functions.inputs(&pool, &[]);
        let pi = Tape::new(&pool, &get("standard_parameters")).eval(&values);
        Regressor {
            pool,
            functions,
            y,
            pi,
        }
    }

    /// `Y` at a state, row-major `n × 10n`.
    fn at(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        let values = self
            .functions
            .inputs(&self.pool, &[(Arg::Q, q), (Arg::Qd, qd), (Arg::Qdd, qdd)]);
        self.y.eval(&values)
    }
}

fn times(y: &[f64], pi: &[f64]) -> Vec<f64> {
    y.chunks(pi.len())
        .map(|row| row.iter().zip(pi).map(|(a, b)| a * b).sum())
        .collect()
}

#[test]
fn the_regressor_times_the_standard_parameters_is_the_inverse_dynamics() {
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        let n = robot.dof();
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        for mode in [Mode::Numeric, Mode::Symbolic] {
            let r = Regressor::new(&robot, mode);
            assert_eq!(r.pi.len(), 10 * n + robot.joint_terms().len());
            let mut rng = Rng::new(0x5e9 ^ n as u64);
            for _ in 0..20 {
                let (q, qd, qdd) = (rng.vector(n, 3.0), rng.vector(n, 2.0), rng.vector(n, 3.0));
                let y = r.at(&q, &qd, &qdd);
                let tau = rnea.torques(&q, &qd, &qdd);
                let e = rel_err(&times(&y, &r.pi), &tau);
                assert!(e <= 1e-9, "{path:?} {mode:?}: Y π off tau by {e:e}");
                // Blind check: the parameters of another link in one column are far off.
                let mut pi = r.pi.clone();
                pi[0] += 1.0;
                pi[10 * (n - 1) + 3] += 0.1;
                assert!(rel_err(&times(&y, &pi), &tau) > 1e-6, "{path:?}: blind");
            }
        }
    }
}

/// The numerical rank of `Y` stacked over `states` random states: singular values above
/// `1e-9 ×` the largest.
fn rank(robot: &Robot, states: usize) -> usize {
    let n = robot.dof();
    let r = Regressor::new(robot, Mode::Numeric);
    let p = 10 * n + robot.joint_terms().len();
    let mut rng = Rng::new(0xba5e);
    let mut rows = Vec::with_capacity(states * n * p);
    for _ in 0..states {
        let (q, qd, qdd) = (rng.vector(n, 3.0), rng.vector(n, 2.0), rng.vector(n, 3.0));
        rows.extend(r.at(&q, &qd, &qdd));
    }
    let m = nalgebra::DMatrix::from_row_slice(states * n, p, &rows);
    let sv = m.singular_values();
    let top = sv.iter().fold(0.0f64, |a, b| a.max(*b));
    sv.iter().filter(|s| **s > 1e-9 * top).count()
}

#[test]
fn the_ur5_regressor_has_pinocchios_rank() {
    let data = dynsym_tests::data_json("reference/ur5_pinocchio_ext.json");
    let robot = dynsym_core::robot::load(&dynsym_tests::robots_dir().join("ur5.urdf")).unwrap();
    assert_eq!(data["standard_parameters"], 10 * robot.dof());
    assert_eq!(
        rank(&robot, 200),
        data["base_parameters"].as_u64().unwrap() as usize
    );
}

#[test]
fn the_planar_rr_has_six_base_parameters() {
    // Two parallel revolute joints, gravity in the plane (Khalil and Gautier's rules): of the
    // twenty standard parameters six combinations enter, ZZ1 + a1²·m2, MX1 + a1·m2, MY1, ZZ2,
    // MX2 and MY2 (the lecture's centres of mass on the links' x axes make MY1 = MY2 = 0, but
    // their columns are independent all the same).
    let robot = dynsym_tests::load("planar_rr");
    assert_eq!(rank(&robot, 50), 6);
}

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    numeric,
    functions = "regressor, standard_parameters, inverse_dynamics"
)]
struct Ur5Identification;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/planar_rr.yaml",
    functions = "regressor, standard_parameters"
)]
struct PlanarRrIdentification;

/// The derive's compiled `regressor` and `standard_parameters` (the emitted code, not the
/// evaluator): `Y π` is the generated and the numeric inverse dynamics; with symbolic
/// parameters `standard_parameters` follows them.
#[test]
fn the_derived_regressor_reproduces_the_inverse_dynamics() {
    let robot = dynsym_core::robot::load(&dynsym_tests::robots_dir().join("ur5.urdf")).unwrap();
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let p = Ur5IdentificationParams::default();
    let pi = Ur5Identification::standard_parameters(&p);
    let mut rng = Rng::new(0x1de);
    for _ in 0..20 {
        let q: [f64; 6] = rng.vector(6, 3.0).try_into().unwrap();
        let qd: [f64; 6] = rng.vector(6, 2.0).try_into().unwrap();
        let qdd: [f64; 6] = rng.vector(6, 3.0).try_into().unwrap();
        let y = Ur5Identification::regressor(&q, &qd, &qdd, &p);
        let y_pi: Vec<f64> = y
            .iter()
            .map(|r| r.iter().zip(&pi).map(|(a, b)| a * b).sum())
            .collect();
        let tau = rnea.torques(&q, &qd, &qdd);
        assert!(rel_err(&y_pi, &tau) <= 1e-9, "{:e}", rel_err(&y_pi, &tau));
        let generated = Ur5Identification::inverse_dynamics(&q, &qd, &qdd, &p);
        assert!(rel_err(&y_pi, &generated) <= 1e-12);
    }
    // The lecture's arm: π from its symbolic fields, a heavier second link moves m2's entries.
    let mut p = PlanarRrIdentificationParams::default();
    let before = PlanarRrIdentification::standard_parameters(&p);
    p.update(|v| v.m2 = 2.5);
    let after = PlanarRrIdentification::standard_parameters(&p);
    assert_eq!(before[10], 1.0);
    assert_eq!(after[10], 2.5);
    assert_eq!(before[..10], after[..10]);
}

/// The base parameters by rank analysis: their count is the regressor's rank (the UR5's is
/// Pinocchio's 36), and the kept columns times the regrouped values reproduce the torques,
/// `Y_b β = tau`, on every bundled robot.
#[test]
fn the_base_parameters_reproduce_the_torques() {
    use dynsym_core::regressor::{NumericRegressor, base_parameters};
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        let n = robot.dof();
        let base = base_parameters(&robot, 100);
        assert_eq!(base.kept.len(), rank(&robot, 100), "{path:?}");
        // A regrouped parameter is kept or regrouped into kept ones, never both.
        for group in &base.regrouped {
            for (d, _) in group {
                assert!(!base.kept.contains(d), "{path:?}");
            }
        }
        let r = Regressor::new(&robot, Mode::Numeric);
        let beta = base.values(&r.pi);
        let y = NumericRegressor::regrouped(&robot);
        let full_y = NumericRegressor::new(&robot);
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        let mut rng = Rng::new(0xb0b ^ n as u64);
        for _ in 0..10 {
            let (q, qd, qdd) = (rng.vector(n, 3.0), rng.vector(n, 2.0), rng.vector(n, 3.0));
            let full = y.at(&q, &qd, &qdd);
            let yb: Vec<f64> = full
                .chunks(y.parameters)
                .flat_map(|row| base.kept.iter().map(move |b| row[*b]))
                .collect();
            let tau = rnea.torques(&q, &qd, &qdd);
            let e = rel_err(&times(&yb, &beta), &tau);
            assert!(e <= 1e-9, "{path:?}: Y_b β off tau by {e:e}");
            // A standard parameter in no base parameter does not act: its column is zero.
            let yp = full_y.at(&q, &qd, &qdd);
            let top = yp.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for a in &base.absent {
                for row in yp.chunks(full_y.parameters) {
                    assert!(
                        row[*a].abs() <= 1e-12 * top,
                        "{path:?}: {} acts",
                        base.name(*a)
                    );
                }
            }
        }
        // Blind: a changed kept combination changes the torques.
        let mut other = beta.clone();
        other[0] += 0.5;
        let (q, qd, qdd) = (rng.vector(n, 3.0), rng.vector(n, 2.0), rng.vector(n, 3.0));
        let yb: Vec<f64> = y
            .at(&q, &qd, &qdd)
            .chunks(y.parameters)
            .flat_map(|row| base.kept.iter().map(move |b| row[*b]))
            .collect();
        assert!(rel_err(&times(&yb, &other), &rnea.torques(&q, &qd, &qdd)) > 1e-9);
    }
    let ur5 = dynsym_core::robot::load(&dynsym_tests::robots_dir().join("ur5.urdf")).unwrap();
    assert_eq!(base_parameters(&ur5, 200).kept.len(), 36);
}

/// Issue 22, row 6: past 2,400 rows the regressor is stacked over only as many states as give
/// four rows per regrouped parameter, and the count of base parameters is still the rank of the
/// standard regressor over all the states asked for; up to 12 joints nothing changes.
#[test]
fn long_chains_are_stacked_over_fewer_states_and_keep_their_rank() {
    use dynsym_core::regressor::{MIN_STACKED_ROWS, base_parameters, stacked_states};
    for (n, seed) in [(14, 1401), (20, 2001)] {
        let robot =
            dynsym_core::robot::yaml::parse(&dynsym_tests::random_chain(n, seed), "r").unwrap();
        let base = base_parameters(&robot, 200);
        let regrouped = base
            .removed
            .iter()
            .map(|r| r.iter().filter(|gone| !**gone).count())
            .sum::<usize>()
            + robot.joint_terms().len();
        assert_eq!(base.states, stacked_states(200, n, regrouped), "{n}");
        assert!(base.states < 200, "{n}: {} states", base.states);
        assert!(
            base.states * n >= MIN_STACKED_ROWS.max(4 * regrouped),
            "{n}"
        );
        assert_eq!(base.len(), rank(&robot, 200), "{n} joints");
    }
    for n in 1..=12 {
        assert_eq!(stacked_states(200, n, 13 * n), 200, "{n}");
    }
    // Four rows per parameter, once they pass the minimum; never more states than asked for.
    assert_eq!(stacked_states(200, 100, 700), 28);
    assert_eq!(stacked_states(20, 100, 700), 20);
}

/// Issue 22, row 6: the rank analysis is bounded in joints × standard parameters, checked
/// before anything is derived: a 150-link chain is within it, 151 links are not.
#[test]
fn the_rank_analysis_is_refused_past_its_size() {
    use dynsym_core::regressor::{MAX_RANK_SIZE, RankTooLarge, check_rank_size, rank_size};
    let parse = |n| dynsym_core::robot::yaml::parse(&dynsym_tests::planar_chain(n), "p").unwrap();
    let within = parse(150);
    assert_eq!(rank_size(&within), 150 * 1500);
    assert_eq!(check_rank_size(&within), Ok(()));
    let past = parse(151);
    assert_eq!(
        check_rank_size(&past),
        Err(RankTooLarge {
            dof: 151,
            parameters: 1510,
            size: 151 * 1510,
            limit: MAX_RANK_SIZE,
        })
    );
    let text = check_rank_size(&parse(1000)).unwrap_err().to_string();
    assert!(text.contains("1000-joint chain"), "{text}");
    assert!(text.contains("= 10000000, more than the 225000"), "{text}");
    assert!(text.contains("\n  help: "), "{text}");
}

/// `count` samples of an exciting trajectory, a finite Fourier series per joint (Swevers et
/// al.): `q_i(t) = q0_i + Σ_l (a_il sin(lωt) − b_il cos(lωt)) / (lω)`, five harmonics of
/// 0.1 Hz over one period, with the Newton–Euler's torques plus Gaussian noise of deviation
/// `noise`.
fn fourier_samples(robot: &Robot, count: usize, noise: f64, seed: u64) -> Vec<Sample> {
    let n = robot.dof();
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let mut rng = Rng::new(seed);
    let w = 2.0 * std::f64::consts::PI * 0.1;
    let harmonics = 5;
    let a: Vec<Vec<f64>> = (0..n).map(|_| rng.vector(harmonics, 0.4)).collect();
    let b: Vec<Vec<f64>> = (0..n).map(|_| rng.vector(harmonics, 0.4)).collect();
    let q0 = rng.vector(n, 1.0);
    let mut gauss = move || {
        let (u, v) = (rng.uniform(1e-12, 1.0), rng.uniform(0.0, 1.0));
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    };
    (0..count)
        .map(|k| {
            let t = 10.0 * k as f64 / count as f64;
            let mut q = q0.clone();
            let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
            for i in 0..n {
                for l in 0..harmonics {
                    let lw = (l + 1) as f64 * w;
                    let (s, c) = (lw * t).sin_cos();
                    q[i] += (a[i][l] * s - b[i][l] * c) / lw;
                    qd[i] += a[i][l] * c + b[i][l] * s;
                    qdd[i] += lw * (-a[i][l] * s + b[i][l] * c);
                }
            }
            let mut tau = rnea.torques(&q, &qd, &qdd);
            tau.iter_mut().for_each(|x| *x += noise * gauss());
            Sample { q, qd, qdd, tau }
        })
        .collect()
}

use dynsym_core::identification::{Sample, identify};
use dynsym_core::regressor::{NumericRegressor, base_parameters};

/// Identification end to end: torques of an exciting trajectory, with noise, give back the
/// description's base parameters within the noise (each within 5 of its standard deviations),
/// and without noise to rounding.
#[test]
fn least_squares_recovers_the_base_parameters() {
    for name in [
        "ur5.urdf",
        "puma560.yaml",
        "panda.yaml",
        "puma560_drives.yaml",
    ] {
        let robot = dynsym_core::robot::load(&dynsym_tests::robots_dir().join(name)).unwrap();
        let base = base_parameters(&robot, 100);
        let y = NumericRegressor::regrouped(&robot);
        let truth = base.values(&Regressor::new(&robot, Mode::Numeric).pi);
        let exact = identify(&y, &base, &fourier_samples(&robot, 300, 0.0, 11)).unwrap();
        let scale = truth.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (k, (e, t)) in exact.values.iter().zip(&truth).enumerate() {
            assert!(
                (e - t).abs() <= 1e-7 * scale,
                "{name} b{}: {e} vs {t}",
                k + 1
            );
        }
        let noisy = identify(&y, &base, &fourier_samples(&robot, 300, 0.05, 12)).unwrap();
        assert!(noisy.condition.is_finite() && noisy.condition > 1.0);
        assert!(
            (noisy.residual_rms - 0.05).abs() < 0.01,
            "{name}: rms {}",
            noisy.residual_rms
        );
        for (k, ((e, s), t)) in noisy
            .values
            .iter()
            .zip(&noisy.std_dev)
            .zip(&truth)
            .enumerate()
        {
            assert!(
                (e - t).abs() <= 5.0 * s,
                "{name} b{}: {e} ± {s} vs {t}",
                k + 1
            );
        }
        println!(
            "{name}: {} base parameters, condition {:.1}, residual {:.4} N·m",
            truth.len(),
            noisy.condition,
            noisy.residual_rms
        );
    }
}

/// Coulomb friction is identified: on the PUMA 560 with its drives, each joint's `fc` is a base
/// parameter of its own, recovered from noisy torques within the noise (5 standard deviations,
/// and within 2 % of its value); a rigid-body model fitted to the same torques leaves a
/// residual many times the noise.
#[test]
fn coulomb_friction_is_recovered() {
    let robot = dynsym_tests::load("puma560_drives");
    let base = base_parameters(&robot, 100);
    let y = NumericRegressor::regrouped(&robot);
    let truth = base.values(&Regressor::new(&robot, Mode::Numeric).pi);
    let samples = fourier_samples(&robot, 400, 0.05, 21);
    let est = identify(&y, &base, &samples).unwrap();
    let mut found = 0;
    for (k, name) in base.text.iter().enumerate() {
        if !name.starts_with("fc") {
            continue;
        }
        found += 1;
        assert!(base.combos[k].len() == 1, "{name} stands alone");
        let (e, s, t) = (est.values[k], est.std_dev[k], truth[k]);
        let name = name.as_str();
        assert!((e - t).abs() <= 5.0 * s, "{name}: {e} ± {s} vs {t}");
        assert!((e - t).abs() <= 0.02 * t, "{name}: {e} vs {t}");
        println!("{name}: {e:.4} ± {s:.4} (description {t})");
    }
    assert_eq!(found, 6);
    // Blind: the rigid-body model cannot explain the friction.
    let rigid = dynsym_tests::load("puma560");
    let rigid_base = base_parameters(&rigid, 100);
    let fit = identify(&NumericRegressor::regrouped(&rigid), &rigid_base, &samples).unwrap();
    assert!(
        fit.residual_rms > 20.0 * 0.05,
        "rigid residual {}",
        fit.residual_rms
    );
}

#[test]
fn too_few_or_unexciting_samples_are_refused() {
    let robot = dynsym_tests::load("planar_rr");
    let base = base_parameters(&robot, 50);
    let y = NumericRegressor::regrouped(&robot);
    let few = fourier_samples(&robot, 2, 0.0, 3);
    let e = identify(&y, &base, &few).unwrap_err().to_string();
    assert!(e.contains("give at least 4 samples"), "{e}");
    // The arm at rest: only gravity's parameters are excited.
    let still: Vec<Sample> = (0..20)
        .map(|_| Sample {
            q: vec![0.3, 0.2],
            qd: vec![0.0; 2],
            qdd: vec![0.0; 2],
            tau: vec![1.0, 1.0],
        })
        .collect();
    let e = identify(&y, &base, &still).unwrap_err().to_string();
    assert!(e.contains("do not excite every base parameter"), "{e}");
}

/// Whether `a` is within `tol` of `b`, relative.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs()
}

/// The least squares accumulate as the samples stream: the accumulator holds the same numbers
/// after 10 samples as after 3,000 (memory independent of the count), and its estimate, standard
/// deviations, condition number and residual are those of the SVD of the whole stacked base
/// regressor.
#[test]
fn streamed_least_squares_hold_a_fixed_size_and_match_the_stacked_svd() {
    use dynsym_core::identification::LeastSquares;
    let robot = dynsym_tests::load("puma560_drives");
    let base = base_parameters(&robot, 100);
    let y = NumericRegressor::regrouped(&robot);
    let samples = fourier_samples(&robot, 3000, 0.05, 5);
    let mut ls = LeastSquares::new(&base, y.dof);
    let mut held = Vec::new();
    for (k, s) in samples.iter().enumerate() {
        ls.add(&y, s, k + 1).unwrap();
        if k + 1 == 10 || k + 1 == samples.len() {
            held.push(ls.held());
        }
    }
    assert_eq!(held[0], held[1], "held numbers grow with the samples");
    let b = base.len();
    assert!(held[0] < 10 * (b + 1) * (b + 1), "{} numbers", held[0]);
    let est = ls.finish().unwrap();
    // The stacked regressor, solved whole.
    let n = y.dof;
    let rows = samples.len() * n;
    let mut w = nalgebra::DMatrix::<f64>::zeros(rows, b);
    let mut t = nalgebra::DVector::<f64>::zeros(rows);
    for (s, sample) in samples.iter().enumerate() {
        let full = y.at(&sample.q, &sample.qd, &sample.qdd);
        for i in 0..n {
            for (k, col) in base.kept.iter().enumerate() {
                w[(s * n + i, k)] = full[i * y.parameters + col];
            }
            t[s * n + i] = sample.tau[i];
        }
    }
    let svd = w.clone().svd(true, true);
    let x = svd.solve(&t, 0.0).unwrap();
    let sv = &svd.singular_values;
    let condition = sv.max() / sv.min();
    let r = &t - &w * &x;
    let rms = (r.norm_squared() / rows as f64).sqrt();
    let var = r.norm_squared() / (rows - b) as f64;
    let v_t = svd.v_t.as_ref().unwrap();
    for k in 0..b {
        let sd = (var * (0..b).map(|j| (v_t[(j, k)] / sv[j]).powi(2)).sum::<f64>()).sqrt();
        assert!(
            (est.values[k] - x[k]).abs() <= 1e-9 * x[k].abs().max(sd),
            "b{}: {} vs {}",
            k + 1,
            est.values[k],
            x[k]
        );
        assert!(close(est.std_dev[k], sd, 1e-8), "sd b{}", k + 1);
    }
    assert!(close(est.condition, condition, 1e-8));
    assert!(close(est.residual_rms, rms, 1e-9));
    assert_eq!(est.samples, samples.len());
    assert_eq!(est.outlier, None);
}

/// Samples beyond the bounds that keep the least squares finite (a torque of 1e300, a velocity
/// of 1e155) are refused, naming the sample and the column; an outlier that ruins the fit is
/// named rather than reported as a trajectory that does not excite.
#[test]
fn out_of_range_and_outlier_samples_are_named() {
    use dynsym_core::identification::IdentifyError;
    let robot = dynsym_tests::load("planar_rr");
    let base = base_parameters(&robot, 50);
    let y = NumericRegressor::regrouped(&robot);
    let good = fourier_samples(&robot, 40, 0.0, 3);
    let mut bad = good.clone();
    bad[6].tau[1] = 1e300;
    let e = identify(&y, &base, &bad).unwrap_err();
    assert_eq!(e.line(), Some(7));
    let text = e.to_string();
    assert!(text.starts_with("`tau2` = 1e300 is beyond ±1e12"), "{text}");
    let mut bad = good.clone();
    bad[3].qd[0] = -1e155;
    let e = identify(&y, &base, &bad).unwrap_err();
    assert!(
        matches!(&e, IdentifyError::OutOfRange { line: 4, column, .. } if column == "qd1"),
        "{e}"
    );
    let mut bad = good.clone();
    bad[11].qd[1] = 1e9;
    let e = identify(&y, &base, &bad).unwrap_err();
    assert_eq!(e.line(), Some(12), "{e}");
    assert!(e.to_string().starts_with("`qd2` = 1e9 is "), "{e}");
    assert!(e.to_string().contains("an outlier"), "{e}");
}

/// `robot` with standard parameters `pi`, written as YAML and read back by the loader, which
/// checks every link's mass and inertia (positive semi-definite, triangle inequalities).
fn written(robot: &Robot, pi: &[f64]) -> (Robot, String) {
    use dynsym_core::robot::yaml_write::{Comments, to_yaml};
    let identified = dynsym_core::regressor::with_standard(robot, pi).unwrap();
    let comments = Comments {
        header: Vec::new(),
        links: Vec::new(),
    };
    let text = to_yaml(&identified, &comments);
    let back = dynsym_core::robot::yaml::parse(&text, "written.yaml").unwrap();
    (back, text)
}

/// The write-back of `identify --write`: the standard parameters reproduce the estimated base
/// parameters to 1e-9, every written link is physically consistent (the loader's checks, with
/// no `check_triangle_inequality: false`), including where the description's own links are not
/// (the PUMA 560's links 1 and 3) and a link 1.5 times heavier; the parameters that enter no
/// base parameter keep the description's values where the link stays consistent; and estimates
/// no consistent body has are refused, naming the base parameter.
#[test]
fn the_write_back_is_the_closest_consistent_description() {
    use dynsym_core::identification::consistent_standard;
    use dynsym_core::regressor::standard_numbers;
    let check = |robot: &Robot, truth: &Robot| {
        let base = base_parameters(robot, 100);
        let beta = base.values(&standard_numbers(truth));
        let pi = consistent_standard(&base, &beta, &standard_numbers(robot)).unwrap();
        let got = base.values(&pi);
        let scale = beta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (k, (g, w)) in got.iter().zip(&beta).enumerate() {
            assert!(
                (g - w).abs() <= 1e-9 * w.abs().max(1e-3 * scale),
                "{} b{}: {g} vs {w}",
                robot.name,
                k + 1
            );
        }
        let (back, text) = written(robot, &pi);
        assert!(!text.contains("check_triangle_inequality"), "{text}");
        (base, pi, back)
    };
    // Heavier links: every link 1.5 times heavier, and the UR5's wrist with a payload.
    for name in ["ur5", "puma560", "puma560_drives"] {
        let robot = dynsym_tests::load(name);
        let text = std::fs::read_to_string(dynsym_tests::robots_dir().join(format!("{name}.yaml")))
            .unwrap();
        let heavier = text.replace("mass: ", "mass: 1.5 * ");
        let truth = dynsym_core::robot::yaml::parse(&heavier, "heavier.yaml").unwrap();
        check(&robot, &truth);
    }
    // The planar arm (link 2 not a thin rod, so its inertia has room) with link 2 5 % heavier:
    // the parameters that enter no base parameter keep the description's values.
    let planar = std::fs::read_to_string(dynsym_tests::robots_dir().join("planar_rr.yaml"))
        .unwrap()
        .replace(
            "inertia: { iyy: Izz2, izz: Izz2 }",
            "inertia: { ixx: 0.05, iyy: Izz2, izz: Izz2 }",
        );
    let robot = dynsym_core::robot::yaml::parse(&planar, "planar.yaml").unwrap();
    let truth =
        dynsym_core::robot::yaml::parse(&planar.replace("m2: 1.0", "m2: 1.05"), "truth.yaml")
            .unwrap();
    let (base, pi, back) = check(&robot, &truth);
    let prior = standard_numbers(&robot);
    assert!(base.absent.contains(&16), "iyy2 enters no base parameter");
    assert_ne!(pi[10], prior[10], "m2 moves");
    let values = back.parameter_values();
    let link = &back.links[1];
    let number = |q: &dynsym_core::robot::Quantity| q.eval(&values);
    assert!(
        (number(&link.inertia.iyy) - 0.1).abs() <= 1e-12,
        "{:?}",
        link.inertia
    );
    assert!(
        (number(&link.inertia.ixx) - 0.05).abs() <= 1e-12,
        "{:?}",
        link.inertia
    );
    assert!(number(&link.com[2]).abs() <= 1e-12);
    // No consistent body: link 2's inertia about its joint axis (b6) negative.
    let mut beta = base.values(&prior);
    let k = base.text.iter().position(|t| t.contains("izz2")).unwrap();
    beta[k] = -0.1;
    let e = consistent_standard(&base, &beta, &prior).unwrap_err();
    assert_eq!(e.base, k, "{e}");
    assert!(
        e.to_string().starts_with(&format!(
            "no physically consistent body reproduces base parameter b{}",
            k + 1
        )),
        "{e}"
    );
}

/// The regrouped model (the inverse dynamics over the base parameters alone) is cheaper than
/// the standard one, both as plain symbols and with the parameter products prepared.
#[test]
fn the_regrouped_model_costs_less() {
    for name in ["puma560.yaml", "panda.yaml", "ur5.urdf"] {
        let robot = dynsym_core::robot::load(&dynsym_tests::robots_dir().join(name)).unwrap();
        let base = base_parameters(&robot, 100);
        let c = dynsym_core::codegen::model_counts(&robot, &base);
        println!(
            "{name}: standard {} ({} prepared), base {} ({} prepared)",
            c.standard_raw, c.standard_prepared, c.base_raw, c.base_prepared
        );
        assert!(
            c.base_raw.arithmetic() < c.standard_raw.arithmetic(),
            "{name}"
        );
        assert!(
            c.base_prepared.arithmetic() < c.standard_prepared.arithmetic(),
            "{name}"
        );
        assert!(
            c.standard_prepared.arithmetic() <= c.standard_raw.arithmetic(),
            "{name}"
        );
    }
}

/// `MATH.md`'s base parameters of the planar RR, at random parameter values: b1 = m1 ac1 +
/// m2 a1, b3 = θ1, b4 = m2 ac2, b6 = θ3 (b2 = b5 = 0), the coefficients exact in the geometry.
#[test]
fn the_planar_rr_base_parameters_are_the_textbook_combinations() {
    let mut rng = Rng::new(0x7ab);
    for _ in 0..5 {
        let mut robot = dynsym_tests::load("planar_rr");
        for p in &mut robot.parameters {
            if p.name != "g" {
                p.value *= rng.uniform(0.5, 2.0);
            }
        }
        let v = |name: &str| {
            robot
                .parameters
                .iter()
                .find(|p| p.name == name)
                .unwrap()
                .value
        };
        let (m1, m2, a1, _a2, ac1, ac2, i1, i2) = (
            v("m1"),
            v("m2"),
            v("a1"),
            v("a2"),
            v("ac1"),
            v("ac2"),
            v("Izz1"),
            v("Izz2"),
        );
        let base = base_parameters(&robot, 60);
        // Exact over the standard parameters (about the link frames at the links' ends).
        assert_eq!(
            base.text,
            [
                "a1·m1 + mx1 + a1·m2",
                "my1",
                "a1^2·m1 + 2·a1·mx1 + izz1 + a1^2·m2",
                "a2·m2 + mx2",
                "my2",
                "a2^2·m2 + 2·a2·mx2 + izz2"
            ]
        );
        assert!(base.exact);
        let b = base.values(&Regressor::new(&robot, Mode::Numeric).pi);
        let b1 = m1 * ac1 + m2 * a1;
        let b4 = m2 * ac2;
        let theta1 = i1 + m1 * ac1 * ac1 + m2 * a1 * a1;
        let theta3 = i2 + m2 * ac2 * ac2;
        // The lecture's combinations.
        let want = [b1, 0.0, theta1, b4, 0.0, theta3];
        for (k, (got, want)) in b.iter().zip(want).enumerate() {
            assert!(
                (got - want).abs() <= 1e-9 * (1.0 + want.abs()),
                "b{}: {got} vs {want}",
                k + 1
            );
        }
    }
}

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/puma560.yaml",
    numeric,
    functions = "base_regressor, base_parameters, base_inverse_dynamics"
)]
struct PumaBase;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/puma560_drives.yaml",
    functions = "base_regressor, base_parameters, base_inverse_dynamics"
)]
struct PumaDrivesBase;

/// The derive's `base_regressor` (`6 × 36`) times its `base_parameters` is the Newton–Euler's
/// torque.
#[test]
fn the_derived_base_regressor_reproduces_the_inverse_dynamics() {
    let robot = dynsym_tests::load("puma560");
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let p = PumaBaseParams::default();
    let beta = PumaBase::base_parameters(&p);
    assert_eq!(beta.len(), 36);
    let mut rng = Rng::new(0xba5);
    for _ in 0..20 {
        let q: [f64; 6] = rng.vector(6, 3.0).try_into().unwrap();
        let qd: [f64; 6] = rng.vector(6, 2.0).try_into().unwrap();
        let qdd: [f64; 6] = rng.vector(6, 3.0).try_into().unwrap();
        let y = PumaBase::base_regressor(&q, &qd, &qdd, &p);
        let tau: Vec<f64> = y
            .iter()
            .map(|r| r.iter().zip(&beta).map(|(a, b)| a * b).sum())
            .collect();
        let e = rel_err(&tau, &rnea.torques(&q, &qd, &qdd));
        assert!(e <= 1e-9, "Y_b β off tau by {e:e}");
    }
}

/// The regrouped model `base_inverse_dynamics(q, qd, qdd, β)`: at the description's base
/// parameters the Newton–Euler's torques; at any other `β` (estimates) `Y_b β`, linear in `β`;
/// with the drives' friction too.
#[test]
fn the_regrouped_model_is_the_base_regressor_times_beta() {
    let mut rng = Rng::new(0xbe7a);
    let robot = dynsym_tests::load("puma560");
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let drives = dynsym_tests::load("puma560_drives");
    let rnea_drives = Rnea::new(&drives, &drives.parameter_values());
    let p = PumaBaseParams::default();
    let pd = PumaDrivesBaseParams::default();
    let beta = PumaBase::base_parameters(&p);
    let beta_d = PumaDrivesBase::base_parameters(&pd);
    assert_eq!(beta_d.len(), 52);
    for _ in 0..20 {
        let q: [f64; 6] = rng.vector(6, 3.0).try_into().unwrap();
        let qd: [f64; 6] = rng.vector(6, 2.0).try_into().unwrap();
        let qdd: [f64; 6] = rng.vector(6, 3.0).try_into().unwrap();
        let tau = PumaBase::base_inverse_dynamics(&q, &qd, &qdd, &beta, &p);
        assert!(rel_err(&tau, &rnea.torques(&q, &qd, &qdd)) <= 1e-9);
        let tau = PumaDrivesBase::base_inverse_dynamics(&q, &qd, &qdd, &beta_d, &pd);
        assert!(rel_err(&tau, &rnea_drives.torques(&q, &qd, &qdd)) <= 1e-9);
        let other: [f64; 36] =
            std::array::from_fn(|k| beta[k] * (1.0 + 0.3 * rng.uniform(-1.0, 1.0)));
        let y = PumaBase::base_regressor(&q, &qd, &qdd, &p);
        let want: Vec<f64> = y
            .iter()
            .map(|r| r.iter().zip(&other).map(|(a, b)| a * b).sum())
            .collect();
        let got = PumaBase::base_inverse_dynamics(&q, &qd, &qdd, &other, &p);
        assert!(rel_err(&got, &want) <= 1e-9, "{got:?} vs {want:?}");
        assert!(rel_err(&got, &rnea.torques(&q, &qd, &qdd)) > 1e-6, "blind");
    }
}

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/planar_rr.yaml",
    functions = "inverse_dynamics, base_regressor, base_parameters"
)]
struct PlanarBase;

/// The generated `base_parameters` of a description with parameters is exact in them: after
/// changing the link lengths and masses at run time (`Params::update`), it still gives the
/// lecture's combinations, and `base_regressor · base_parameters` the inverse dynamics.
#[test]
fn generated_base_parameters_follow_the_parameters() {
    let mut rng = Rng::new(0x51);
    for _ in 0..5 {
        let mut p = PlanarBaseParams::default();
        let f: Vec<f64> = (0..8).map(|_| rng.uniform(0.5, 2.0)).collect();
        p.update(|v| {
            v.m1 *= f[0];
            v.m2 *= f[1];
            v.a1 *= f[2];
            v.a2 *= f[3];
            v.ac1 *= f[4];
            v.ac2 *= f[5];
            v.Izz1 *= f[6];
            v.Izz2 *= f[7];
        });
        let v = *p.values();
        let b = PlanarBase::base_parameters(&p);
        let want = [
            v.m1 * v.ac1 + v.m2 * v.a1,
            0.0,
            v.Izz1 + v.m1 * v.ac1 * v.ac1 + v.m2 * v.a1 * v.a1,
            v.m2 * v.ac2,
            0.0,
            v.Izz2 + v.m2 * v.ac2 * v.ac2,
        ];
        for k in 0..6 {
            assert!(
                (b[k] - want[k]).abs() <= 1e-12 * (1.0 + want[k].abs()),
                "b{}: {} vs {}",
                k + 1,
                b[k],
                want[k]
            );
        }
        let (q, qd, qdd) = (rng.vector(2, 3.0), rng.vector(2, 2.0), rng.vector(2, 3.0));
        let (q, qd, qdd): ([f64; 2], [f64; 2], [f64; 2]) = (
            q.try_into().unwrap(),
            qd.try_into().unwrap(),
            qdd.try_into().unwrap(),
        );
        let y = PlanarBase::base_regressor(&q, &qd, &qdd, &p);
        let tau: Vec<f64> = y
            .iter()
            .map(|row| row.iter().zip(&b).map(|(a, c)| a * c).sum())
            .collect();
        let want = PlanarBase::inverse_dynamics(&q, &qd, &qdd, &p);
        assert!(rel_err(&tau, &want) <= 1e-9, "{tau:?} vs {want:?}");
    }
}
