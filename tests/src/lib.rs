//! Helpers shared by dynsym's cross-crate tests: bundled robots, a deterministic random
//! generator, error measures.

use dynsym_core::expr::Pool;
use dynsym_core::kinematics::Mode;
use dynsym_core::lagrange::{self, Dynamics, Evaluator, Options};
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{self, Robot};
use std::path::PathBuf;

/// The project's `robots/` folder.
pub fn robots_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../robots"))
}

/// Test data carried by the project (`tests/data`).
pub fn data_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"))
}

/// Every bundled robot description, sorted by file name: each YAML file and each URDF file,
/// except a YAML file that `dynsym convert` wrote from a URDF beside it (`ur5.yaml` from
/// `ur5.urdf`), which `tests/tests/suite/urdf.rs` checks to be identical to its URDF.
pub fn bundled() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(robots_dir())
        .expect("robots/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml" || e == "urdf"))
        .filter(|p| !is_conversion(p))
        .collect();
    files.sort();
    assert!(
        files.len() >= 6,
        "the bundled robots are missing: {files:?}"
    );
    files
}

/// Whether a YAML file is the output of `dynsym convert` from the URDF beside it.
fn is_conversion(path: &std::path::Path) -> bool {
    path.extension().is_some_and(|e| e == "yaml")
        && path.with_extension("urdf").exists()
        && std::fs::read_to_string(path)
            .is_ok_and(|t| t.starts_with("# Converted by `dynsym convert`"))
}

/// Loads a bundled robot by file stem (`"puma560"`).
pub fn load(name: &str) -> Robot {
    let path = robots_dir().join(format!("{name}.yaml"));
    robot::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The bundled robots and the synthetic hard cases (prismatic joints on oblique axes, modified
/// DH, offsets, gravity off the z axis, a locked joint, drives with friction), each in numeric
/// mode and, where the description has parameters, in symbolic mode.
pub fn hard_cases() -> Vec<(Robot, Mode)> {
    let locked = robot::LoadOptions {
        lock: vec![("side_joint".into(), 0.7)],
        ..Default::default()
    };
    let synthetic = ["hard.yaml", "hard.urdf", "planar_rr_drives.yaml"]
        .map(|f| data_dir().join("synthetic").join(f));
    let mut cases = Vec::new();
    for path in bundled().into_iter().chain(synthetic) {
        let robot = if path.ends_with("hard.urdf") {
            robot::load_with(&path, &locked)
        } else {
            robot::load(&path)
        }
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        if !robot.parameters.is_empty() {
            cases.push((robot.clone(), Mode::Symbolic));
        }
        cases.push((robot, Mode::Numeric));
    }
    cases
}

/// A robot derived in one mode, with its pool and an evaluator.
pub struct Derived {
    /// The pool holding every expression.
    pub pool: Pool,
    /// The derived expressions.
    pub dynamics: Dynamics,
    /// Their evaluator at the description's parameter values.
    pub evaluator: Evaluator,
}

/// Derives a robot in a mode.
pub fn derive(robot: &Robot, mode: Mode) -> Derived {
    let mut pool = Pool::new();
    let dynamics = lagrange::derive(&mut pool, robot, Options { mode })
        .unwrap_or_else(|e| panic!("{}: {e}", robot.name));
    let evaluator = dynamics.evaluator(&pool, robot);
    Derived {
        pool,
        dynamics,
        evaluator,
    }
}

/// SplitMix64: a small deterministic generator, so failures reproduce.
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// `n` values uniform in `[-a, a)`.
    pub fn vector(&mut self, n: usize, a: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-a, a)).collect()
    }
}

/// `‖a − b‖∞ / max(‖b‖∞, 1e-12)`: the error of `a` relative to the size of the reference `b`.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1e-12f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// [`rel_err`] of two matrices, flattened.
pub fn rel_err_mat(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let fa: Vec<f64> = a.iter().flatten().copied().collect();
    let fb: Vec<f64> = b.iter().flatten().copied().collect();
    rel_err(&fa, &fb)
}

/// Parses a plain-text formula (`m2*(ac2^2 + a1*ac2*cos(q2)) + Izz2`) into a pool, so tests can
/// state closed forms as they are written in `MATH.md`. Names become symbols; `+ - * / ^`,
/// parentheses, `sin`, `cos` and `sgn` as usual.
pub fn formula(pool: &mut Pool, text: &str) -> dynsym_core::expr::ExprId {
    let tokens = tokenize(text);
    let mut pos = 0;
    let e = sum(pool, &tokens, &mut pos);
    assert_eq!(pos, tokens.len(), "trailing input in formula `{text}`");
    e
}

fn tokenize(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_alphanumeric() || c == '_' || c == '.' {
            let start = i;
            while i < chars.len()
                && (chars[i].is_ascii_alphanumeric() || chars[i] == '_' || chars[i] == '.')
            {
                i += 1;
            }
            out.push(chars[start..i].iter().collect());
        } else {
            out.push(c.to_string());
            i += 1;
        }
    }
    out
}

fn sum(pool: &mut Pool, t: &[String], pos: &mut usize) -> dynsym_core::expr::ExprId {
    let mut left = product(pool, t, pos);
    while *pos < t.len() && (t[*pos] == "+" || t[*pos] == "-") {
        let minus = t[*pos] == "-";
        *pos += 1;
        let right = product(pool, t, pos);
        left = if minus {
            pool.sub(left, right)
        } else {
            pool.add(left, right)
        };
    }
    left
}

fn product(pool: &mut Pool, t: &[String], pos: &mut usize) -> dynsym_core::expr::ExprId {
    let mut left = unary(pool, t, pos);
    while *pos < t.len() && (t[*pos] == "*" || t[*pos] == "/") {
        let div = t[*pos] == "/";
        *pos += 1;
        let mut right = unary(pool, t, pos);
        if div {
            right = pool.pow(right, -1);
        }
        left = pool.mul(left, right);
    }
    left
}

fn unary(pool: &mut Pool, t: &[String], pos: &mut usize) -> dynsym_core::expr::ExprId {
    if t[*pos] == "-" {
        *pos += 1;
        let x = unary(pool, t, pos);
        return pool.neg(x);
    }
    let base = atom(pool, t, pos);
    if *pos < t.len() && t[*pos] == "^" {
        *pos += 1;
        let n: i32 = t[*pos].parse().expect("integer exponent");
        *pos += 1;
        return pool.pow(base, n);
    }
    base
}

fn atom(pool: &mut Pool, t: &[String], pos: &mut usize) -> dynsym_core::expr::ExprId {
    let tok = t[*pos].clone();
    *pos += 1;
    if tok == "(" {
        let e = sum(pool, t, pos);
        assert_eq!(t[*pos], ")");
        *pos += 1;
        return e;
    }
    if let Ok(v) = tok.parse::<f64>() {
        return pool.num(dynsym_core::expr::Number::from_decimal(v));
    }
    if (tok == "sin" || tok == "cos" || tok == "sgn") && t.get(*pos).is_some_and(|s| s == "(") {
        *pos += 1;
        let arg = sum(pool, t, pos);
        assert_eq!(t[*pos], ")");
        *pos += 1;
        return match tok.as_str() {
            "sin" => pool.sin(arg),
            "cos" => pool.cos(arg),
            _ => pool.sign(arg),
        };
    }
    pool.var(&tok)
}

/// An `n`-link planar arm (standard DH, revolute joints about parallel axes), numeric, link
/// lengths and masses varying along the chain: the chain whose expanded closed forms grow
/// fastest with `n`.
pub fn planar_chain(n: usize) -> String {
    let mut s = format!("name: planar{n}\ngravity: [0, -9.81, 0]\nlinks:\n");
    for i in 1..=n {
        let a = 0.3 + 0.01 * i as f64;
        s += &format!(
            "  - name: link{i}\n    joint: revolute\n    dh: {{ a: {a}, alpha: 0, d: 0 }}\n    mass: {}\n    com: [{}, 0, 0]\n    inertia: {{ iyy: {}, izz: {} }}\n",
            1.0 + 0.1 * i as f64,
            -a / 2.0,
            0.01 * i as f64,
            0.01 * i as f64
        );
    }
    s
}

/// An `n`-joint spatial chain drawn from `seed`: general joint origins (`xyz`, `rpy`), general
/// unit axes, revolute and prismatic joints mixed (joint 2 and about one in four others prismatic), and physical
/// inertias (principal moments obeying the triangle inequality, rotated by a random `rpy`).
pub fn random_chain(n: usize, seed: u64) -> String {
    let mut rng = Rng::new(seed);
    let mut s = format!("name: random{n}\ngravity: [0.3, -0.2, -9.81]\nlinks:\n");
    for i in 1..=n {
        let draw = rng.uniform(0.0, 1.0);
        // Joint 1 revolute, joint 2 prismatic: every chain mixes both.
        let kind = if i == 2 || (i > 2 && draw < 0.25) {
            "prismatic"
        } else {
            "revolute"
        };
        let v = |rng: &mut Rng, a: f64| -> String {
            let x = rng.vector(3, a);
            format!("[{}, {}, {}]", x[0], x[1], x[2])
        };
        let xyz = v(&mut rng, 0.3);
        let rpy = v(&mut rng, 3.0);
        let axis = {
            let a = rng.vector(3, 1.0);
            let len = a.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-3);
            format!("[{}, {}, {}]", a[0] / len, a[1] / len, a[2] / len)
        };
        let com = v(&mut rng, 0.1);
        // Principal moments a ≤ b + c etc.: draw b, c and put a between |b − c| and b + c.
        let (b, c) = (rng.uniform(0.01, 0.1), rng.uniform(0.01, 0.1));
        let a = rng.uniform((b - c).abs(), b + c);
        let r = rng.vector(3, 3.0);
        let inertia = rotated_inertia([a, b, c], [r[0], r[1], r[2]]);
        s += &format!(
            "  - name: link{i}\n    joint: {kind}\n    origin: {{ xyz: {xyz}, rpy: {rpy} }}\n    axis: {axis}\n    mass: {}\n    com: {com}\n    inertia: {{ ixx: {}, iyy: {}, izz: {}, ixy: {}, ixz: {}, iyz: {} }}\n",
            rng.uniform(0.5, 3.0),
            inertia[0][0],
            inertia[1][1],
            inertia[2][2],
            inertia[0][1],
            inertia[0][2],
            inertia[1][2]
        );
    }
    s
}

/// `R diag(p) Rᵀ` with `R = Rz(yaw) Ry(pitch) Rx(roll)`.
fn rotated_inertia(p: [f64; 3], rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let r = nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    let m = r.matrix()
        * nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::from(p))
        * r.matrix().transpose();
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// The floor of [`entry_err`], relative to the reference's largest entry.
pub const ENTRY_FLOOR: f64 = 1e-3;

/// The worst error of one entry: `max_i |a_i − b_i| / (|b_i| + ENTRY_FLOOR·‖b‖∞)`. Unlike
/// [`rel_err`], a small entry (a wrist's) is held to its own size, down to the floor.
pub fn entry_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let floor = ENTRY_FLOOR * b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / (y.abs() + floor))
        .fold(0.0, f64::max)
}

/// [`entry_err`] of two matrices, flattened.
pub fn entry_err_mat(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    entry_err(&a.concat(), &b.concat())
}

/// `qdd` with `D qdd = tau − ID(q, qd, 0)`, from the Newton–Euler alone (an LU solve of its `D`):
/// the oracle of forward dynamics.
pub fn forward_dynamics(rnea: &Rnea, q: &[f64], qd: &[f64], tau: &[f64]) -> Vec<f64> {
    rnea.forward_dynamics(q, qd, tau).expect("D regular")
}

/// `½ qdᵀ D qd`: the oracle of the kinetic energy, over the Newton–Euler's `D` (rows).
pub fn kinetic_energy(d: &[Vec<f64>], qd: &[f64]) -> f64 {
    let n = qd.len();
    (0..n)
        .map(|i| (0..n).map(|j| qd[i] * d[i][j] * qd[j]).sum::<f64>())
        .sum::<f64>()
        / 2.0
}

/// A JSON file of `tests/data` (a reference's recorded values), by its path there.
///
/// # Panics
///
/// If it cannot be read or is not JSON.
pub fn data_json(relative: &str) -> serde_json::Value {
    let path = data_dir().join(relative);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"))
}

/// A JSON array of numbers.
///
/// # Panics
///
/// If `v` is not one.
pub fn json_vector(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// A JSON array of rows of numbers.
///
/// # Panics
///
/// If `v` is not one.
pub fn json_matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(json_vector)
        .collect()
}

/// The worst error of one entry against finite differences `fd`: `|a − b| / (|b| + floor)`,
/// the floor `1e-3·max(‖fd‖∞, 1)`. Like [`entry_err`] a small entry is held to its own size,
/// but an entry that is exactly zero (a link origin on its joint's axis) is compared at the
/// units' scale (1 m, 1 rad), where the differences leave rounding noise.
///
/// # Panics
///
/// If the lengths differ.
pub fn fd_err(a: &[f64], fd: &[f64]) -> f64 {
    assert_eq!(a.len(), fd.len());
    let floor = 1e-3 * fd.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(fd)
        .map(|(x, y)| (x - y).abs() / (y.abs() + floor))
        .fold(0.0, f64::max)
}

/// The fourth-order central difference of `f` at 0 with step `h`, entry by entry.
pub fn derivative(h: f64, f: impl Fn(f64) -> Vec<f64>) -> Vec<f64> {
    let (p1, m1, p2, m2) = (f(h), f(-h), f(2.0 * h), f(-2.0 * h));
    (0..p1.len())
        .map(|k| (8.0 * (p1[k] - m1[k]) - (p2[k] - m2[k])) / (12.0 * h))
        .collect()
}

/// A temporary folder of a test, removed with its contents when dropped, also when the test
/// panics; it dereferences to its path.
pub struct Scratch(tempfile::TempDir);

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        self.0.path()
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        self.0.path()
    }
}

/// A new, empty temporary folder `dynsym-NAME-…` (see [`Scratch`]).
pub fn scratch(name: &str) -> Scratch {
    Scratch(
        tempfile::Builder::new()
            .prefix(&format!("dynsym-{name}-"))
            .tempdir()
            .expect("a temporary folder"),
    )
}

/// FNV-1a, 64 bits: a digest that is the same on every machine and in every process.
pub fn digest(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// `lines` against the committed `tests/tests/suite/digests/NAME`: output is deterministic
/// across processes and machines (an iteration order that varied would change it), and a
/// change of it is a decision. With `DYNSYM_UPDATE_DIGESTS` set the file is rewritten first
/// (then review its diff).
pub fn check_digests(name: &str, lines: &[String]) {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/suite/digests")
        .join(name);
    let text = lines.join("\n") + "\n";
    if std::env::var_os("DYNSYM_UPDATE_DIGESTS").is_some() {
        std::fs::write(&file, &text).unwrap();
    }
    let committed = std::fs::read_to_string(&file).unwrap_or_default();
    assert!(
        committed == text,
        "the outputs differ from {}:\n{text}\nif the change is intended, rerun with DYNSYM_UPDATE_DIGESTS=1 and commit the file",
        file.display()
    );
}
