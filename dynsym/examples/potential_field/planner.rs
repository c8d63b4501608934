//! The potential-field planner of Spong, Hutchinson and Vidyasagar, *Robot Modeling and
//! Control* ("Path and trajectory planning": ch. 5 of the first edition, ch. 7 of the second),
//! artificial potential fields in the workspace acting on control points of the arm, mapped to
//! the configuration space through their Jacobians.
//!
//! Generic over the arm ([`Arm`]): it needs only the positions of some control points on the arm
//! (the link origins, as in the book) and their 3 × N position Jacobians.
//!
//! - Attraction: each control point `i` is pulled toward its own position at the goal
//!   configuration, `g_i = o_i(q_goal)`: parabolic within distance `d` of it (`F = −ζ (o − g)`,
//!   potential `½ ζ |o − g|²`), conic beyond (`F = −d ζ (o − g)/|o − g|`, potential
//!   `d ζ |o − g| − ½ ζ d²`, so potential and force are continuous at `d`).
//! - Repulsion: from each obstacle (spheres, axis-aligned boxes) on each *probe*: every control
//!   point, and `samples` points spaced evenly along each segment of the arm's skeleton
//!   ([`Arm::segments`], the book's "floating repulsive control points"), whose Jacobian is the
//!   same interpolation of the end points' Jacobians (exact, since the probe is that
//!   interpolation of their positions). `F = η (1/ρ − 1/ρ₀)(1/ρ²) ∇ρ` for `ρ ≤ ρ₀`, zero beyond,
//!   with `ρ` the distance from the probe to the obstacle's surface and `∇ρ` its unit gradient
//!   (potential `½ η (1/ρ − 1/ρ₀)²`).
//! - Joint space: `τ = Σ Jᵢᵀ Fᵢ` (`= −∇_q U`), step `q ← q + α τ/|τ|`, clamped to the joint
//!   limits. The step length backtracks: halved (up to [`Params::max_halvings`] times) while
//!   the step would not lower the potential, doubled back toward `α` after each success. The
//!   potential is +∞ with a probe inside an obstacle, so no step enters one; near the goal the
//!   shorter steps end the zig-zag a fixed-length normalised step falls into.
//! - Local minimum: the potential fell by less than `stall_fraction` over the last `window`
//!   steps (the book tests the configuration's progress instead; with shrinking steps near the
//!   goal that would fire too early), or no step lowers it. Then a random walk of `walk_steps`
//!   steps, each joint moved by a uniform random amount in `±walk_amplitude` (clamped to the
//!   limits, collision-free), and descent goes on. After `max_walks` walks the run ends
//!   [`Outcome::Stuck`]; so does a run that uses up `max_steps`.
//! - Stop: `|q − q_goal| < tolerance` (joint space, radians) or every control point within
//!   `epsilon` (m) of its goal position. A goal configuration that puts a probe inside an
//!   obstacle is unreachable: detected before the first step.
//!
//! Clearance: the smallest signed distance from any probe (control points and the samples along
//! the segments) to any obstacle surface; negative inside an obstacle.

use std::fmt;

/// An arm as the planner sees it: `N` joints, `M` control points.
pub(crate) trait Arm<const N: usize, const M: usize> {
    /// The control points (base frame) and their position Jacobians (`[i]` is the 3 × N
    /// Jacobian of point `i`, base axes) at `q`.
    fn points(&self, q: &[f64; N]) -> Points<N, M>;
    /// Lower and upper limit of each joint (radians).
    fn limits(&self) -> [(f64, f64); N];
    /// Pairs of control points joined by a rigid part of the arm, sampled for repulsion and
    /// clearance.
    fn segments(&self) -> &[(usize, usize)];
    /// What each control point is, for messages.
    fn point_names(&self) -> [&'static str; M];
}

/// Control-point positions and their Jacobians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Points<const N: usize, const M: usize> {
    /// Position of each control point.
    pub(crate) pos: [[f64; 3]; M],
    /// `jac[i][r][j] = ∂ pos[i][r] / ∂ q[j]`.
    pub(crate) jac: [[[f64; N]; 3]; M],
}

/// An obstacle in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Obstacle {
    /// A ball.
    Sphere {
        /// Centre.
        centre: [f64; 3],
        /// Radius (> 0).
        radius: f64,
    },
    /// An axis-aligned box `min ≤ p ≤ max`.
    Box {
        /// Lower corner.
        min: [f64; 3],
        /// Upper corner.
        max: [f64; 3],
    },
}

impl Obstacle {
    /// Signed distance from `p` to the surface (negative inside) and its unit gradient in `p`.
    pub(crate) fn distance(&self, p: &[f64; 3]) -> (f64, [f64; 3]) {
        match *self {
            Obstacle::Sphere { centre, radius } => {
                let e = sub(p, &centre);
                let n = norm(&e);
                if n == 0.0 {
                    // At the centre every direction is steepest: pick +z.
                    (-radius, [0.0, 0.0, 1.0])
                } else {
                    (n - radius, scale(&e, 1.0 / n))
                }
            }
            Obstacle::Box { min, max } => {
                let closest = [0, 1, 2].map(|k| p[k].clamp(min[k], max[k]));
                let e = sub(p, &closest);
                let n = norm(&e);
                if n > 0.0 {
                    (n, scale(&e, 1.0 / n))
                } else {
                    // Inside: the nearest face, its outward normal.
                    let mut best = (f64::INFINITY, [0.0; 3]);
                    for k in 0..3 {
                        let mut g = [0.0; 3];
                        if p[k] - min[k] < best.0 {
                            g[k] = -1.0;
                            best = (p[k] - min[k], g);
                        }
                        let mut g = [0.0; 3];
                        if max[k] - p[k] < best.0 {
                            g[k] = 1.0;
                            best = (max[k] - p[k], g);
                        }
                    }
                    (-best.0, best.1)
                }
            }
        }
    }

    /// Why the obstacle is malformed, if it is.
    fn invalid(&self) -> Option<String> {
        match *self {
            Obstacle::Sphere { centre, radius } => {
                if !(centre.iter().all(|c| c.is_finite()) && radius.is_finite() && radius > 0.0) {
                    return Some(format!(
                        "sphere centre {centre:?} radius {radius}: needs a finite centre and a radius > 0"
                    ));
                }
            }
            Obstacle::Box { min, max } => {
                if !(0..3).all(|k| min[k].is_finite() && max[k].is_finite() && min[k] < max[k]) {
                    return Some(format!(
                        "box min {min:?} max {max:?}: needs finite corners with min < max on every axis"
                    ));
                }
            }
        }
        None
    }
}

/// Gains, step size and budgets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Params {
    /// Attractive gain ζ.
    pub(crate) zeta: f64,
    /// Distance `d` (m) where the attractive field turns from parabolic to conic.
    pub(crate) d: f64,
    /// Repulsive gain η.
    pub(crate) eta: f64,
    /// Influence distance ρ₀ (m) of an obstacle.
    pub(crate) rho0: f64,
    /// Step length α (rad) of the normalised gradient step.
    pub(crate) alpha: f64,
    /// Goal tolerance `|q − q_goal|` (rad).
    pub(crate) tolerance: f64,
    /// Goal tolerance in the workspace: every control point within this (m) of its goal
    /// position.
    pub(crate) epsilon: f64,
    /// Probes per segment, besides its end points.
    pub(crate) samples: usize,
    /// Steps of the local-minimum test.
    pub(crate) window: usize,
    /// A local minimum: the potential fell by less than this fraction over `window` steps.
    pub(crate) stall_fraction: f64,
    /// Halvings of a step that does not lower the potential before it counts as a local
    /// minimum.
    pub(crate) max_halvings: usize,
    /// Steps of one random walk.
    pub(crate) walk_steps: usize,
    /// Largest move of one joint in one random-walk step (rad).
    pub(crate) walk_amplitude: f64,
    /// Random walks before giving up.
    pub(crate) max_walks: usize,
    /// Steps in all (descent and walks) before giving up.
    pub(crate) max_steps: usize,
    /// Seed of the random walks.
    pub(crate) seed: u64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            zeta: 1.0,
            d: 0.2,
            eta: 1e-4,
            rho0: 0.1,
            alpha: 0.01,
            tolerance: 0.02,
            epsilon: 0.005,
            samples: 3,
            window: 50,
            stall_fraction: 0.01,
            max_halvings: 10,
            walk_steps: 30,
            walk_amplitude: 0.05,
            max_walks: 10,
            max_steps: 4000,
            seed: 1,
        }
    }
}

/// Why a run did not reach the goal.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum StuckReason {
    /// A probe of the goal configuration is inside (or on) an obstacle: found before the first
    /// step.
    GoalInObstacle {
        /// The probe: a control point's name, or `"the point 1/4 of the way from A to B"`.
        probe: String,
        /// Index of the obstacle.
        obstacle: usize,
        /// How deep the probe is inside (m, ≥ 0).
        depth: f64,
    },
    /// Still in a local minimum after every random walk.
    NoProgress {
        /// Random walks made.
        walks: usize,
    },
    /// The step budget ran out.
    StepBudget,
}

impl fmt::Display for StuckReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StuckReason::GoalInObstacle {
                probe,
                obstacle,
                depth,
            } => write!(
                f,
                "the goal is unreachable: at the goal configuration {probe} is {depth:.4} m inside obstacle {obstacle}"
            ),
            StuckReason::NoProgress { walks } => write!(
                f,
                "no progress: still in a local minimum after {walks} random walks"
            ),
            StuckReason::StepBudget => write!(f, "the step budget ran out"),
        }
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Outcome {
    /// Within the tolerance of the goal.
    Reached,
    /// Not reached, for this reason.
    Stuck {
        /// Why.
        reason: StuckReason,
        /// Steps taken.
        steps: usize,
        /// Random walks made.
        walks: usize,
    },
}

/// What a step was.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum StepKind {
    /// The start configuration.
    Start,
    /// A gradient step.
    Descent,
    /// A random-walk step.
    Walk,
}

/// One configuration along the run.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Sample<const N: usize> {
    /// What brought the arm here.
    pub(crate) kind: StepKind,
    /// The configuration.
    pub(crate) q: [f64; N],
    /// `|q − q_goal|` (rad).
    pub(crate) joint_distance: f64,
    /// Largest distance of a control point from its goal position (m).
    pub(crate) task_distance: f64,
    /// Smallest signed distance of a probe to an obstacle (m; +∞ without obstacles).
    pub(crate) clearance: f64,
    /// The total potential.
    pub(crate) potential: f64,
}

/// A finished run.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Run<const N: usize> {
    /// How it ended.
    pub(crate) outcome: Outcome,
    /// Every configuration visited, the start first.
    pub(crate) trace: Vec<Sample<N>>,
    /// Random walks made.
    pub(crate) walks: usize,
}

impl<const N: usize> Run<N> {
    /// Steps taken (descent and walks).
    pub(crate) fn steps(&self) -> usize {
        self.trace.len() - 1
    }

    /// The last configuration.
    pub(crate) fn last(&self) -> &Sample<N> {
        self.trace.last().expect("a run has its start")
    }

    /// One line on how the run ended.
    pub(crate) fn outcome_message(&self) -> String {
        match &self.outcome {
            Outcome::Reached => "reached the goal".into(),
            Outcome::Stuck { reason, .. } => format!("stuck: {reason}"),
        }
    }

    /// The smallest clearance along the run.
    pub(crate) fn min_clearance(&self) -> f64 {
        self.trace
            .iter()
            .map(|s| s.clearance)
            .fold(f64::INFINITY, f64::min)
    }
}

/// Bad input to the planner (not a planning failure).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PlanError(pub(crate) String);

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// A probe: `(1 − s) point[a] + s point[b]`.
#[derive(Clone, Copy, Debug)]
struct Probe {
    a: usize,
    b: usize,
    s: f64,
}

impl Probe {
    fn name<const M: usize>(&self, names: &[&str; M], samples: usize) -> String {
        if self.a == self.b {
            names[self.a].to_string()
        } else {
            let k = (self.s * (samples + 1) as f64).round() as usize;
            format!(
                "the point {k}/{} of the way from {} to {}",
                samples + 1,
                names[self.a],
                names[self.b]
            )
        }
    }
}

/// The fields of one scene: arm, goal, obstacles, gains.
pub(crate) struct Field<'a, A, const N: usize, const M: usize> {
    arm: &'a A,
    goal: [[f64; 3]; M],
    obstacles: &'a [Obstacle],
    params: Params,
    probes: Vec<Probe>,
}

/// The potential and the joint-space force at one configuration.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Eval<const N: usize> {
    /// Total potential `U(q)`.
    pub(crate) potential: f64,
    /// `τ = Σ Jᵢᵀ Fᵢ = −∇_q U`.
    pub(crate) tau: [f64; N],
    /// Smallest signed probe–obstacle distance.
    pub(crate) clearance: f64,
    /// Largest control-point distance from its goal position.
    pub(crate) task_distance: f64,
}

impl<'a, A: Arm<N, M>, const N: usize, const M: usize> Field<'a, A, N, M> {
    /// The scene; the goal positions are the control points at `q_goal`.
    pub(crate) fn new(
        arm: &'a A,
        q_goal: &[f64; N],
        obstacles: &'a [Obstacle],
        params: Params,
    ) -> Self {
        let mut probes: Vec<Probe> = (0..M).map(|i| Probe { a: i, b: i, s: 0.0 }).collect();
        for &(a, b) in arm.segments() {
            for k in 1..=params.samples {
                probes.push(Probe {
                    a,
                    b,
                    s: k as f64 / (params.samples + 1) as f64,
                });
            }
        }
        Field {
            arm,
            goal: arm.points(q_goal).pos,
            obstacles,
            params,
            probes,
        }
    }

    fn probe_pos(&self, pts: &Points<N, M>, p: &Probe) -> [f64; 3] {
        let (pa, pb) = (&pts.pos[p.a], &pts.pos[p.b]);
        [0, 1, 2].map(|r| (1.0 - p.s) * pa[r] + p.s * pb[r])
    }

    /// Smallest signed probe–obstacle distance at `pts`, with the probe and obstacle.
    fn nearest(&self, pts: &Points<N, M>) -> (f64, usize, usize) {
        let mut best = (f64::INFINITY, 0, 0);
        for (k, probe) in self.probes.iter().enumerate() {
            let x = self.probe_pos(pts, probe);
            for (o, obs) in self.obstacles.iter().enumerate() {
                let (rho, _) = obs.distance(&x);
                if rho < best.0 {
                    best = (rho, k, o);
                }
            }
        }
        best
    }

    /// The potential and force at `q` (the repulsive potential is +∞ where a probe is inside or
    /// on an obstacle, and the force there is not used).
    pub(crate) fn eval(&self, q: &[f64; N]) -> Eval<N> {
        let pts = self.arm.points(q);
        let Params {
            zeta, d, eta, rho0, ..
        } = self.params;
        let mut potential = 0.0;
        let mut tau = [0.0; N];
        let mut task_distance: f64 = 0.0;
        // Adds Jᵀ F for the probe (1 − s) point[a] + s point[b].
        let push = |tau: &mut [f64; N], a: usize, b: usize, s: f64, f: &[f64; 3]| {
            for (j, t) in tau.iter_mut().enumerate() {
                for (r, fr) in f.iter().enumerate() {
                    *t += ((1.0 - s) * pts.jac[a][r][j] + s * pts.jac[b][r][j]) * fr;
                }
            }
        };
        for i in 0..M {
            let e = sub(&pts.pos[i], &self.goal[i]);
            let n = norm(&e);
            task_distance = task_distance.max(n);
            let f = if n <= d {
                potential += 0.5 * zeta * n * n;
                scale(&e, -zeta)
            } else {
                potential += d * zeta * n - 0.5 * zeta * d * d;
                scale(&e, -d * zeta / n)
            };
            push(&mut tau, i, i, 0.0, &f);
        }
        let mut clearance = f64::INFINITY;
        for probe in &self.probes {
            let x = self.probe_pos(&pts, probe);
            for obs in self.obstacles {
                let (rho, grad) = obs.distance(&x);
                clearance = clearance.min(rho);
                if rho <= 0.0 {
                    potential = f64::INFINITY;
                } else if rho <= rho0 {
                    let w = 1.0 / rho - 1.0 / rho0;
                    potential += 0.5 * eta * w * w;
                    push(
                        &mut tau,
                        probe.a,
                        probe.b,
                        probe.s,
                        &scale(&grad, eta * w / (rho * rho)),
                    );
                }
            }
        }
        Eval {
            potential,
            tau,
            clearance,
            task_distance,
        }
    }
}

/// Plans from `start` to `goal` among `obstacles`.
///
/// `Err` for bad input (a configuration outside the joint limits or not finite, a malformed
/// obstacle or parameter, the start inside an obstacle); otherwise a [`Run`], which ends
/// [`Outcome::Reached`] or [`Outcome::Stuck`] within `max_steps` steps.
pub(crate) fn plan<A: Arm<N, M>, const N: usize, const M: usize>(
    arm: &A,
    start: &[f64; N],
    goal: &[f64; N],
    obstacles: &[Obstacle],
    params: &Params,
) -> Result<Run<N>, PlanError> {
    check_params(params)?;
    let limits = arm.limits();
    for (name, q) in [("start", start), ("goal", goal)] {
        for (j, (&x, &(lo, hi))) in q.iter().zip(&limits).enumerate() {
            if !(x.is_finite() && lo <= x && x <= hi) {
                return Err(PlanError(format!(
                    "{name} configuration: joint {} = {x} is outside its limits [{lo}, {hi}]",
                    j + 1
                )));
            }
        }
    }
    for (k, obs) in obstacles.iter().enumerate() {
        if let Some(why) = obs.invalid() {
            return Err(PlanError(format!("obstacle {k}: {why}")));
        }
    }
    let field = Field::new(arm, goal, obstacles, *params);
    for (name, q) in [("start", start), ("goal", goal)] {
        let pts = arm.points(q);
        let finite = pts.pos.iter().flatten().all(|x| x.is_finite())
            && pts.jac.iter().flatten().flatten().all(|x| x.is_finite());
        if !finite {
            return Err(PlanError(format!(
                "the arm's kinematics at the {name} configuration {q:?} are not finite"
            )));
        }
    }
    let sample = |kind, q: &[f64; N], e: &Eval<N>| Sample {
        kind,
        q: *q,
        joint_distance: norm(&sub(q, goal)),
        task_distance: e.task_distance,
        clearance: e.clearance,
        potential: e.potential,
    };
    let mut current = field.eval(start);
    if current.clearance <= 0.0 {
        let (rho, k, o) = field.nearest(&arm.points(start));
        return Err(PlanError(format!(
            "the start configuration is in collision: {} is {:.4} m inside obstacle {o}",
            field.probes[k].name(&arm.point_names(), params.samples),
            -rho
        )));
    }
    let mut trace = vec![sample(StepKind::Start, start, &current)];
    let (rho, k, o) = field.nearest(&arm.points(goal));
    if rho <= 0.0 {
        return Ok(Run {
            outcome: Outcome::Stuck {
                reason: StuckReason::GoalInObstacle {
                    probe: field.probes[k].name(&arm.point_names(), params.samples),
                    obstacle: o,
                    depth: -rho,
                },
                steps: 0,
                walks: 0,
            },
            trace,
            walks: 0,
        });
    }

    let mut rng = Rng::new(params.seed);
    let mut q = *start;
    let mut walks = 0;
    let mut alpha = params.alpha;
    // Index into `trace` where the current descent began (the local-minimum window does not
    // reach back into a walk).
    let mut descent_from = 0;
    let stuck = |reason, trace: Vec<Sample<N>>, walks| Run {
        outcome: Outcome::Stuck {
            reason,
            steps: trace.len() - 1,
            walks,
        },
        trace,
        walks,
    };
    loop {
        let last = trace.last().expect("non-empty");
        if last.joint_distance < params.tolerance || last.task_distance < params.epsilon {
            return Ok(Run {
                outcome: Outcome::Reached,
                trace,
                walks,
            });
        }
        if trace.len() > params.max_steps {
            return Ok(stuck(StuckReason::StepBudget, trace, walks));
        }
        // One normalised gradient step, halved while it would not lower the potential (which
        // is +∞ inside an obstacle, so no step enters one). A joint at a limit with τ pushing
        // it beyond stays there: that component of τ is dropped before normalising.
        let tau: [f64; N] = std::array::from_fn(|j| {
            let (t, (lo, hi)) = (current.tau[j], limits[j]);
            if (q[j] <= lo && t < 0.0) || (q[j] >= hi && t > 0.0) {
                0.0
            } else {
                t
            }
        });
        let tn = norm(&tau);
        let mut next = None;
        if tn > 0.0 && tn.is_finite() {
            for _ in 0..=params.max_halvings {
                let cand = clamp(&add(&q, &scale(&tau, alpha / tn)), &limits);
                let e = field.eval(&cand);
                if e.potential < current.potential && e.clearance > 0.0 {
                    next = Some((cand, e));
                    break;
                }
                alpha *= 0.5;
            }
        }
        let mut minimum = next.is_none();
        if let Some((cand, e)) = next {
            q = cand;
            current = e;
            alpha = (2.0 * alpha).min(params.alpha);
            trace.push(sample(StepKind::Descent, &q, &current));
            let n = trace.len() - 1;
            minimum = n - descent_from >= params.window
                && current.potential
                    > (1.0 - params.stall_fraction) * trace[n - params.window].potential;
        }
        if minimum {
            if walks == params.max_walks {
                return Ok(stuck(StuckReason::NoProgress { walks }, trace, walks));
            }
            walks += 1;
            for _ in 0..params.walk_steps {
                if trace.len() > params.max_steps {
                    break;
                }
                // A collision-free random move (a few draws; staying put if none is).
                for _ in 0..8 {
                    let dq: [f64; N] = std::array::from_fn(|_| {
                        params.walk_amplitude * (2.0 * rng.uniform() - 1.0)
                    });
                    let cand = clamp(&add(&q, &dq), &limits);
                    let e = field.eval(&cand);
                    if e.clearance > 0.0 {
                        (q, current) = (cand, e);
                        break;
                    }
                }
                trace.push(sample(StepKind::Walk, &q, &current));
            }
            alpha = params.alpha;
            descent_from = trace.len() - 1;
        }
    }
}

fn check_params(p: &Params) -> Result<(), PlanError> {
    let positive = [
        ("zeta", p.zeta),
        ("d", p.d),
        ("eta", p.eta),
        ("rho0", p.rho0),
        ("alpha", p.alpha),
        ("tolerance", p.tolerance),
        ("epsilon", p.epsilon),
        ("stall_fraction", p.stall_fraction),
        ("walk_amplitude", p.walk_amplitude),
    ];
    for (name, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(PlanError(format!(
                "parameter {name} = {v}: needs a finite value > 0"
            )));
        }
    }
    if p.stall_fraction >= 1.0 {
        return Err(PlanError(format!(
            "parameter stall_fraction = {}: needs a value < 1",
            p.stall_fraction
        )));
    }
    if p.window == 0 || p.walk_steps == 0 || p.max_steps == 0 {
        return Err(PlanError(
            "parameters window, walk_steps and max_steps need to be ≥ 1".into(),
        ));
    }
    Ok(())
}

/// xorshift64* (Vigna, "An experimental exploration of Marsaglia's xorshift generators,
/// scrambled", 2016), seeded through one round of splitmix64 so that every seed, 0 included,
/// gives a non-zero state. Deterministic across platforms.
pub(crate) struct Rng(u64);

impl Rng {
    /// The generator for `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        Rng(if z == 0 { 1 } else { z })
    }

    /// The next 64 random bits.
    pub(crate) fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[0, 1)`, 53 bits.
    pub(crate) fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

pub(crate) fn sub<const K: usize>(a: &[f64; K], b: &[f64; K]) -> [f64; K] {
    std::array::from_fn(|k| a[k] - b[k])
}

fn add<const K: usize>(a: &[f64; K], b: &[f64; K]) -> [f64; K] {
    std::array::from_fn(|k| a[k] + b[k])
}

fn scale<const K: usize>(a: &[f64; K], s: f64) -> [f64; K] {
    a.map(|x| x * s)
}

pub(crate) fn norm<const K: usize>(a: &[f64; K]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn clamp<const N: usize>(q: &[f64; N], limits: &[(f64, f64); N]) -> [f64; N] {
    std::array::from_fn(|j| q[j].clamp(limits[j].0, limits[j].1))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// TEST STAND-IN, not a bundled robot: a planar 3R arm in the base's x–y plane (links 1.0,
    /// 0.8, 0.6 m, joints at ±π), with hand-written kinematics. Control points: the base (fixed)
    /// and the origins of links 2, 3 and the tip; the segments join them in order.
    pub(crate) struct Planar3;

    const L: [f64; 3] = [1.0, 0.8, 0.6];

    impl Arm<3, 4> for Planar3 {
        fn points(&self, q: &[f64; 3]) -> Points<3, 4> {
            let mut pos = [[0.0; 3]; 4];
            let mut jac = [[[0.0; 3]; 3]; 4];
            let mut angle = 0.0;
            // Direction of each link, d/dθ of it.
            let mut dirs = [[0.0; 2]; 3];
            for k in 0..3 {
                angle += q[k];
                dirs[k] = [angle.cos(), angle.sin()];
                pos[k + 1] = [
                    pos[k][0] + L[k] * dirs[k][0],
                    pos[k][1] + L[k] * dirs[k][1],
                    0.0,
                ];
            }
            // Link k (turned by joints 0..=k) carries the points k+1 and beyond.
            for (k, dir) in dirs.iter().enumerate() {
                for [x, y, _] in jac.iter_mut().skip(k + 1) {
                    for (xj, yj) in x.iter_mut().zip(y.iter_mut()).take(k + 1) {
                        *xj -= L[k] * dir[1];
                        *yj += L[k] * dir[0];
                    }
                }
            }
            Points { pos, jac }
        }

        fn limits(&self) -> [(f64, f64); 3] {
            [(-std::f64::consts::PI, std::f64::consts::PI); 3]
        }

        fn segments(&self) -> &[(usize, usize)] {
            &[(0, 1), (1, 2), (2, 3)]
        }

        fn point_names(&self) -> [&'static str; 4] {
            ["the base", "the elbow", "the wrist", "the tip"]
        }
    }

    const START: [f64; 3] = [0.2, 0.3, -0.2];
    const GOAL: [f64; 3] = [1.4, -0.5, 0.6];

    fn lerp(a: &[f64; 3], b: &[f64; 3], s: f64) -> [f64; 3] {
        std::array::from_fn(|k| (1.0 - s) * a[k] + s * b[k])
    }

    /// A sphere on the tip's path along the straight joint-space line from START to GOAL. (On
    /// the elbow's instead, it would block every path: in the plane the elbow stays on its
    /// circle about the base.)
    fn sphere_on_path() -> Obstacle {
        Obstacle::Sphere {
            centre: Planar3.points(&lerp(&START, &GOAL, 0.5)).pos[3],
            radius: 0.15,
        }
    }

    /// Smallest clearance along the straight joint-space line (200 configurations).
    fn straight_line_clearance(obstacles: &[Obstacle]) -> f64 {
        let field = Field::new(&Planar3, &GOAL, obstacles, Params::default());
        (0..=200)
            .map(|k| field.eval(&lerp(&START, &GOAL, k as f64 / 200.0)).clearance)
            .fold(f64::INFINITY, f64::min)
    }

    fn assert_reached(run: &Run<3>, p: &Params) {
        assert_eq!(run.outcome, Outcome::Reached, "{:?}", run.last());
        assert!(run.steps() <= p.max_steps);
        let last = run.last();
        assert!(last.joint_distance < p.tolerance || last.task_distance < p.epsilon);
    }

    #[test]
    fn stand_in_jacobians_are_the_derivatives_of_its_points() {
        let q = [0.4, -0.9, 1.3];
        let pts = Planar3.points(&q);
        let h = 1e-6;
        for j in 0..3 {
            let (mut qp, mut qm) = (q, q);
            qp[j] += h;
            qm[j] -= h;
            let (a, b) = (Planar3.points(&qp).pos, Planar3.points(&qm).pos);
            for i in 0..4 {
                for r in 0..3 {
                    let fd = (a[i][r] - b[i][r]) / (2.0 * h);
                    assert!((fd - pts.jac[i][r][j]).abs() < 1e-8, "J[{i}][{r}][{j}]");
                }
            }
        }
    }

    #[test]
    fn obstacle_distances() {
        let ball = Obstacle::Sphere {
            centre: [1.0, 0.0, 0.0],
            radius: 0.5,
        };
        assert_eq!(ball.distance(&[3.0, 0.0, 0.0]), (1.5, [1.0, 0.0, 0.0]));
        assert_eq!(ball.distance(&[1.0, 0.25, 0.0]), (-0.25, [0.0, 1.0, 0.0]));
        let cube = Obstacle::Box {
            min: [0.0, 0.0, 0.0],
            max: [1.0, 2.0, 3.0],
        };
        // Beyond a face, beyond an edge, inside nearest the y = 2 face.
        assert_eq!(cube.distance(&[0.5, 1.0, 4.0]), (1.0, [0.0, 0.0, 1.0]));
        let (rho, g) = cube.distance(&[2.0, 3.0, 1.0]);
        assert!((rho - 2f64.sqrt()).abs() < 1e-15);
        assert!((g[0] - g[1]).abs() < 1e-15 && g[2] == 0.0);
        assert_eq!(cube.distance(&[0.5, 1.9, 1.0]).1, [0.0, 1.0, 0.0]);
        assert!((cube.distance(&[0.5, 1.9, 1.0]).0 + 0.1).abs() < 1e-12);
    }

    #[test]
    fn tau_is_minus_the_gradient_of_the_potential() {
        // A sphere and a box both within ρ₀ of some probe, control points in both the parabolic
        // and the conic region: τ from the Jacobians against central differences of U.
        let q = [0.5, -0.4, 0.9];
        let pts = Planar3.points(&q);
        let obstacles = [
            Obstacle::Sphere {
                centre: [pts.pos[2][0] + 0.12, pts.pos[2][1] + 0.05, 0.03],
                radius: 0.05,
            },
            Obstacle::Box {
                min: [pts.pos[1][0] - 0.3, pts.pos[1][1] + 0.06, -0.1],
                max: [pts.pos[1][0] + 0.3, pts.pos[1][1] + 0.4, 0.1],
            },
        ];
        let params = Params {
            eta: 1e-3,
            rho0: 0.15,
            ..Params::default()
        };
        let goal = [0.9, -0.6, 0.1];
        let field = Field::new(&Planar3, &goal, &obstacles, params);
        let gp = Planar3.points(&goal).pos;
        let dist: Vec<f64> = (0..4).map(|i| norm(&sub(&pts.pos[i], &gp[i]))).collect();
        assert!(dist.iter().any(|&x| x > 0.0 && x < params.d), "{dist:?}");
        assert!(dist.iter().any(|&x| x > params.d), "{dist:?}");
        let e = field.eval(&q);
        assert!(e.clearance > 0.0 && e.clearance < 0.1, "{}", e.clearance);
        // Both obstacles act: drop each and τ changes.
        for (k, o) in obstacles.iter().enumerate() {
            let one = [*o];
            let f1 = Field::new(&Planar3, &goal, &one, params).eval(&q);
            assert!(f1.clearance < params.rho0, "obstacle {k} out of range");
        }
        let h = 1e-6;
        for j in 0..3 {
            let (mut qp, mut qm) = (q, q);
            qp[j] += h;
            qm[j] -= h;
            let fd = (field.eval(&qp).potential - field.eval(&qm).potential) / (2.0 * h);
            let scale = e.tau.iter().map(|t| t.abs()).fold(1.0, f64::max);
            assert!(
                (e.tau[j] + fd).abs() < 1e-6 * scale,
                "joint {j}: tau {} vs -dU/dq {}",
                e.tau[j],
                -fd
            );
        }
    }

    #[test]
    fn free_space_reaches_the_goal() {
        let p = Params::default();
        let run = plan(&Planar3, &START, &GOAL, &[], &p).unwrap();
        assert_reached(&run, &p);
        assert_eq!(run.walks, 0);
        assert_eq!(run.min_clearance(), f64::INFINITY);
    }

    #[test]
    fn obstacle_on_the_straight_path_is_avoided() {
        let p = Params::default();
        let boxed = {
            let c = Planar3.points(&lerp(&START, &GOAL, 0.5)).pos[3];
            Obstacle::Box {
                min: [c[0] - 0.1, c[1] - 0.1, -0.1],
                max: [c[0] + 0.1, c[1] + 0.1, 0.1],
            }
        };
        for obstacles in [[sphere_on_path()], [boxed]] {
            // The obstacle really blocks the straight line…
            assert!(straight_line_clearance(&obstacles) < 0.0);
            let run = plan(&Planar3, &START, &GOAL, &obstacles, &p).unwrap();
            assert_reached(&run, &p);
            // …and no configuration of the run touches it.
            for (k, s) in run.trace.iter().enumerate() {
                assert!(s.clearance > 0.0, "step {k}: clearance {}", s.clearance);
            }
        }
    }

    #[test]
    fn goal_inside_an_obstacle_is_stuck_before_the_first_step() {
        let tip = Planar3.points(&GOAL).pos[3];
        let obstacles = [Obstacle::Box {
            min: [tip[0] - 0.05, tip[1] - 0.05, -0.05],
            max: [tip[0] + 0.05, tip[1] + 0.05, 0.05],
        }];
        let run = plan(&Planar3, &START, &GOAL, &obstacles, &Params::default()).unwrap();
        match &run.outcome {
            Outcome::Stuck {
                reason:
                    StuckReason::GoalInObstacle {
                        probe,
                        obstacle: 0,
                        depth,
                    },
                steps: 0,
                walks: 0,
            } => {
                assert_eq!(probe, "the tip");
                assert!((depth - 0.05).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        assert!(run.outcome_message().contains("unreachable"));
    }

    /// Walls across link 1's sweep at ±90°: the goal (q₁ = 3) is collision-free but cannot be
    /// reached from q₁ = 0 within the joint limits ±π.
    fn walls() -> [Obstacle; 2] {
        [
            Obstacle::Box {
                min: [-0.1, 0.3, -0.1],
                max: [0.1, 0.7, 0.1],
            },
            Obstacle::Box {
                min: [-0.1, -0.7, -0.1],
                max: [0.1, -0.3, 0.1],
            },
        ]
    }

    fn walled_run(seed: u64) -> Run<3> {
        let p = Params {
            max_walks: 3,
            max_steps: 1500,
            seed,
            ..Params::default()
        };
        plan(&Planar3, &[0.0, 0.2, 0.2], &[3.0, 0.2, 0.2], &walls(), &p).unwrap()
    }

    #[test]
    fn unreachable_goal_ends_stuck_within_the_budget() {
        let run = walled_run(7);
        match run.outcome {
            Outcome::Stuck {
                reason: StuckReason::NoProgress { walks: 3 },
                steps,
                walks: 3,
            } => assert!(steps <= 1500 && steps == run.steps()),
            ref other => panic!("{other:?}"),
        }
        assert!(run.min_clearance() > 0.0);
        assert!(run.trace.iter().any(|s| s.kind == StepKind::Walk));
    }

    #[test]
    fn joint_limits_hold_at_every_step() {
        // The goal on joint 1's upper limit, joint 3 starting on its lower one: the descent
        // presses on both and never passes them.
        let p = Params::default();
        let pi = std::f64::consts::PI;
        let run = plan(&Planar3, &[2.0, 0.5, -pi], &[pi, -0.3, -2.0], &[], &p).unwrap();
        assert_reached(&run, &p);
        for (k, s) in run.trace.iter().enumerate() {
            assert!(s.q.iter().all(|x| x.abs() <= pi), "step {k}: {:?}", s.q);
        }
    }

    #[test]
    fn step_budget_ends_the_run() {
        let p = Params {
            max_steps: 10,
            ..Params::default()
        };
        let run = plan(&Planar3, &START, &GOAL, &[], &p).unwrap();
        assert_eq!(
            run.outcome,
            Outcome::Stuck {
                reason: StuckReason::StepBudget,
                steps: 10,
                walks: 0
            }
        );
    }

    #[test]
    fn deterministic_for_a_fixed_seed() {
        let bits = |r: &Run<3>| -> Vec<u64> {
            r.trace
                .iter()
                .flat_map(|s| {
                    s.q.iter()
                        .chain([&s.joint_distance, &s.task_distance, &s.clearance])
                        .map(|x| x.to_bits())
                        .collect::<Vec<_>>()
                })
                .collect()
        };
        let (a, b) = (walled_run(7), walled_run(7));
        assert!(a.walks > 0);
        assert_eq!(a.outcome, b.outcome);
        assert_eq!(bits(&a), bits(&b));
        // The seed matters (the walks differ).
        assert_ne!(bits(&a), bits(&walled_run(8)));
    }

    #[test]
    fn bad_input_is_an_error_not_a_run() {
        let p = Params::default();
        let e = plan(&Planar3, &[0.0, 4.0, 0.0], &GOAL, &[], &p).unwrap_err();
        assert!(e.0.contains("start configuration: joint 2 = 4"), "{e}");
        let e = plan(&Planar3, &START, &[f64::NAN, 0.0, 0.0], &[], &p).unwrap_err();
        assert!(e.0.contains("goal configuration: joint 1 = NaN"), "{e}");
        let bad = [Obstacle::Sphere {
            centre: [0.0; 3],
            radius: -1.0,
        }];
        let e = plan(&Planar3, &START, &GOAL, &bad, &p).unwrap_err();
        assert!(e.0.contains("obstacle 0: sphere"), "{e}");
        let on_start = [Obstacle::Sphere {
            centre: Planar3.points(&START).pos[3],
            radius: 0.1,
        }];
        let e = plan(&Planar3, &START, &GOAL, &on_start, &p).unwrap_err();
        assert!(e.0.contains("start configuration is in collision"), "{e}");
        let zero_step = Params { alpha: 0.0, ..p };
        let e = plan(&Planar3, &START, &GOAL, &[], &zero_step).unwrap_err();
        assert!(e.0.contains("alpha"), "{e}");
    }
}
