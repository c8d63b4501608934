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
/// [`OUTLIER_RATIO`] times their root-mean-square.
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
pub const OUTLIER_RATIO: f64 = 1e3;

/// The largest joint position a sample may give (rad or m): a description's largest angle and
/// length ([`crate::robot::MAX_ANGLE`], [`crate::robot::MAX_LENGTH`]).
pub const MAX_POSITION: f64 = crate::robot::MAX_ANGLE;

/// The largest velocity, acceleration or torque a sample may give (SI units): a description's
/// largest value ([`crate::robot::MAX_MAGNITUDE`]). The regressor is at most quadratic in the
/// velocities and linear in the accelerations, over lengths and gravity within the loaders'
/// bounds, so every entry stays below about 1e45 and the sums of squares of any number of rows
/// far below f64's largest value (1.8e308): the factorisation stays finite.
pub const MAX_SAMPLE: f64 = crate::robot::MAX_MAGNITUDE;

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
    /// A value beyond [`MAX_POSITION`] or [`MAX_SAMPLE`].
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
pub fn column_name(c: usize, n: usize) -> String {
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
    /// ([`MAX_POSITION`], [`MAX_SAMPLE`]) is an error and adds nothing.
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
