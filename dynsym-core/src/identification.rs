//! Identification from measured samples: the least-squares estimate of the base parameters
//! ([`crate::regressor::BaseParameters`]), accumulated as the samples stream in
//! ([`LeastSquares`]: memory independent of their number).
//!
//! The stacked base regressor `W` (one row per joint and sample) and the torques `t` are never
//! held: each block of rows is folded into the upper-triangular factor `R` of the augmented
//! matrix `[W t]` by a Householder QR of `R` stacked on the block (a blocked, incremental QR).
//! Orthogonal transformations keep the conditioning of `W` itself, where the normal equations
//! `WᵀW` would square it; the last diagonal entry of `R` is the residual's norm.

use crate::regressor::{BaseParameters, NumericRegressor};
use nalgebra::{DMatrix, DVector};

/// One measured state: joint positions, velocities, accelerations and torques.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// `q`.
    pub q: Vec<f64>,
    /// `qd`.
    pub qd: Vec<f64>,
    /// `qdd`.
    pub qdd: Vec<f64>,
    /// `tau`.
    pub tau: Vec<f64>,
}

/// The least-squares estimate of the base parameters from samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// The estimates, one per base parameter.
    pub values: Vec<f64>,
    /// Their standard deviations, `σ √((WᵀW)⁻¹)_kk` with `σ²` the residual variance.
    pub std_dev: Vec<f64>,
    /// The condition number of the stacked base regressor `W` (its largest singular value over
    /// its smallest): how well the trajectory excites the parameters.
    pub condition: f64,
    /// The root-mean-square torque residual.
    pub residual_rms: f64,
    /// The samples and the equations (samples × joints) fitted.
    pub samples: usize,
    /// A value far out of scale with the rest of its column ([`Outlier`]), if any: the fit
    /// stands, but it may be a glitch.
    pub outlier: Option<Outlier>,
}

/// A sample's value out of scale with the other samples of its column: more than
/// `OUTLIER_RATIO` times their root-mean-square.
#[derive(Clone, Debug, PartialEq)]
pub struct Outlier {
    /// The sample's label (the CLI: its line in the file).
    pub line: usize,
    /// The column: `q1`…, `qd1`…, `qdd1`…, `tau1`….
    pub column: String,
    /// The value.
    pub value: f64,
    /// The root-mean-square of the column's other values.
    pub others_rms: f64,
}

impl std::fmt::Display for Outlier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let ratio = if self.others_rms > 0.0 {
            format!("{:.1e} times", self.value.abs() / self.others_rms)
        } else {
            "far beyond".to_owned()
        };
        write!(
            f,
            "`{}` = {:e} is {ratio} the root-mean-square of the column's other samples ({:.3e})",
            self.column, self.value, self.others_rms
        )
    }
}

/// A value more than this many times the root-mean-square of its column's other samples is
/// reported as an [`Outlier`].
pub(crate) const OUTLIER_RATIO: f64 = 1e3;

/// The largest joint position a sample may give (rad or m): a description's largest angle and
/// length ([`crate::robot::MAX_ANGLE`], [`crate::robot::MAX_LENGTH`]).
pub(crate) const MAX_POSITION: f64 = crate::robot::MAX_ANGLE;

/// The largest velocity, acceleration or torque a sample may give (SI units): a description's
/// largest value ([`crate::robot::MAX_MAGNITUDE`]). The regressor is at most quadratic in the
/// velocities and linear in the accelerations, over lengths and gravity within the loaders'
/// bounds, so every entry stays below about 1e45 and the sums of squares of any number of rows
/// far below f64's largest value (1.8e308): the factorisation stays finite.
pub(crate) const MAX_SAMPLE: f64 = crate::robot::MAX_MAGNITUDE;

/// Why an identification cannot be solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    /// Fewer equations than base parameters.
    #[error(
        "{rows} torque equations ({samples} samples × {dof} joints) cannot determine {base} base parameters: give at least {needed} samples, more for an estimate of the noise"
    )]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// Degrees of freedom.
        dof: usize,
        /// Equations.
        rows: usize,
        /// Base parameters.
        base: usize,
        /// The fewest samples that could work.
        needed: usize,
    },
    /// The samples do not excite every base parameter.
    #[error(
        "the samples do not excite every base parameter (the stacked regressor's condition number is {condition}): use a trajectory that moves every joint with varied velocities and accelerations"
    )]
    NotExciting {
        /// The condition number, as text.
        condition: String,
    },
    /// One sample's value dwarfs the others' and ruins the fit.
    #[error(
        "{outlier}, and makes the stacked regressor's condition number {condition}: an outlier (a glitch, another unit, a misplaced exponent?): fix or remove that sample"
    )]
    Outlier {
        /// The value.
        outlier: Outlier,
        /// The condition number, as text.
        condition: String,
    },
    /// A value beyond `MAX_POSITION` or `MAX_SAMPLE`.
    #[error(
        "`{column}` = {value:e} is beyond ±{bound:e}: samples are in SI units (rad or m, rad/s, N·m), positions within ±{MAX_POSITION:e} and every other value within ±{MAX_SAMPLE:e}, so that the least squares stay finite: check the units or a misplaced exponent"
    )]
    OutOfRange {
        /// The sample's label.
        line: usize,
        /// The column.
        column: String,
        /// The value.
        value: f64,
        /// Its bound.
        bound: f64,
    },
    /// The estimates are not finite numbers (a defensive check: the bounds prevent it).
    #[error(
        "the least squares did not give finite estimates (condition number {condition}): check the samples' scale"
    )]
    NonFinite {
        /// The condition number, as text.
        condition: String,
    },
}

impl IdentifyError {
    /// The label (line) of the sample the error is about, if it is about one.
    pub fn line(&self) -> Option<usize> {
        match self {
            IdentifyError::OutOfRange { line, .. } => Some(*line),
            IdentifyError::Outlier { outlier, .. } => Some(outlier.line),
            _ => None,
        }
    }
}

/// The name of a sample's column `c` of `4 n`: `q1`…`qN`, `qd1`…, `qdd1`…, `tau1`….
pub(crate) fn column_name(c: usize, n: usize) -> String {
    format!("{}{}", ["q", "qd", "qdd", "tau"][c / n], c % n + 1)
}

/// The least squares of the base parameters, accumulated sample by sample: the augmented
/// triangular factor and per input column the statistics of the outlier check. What it holds
/// does not depend on the number of samples ([`LeastSquares::held`]).
pub struct LeastSquares {
    dof: usize,
    /// The base regressor's columns in the regrouped regressor.
    kept: Vec<usize>,
    /// `R` of `[W t]`, `(B + 1) × (B + 1)`, upper triangular.
    r: DMatrix<f64>,
    /// Rows not yet folded in, row-major, `B + 1` each.
    block: Vec<f64>,
    /// Rows per block.
    block_rows: usize,
    samples: usize,
    /// Per input column: sum of squares, the largest magnitude's value and its label.
    squares: Vec<f64>,
    largest: Vec<(f64, usize)>,
}

impl LeastSquares {
    /// An empty accumulator for `base`'s parameters on a robot of `dof` joints.
    pub fn new(base: &BaseParameters, dof: usize) -> LeastSquares {
        let c = base.kept.len() + 1;
        let block_rows = (4 * c).max(64);
        LeastSquares {
            dof,
            kept: base.kept.clone(),
            r: DMatrix::zeros(c, c),
            block: Vec::with_capacity(block_rows * c),
            block_rows,
            samples: 0,
            squares: vec![0.0; 4 * dof],
            largest: vec![(0.0, 0); 4 * dof],
        }
    }

    /// The samples added.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The numbers it holds: `(B + 1)²` for the factor, a block of rows, and four per input
    /// column; independent of the samples added.
    pub fn held(&self) -> usize {
        self.r.len() + self.block.capacity() + 3 * self.squares.len()
    }

    /// Adds one sample (`line` labels it in errors) through the regrouped regressor `y`
    /// ([`NumericRegressor::regrouped`]). A value that is not finite or beyond its bound
    /// (`MAX_POSITION`, `MAX_SAMPLE`) is an error and adds nothing.
    pub fn add(
        &mut self,
        y: &NumericRegressor,
        sample: &Sample,
        line: usize,
    ) -> Result<(), IdentifyError> {
        let n = self.dof;
        let groups = [&sample.q, &sample.qd, &sample.qdd, &sample.tau];
        for (g, values) in groups.iter().enumerate() {
            let bound = if g == 0 { MAX_POSITION } else { MAX_SAMPLE };
            for (i, x) in values.iter().take(n).enumerate() {
                if !x.is_finite() || x.abs() > bound {
                    return Err(IdentifyError::OutOfRange {
                        line,
                        column: column_name(g * n + i, n),
                        value: *x,
                        bound,
                    });
                }
            }
        }
        for (g, values) in groups.iter().enumerate() {
            for (i, x) in values.iter().take(n).enumerate() {
                let c = g * n + i;
                self.squares[c] += x * x;
                if x.abs() > self.largest[c].0.abs() {
                    self.largest[c] = (*x, line);
                }
            }
        }
        let full = y.at(&sample.q, &sample.qd, &sample.qdd);
        for i in 0..n {
            for col in &self.kept {
                self.block.push(full[i * y.parameters + col]);
            }
            self.block.push(sample.tau[i]);
            if self.block.len() == self.block_rows * (self.kept.len() + 1) {
                self.fold();
            }
        }
        self.samples += 1;
        Ok(())
    }

    /// Folds the pending rows into `R`: the QR of `R` stacked on them.
    fn fold(&mut self) {
        let c = self.kept.len() + 1;
        let pending = self.block.len() / c;
        if pending == 0 {
            return;
        }
        let mut m = DMatrix::<f64>::zeros(c + pending, c);
        m.view_mut((0, 0), (c, c)).copy_from(&self.r);
        for i in 0..pending {
            for j in 0..c {
                m[(c + i, j)] = self.block[i * c + j];
            }
        }
        self.r = m.qr().r();
        self.block.clear();
    }

    /// The value most out of scale with its column's other samples, beyond [`OUTLIER_RATIO`]
    /// times their root-mean-square (with `any_scale`, also one whose column is otherwise zero).
    fn outlier(&self, any_scale: bool) -> Option<Outlier> {
        if self.samples < 2 {
            return None;
        }
        let mut worst: Option<(f64, Outlier)> = None;
        for (c, (&ss, &(value, line))) in self.squares.iter().zip(&self.largest).enumerate() {
            let others = ((ss - value * value).max(0.0) / (self.samples - 1) as f64).sqrt();
            if value == 0.0 || (others == 0.0 && !any_scale) {
                continue;
            }
            let ratio = if others > 0.0 {
                value.abs() / others
            } else {
                f64::INFINITY
            };
            if ratio > OUTLIER_RATIO && worst.as_ref().is_none_or(|(r, _)| ratio > *r) {
                let outlier = Outlier {
                    line,
                    column: column_name(c, self.dof),
                    value,
                    others_rms: others,
                };
                worst = Some((ratio, outlier));
            }
        }
        worst.map(|(_, o)| o)
    }

    /// The estimate: the least-squares solution by the singular value decomposition of `R`
    /// (whose singular values are `W`'s), the residual from `R`'s last diagonal entry.
    pub fn finish(mut self) -> Result<Estimate, IdentifyError> {
        let n = self.dof;
        let b = self.kept.len();
        let rows = self.samples * n;
        if rows <= b {
            return Err(IdentifyError::TooFewSamples {
                samples: self.samples,
                dof: n,
                rows,
                base: b,
                needed: b / n + 1,
            });
        }
        self.fold();
        let r = self.r.view((0, 0), (b, b)).into_owned();
        let z: DVector<f64> = self.r.view((0, b), (b, 1)).column(0).into_owned();
        let residual = self.r[(b, b)].abs();
        let svd = r.svd(true, true);
        let sv = &svd.singular_values;
        let top = sv.iter().fold(0.0f64, |m, x| m.max(*x));
        let low = sv.iter().fold(f64::INFINITY, |m, x| m.min(*x));
        let condition = top / low;
        let shown = format!("{condition:.3e}");
        if condition.is_nan() || condition >= 1e12 {
            return Err(match self.outlier(true) {
                Some(outlier) => IdentifyError::Outlier {
                    outlier,
                    condition: shown,
                },
                None => IdentifyError::NotExciting { condition: shown },
            });
        }
        let x = svd.solve(&z, 0.0).expect("a full decomposition");
        let variance = residual * residual / (rows - b) as f64;
        // (WᵀW)⁻¹ = (RᵀR)⁻¹ = V Σ⁻² Vᵀ.
        let v_t = svd.v_t.as_ref().expect("V computed");
        let std_dev: Vec<f64> = (0..b)
            .map(|k| {
                let c: f64 = (0..sv.len()).map(|j| (v_t[(j, k)] / sv[j]).powi(2)).sum();
                (variance * c).sqrt()
            })
            .collect();
        let residual_rms = residual / (rows as f64).sqrt();
        if !(x.iter().chain(&std_dev).all(|v| v.is_finite()) && residual_rms.is_finite()) {
            return Err(IdentifyError::NonFinite { condition: shown });
        }
        Ok(Estimate {
            values: x.iter().copied().collect(),
            std_dev,
            condition,
            residual_rms,
            samples: self.samples,
            outlier: self.outlier(false),
        })
    }
}

/// The least-squares estimate of `base`'s parameters from `samples` (labelled 1, 2, … in
/// errors) of a robot whose regressor over the regrouped parameters is `y`
/// ([`NumericRegressor::regrouped`]): [`LeastSquares`] over them.
pub fn identify(
    y: &NumericRegressor,
    base: &BaseParameters,
    samples: &[Sample],
) -> Result<Estimate, IdentifyError> {
    let mut ls = LeastSquares::new(base, y.dof);
    for (k, s) in samples.iter().enumerate() {
        ls.add(y, s, k + 1)?;
    }
    ls.finish()
}

// ----- the write-back: the closest physically consistent standard parameters -----

/// Why no physically consistent set of standard parameters reproduces the estimated base
/// parameters: the base parameter the nearest consistent ones miss most (relative to its
/// scale), what it is and what they give.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "no physically consistent body reproduces base parameter b{} (= {wanted:e}): the nearest consistent standard parameters give {nearest:e}",
    .base + 1
)]
pub struct Inconsistent {
    /// The base parameter's index.
    pub base: usize,
    /// Its estimate.
    pub wanted: f64,
    /// What the nearest consistent standard parameters give.
    pub nearest: f64,
}

/// The write-back's limit on Newton steps (a feasible problem takes a few hundred at most on
/// the bundled robots).
pub(crate) const MAX_PROJECTIONS: usize = 5_000;

/// The smallest eigenvalue a written link's scaled pseudo-inertia keeps: strictly positive
/// mass and inertia, far below anything measurable.
const MARGIN: f64 = 1e-12;

/// Per link, the pseudo-inertia `J = [[Σ, h], [hᵀ, m]]` with `Σ = ½ tr(I) 1 − I` (the second
/// moment `∫ r rᵀ dm` about the link frame's origin) of standard parameters `p`, scaled as
/// `D J D / M` with `D = diag(1/L, 1/L, 1/L, 1)`.
fn pseudo_inertia(p: &[f64], mass: f64, length: f64) -> nalgebra::Matrix4<f64> {
    let i = nalgebra::Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]);
    let sigma = nalgebra::Matrix3::identity() * (0.5 * i.trace()) - i;
    let mut j = nalgebra::Matrix4::zeros();
    let l2 = length * length;
    for r in 0..3 {
        for c in 0..3 {
            j[(r, c)] = sigma[(r, c)] / (l2 * mass);
        }
        j[(r, 3)] = p[1 + r] / (length * mass);
        j[(3, r)] = j[(r, 3)];
    }
    j[(3, 3)] = p[0] / mass;
    j
}

/// The standard parameters of a scaled pseudo-inertia ([`pseudo_inertia`]'s inverse:
/// `I = tr(Σ) 1 − Σ`).
fn from_pseudo_inertia(j: &nalgebra::Matrix4<f64>, mass: f64, length: f64) -> [f64; 10] {
    let l2 = length * length;
    let sigma = nalgebra::Matrix3::from_fn(|r, c| 0.5 * (j[(r, c)] + j[(c, r)]) * l2 * mass);
    let i = nalgebra::Matrix3::identity() * sigma.trace() - sigma;
    let h = |r: usize| 0.5 * (j[(r, 3)] + j[(3, r)]) * length * mass;
    [
        j[(3, 3)] * mass,
        h(0),
        h(1),
        h(2),
        i[(0, 0)],
        i[(0, 1)],
        i[(1, 1)],
        i[(0, 2)],
        i[(1, 2)],
        i[(2, 2)],
    ]
}

/// The entries of a symmetric 4×4 as 10 coordinates whose Euclidean norm is its Frobenius
/// norm (off-diagonal entries times √2).
fn svec(j: &nalgebra::Matrix4<f64>, out: &mut [f64]) {
    let mut k = 0;
    for r in 0..4 {
        for c in r..4 {
            out[k] = if r == c {
                j[(r, c)]
            } else {
                std::f64::consts::SQRT_2 * j[(r, c)]
            };
            k += 1;
        }
    }
}

/// [`svec`]'s inverse.
fn smat(x: &[f64]) -> nalgebra::Matrix4<f64> {
    let mut j = nalgebra::Matrix4::zeros();
    let mut k = 0;
    for r in 0..4 {
        for c in r..4 {
            let v = if r == c {
                x[k]
            } else {
                x[k] / std::f64::consts::SQRT_2
            };
            j[(r, c)] = v;
            j[(c, r)] = v;
            k += 1;
        }
    }
    j
}

/// The coordinates of the write-back: per link the [`svec`] of its scaled pseudo-inertia, then
/// each joint term over its scale; a linear bijection of the standard parameters in which
/// physical consistency is a positive semi-definite `J` per link and non-negative joint terms.
struct Coordinates {
    dof: usize,
    /// Per link, the mass and length of its scale (the description's mass and radius of
    /// gyration about the link frame's origin, or the arm's mean where those are zero).
    links: Vec<(f64, f64)>,
    /// Per joint term, its scale.
    terms: Vec<f64>,
}

impl Coordinates {
    fn new(base: &BaseParameters, prior: &[f64]) -> Coordinates {
        let n = base.dof;
        let masses: Vec<f64> = (0..n).map(|j| prior[10 * j]).filter(|m| *m > 0.0).collect();
        let total: f64 = masses.iter().sum();
        let mass = if total > 0.0 && total.is_finite() {
            total / masses.len() as f64
        } else {
            1.0
        };
        // The links' radius of gyration about their frames' origins, over the whole arm.
        let second: f64 = (0..n)
            .map(|j| 0.25 * (prior[10 * j + 4] + prior[10 * j + 6] + prior[10 * j + 9]))
            .sum();
        let length = if total > 0.0 && second > 0.0 && (second / total).is_finite() {
            (second / total).sqrt()
        } else {
            1.0
        };
        let torque = mass * length * 9.81;
        let terms = base.names[10 * n..]
            .iter()
            .map(|name| {
                if name.starts_with("ia") {
                    mass * length * length
                } else {
                    torque
                }
            })
            .collect();
        let links = (0..n)
            .map(|j| {
                let m = prior[10 * j];
                let r2 = 0.5 * (prior[10 * j + 4] + prior[10 * j + 6] + prior[10 * j + 9]) / m;
                if m > 1e-6 * mass && r2 > 0.0 && r2.is_finite() {
                    (m, r2.sqrt())
                } else {
                    (mass, length)
                }
            })
            .collect();
        Coordinates {
            dof: n,
            links,
            terms,
        }
    }

    fn to_x(&self, pi: &[f64]) -> DVector<f64> {
        let mut x = DVector::zeros(pi.len());
        for j in 0..self.dof {
            let (mass, length) = self.links[j];
            let jm = pseudo_inertia(&pi[10 * j..10 * j + 10], mass, length);
            svec(&jm, &mut x.as_mut_slice()[10 * j..10 * j + 10]);
        }
        for (k, s) in self.terms.iter().enumerate() {
            x[10 * self.dof + k] = pi[10 * self.dof + k] / s;
        }
        x
    }

    fn to_pi(&self, x: &DVector<f64>) -> Vec<f64> {
        let mut pi = vec![0.0; x.len()];
        for j in 0..self.dof {
            let jm = smat(&x.as_slice()[10 * j..10 * j + 10]);
            pi[10 * j..10 * j + 10].copy_from_slice(&from_pseudo_inertia(
                &jm,
                self.links[j].0,
                self.links[j].1,
            ));
        }
        for (k, s) in self.terms.iter().enumerate() {
            pi[10 * self.dof + k] = x[10 * self.dof + k] * s;
        }
        pi
    }

    /// The nearest physically consistent point (Frobenius norm): each link's `J` with its
    /// eigenvalues raised to at least [`MARGIN`], each joint term raised to 0.
    fn project_consistent_with(&self, x: &mut DVector<f64>, margin: f64) {
        for j in 0..self.dof {
            let slot = &mut x.as_mut_slice()[10 * j..10 * j + 10];
            let jm = smat(slot);
            let eigen = jm.symmetric_eigen();
            if eigen.eigenvalues.min() >= margin {
                continue;
            }
            let clipped = eigen.eigenvalues.map(|l| l.max(margin));
            let back = eigen.eigenvectors
                * nalgebra::Matrix4::from_diagonal(&clipped)
                * eigen.eigenvectors.transpose();
            svec(&back, slot);
        }
        for v in x.as_mut_slice()[10 * self.dof..].iter_mut() {
            *v = v.max(margin);
        }
    }
}

/// The barrier of the consistent cone at `x` (`−Σ log det J_j − Σ log x_term`): its value,
/// gradient and (block-diagonal) Hessian, or `None` where `x` is not strictly inside.
fn barrier(coords: &Coordinates, x: &DVector<f64>) -> Option<(f64, DVector<f64>, DMatrix<f64>)> {
    let p = x.len();
    let (mut value, mut g, mut h) = (0.0, DVector::zeros(p), DMatrix::zeros(p, p));
    let unit = |a: usize| {
        let mut e = [0.0; 10];
        e[a] = 1.0;
        smat(&e)
    };
    let basis: Vec<nalgebra::Matrix4<f64>> = (0..10).map(unit).collect();
    for j in 0..coords.dof {
        let jm = smat(&x.as_slice()[10 * j..10 * j + 10]);
        let chol = jm.cholesky()?;
        value -= 2.0 * chol.l().diagonal().iter().map(|d| d.ln()).sum::<f64>();
        let inv = chol.inverse();
        let mut col = [0.0; 10];
        for (a, e) in basis.iter().enumerate() {
            g[10 * j + a] = -(inv * e).trace();
            svec(&(inv * e * inv), &mut col);
            for (c, v) in col.iter().enumerate() {
                h[(10 * j + c, 10 * j + a)] = *v;
            }
        }
    }
    for i in 10 * coords.dof..p {
        if x[i] <= 0.0 {
            return None;
        }
        value -= x[i].ln();
        g[i] = -1.0 / x[i];
        h[(i, i)] = 1.0 / (x[i] * x[i]);
    }
    Some((value, g, h))
}

/// The projection of `reference` onto the standard parameters that are physically consistent
/// and reproduce `beta` (`K π = β`), in [`Coordinates`]: a log-barrier interior-point method
/// (Newton steps from a strictly consistent start that need not reproduce `beta`, the equality
/// residual driven to zero on the way; Boyd and Vandenberghe's infeasible-start Newton method),
/// the barrier's weight divided by ten until its bound on the distance's excess is below 1e-12.
fn project(
    coords: &Coordinates,
    k: &DMatrix<f64>,
    beta: &DVector<f64>,
    reference: &[f64],
) -> Result<Vec<f64>, Inconsistent> {
    let p = reference.len();
    let b = k.nrows();
    // K over the coordinates: its columns at the coordinates' unit vectors.
    let mut a = DMatrix::<f64>::zeros(b, p);
    for c in 0..p {
        let mut e = DVector::zeros(p);
        e[c] = 1.0;
        let pi = DVector::from_vec(coords.to_pi(&e));
        a.set_column(c, &(k * pi));
    }
    let scale: Vec<f64> = (0..b).map(|r| a.row(r).norm().max(beta[r].abs())).collect();
    let x_ref = coords.to_x(reference);
    // A strictly consistent start: the reference with each link's eigenvalues raised to 1e-2.
    let mut x = x_ref.clone();
    coords.project_consistent_with(&mut x, 1e-2);
    let mut nu = DVector::<f64>::zeros(b);
    // The barrier's "degree": 4 per link, 1 per joint term.
    let degree = (4 * coords.dof + p - 10 * coords.dof) as f64;
    let mut t = 1.0;
    let residual = |x: &DVector<f64>, nu: &DVector<f64>, t: f64| {
        barrier(coords, x).map(|(_, g, _)| {
            let dual = (x - &x_ref) * t + g + a.transpose() * nu;
            let primal = &a * x - beta;
            (dual.norm_squared() + primal.norm_squared()).sqrt()
        })
    };
    let mut steps = 0;
    loop {
        for _ in 0..100 {
            steps += 1;
            let (_, g, h) = barrier(coords, &x).expect("strictly inside");
            let dual = (&x - &x_ref) * t + &g + a.transpose() * &nu;
            let primal = &a * &x - beta;
            let mut kkt = DMatrix::<f64>::zeros(p + b, p + b);
            kkt.view_mut((0, 0), (p, p))
                .copy_from(&(h + DMatrix::identity(p, p) * t));
            kkt.view_mut((0, p), (p, b)).copy_from(&a.transpose());
            kkt.view_mut((p, 0), (b, p)).copy_from(&a);
            let mut rhs = DVector::<f64>::zeros(p + b);
            rhs.rows_mut(0, p).copy_from(&(-&dual));
            rhs.rows_mut(p, b).copy_from(&(-&primal));
            let Some(step) = kkt.lu().solve(&rhs) else {
                break;
            };
            let (dx, dnu) = (step.rows(0, p).into_owned(), step.rows(p, b).into_owned());
            let before = (dual.norm_squared() + primal.norm_squared()).sqrt();
            let mut s = 1.0;
            let mut taken = false;
            while s > 1e-12 {
                let (xs, nus) = (&x + &dx * s, &nu + &dnu * s);
                if let Some(after) = residual(&xs, &nus, t)
                    && after <= (1.0 - 0.01 * s) * before
                {
                    x = xs;
                    nu = nus;
                    taken = true;
                    break;
                }
                s *= 0.5;
            }
            let primal = &a * &x - beta;
            let met = primal
                .iter()
                .zip(&scale)
                .all(|(r, sc)| r.abs() <= 1e-12 * sc);
            if !taken || (met && dx.norm() * s <= 1e-13 * (1.0 + x.norm())) {
                break;
            }
        }
        let primal = &a * &x - beta;
        let met = primal
            .iter()
            .zip(&scale)
            .all(|(r, sc)| r.abs() <= 1e-11 * sc);
        if !met {
            let worst = (0..b)
                .max_by(|i, j| {
                    (primal[*i].abs() / scale[*i]).total_cmp(&(primal[*j].abs() / scale[*j]))
                })
                .unwrap_or(0);
            return Err(Inconsistent {
                base: worst,
                wanted: beta[worst],
                nearest: beta[worst] + primal[worst],
            });
        }
        if degree / t <= 1e-12 || steps >= MAX_PROJECTIONS {
            return Ok(coords.to_pi(&x));
        }
        t *= 10.0;
    }
}

/// Standard parameters whose base parameters are `beta` (to rounding) and that are physically
/// consistent — per link a positive mass and a positive-definite inertia about the centre of
/// mass within the triangle inequalities (the pseudo-inertia `J ≻ 0`, Wensing et al. 2017),
/// every joint term non-negative — the closest such to `prior` (the description's) in the
/// Frobenius norm of the links' scaled pseudo-inertias (`Coordinates`).
///
/// Then the standard parameters that enter no base parameter ([`BaseParameters::absent`]) are
/// set back to the description's centre-of-mass coordinate and inertia about the centre of mass
/// (at the new mass and centre of mass), on every link that stays consistent so: they change
/// no base parameter, and the distance alone would move them with the others.
pub fn consistent_standard(
    base: &BaseParameters,
    beta: &[f64],
    prior: &[f64],
) -> Result<Vec<f64>, Inconsistent> {
    let p = prior.len();
    let mut k = DMatrix::<f64>::zeros(base.len(), p);
    for (r, c) in base.combos.iter().enumerate() {
        for (i, x) in c {
            k[(r, *i)] = *x;
        }
    }
    let beta = DVector::from_column_slice(beta);
    let coords = Coordinates::new(base, prior);
    let mut out = project(&coords, &k, &beta, prior)?;
    let absent = |i: usize| base.absent.contains(&i);
    for j in 0..base.dof {
        let at = 10 * j;
        let (m0, m1) = (prior[at], out[at]);
        if m1 <= 0.0 || (at..at + 10).all(|i| !absent(i)) {
            continue;
        }
        let mut link: [f64; 10] = std::array::from_fn(|i| out[at + i]);
        let c0: [f64; 3] = std::array::from_fn(|a| {
            if m0 > 0.0 {
                prior[at + 1 + a] / m0
            } else {
                0.0
            }
        });
        for a in 0..3 {
            if absent(at + 1 + a) {
                link[1 + a] = m1 * c0[a];
            }
        }
        let c: [f64; 3] = std::array::from_fn(|a| link[1 + a] / m1);
        let square = |v: &[f64; 3]| v.iter().map(|x| x * x).sum::<f64>();
        let (cc0, cc) = (square(&c0), square(&c));
        let entries = [(0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2)];
        for (slot, (r, s)) in entries.into_iter().enumerate() {
            if absent(at + 4 + slot) {
                let delta = if r == s { 1.0 } else { 0.0 };
                let about_com = prior[at + 4 + slot] - m0 * (delta * cc0 - c0[r] * c0[s]);
                link[4 + slot] = about_com + m1 * (delta * cc - c[r] * c[s]);
            }
        }
        let (mass, length) = coords.links[j];
        let j_link = pseudo_inertia(&link, mass, length);
        if j_link.symmetric_eigenvalues().min() >= 0.5 * MARGIN {
            out[at..at + 10].copy_from_slice(&link);
        }
    }
    // Rounding noise (1e-111 where the description has 0) is 0.
    for link in out[..10 * base.dof].chunks_mut(10) {
        let top = link.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for v in link.iter_mut().filter(|v| v.abs() <= 1e-15 * top) {
            *v = 0.0;
        }
    }
    Ok(out)
}
