//! A standalone crate of one robot's generated functions: `Cargo.toml`, `src/lib.rs`, a README
//! and `tests/reference.rs`, which compares every function with values recorded at generation
//! time from the numeric Newton–Euler ([`crate::rnea`]). The crate depends on nothing (with `--libm` it is `#![no_std]`, and depends on `libm` only where its code calls it: `--trig std`).

#[cfg(feature = "pretty")]
use super::rust::{self, module_tokens_with};
#[cfg(feature = "pretty")]
use super::{Functions, OpCounts};
#[cfg(feature = "pretty")]
use crate::expr::Pool;
#[cfg(feature = "pretty")]
use crate::rnea::Rnea;
use crate::robot::Robot;
#[cfg(feature = "pretty")]
use std::fmt::Write as _;
#[cfg(feature = "pretty")]
use std::path::PathBuf;

/// How many recorded states the crate's tests check.
pub const RECORDED_STATES: usize = 8;

/// The longest package name written (crates.io's limit).
pub const MAX_PACKAGE_NAME: usize = 64;

/// The crate's package name, derived from the robot's name by one rule: ASCII letters and digits
/// kept (lowercase), every run of other characters one `-`, none at either end; `robot-` in
/// front unless it then starts with a letter; cut to [`MAX_PACKAGE_NAME`] with `-dynamics`. The result is always a valid Cargo
/// package name, and with `-` as `_` a valid library name.
pub fn package_name(robot: &str) -> String {
    const SUFFIX: &str = "-dynamics";
    let mut name: String = robot
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    while let Some(i) = name.find("--") {
        name.remove(i);
    }
    let mut name = name.trim_matches('-').to_owned();
    if !name.starts_with(|c: char| c.is_ascii_alphabetic()) {
        name.insert_str(0, if name.is_empty() { "robot" } else { "robot-" });
    }
    // ASCII only, so any byte index is a character boundary.
    name.truncate(MAX_PACKAGE_NAME - SUFFIX.len());
    format!("{}{SUFFIX}", name.trim_end_matches('-'))
}

/// `text` as a TOML basic string, quotes included: `"` and `\\` escaped, control characters as
/// `\\uXXXX` (newlines too, so the value stays on its line).
#[cfg(feature = "pretty")]
pub(crate) fn toml_string(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// One recorded state.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Positions, in `[−π, π)`.
    pub q: Vec<f64>,
    /// Velocities, in `[−2, 2)`.
    pub qd: Vec<f64>,
    /// Accelerations, in `[−3, 3)`.
    pub qdd: Vec<f64>,
}

/// The [`RECORDED_STATES`] states of an `n`-joint robot that the crate's tests check (and at
/// which `super::check_mass_matrix` checks `D`): deterministic, from SplitMix64.
pub fn states(n: usize) -> Vec<State> {
    let mut seed = 0x5eed_0000 + n as u64;
    (0..RECORDED_STATES)
        .map(|_| {
            let q = (0..n)
                .map(|_| std::f64::consts::PI * next(&mut seed))
                .collect();
            let qd = (0..n).map(|_| 2.0 * next(&mut seed)).collect();
            let qdd = (0..n).map(|_| 3.0 * next(&mut seed)).collect();
            State { q, qd, qdd }
        })
        .collect()
}

/// The files of the crate, as `(relative path, contents)`. `source` is Markdown (where the
/// description came from, for example a code span of its file name).
#[cfg(feature = "pretty")]
pub fn files(
    pool: &Pool,
    functions: &Functions,
    robot: &Robot,
    source: &str,
) -> Result<Vec<(PathBuf, String)>, super::Error> {
    files_with(pool, functions, robot, source, rust::Math::Std)
}

/// [`files`], with `sin` and `cos` from `math`: with [`rust::Math::Libm`] the library is
/// `#![no_std]` (the tests still use std), and depends on `libm` where its code calls it (one
/// call per angle, [`rust::Trig::Platform`]; the batched kernel is plain arithmetic).
#[cfg(feature = "pretty")]
pub fn files_with(
    pool: &Pool,
    functions: &Functions,
    robot: &Robot,
    source: &str,
    emit: impl Into<rust::Emit>,
) -> Result<Vec<(PathBuf, String)>, super::Error> {
    let emit = emit.into();
    let math = emit.math;
    let package = package_name(&functions.robot);
    let lib_name = package.replace('-', "_");
    let options = rust::Options {
        source: Some(source.to_owned()),
    };
    let doc = rust::header(functions, &options);
    let finite = rust::finiteness_doc(functions, emit.trig);
    let items = module_tokens_with(pool, functions, emit)?;
    let no_std = (math == rust::Math::Libm).then(|| quote::quote!(#![no_std]));
    let lib = rust::format_tokens(quote::quote! {
        #![doc = #doc]
        #( #![doc = #finite] )*
        #![forbid(unsafe_code)]
        #no_std
        #items
    });
    // `--libm` with the batched trigonometry calls nothing of libm: no dependency then.
    let uses_libm = math == rust::Math::Libm && lib.contains("::libm::");
    let dependencies = if uses_libm { "libm = \"0.2\"\n" } else { "" };
    let description = toml_string(&format!(
        "{} of {}, generated by dynsym",
        functions.title(),
        functions.robot
    ));
    let cargo = format!(
        "[package]\nname = \"{package}\"\nversion = \"0.1.0\"\nedition = \"2021\"\ndescription = {description}\npublish = false\n\n[dependencies]\n{dependencies}\n[profile.dev]\ndebug = \"line-tables-only\"\n\n# A crate of its own, even inside another workspace.\n[workspace]\n"
    );
    let source = rust::one_line(source);
    // The usage example calls the first function, with zeros for every argument.
    let example = functions.functions.first().map_or(String::new(), |f| {
        let args: String = f
            .args
            .iter()
            .map(|a| format!("&{}, ", format!("{a:?}").to_lowercase()))
            .collect();
        let lets: String = f
            .args
            .iter()
            .map(|a| {
                format!(
                    "let {} = [0.0; {lib_name}::DOF];\n",
                    format!("{a:?}").to_lowercase()
                )
            })
            .collect();
        format!(
            "```rust\nlet p = {lib_name}::Params::default();\n{lets}let value = {lib_name}::{}({args}&p);\n```\n\n",
            f.name
        )
    });
    let mut readme = format!(
        "# {package}\n\nThe equations of motion `tau = D(q) qdd + C(q, qd) qd + g(q)` of {} ({} joints), generated by dynsym from {source}: flattened, branch-free, allocation-free functions{deps}.\n\n{example}| function | statements | mul | add | div | trig |\n| --- | --- | --- | --- | --- | --- |\n",
        rust::md_code(&functions.robot),
        functions.dof,
        deps = if uses_libm {
            ", `#![no_std]`, depending only on `libm`"
        } else if math == rust::Math::Libm {
            ", `#![no_std]`, with no dependencies"
        } else {
            " with no dependencies"
        }
    );
    let mut total = OpCounts::default();
    for p in functions.programs(pool) {
        let c = p.counts();
        total += c;
        let _ = writeln!(
            readme,
            "| `{}` | {} | {} | {} | {} | {} |",
            p.name,
            p.stmts.len(),
            c.mul,
            c.add,
            c.div,
            c.trig
        );
    }
    for line in &finite {
        let line = line.strip_prefix(' ').unwrap_or(line);
        let line = line
            .strip_prefix('#')
            .map_or(line.to_owned(), |h| format!("##{h}"));
        let _ = writeln!(readme, "{line}");
    }
    let _ = writeln!(
        readme,
        "\n`cargo test` compares every function with values recorded at generation time from dynsym's numeric recursive Newton–Euler ({RECORDED_STATES} states, relative error ≤ 1e-9 of the state's largest torque; `forward_dynamics` within a bound that grows with `D`'s condition number).\n\nGenerated code: do not edit; regenerate with `dynsym crate`."
    );
    let tests = reference_tests(functions, robot, &lib_name)?;
    Ok(vec![
        (PathBuf::from("Cargo.toml"), cargo),
        (PathBuf::from("README.md"), readme),
        (PathBuf::from("src/lib.rs"), lib),
        (PathBuf::from("tests/reference.rs"), tests),
    ])
}

/// The statement of `tests/reference.rs` that checks one generated function at recorded case `c`
/// ([`super::catalogue::Spec::recorded_check`]), or `None` for a name the catalogue does not have.
#[cfg(feature = "pretty")]
fn recorded_check(name: &str) -> Option<&'static str> {
    super::catalogue::spec(name).map(|s| s.recorded_check)
}

/// The standard parameters of `robot` at its parameters' defaults, from the description's
/// fields alone: per link `m, m c, I_c + m (|c|² 1 − c cᵀ)` in `regressor`'s order.
#[cfg(feature = "pretty")]
pub fn standard_parameters(robot: &Robot) -> Vec<f64> {
    let mut out = Vec::with_capacity(10 * robot.dof());
    for link in &robot.links {
        let m = robot.value(&link.mass);
        let c = link.com.each_ref().map(|x| robot.value(x));
        let i = &link.inertia;
        let ic = [
            [
                robot.value(&i.ixx),
                robot.value(&i.ixy),
                robot.value(&i.ixz),
            ],
            [
                robot.value(&i.ixy),
                robot.value(&i.iyy),
                robot.value(&i.iyz),
            ],
            [
                robot.value(&i.ixz),
                robot.value(&i.iyz),
                robot.value(&i.izz),
            ],
        ];
        let cc: f64 = c.iter().map(|x| x * x).sum();
        let k = |a: usize, b: usize| ic[a][b] + m * (if a == b { cc } else { 0.0 } - c[a] * c[b]);
        out.extend([
            m,
            m * c[0],
            m * c[1],
            m * c[2],
            k(0, 0),
            k(0, 1),
            k(1, 1),
            k(0, 2),
            k(1, 2),
            k(2, 2),
        ]);
    }
    // Then the joint terms the description gives, joint by joint.
    for link in &robot.links {
        for x in link.joint.dynamics.fields().into_iter().flatten() {
            out.push(robot.value(x));
        }
    }
    out
}

/// The derivatives a crate records (see the `derivatives` of its `Case`): ∂tau/∂q and ∂tau/∂qd
/// of the Newton–Euler at `qdd`, ∂qdd/∂q and ∂qdd/∂qd of its forward dynamics (an LU solve of
/// its `D`) at `tau`, by fourth-order central differences with step 1e-3, and `D⁻¹`.
#[cfg(feature = "pretty")]
fn recorded_derivatives(rnea: &Rnea, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) -> Vec<f64> {
    let n = q.len();
    let forward = |q: &[f64], qd: &[f64]| -> Vec<f64> {
        rnea.forward_dynamics(q, qd, tau)
            .unwrap_or_else(|| vec![f64::NAN; n])
    };
    let jacobian = |f: &dyn Fn(&[f64]) -> Vec<f64>, x: &[f64]| crate::rnea::differences(f, x, 1e-3);
    let mut out = jacobian(&|x| rnea.torques(x, qd, qdd), q);
    out.extend(jacobian(&|x| rnea.torques(q, x, qdd), qd));
    out.extend(jacobian(&|x| forward(x, qd), q));
    out.extend(jacobian(&|x| forward(q, x), qd));
    let d = rnea.mass_matrix(q);
    let dm = nalgebra::DMatrix::from_fn(n, n, |i, j| d[i][j]);
    match dm.try_inverse() {
        Some(inv) => out.extend(inv.transpose().iter().copied()),
        None => out.extend(vec![f64::NAN; n * n]),
    }
    out
}

/// SplitMix64, for reproducible recorded states.
fn next(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

#[cfg(feature = "pretty")]
fn array(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", parts.join(", "))
}

/// The ∞-norm of a vector.
#[cfg(feature = "pretty")]
fn norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The ∞-norm of a matrix (largest row sum).
#[cfg(feature = "pretty")]
fn matrix_norm(m: &[Vec<f64>]) -> f64 {
    m.iter()
        .map(|r| r.iter().map(|x| x.abs()).sum())
        .fold(0.0, f64::max)
}

/// The relative accuracy assumed of every generated function when bounding the error of
/// `forward_dynamics` (about 4500 ulps; the bundled robots measure below 1e-14).
#[cfg(feature = "pretty")]
const FUNCTION_ACCURACY: f64 = 1e-12;

/// The tolerance of `forward_dynamics` at one state: `x = D⁻¹ r` with `r = tau − C qd − g`
/// computed to [`FUNCTION_ACCURACY`] of `‖tau‖ + ‖C qd + g‖` and `D` to that of `‖D‖` has
/// `‖Δx‖/‖x‖ ≤ ε cond(D) (1 + (‖tau‖ + ‖C qd + g‖) / (‖D‖ ‖x‖))`, ∞-norms; at least 1e-9.
#[cfg(feature = "pretty")]
fn forward_tolerance(d: &[Vec<f64>], tau: &[f64], bias: &[f64], qdd: &[f64]) -> f64 {
    let n = d.len();
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| d[i][j]);
    let inverse_norm = m.cholesky().map_or(f64::INFINITY, |c| {
        let inv = c.inverse();
        (0..n)
            .map(|i| (0..n).map(|j| inv[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max)
    });
    let cond = matrix_norm(d) * inverse_norm;
    let amplification = 1.0 + (norm(tau) + norm(bias)) / (matrix_norm(d) * norm(qdd));
    (FUNCTION_ACCURACY * cond * amplification).max(1e-9)
}

/// The largest residual of the base parameters' fit, relative to the torques: the fit is exact
/// in exact arithmetic, so more means the base regressor cannot produce the torques.
#[cfg(feature = "pretty")]
const FIT_ACCURACY: f64 = 1e-9;

/// The base parameters `β` that fit the numeric Newton–Euler's torques: the least-squares
/// solution of `Y_b(s) β = tau(s)` stacked over random states `s`, with `Y_b` the regressor's
/// columns the base parameters kept ([`crate::regressor::NumericRegressor::regrouped`]). They
/// are the regrouping's values exactly when the regrouping is right; the fit's residual is
/// refused above [`FIT_ACCURACY`] of the torques.
#[cfg(feature = "pretty")]
fn fitted_base_parameters(
    robot: &Robot,
    base: &crate::regressor::BaseParameters,
    rnea: &Rnea,
) -> Result<Vec<f64>, super::Error> {
    let y = crate::regressor::NumericRegressor::regrouped(robot);
    let (n, p, b) = (y.dof, y.parameters, base.kept.len());
    // Twice as many rows as unknowns, and at least the recorded states.
    let states = (2 * b).div_ceil(n.max(1)).max(RECORDED_STATES);
    let mut seed = 0xba5e_0000 + n as u64;
    let mut a = nalgebra::DMatrix::<f64>::zeros(states * n, b);
    let mut tau = nalgebra::DVector::<f64>::zeros(states * n);
    for k in 0..states {
        let q: Vec<f64> = (0..n)
            .map(|_| std::f64::consts::PI * next(&mut seed))
            .collect();
        let qd: Vec<f64> = (0..n).map(|_| 2.0 * next(&mut seed)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| 3.0 * next(&mut seed)).collect();
        let row = y.at(&q, &qd, &qdd);
        for i in 0..n {
            for (c, j) in base.kept.iter().enumerate() {
                a[(k * n + i, c)] = row[i * p + j];
            }
        }
        for (i, t) in rnea.torques(&q, &qd, &qdd).into_iter().enumerate() {
            tau[k * n + i] = t;
        }
    }
    let scale = tau.amax().max(1e-300);
    let beta = a
        .clone()
        .svd(true, true)
        .solve(&tau, 0.0)
        .unwrap_or_else(|_| nalgebra::DVector::from_element(b, f64::NAN));
    let residual = (&a * &beta - &tau).amax() / scale;
    if !residual.is_finite() || residual > FIT_ACCURACY || !beta.iter().all(|x| x.is_finite()) {
        return Err(super::Error::BaseFit { residual });
    }
    Ok(beta.iter().copied().collect())
}

/// One recorded `Case` of `tests/reference.rs`, appended to `cases`: the Newton–Euler's values
/// at `state`; fails rather than record a non-finite value (which would not compile).
#[cfg(feature = "pretty")]
fn recorded_case(
    cases: &mut String,
    functions: &Functions,
    rnea: &Rnea,
    State { q, qd, qdd }: State,
) -> Result<(), super::Error> {
    let n = functions.dof;
    let d = rnea.mass_matrix(&q);
    let rows: Vec<String> = d.iter().map(|r| array(r)).collect();
    let coriolis = rnea.coriolis_torque(&q, &qd);
    let gravity = rnea.gravity_torque(&q);
    let tau = rnea.torques(&q, &qd, &qdd);
    let friction = rnea.friction(&qd);
    let bias: Vec<f64> = (0..n)
        .map(|k| coriolis[k] + gravity[k] + friction[k])
        .collect();
    // The size of the torques at this state: errors are measured against it, so that a
    // term that is zero in closed form (gravity across a planar arm) and rounding noise
    // in the recursion compare equal.
    let torque_scale = [
        norm(&tau),
        norm(&coriolis),
        norm(&gravity),
        matrix_norm(&d) * norm(&qdd),
    ]
    .into_iter()
    .fold(0.0, f64::max);
    let forward = forward_tolerance(&d, &tau, &bias, &qdd);
    // The whole C by its definition over differences of the Newton–Euler's D (only when
    // generated: 4n² inverse dynamics per state), and P by forward kinematics, with the
    // sum of its terms' magnitudes as its scale.
    let christoffel = if functions.get("coriolis_matrix").is_some() {
        rnea.christoffel_matrix(&q, &qd)
    } else {
        vec![vec![0.0; n]; n]
    };
    let poses = rnea.link_poses(&q);
    let link_poses: Vec<f64> = poses.iter().flatten().flatten().copied().collect();
    let origin_jacobians: Vec<f64> = rnea
        .link_origin_jacobians(&q)
        .iter()
        .flatten()
        .flatten()
        .copied()
        .collect();
    let frame = &functions.frame;
    let frame_pose = frame.pose_from_link(&poses[frame.link]);
    let frame_pose: Vec<f64> = frame_pose.iter().flatten().copied().collect();
    let jacobian: Vec<f64> = rnea
        .jacobian(&q, frame.link, &frame.point)
        .into_iter()
        .flatten()
        .collect();
    let jacobian_dot_qd = rnea.jacobian_dot_qd(&q, &qd, frame.link, &frame.point);
    let derivatives = if [
        "inverse_dynamics_derivatives",
        "inverse_mass_matrix",
        "forward_dynamics_derivatives",
    ]
    .iter()
    .any(|f| functions.get(f).is_some())
    {
        recorded_derivatives(rnea, &q, &qd, &qdd, &tau)
    } else {
        vec![0.0; 5 * n * n]
    };
    let terms = rnea.potential_energy_terms(&q);
    let potential: f64 = terms.iter().sum();
    let potential_scale: f64 = terms.iter().map(|t| t.abs()).sum();
    let recorded = d
        .iter()
        .flatten()
        .chain(christoffel.iter().flatten())
        .chain(&coriolis)
        .chain(&gravity)
        .chain(&friction)
        .chain(&tau)
        .chain(&link_poses)
        .chain(&origin_jacobians)
        .chain(&frame_pose)
        .chain(&jacobian)
        .chain(&jacobian_dot_qd)
        .chain(&derivatives);
    if !recorded
        .chain([&torque_scale, &forward, &potential, &potential_scale])
        .all(|x| x.is_finite())
    {
        return Err(super::Error::NonFinite {
            function: "tests/reference.rs".into(),
        });
    }
    let _ = writeln!(
        cases,
        "    Case {{\n        q: {},\n        qd: {},\n        qdd: {},\n        mass_matrix: [{}],\n        coriolis_matrix: [{}],\n        coriolis_torque: {},\n        gravity: {},\n        friction: {},\n        tau: {},\n        torque_scale: {:?},\n        forward_tolerance: {:?},\n        potential_energy: {:?},\n        potential_scale: {:?},\n        link_poses: {},\n        link_origin_jacobians: {},\n        frame_pose: {},\n        jacobian: {},\n        jacobian_dot_qd: {},\n        derivatives: {},\n    }},",
        array(&q),
        array(&qd),
        array(&qdd),
        rows.join(", "),
        christoffel
            .iter()
            .map(|r| array(r))
            .collect::<Vec<_>>()
            .join(", "),
        array(&coriolis),
        array(&gravity),
        array(&friction),
        array(&tau),
        torque_scale,
        forward,
        potential,
        potential_scale,
        array(&link_poses),
        array(&origin_jacobians),
        array(&frame_pose),
        array(&jacobian),
        array(&jacobian_dot_qd),
        array(&derivatives),
    );
    Ok(())
}

/// `tests/reference.rs`; fails rather than write a non-finite recorded value (which would not
/// compile).
#[cfg(feature = "pretty")]
fn reference_tests(
    functions: &Functions,
    robot: &Robot,
    lib: &str,
) -> Result<String, super::Error> {
    let n = functions.dof;
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let mut cases = String::new();
    for state in states(n) {
        recorded_case(&mut cases, functions, &rnea, state)?;
    }
    let standard_values = standard_parameters(robot);
    let standard = array(&standard_values);
    let standard_len = standard_values.len();
    // The base parameters fitted to the Newton–Euler's torques, not the regrouping the
    // generated `base_parameters` was built from: the test then compares the two.
    let base_values = match &functions.base {
        Some(base) => fitted_base_parameters(robot, base, &rnea)?,
        None => Vec::new(),
    };
    let base_len = base_values.len();
    let base_values = array(&base_values);
    let checks: String = functions
        .functions
        .iter()
        .filter_map(|f| recorded_check(f.name))
        .map(|check| format!("        {check}\n"))
        .collect();
    Ok(format!(
        r#"//! The generated functions against values recorded at generation time from dynsym's numeric
//! recursive Newton–Euler.

use {lib}::*;

const N: usize = DOF;

#[allow(dead_code)] // a crate of some of the functions checks only what they use
struct Case {{
    q: [f64; N],
    qd: [f64; N],
    qdd: [f64; N],
    mass_matrix: [[f64; N]; N],
    coriolis_torque: [f64; N],
    gravity: [f64; N],
    /// The joints' friction (zeros for a rigid-body model).
    friction: [f64; N],
    tau: [f64; N],
    /// The largest torque at this state (of tau, C qd, g and D qdd).
    torque_scale: f64,
    /// The Christoffel C by finite differences of the Newton–Euler's D (good to about 1e-11).
    coriolis_matrix: [[f64; N]; N],
    /// P by forward kinematics, and the sum of its terms' magnitudes.
    potential_energy: f64,
    potential_scale: f64,
    /// The error bound of forward dynamics at this state (it grows with D's condition number).
    forward_tolerance: f64,
    /// The kinematics by the Newton–Euler's own transforms, row-major: every link's pose, every
    /// link origin's position Jacobian, and the pose, Jacobian and J̇ qd of the crate's frame.
    link_poses: [f64; 16 * N],
    link_origin_jacobians: [f64; 3 * N * N],
    frame_pose: [f64; 16],
    jacobian: [f64; 6 * N],
    jacobian_dot_qd: [f64; 6],
    /// ∂tau/∂q, ∂tau/∂qd at qdd, ∂qdd/∂q, ∂qdd/∂qd at tau, and D⁻¹, row-major one after the
    /// other, by fourth-order central differences of the Newton–Euler (step 1e-3: good to about
    /// 1e-10 of each matrix; zeros where the crate has no derivatives).
    derivatives: [f64; 5 * N * N],
}}

#[rustfmt::skip]
const CASES: [Case; {RECORDED_STATES}] = [
{cases}];

/// The description's standard parameters, per link `m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz,
/// Iyz, Izz` about the link frame's origin, from its mass, centre of mass and inertia.
#[allow(dead_code)]
#[rustfmt::skip]
const STANDARD: [f64; {standard_len}] = {standard};

/// The base parameters (where generated), fitted by least squares to the Newton–Euler's
/// torques at random states: `base_parameters` must agree with them.
#[allow(dead_code)]
#[rustfmt::skip]
const BASE: [f64; {base_len}] = {base_values};

/// `max |a − b| / max(max |b|, scale, 1e-300)`.
#[allow(dead_code)]
fn rel_err(a: &[f64], b: &[f64], scale: f64) -> f64 {{
    let scale = b.iter().fold(scale.max(1e-300), |m, x| m.max(x.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale
}}

/// `max |a_i − b_i| / (|b_i| + 1e-3 max |b|)`: every entry against its own size, down to a floor.
#[allow(dead_code)]
fn entry_err(a: &[f64], b: &[f64]) -> f64 {{
    let floor = 1e-3 * b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / (y.abs() + floor)).fold(0.0, f64::max)
}}

#[allow(dead_code)]
fn flat(m: &[[f64; N]; N]) -> Vec<f64> {{
    m.iter().flatten().copied().collect()
}}

#[allow(dead_code)]
fn mat_vec(m: &[[f64; N]; N], v: &[f64; N]) -> Vec<f64> {{
    m.iter().map(|r| r.iter().zip(v).map(|(a, b)| a * b).sum()).collect()
}}

#[allow(dead_code)]
fn add(a: &[f64; N], b: &[f64; N], c: &[f64; N]) -> Vec<f64> {{
    (0..N).map(|k| a[k] + b[k] + c[k]).collect()
}}

#[allow(dead_code)]
fn quadratic_form(m: &[[f64; N]; N], v: &[f64; N]) -> f64 {{
    (0..N).map(|a| (0..N).map(|b| v[a] * m[a][b] * v[b]).sum::<f64>()).sum()
}}

fn check(state: usize, name: &str, err: f64, tolerance: f64) {{
    assert!(err <= tolerance, "state {{state}}: {{name}} differs from the recorded value by {{err:e}} (tolerance {{tolerance:e}})");
}}

#[test]
#[allow(unused_variables)] // `s` where no function needs the torque scale
fn matches_the_recorded_newton_euler_values() {{
    let p = Params::default();
    for (i, c) in CASES.iter().enumerate() {{
        let s = c.torque_scale;
{checks}    }}
}}
"#
    ))
}

/// Relative size under which a pivot of the `LDLᵀ` factorisation of `D` counts as zero (its
/// joint's motion then adds no inertia): `e_j ≤ SINGULAR_TOLERANCE · D_jj`, with `D_jj` no
/// smaller than `1e-14 · max D_kk`.
pub(crate) const SINGULAR_TOLERANCE: f64 = 1e-9;

/// The first joint where the numeric `D` (columns of [`crate::rnea`]'s inverse dynamics, at the
/// parameters' defaults) is not positive definite at one of the
/// configurations a crate records ([`states`]), or `Ok`.
pub(crate) fn check_mass_matrix(robot: &Robot) -> Result<(), super::Error> {
    let rnea = crate::rnea::Rnea::new(robot, &robot.parameter_values());
    let n = robot.dof();
    for state in states(n) {
        // Columns of the inverse dynamics, not the CRBA: the CRBA's inertias about the base
        // origin lose digits to a body far from it (a DH offset of a kilometre).
        let d = rnea.mass_matrix(&state.q);
        if d.iter().flatten().any(|x| !x.is_finite()) {
            return Err(super::Error::NonFinite {
                function: "mass_matrix".into(),
            });
        }
        if let Some(j) = singular_pivot(&d) {
            return Err(super::Error::SingularMassMatrix {
                joint: j,
                link: robot.links[j].name.clone(),
                q: state.q,
            });
        }
    }
    Ok(())
}

/// The first `j` whose `LDLᵀ` pivot of `d` is zero by [`SINGULAR_TOLERANCE`] (or not a number).
fn singular_pivot(d: &[Vec<f64>]) -> Option<usize> {
    let n = d.len();
    let max_diag = (0..n).map(|k| d[k][k].abs()).fold(0.0, f64::max);
    let mut l = vec![vec![0.0; n]; n];
    let mut e = vec![0.0; n];
    for j in 0..n {
        e[j] = d[j][j] - (0..j).map(|k| l[j][k] * l[j][k] * e[k]).sum::<f64>();
        let scale = d[j][j].max(1e-14 * max_diag);
        if e[j].is_nan() || e[j] <= SINGULAR_TOLERANCE * scale {
            return Some(j);
        }
        for i in j + 1..n {
            l[i][j] = (d[i][j] - (0..j).map(|k| l[i][k] * l[j][k] * e[k]).sum::<f64>()) / e[j];
        }
    }
    None
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_catalogue_function_has_a_recorded_check() {
        for spec in super::super::CATALOGUE {
            let check = super::recorded_check(spec.name);
            assert!(
                check.is_some_and(|c| c.contains(&format!("{}(", spec.name))),
                "{}",
                spec.name
            );
        }
    }

    /// The recorded base parameters come from the Newton–Euler's torques: they equal the
    /// regrouping's values where that is right, and a base regressor that lacks a column is
    /// refused rather than recorded.
    #[test]
    #[cfg(feature = "pretty")]
    fn the_recorded_base_parameters_are_fitted_to_the_newton_euler() {
        for name in ["puma560_drives", "stanford", "panda"] {
            let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
            let robot = crate::robot::load(path.as_ref()).unwrap();
            let rnea = super::Rnea::new(&robot, &robot.parameter_values());
            let mut base = crate::regressor::base_parameters(&robot, 200);
            let fitted = super::fitted_base_parameters(&robot, &base, &rnea).unwrap();
            let want = base.values(&super::standard_parameters(&robot));
            let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (k, (a, b)) in fitted.iter().zip(&want).enumerate() {
                assert!((a - b).abs() <= 1e-12 * scale, "{name}: β{k} {a} ≠ {b}");
            }
            base.kept.pop();
            let err = super::fitted_base_parameters(&robot, &base, &rnea).unwrap_err();
            assert!(
                matches!(err, super::super::Error::BaseFit { residual } if residual > 1e-6),
                "{name}: {err}"
            );
        }
    }
}
