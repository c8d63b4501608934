//! The properties each target asserts of one input. A property that does not hold is an
//! `Err(message)`; a panic is caught by the harness (`harness.rs`).

use dynsym_core::codegen::{self, Arg, Functions};
use dynsym_core::expr::{Pool, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::lagrange::{self, Options};
use dynsym_core::latex;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{self, Error, JointFrame, JointKind, LoadOptions, Quantity, Robot};
use dynsym_tests::Rng;

/// Agreement of the derived expressions with the numeric Newton–Euler: relative to the size of
/// the reference (or of the terms it sums, whichever is larger).
pub(crate) const TOLERANCE: f64 = 1e-9;

/// The absolute floor of a comparison: differences this small pass whatever the scale.
pub(crate) const FLOOR: f64 = 1e-12;

/// What a case did, when every property held.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// The loader refused the input with a located error.
    Refused,
    /// The input loaded and every check on it passed.
    Loaded,
}

/// The file name every case is loaded under (errors must name it).
pub(crate) const FILE: &str = "fuzz-input";

/// Loaded robots with at most this many joints are also derived numerically and compared with
/// Newton–Euler (a 7-joint derivation costs what a thousand loads do; the pipeline target
/// covers the derivation).
pub(crate) const DERIVE_DOF: usize = 3;

/// The YAML loader: an error naming the file, or a robot that passes [`robot_invariants`] (and,
/// for some, agrees with Newton–Euler).
pub(crate) fn yaml(text: &str) -> Result<Outcome, String> {
    match robot::yaml::parse(text, FILE) {
        Err(e) => error_is_located(&e, text).map(|()| Outcome::Refused),
        Ok(r) => loaded(&r, text),
    }
}

/// The URDF loader with the default options, as [`yaml`].
pub(crate) fn urdf(text: &str) -> Result<Outcome, String> {
    match robot::urdf::parse(text, FILE, &LoadOptions::default()) {
        Err(e) => error_is_located(&e, text).map(|()| Outcome::Refused),
        Ok(r) => loaded(&r, text),
    }
}

fn loaded(robot: &Robot, text: &str) -> Result<Outcome, String> {
    robot_invariants(robot, text)?;
    let (q, qd, qdd, reference) = state(robot, text)?;
    // The composite-rigid-body mass matrix equals the Newton–Euler one.
    let rnea = Rnea::new(robot, &robot.parameter_values());
    // The CRBA sums inertias about the base origin: its rounding scales with Σ m · reach².
    agree(
        "composite-rigid-body D",
        &flat(&rnea.mass_matrix_crba(&q)),
        &flat(&reference.d),
        reference.d_scale.max(mass_reach(robot, 2)),
        reference.rel,
    )?;
    if robot.dof() <= DERIVE_DOF {
        lagrange_agrees(robot, Mode::Numeric, &reference, &q, &qd, &qdd, false)?;
    }
    Ok(Outcome::Loaded)
}

/// `(q, qd, qdd)` and Newton–Euler there.
type State = (Vec<f64>, Vec<f64>, Vec<f64>, Reference);

/// A random state of the robot (from the input's hash) and Newton–Euler there.
fn state(robot: &Robot, text: &str) -> Result<State, String> {
    let mut rng = Rng::new(hash(text));
    let n = robot.dof();
    let q = rng.vector(n, std::f64::consts::PI);
    let qd = rng.vector(n, 2.0);
    let qdd = rng.vector(n, 3.0);
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let mut reference = Reference::new(&rnea, &q, &qd, &qdd, &mut rng)?;
    reference.rel = TOLERANCE.max(16.0 * f64::EPSILON * largest_angle(robot));
    // Newton–Euler carries gravity as a base acceleration through the chain: its own rounding
    // is relative to |gravity| · mass · reach, even where the torques are small.
    reference.tau_scale = reference.tau_scale.max(gravity_moment(robot));
    Ok((q, qd, qdd, reference))
}

/// The whole pipeline on a YAML description: load, then (if it loads) derive in both modes,
/// generate code, print LaTeX and text, and check every number against Newton–Euler.
pub(crate) fn pipeline(text: &str) -> Result<Outcome, String> {
    let robot = match robot::yaml::parse(text, FILE) {
        Err(e) => return error_is_located(&e, text).map(|()| Outcome::Refused),
        Ok(r) => r,
    };
    robot_invariants(&robot, text)?;
    let (q, qd, qdd, reference) = state(&robot, text)?;
    for mode in [Mode::Numeric, Mode::Symbolic] {
        lagrange_agrees(&robot, mode, &reference, &q, &qd, &qdd, true)?;
        generated_agrees(&robot, mode, &reference, &q, &qd, &qdd)?;
    }
    Ok(Outcome::Loaded)
}

/// The field-arithmetic target is the pipeline on a small robot with one field replaced.
pub(crate) fn field(text: &str) -> Result<Outcome, String> {
    pipeline(text)
}

/// An error names the file, says something, and points inside the text.
fn error_is_located(e: &Error, text: &str) -> Result<(), String> {
    let shown = e.to_string();
    if !shown.starts_with(FILE) {
        return Err(format!("error does not name the file: {shown}"));
    }
    let d = e
        .diagnostic()
        .ok_or_else(|| format!("not a diagnostic: {shown}"))?;
    if d.message.trim().is_empty() {
        return Err(format!("empty error message: {shown:?}"));
    }
    // Line breaks as YAML and XML count them: LF, CR LF, and a lone CR.
    let lines = 1 + text.replace("\r\n", "\n").matches(['\n', '\r']).count() as u64;
    if d.line > lines {
        return Err(format!(
            "error at line {} of a {lines}-line input: {shown}",
            d.line
        ));
    }
    if d.line == 0 && d.column != 0 {
        return Err(format!("a column without a line: {shown}"));
    }
    Ok(())
}

/// What every loaded robot satisfies: joints, finite parameters and quantities, unit axes, and
/// finite Newton–Euler torques at an ordinary state.
fn robot_invariants(r: &Robot, text: &str) -> Result<(), String> {
    if r.dof() == 0 {
        return Err("a robot with no joints loaded".into());
    }
    let params = r.parameter_values();
    if let Some(p) = r.parameters.iter().find(|p| !p.value.is_finite()) {
        return Err(format!("parameter `{}` = {} loaded", p.name, p.value));
    }
    let finite = |what: &str, link: &str, q: &Quantity| -> Result<(), String> {
        let v = q.eval(&params);
        if v.is_finite() {
            Ok(())
        } else {
            Err(format!("link `{link}`: {what} evaluates to {v}"))
        }
    };
    for g in &r.gravity {
        finite("gravity", "-", g)?;
    }
    for l in &r.links {
        let name = &l.name;
        finite("mass", name, &l.mass)?;
        for c in &l.com {
            finite("com", name, c)?;
        }
        for row in l.inertia.matrix() {
            for x in row {
                finite("inertia", name, x)?;
            }
        }
        finite("offset", name, &l.joint.offset)?;
        match &l.joint.frame {
            JointFrame::Dh(dh) | JointFrame::ModifiedDh(dh) => {
                for x in [&dh.a, &dh.alpha, &dh.d, &dh.theta] {
                    finite("dh", name, x)?;
                }
            }
            JointFrame::Origin { xyz, rpy, axis } => {
                for x in xyz.iter().chain(rpy) {
                    finite("origin", name, x)?;
                }
                let a = axis.each_ref().map(|x| x.eval(&params));
                let len = a.iter().map(|x| x * x).sum::<f64>().sqrt();
                if (len - 1.0).abs() > 1e-6 || len.is_nan() {
                    return Err(format!(
                        "link `{name}`: joint axis {a:?} of length {len} loaded"
                    ));
                }
            }
        }
    }
    let n = r.dof();
    let mut rng = Rng::new(hash(text) ^ 0xa5a5);
    let rnea = Rnea::new(r, &params);
    let (q, qd, qdd) = (rng.vector(n, 3.0), rng.vector(n, 2.0), rng.vector(n, 3.0));
    all_finite("Newton–Euler tau", &rnea.torques(&q, &qd, &qdd))?;
    Ok(())
}

/// The numeric Newton–Euler at one state, and the sizes its values are compared at.
struct Reference {
    d: Vec<Vec<f64>>,
    cqd: Vec<f64>,
    g: Vec<f64>,
    tau: Vec<f64>,
    /// The largest entry of `D` at this state and at a few others.
    d_scale: f64,
    /// The largest of the terms `tau` sums (`D qdd`, `C qd`, `g`), at this state and at a few
    /// others: rounding in either computation is relative to it, not to the value here.
    tau_scale: f64,
    /// The relative tolerance: [`TOLERANCE`], or more when an angle is so large that its own
    /// rounding (an ulp of `q + offset`) exceeds it.
    rel: f64,
}

impl Reference {
    fn new(
        rnea: &Rnea,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        rng: &mut Rng,
    ) -> Result<Reference, String> {
        let d = rnea.mass_matrix(q);
        let cqd = rnea.coriolis_torque(q, qd);
        let g = rnea.gravity_torque(q);
        let tau = rnea.torques(q, qd, qdd);
        for row in &d {
            all_finite("Newton–Euler D", row)?;
        }
        all_finite("Newton–Euler C qd", &cqd)?;
        all_finite("Newton–Euler g", &g)?;
        all_finite("Newton–Euler tau", &tau)?;
        let n = q.len();
        let mut d_scale = 0.0f64;
        let mut tau_scale = 0.0f64;
        let mut states = vec![(q.to_vec(), qd.to_vec(), qdd.to_vec())];
        for _ in 0..4 {
            states.push((rng.vector(n, 3.2), rng.vector(n, 2.0), rng.vector(n, 3.0)));
        }
        for (q, qd, qdd) in &states {
            let d = rnea.mass_matrix(q);
            let dqdd: Vec<f64> = d
                .iter()
                .map(|row| row.iter().zip(qdd).map(|(a, b)| (a * b).abs()).sum())
                .collect();
            d_scale = d_scale.max(norm(&flat(&d)));
            for v in [
                dqdd,
                rnea.coriolis_torque(q, qd),
                rnea.gravity_torque(q),
                rnea.torques(q, qd, qdd),
            ] {
                tau_scale = tau_scale.max(norm(&v));
            }
        }
        Ok(Reference {
            d,
            cqd,
            g,
            tau,
            d_scale,
            tau_scale,
            rel: TOLERANCE,
        })
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn all_finite(what: &str, v: &[f64]) -> Result<(), String> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(format!("{what} is not finite: {v:?}"))
    }
}

/// `|gravity| · Σ m · reach`, reach the sum of every length of the chain and the farthest
/// centre of mass.
fn gravity_moment(r: &Robot) -> f64 {
    let v = |q: &Quantity| r.value(q).abs();
    let g = r.gravity.iter().map(|x| v(x).powi(2)).sum::<f64>().sqrt();
    g * mass_reach(r, 1)
}

/// `Σ m · reach^k` (see [`gravity_moment`]): with `k = 2`, the size of the inertias about the
/// base origin that the composite-rigid-body algorithm sums, and whose rounding it keeps.
fn mass_reach(r: &Robot, k: i32) -> f64 {
    let v = |q: &Quantity| r.value(q).abs();
    let mass: f64 = r.links.iter().map(|l| v(&l.mass)).sum();
    let mut reach = 0.0f64;
    let mut com = 0.0f64;
    for l in &r.links {
        match &l.joint.frame {
            JointFrame::Dh(dh) | JointFrame::ModifiedDh(dh) => reach += v(&dh.a) + v(&dh.d),
            JointFrame::Origin { xyz, .. } => reach += xyz.iter().map(v).sum::<f64>(),
        }
        if l.joint.kind == JointKind::Prismatic {
            reach += 3.2;
        }
        com = com.max(l.com.iter().map(v).sum());
    }
    mass * (reach + com).powi(k)
}

/// The largest constant angle of a robot (offsets, DH `theta` and `alpha`, `rpy`), in rad.
fn largest_angle(r: &Robot) -> f64 {
    let v = |q: &Quantity| r.value(q).abs();
    let mut m = std::f64::consts::PI;
    for l in &r.links {
        m = m.max(v(&l.joint.offset));
        match &l.joint.frame {
            JointFrame::Dh(dh) | JointFrame::ModifiedDh(dh) => {
                m = m.max(v(&dh.theta)).max(v(&dh.alpha));
            }
            JointFrame::Origin { rpy, .. } => {
                for x in rpy {
                    m = m.max(v(x));
                }
            }
        }
    }
    m
}

/// `a` agrees with `b`: `|a − b| ≤ rel · max(‖b‖∞, scale) + FLOOR` entrywise.
fn agree(what: &str, a: &[f64], b: &[f64], scale: f64, rel: f64) -> Result<(), String> {
    all_finite(what, a)?;
    let s = norm(b).max(scale);
    let abs = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let err = abs / s.max(f64::MIN_POSITIVE);
    if abs <= rel * s + FLOOR {
        Ok(())
    } else {
        Err(format!(
            "{what} differs from Newton–Euler by {err:e} (relative): {a:?} vs {b:?}"
        ))
    }
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// `lagrange::derive` in `mode`: every value finite and equal to Newton–Euler's; with `print`,
/// the LaTeX and the plain text print without a non-finite number.
fn lagrange_agrees(
    robot: &Robot,
    mode: Mode,
    r: &Reference,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    print: bool,
) -> Result<(), String> {
    let mut pool = Pool::new();
    // A closed form past the expansion budget is a clean error, as it should be.
    let dy = match lagrange::derive(&mut pool, robot, Options { mode }) {
        Ok(dy) => dy,
        Err(e) if !e.to_string().is_empty() => return Ok(()),
        Err(e) => {
            return Err(format!(
                "{mode:?} derivation failed without a message: {e:?}"
            ));
        }
    };
    let e = dy.evaluator(&pool, robot).eval(q, qd, qdd);
    let m = format!("{mode:?}");
    agree(
        &format!("{m} D"),
        &flat(&e.mass_matrix),
        &flat(&r.d),
        r.d_scale,
        r.rel,
    )?;
    agree(
        &format!("{m} C qd"),
        &e.coriolis_torque,
        &r.cqd,
        r.tau_scale,
        r.rel,
    )?;
    agree(&format!("{m} g"), &e.gravity, &r.g, r.tau_scale, r.rel)?;
    agree(&format!("{m} tau"), &e.tau, &r.tau, r.tau_scale, r.rel)?;
    all_finite(&format!("{m} C"), &flat(&e.coriolis))?;
    all_finite(
        &format!("{m} energies"),
        &[e.kinetic_energy, e.potential_energy],
    )?;
    if !print {
        return Ok(());
    }
    let options = latex::Options::default();
    // The values are finite (checked above), so the printers must not refuse.
    let tex = latex::latex(&pool, &dy, &robot.name, &options)
        .map_err(|e| format!("{m} LaTeX refused finite dynamics: {e}"))?;
    printed_finite(&format!("{m} LaTeX"), &tex)?;
    let text = latex::text(&pool, &dy, &robot.name, &options)
        .map_err(|e| format!("{m} text refused finite dynamics: {e}"))?;
    printed_finite(&format!("{m} text"), &text)?;
    Ok(())
}

/// A printed document holds no `inf` or `NaN`.
fn printed_finite(what: &str, s: &str) -> Result<(), String> {
    let bytes = s.as_bytes();
    for word in ["inf", "NaN", "nan"] {
        for (i, _) in s.match_indices(word) {
            let before = i.checked_sub(1).map(|k| bytes[k]);
            let after = bytes.get(i + word.len()).copied();
            let letter = |c: Option<u8>| c.is_some_and(|c| c.is_ascii_alphanumeric() || c == b'\\');
            if !letter(before) && !letter(after) {
                let from = s[..i].rfind('\n').map_or(0, |k| k + 1);
                let to = s[i..].find('\n').map_or(s.len(), |k| i + k);
                return Err(format!("{what} prints `{word}`: {}", &s[from..to]));
            }
        }
    }
    Ok(())
}

/// `codegen::Functions` in `mode` emitted as Rust; its expressions evaluated at the state equal
/// Newton–Euler's (mass matrix, gravity, Coriolis torque, inverse dynamics) and its forward
/// dynamics inverts the inverse dynamics where `D` is well conditioned.
fn generated_agrees(
    robot: &Robot,
    mode: Mode,
    r: &Reference,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<(), String> {
    let mut pool = Pool::new();
    let functions = match Functions::new(&mut pool, robot, mode) {
        Ok(f) => f,
        // Refusing a singular D is right only where D is (nearly) singular.
        Err(e @ codegen::Error::SingularMassMatrix { .. }) => {
            return match eigen_range(&r.d) {
                Some((min, max)) if max / min < 1e8 => Err(format!(
                    "{mode:?} code generation refused a well-conditioned D (cond {:e}): {e}",
                    max / min
                )),
                _ => Ok(()),
            };
        }
        Err(e) => return Err(format!("{mode:?} code generation failed: {e}")),
    };
    let source = codegen::rust::module_source(&pool, &functions, &Default::default())
        .map_err(|e| format!("{mode:?} emission failed: {e}"))?;
    if source.trim().is_empty() {
        return Err("empty generated module".into());
    }
    let mut values = vec![f64::NAN; pool.symbol_count()];
    for p in &functions.params {
        values[p.symbol.index()] = p.value;
    }
    let tau = &r.tau;
    for (arg, symbols) in &functions.symbols {
        let v = match arg {
            Arg::Q => q,
            Arg::Qd => qd,
            Arg::Qdd => qdd,
            Arg::Tau => tau,
            // No base parameters among the functions checked here.
            Arg::Beta => continue,
        };
        for (s, x) in symbols.iter().zip(v) {
            values[s.index()] = *x;
        }
    }
    let m = format!("{mode:?} generated");
    let eval = |name: &str| -> Result<Vec<f64>, String> {
        let f = functions
            .get(name)
            .ok_or_else(|| format!("no generated `{name}`"))?;
        Ok(Tape::new(&pool, &f.roots).eval(&values))
    };
    agree(
        &format!("{m} mass_matrix"),
        &eval("mass_matrix")?,
        &flat(&r.d),
        r.d_scale,
        r.rel,
    )?;
    agree(
        &format!("{m} gravity"),
        &eval("gravity")?,
        &r.g,
        r.tau_scale,
        r.rel,
    )?;
    agree(
        &format!("{m} coriolis_torque"),
        &eval("coriolis_torque")?,
        &r.cqd,
        r.tau_scale,
        r.rel,
    )?;
    agree(
        &format!("{m} inverse_dynamics"),
        &eval("inverse_dynamics")?,
        &r.tau,
        r.tau_scale,
        r.rel,
    )?;
    for name in ["coriolis_matrix", "kinetic_energy", "potential_energy"] {
        all_finite(&format!("{m} {name}"), &eval(name)?)?;
    }
    // Forward dynamics at tau = ID(q, qd, qdd) is finite and gives back qdd where D is well
    // conditioned (a singular or nearly singular D has no stable answer to check).
    let fd = eval("forward_dynamics")?;
    if let Some((min, max)) = eigen_range(&r.d)
        && max / min < 1e8
    {
        all_finite(&format!("{m} forward_dynamics"), &fd)?;
        // Rounding of tau (at its terms' scale) moves qdd by up to tau_scale / min; rounding of
        // D by cond · |qdd|.
        let cond = max / min;
        let bound = 1e-8 * (r.tau_scale / min + cond * norm(qdd)) * (r.rel / TOLERANCE) + FLOOR;
        let err = fd
            .iter()
            .zip(qdd)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if err > bound {
            return Err(format!(
                "{m} forward_dynamics does not invert the inverse dynamics (error {err:e}, bound {bound:e}, cond {cond:e}): {fd:?} vs {qdd:?}"
            ));
        }
    }
    Ok(())
}

/// The smallest and largest eigenvalue of a symmetric matrix (Jacobi), `None` unless it is
/// positive definite.
#[allow(clippy::needless_range_loop)] // rotations of rows and columns by index
fn eigen_range(d: &[Vec<f64>]) -> Option<(f64, f64)> {
    let n = d.len();
    let mut a: Vec<Vec<f64>> = d.to_vec();
    for _ in 0..100 {
        let mut off = 0.0;
        for i in 0..n {
            for j in 0..n {
                if i != j {
                    off += a[i][j] * a[i][j];
                }
            }
        }
        // Relative to the matrix itself: a tiny but singular D (masses of 1e-100) is still singular.
        if off <= 1e-30 * norm(&flat(&a)).powi(2) {
            break;
        }
        for p in 0..n {
            for k in p + 1..n {
                if a[p][k] == 0.0 {
                    continue;
                }
                let theta = (a[k][k] - a[p][p]) / (2.0 * a[p][k]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in a.iter_mut() {
                    let (x, y) = (row[p], row[k]);
                    row[p] = c * x - s * y;
                    row[k] = s * x + c * y;
                }
                for j in 0..n {
                    let (x, y) = (a[p][j], a[k][j]);
                    a[p][j] = c * x - s * y;
                    a[k][j] = s * x + c * y;
                }
            }
        }
    }
    let eig: Vec<f64> = (0..n).map(|i| a[i][i]).collect();
    let min = eig.iter().copied().fold(f64::INFINITY, f64::min);
    let max = eig.iter().copied().fold(0.0, f64::max);
    (min > 0.0 && min.is_finite() && max.is_finite()).then_some((min, max))
}

/// FNV-1a of the input: the seed of its random state, so a case reproduces from its text.
pub(crate) fn hash(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}
