//! The catalogue of generated functions: one entry per function, in emission order. The module
//! emitter, `dynsym program`, `dynsym crate`, the derive and `dynsym eval` all iterate
//! [`CATALOGUE`]; a user may ask for a subset ([`select`]).
//!
//! Each entry lists the forms its expressions may take. One, polynomial in the joints, is
//! always built; every other one is built where it is affordable (`O(n³)` forms up to
//! `CUBIC_FORM_MAX_DOF` joints, the expanded closed forms of [`crate::lagrange`] only within
//! `CLOSED_FORM_BUDGET`); the one of lowest [`super::cost`] is kept. A form may use the chosen
//! expressions of an earlier entry ([`Builder::function`]), even when that entry was not asked
//! for.
//!
//! `entries.rs` is the table, `builder.rs` the shared pieces the forms are built from and the
//! choice among them; this file the entry's type, its key, the selection of entries and the
//! limits of the forms.

use super::{Arg, Shape};
use crate::expr::ExprId;
use crate::robot::Robot;

/// One way of building a function's expressions.
pub struct Form {
    /// How it is built, for `dynsym program` and the docs.
    pub name: &'static str,
    /// The expressions, or `None` where this form is not affordable for the robot.
    build: fn(&mut Builder<'_>) -> Option<Vec<ExprId>>,
}

impl Form {
    /// This form's expressions, or `None` where it is not affordable for the robot (what
    /// [`Builder::build`] compares; tests check every form, chosen or not).
    pub fn build_with(&self, b: &mut Builder<'_>) -> Option<Vec<ExprId>> {
        (self.build)(b)
    }
}

/// One generated function: every fact about it that the emitters, the derive, `dynsym crate`
/// and the CLI need, so that adding a function is adding an entry (and its row in the `dynsym`
/// crate's table of traits, which a test compares with this one).
pub struct Spec {
    /// Its key: `CATALOGUE[id as usize]` is this entry.
    pub id: FunctionId,
    /// The Rust name.
    pub name: &'static str,
    /// Its trait in the `dynsym` crate, which the derive implements.
    pub trait_name: &'static str,
    /// What kind of function it is (the CLI's lists, the titles, the umbrella traits).
    pub group: Group,
    /// Whether it is generated only when named (or with `all`).
    pub opt_in: bool,
    /// One line of documentation.
    pub doc: &'static str,
    /// The array arguments (all `&[f64; N]`), before `p: &Params`.
    pub args: &'static [Arg],
    /// The result shape.
    pub shape: Shape,
    /// The forms it may take; at least one is always available.
    pub forms: &'static [Form],
    /// Whether it divides by `D`'s pivots, so that `D` must be regular
    /// (`super::check_mass_matrix`).
    pub needs_regular_mass_matrix: bool,
    /// Whether it is of the one chosen frame ([`super::Frame`]).
    pub of_frame: bool,
    /// Whether it needs the base parameters, so the rank analysis must be affordable
    /// ([`crate::regressor::check_rank_size`]).
    pub needs_base_parameters: bool,
    /// For which robots it is generated at all.
    pub only_if: OnlyIf,
    /// What its documentation adds for a robot with joint terms.
    pub joint_terms_doc: JointTermsDoc,
    /// The statement of a generated crate's `tests/reference.rs` that checks it at recorded
    /// case `c` (with `i` its index, `s` its torque scale, `p` the parameters).
    pub recorded_check: &'static str,
}

impl Spec {
    /// Whether it is generated for this robot at all ([`OnlyIf`]).
    pub(crate) fn applies_to(&self, robot: &Robot) -> bool {
        match self.only_if {
            OnlyIf::Always => true,
            OnlyIf::RobotHasFriction => robot.has_friction(),
        }
    }

    /// What its documentation adds for a robot with armatures and/or friction: one sentence,
    /// the armature's where the entry has one, else the friction's (nothing for a rigid-body
    /// model, whose code stays as it was).
    pub(crate) fn joint_terms_doc(&self, armature: bool, friction: bool) -> &'static str {
        let JointTermsDoc {
            armature: a,
            friction: f,
        } = self.joint_terms_doc;
        if armature && !a.is_empty() {
            a
        } else if friction {
            f
        } else {
            ""
        }
    }
}

/// The key of a catalogue entry: `Builder::function(FunctionId::MassMatrix)` cannot name an
/// entry that does not exist, as a string could.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[allow(missing_docs)]
pub enum FunctionId {
    MassMatrix,
    CoriolisMatrix,
    CoriolisTorque,
    Gravity,
    Friction,
    NonlinearEffects,
    DynamicsTerms,
    InverseDynamics,
    ForwardDynamics,
    KineticEnergy,
    PotentialEnergy,
    Regressor,
    StandardParameters,
    BaseRegressor,
    BaseParameters,
    BaseInverseDynamics,
    InverseDynamicsDerivatives,
    InverseMassMatrix,
    ForwardDynamicsDerivatives,
    LinkPoses,
    LinkOriginJacobians,
    FramePose,
    Jacobian,
    JacobianDotQd,
}

impl FunctionId {
    /// Its entry.
    pub fn spec(self) -> &'static Spec {
        &CATALOGUE[self as usize]
    }

    /// Its Rust name.
    pub fn name(self) -> &'static str {
        self.spec().name
    }
}

// Every entry sits at its id's index, so `FunctionId::spec` is a lookup, not a search.
const _: () = {
    let mut i = 0;
    while i < CATALOGUE.len() {
        assert!(
            CATALOGUE[i].id as usize == i,
            "a catalogue entry out of its id's place"
        );
        i += 1;
    }
};

/// What kind of function an entry is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// The equations of motion and their parts.
    Dynamics,
    /// The regressors and parameters of identification.
    Identification,
    /// The derivatives of the dynamics.
    Derivatives,
    /// The poses and Jacobians.
    Kinematics,
}

/// For which robots an entry is generated: named for a robot it does not apply to, it is an
/// error ([`super::Error::NoFriction`]); `all` skips it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnlyIf {
    /// Every robot.
    Always,
    /// A robot whose joints give friction (its friction torques would be zero otherwise).
    RobotHasFriction,
}

/// What an entry's documentation adds for a robot with joint terms
/// ([`crate::robot::JointDynamics`]), each sentence empty where it adds nothing.
#[derive(Clone, Copy, Debug)]
pub struct JointTermsDoc {
    /// For a robot with armatures.
    pub armature: &'static str,
    /// For a robot with friction.
    pub friction: &'static str,
}

mod builder;
mod entries;

pub use builder::{Builder, Terms};
pub use entries::CATALOGUE;

/// The names of every function, in emission order.
pub fn names() -> Vec<&'static str> {
    CATALOGUE.iter().map(|s| s.name).collect()
}

/// The entry of this name.
pub fn spec(name: &str) -> Option<&'static Spec> {
    CATALOGUE.iter().find(|s| s.name == name)
}

/// A name in a list of functions that the catalogue does not have.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownFunction {
    /// The name as written.
    pub name: String,
}

impl std::fmt::Display for UnknownFunction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.name.is_empty() {
            write!(f, "an empty function name in the list")?;
        } else {
            write!(f, "no generated function `{}`", self.name)?;
        }
        write!(
            f,
            "; the functions are {} (comma-separated, or `all`)",
            names().join(", ")
        )
    }
}

impl std::error::Error for UnknownFunction {}

/// The functions a comma-separated list names (`all`: every one), in catalogue order, each
/// once.
pub fn select(list: &str) -> Result<Selection, UnknownFunction> {
    let mut chosen = vec![false; CATALOGUE.len()];
    let mut named = vec![false; CATALOGUE.len()];
    for name in list.split(',').map(str::trim) {
        if name == "all" {
            chosen.iter_mut().for_each(|c| *c = true);
            continue;
        }
        match CATALOGUE.iter().position(|s| s.name == name) {
            Some(i) => (chosen[i], named[i]) = (true, true),
            None => {
                return Err(UnknownFunction {
                    name: name.to_owned(),
                });
            }
        }
    }
    Ok(Selection(chosen, named))
}

/// A subset of [`CATALOGUE`], and which of its functions were named (rather than implied by
/// `all` or the default).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Selection(Vec<bool>, Vec<bool>);

impl Selection {
    /// These functions, as named in a list.
    pub fn of(ids: &[FunctionId]) -> Selection {
        let chosen: Vec<bool> = CATALOGUE.iter().map(|s| ids.contains(&s.id)).collect();
        Selection(chosen.clone(), chosen)
    }

    /// Every function.
    pub fn all() -> Selection {
        Selection(vec![true; CATALOGUE.len()], vec![false; CATALOGUE.len()])
    }

    /// Whether the function of this name was named in the list (not only implied by `all`):
    /// `friction` named for a robot without friction is an error, `all` skips it.
    pub fn names(&self, name: &str) -> bool {
        CATALOGUE
            .iter()
            .position(|s| s.name == name)
            .is_some_and(|i| self.1[i])
    }

    /// Whether the function of this name is in it.
    pub fn contains(&self, name: &str) -> bool {
        CATALOGUE
            .iter()
            .position(|s| s.name == name)
            .is_some_and(|i| self.0[i])
    }

    /// Its entries, in catalogue order.
    pub fn specs(&self) -> impl Iterator<Item = &'static Spec> + '_ {
        CATALOGUE
            .iter()
            .zip(&self.0)
            .filter(|(_, c)| **c)
            .map(|(s, _)| s)
    }
}

impl Default for Selection {
    /// Every function but the opt-in ones ([`Spec::opt_in`]).
    fn default() -> Selection {
        Selection(
            CATALOGUE.iter().map(|s| !s.opt_in).collect(),
            vec![false; CATALOGUE.len()],
        )
    }
}

/// The random states the base parameters' rank analysis stacks the regressor over.
#[cfg(feature = "base-parameters")]
pub(crate) const BASE_STATES: usize = 200;

/// Whether the expanded closed forms are worth trying, and within what.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClosedForms {
    /// Only where `closed_forms_affordable` says so, within `CLOSED_FORM_BUDGET`.
    WithinBudget,
    /// Never (the compact forms alone).
    Never,
}

/// The budget of the expanded closed forms during code generation: a small part of a
/// generation's time. The bundled 6-joint robots whose closed forms win a function fit with
/// room to spare; the 7-joint arms do not (their expansions take seconds), and their compact
/// forms are the cheaper for every function anyway.
pub(crate) const CLOSED_FORM_BUDGET: crate::expr::Budget = crate::expr::Budget {
    max_terms: 20_000,
    max_work: 100_000,
};

/// The most joints whose closed forms code generation tries to expand. The expanded algebra
/// grows exponentially with the joints (a planar chain of 10 needs 6.7 M units of work), so
/// beyond this the attempt would only spend [`CLOSED_FORM_BUDGET`] to fail.
pub(crate) const CLOSED_FORM_MAX_DOF: usize = 8;

/// Whether the closed forms are worth expanding for this robot, estimated before anything is
/// built: at most [`CLOSED_FORM_MAX_DOF`] joints. The budget then bounds the attempt.
pub(crate) fn closed_forms_affordable(robot: &Robot) -> bool {
    robot.dof() <= CLOSED_FORM_MAX_DOF
}

/// The most joints for which forms with `O(n³)` nodes or operations are built (the Coriolis
/// matrix by differentiating `D`, forward dynamics by an unrolled `LDLᵀ`, the composite-inertia
/// `D` of the joint frames and what reads it): on the 6–7-joint arms they are often the
/// cheapest, on long chains the `O(n²)` and `O(n)` spatial algorithms always are, by a margin
/// that grows with the joints (the census, `tests/tests/suite/census.rs`, shows which wins
/// where; `dynsym-core/examples/forms.rs` prints every form's cost).
pub(crate) const CUBIC_FORM_MAX_DOF: usize = 12;

#[cfg(test)]
mod tests {
    use super::{Builder, CATALOGUE, ClosedForms, FunctionId, Group, spec};

    /// The groups are contiguous, in the order the CLI and the docs list them, so that the
    /// kinematics come after the dynamics.
    #[test]
    fn the_groups_are_contiguous_with_the_kinematics_last() {
        let order = [
            Group::Dynamics,
            Group::Identification,
            Group::Derivatives,
            Group::Kinematics,
        ];
        let ranks: Vec<usize> = CATALOGUE
            .iter()
            .map(|s| order.iter().position(|g| *g == s.group).unwrap())
            .collect();
        assert!(ranks.windows(2).all(|w| w[0] <= w[1]), "{ranks:?}");
        let kinematics: Vec<&str> = CATALOGUE
            .iter()
            .filter(|s| s.group == Group::Kinematics)
            .map(|s| s.name)
            .collect();
        let tail: Vec<&str> = CATALOGUE[CATALOGUE.len() - kinematics.len()..]
            .iter()
            .map(|s| s.name)
            .collect();
        assert_eq!(tail, kinematics);
    }

    /// No entry keeps a placeholder of the table's `DEFAULTS`.
    #[test]
    fn every_entry_states_its_own_facts() {
        for s in CATALOGUE {
            assert!(
                !s.name.is_empty()
                    && !s.trait_name.is_empty()
                    && !s.doc.is_empty()
                    && !s.forms.is_empty()
                    && s.recorded_check.contains(&format!("{}(", s.name)),
                "{}",
                s.name
            );
        }
    }

    /// Each entry's id, name and trait agree, and the opt-in ones are the identification and
    /// derivative functions.
    #[test]
    fn every_entry_is_at_its_id_and_named_after_it() {
        for s in CATALOGUE {
            assert_eq!(s.id.spec().name, s.name);
            assert_eq!(spec(s.name).map(|e| e.id), Some(s.id));
            let camel: String = s
                .name
                .split('_')
                .map(|w| w[..1].to_uppercase() + &w[1..])
                .collect();
            assert_eq!(s.trait_name, camel, "{}", s.name);
            assert_eq!(format!("{:?}", s.id), camel);
            assert_eq!(
                s.opt_in,
                matches!(s.group, Group::Identification | Group::Derivatives),
                "{}",
                s.name
            );
            assert!(
                s.recorded_check.contains(&format!("{}(", s.name)),
                "{}",
                s.name
            );
        }
    }

    /// Every form of every entry, each in a fresh builder (so that what it asks for is built
    /// through the forms of other entries, not found memoised), on robots with and without joint
    /// terms and parameters: none asks for an entry that is being built. A cycle would panic
    /// naming it ([`Builder::build_form`]) rather than loop.
    #[test]
    fn no_form_asks_for_an_entry_being_built() {
        let load = |name: &str| {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../robots")
                .join(name);
            crate::robot::load(&path).unwrap_or_else(|e| panic!("{e}"))
        };
        for robot in [
            load("planar_rr.yaml"),
            load("puma560.yaml"),
            spatial_chain(3),
        ] {
            for mode in [
                crate::kinematics::Mode::Numeric,
                crate::kinematics::Mode::Symbolic,
            ] {
                for s in CATALOGUE {
                    for form in s.forms {
                        let mut pool = crate::expr::Pool::new();
                        let frame = crate::codegen::Frame::tip(&robot);
                        let mut b =
                            Builder::new(&mut pool, &robot, mode, ClosedForms::Never, frame);
                        b.build_form(s, form);
                    }
                }
            }
        }
    }

    /// A form that asks for its own entry is reported as a cycle, named.
    #[test]
    #[should_panic(expected = "a cycle between the catalogue's forms: mass_matrix → mass_matrix")]
    fn a_form_asking_for_its_own_entry_is_a_named_cycle() {
        static CYCLIC: super::Form = super::Form {
            name: "cyclic",
            build: |b| Some(b.function(FunctionId::MassMatrix)),
        };
        let robot = spatial_chain(2);
        let mut pool = crate::expr::Pool::new();
        let frame = crate::codegen::Frame::tip(&robot);
        let mut b = Builder::new(
            &mut pool,
            &robot,
            crate::kinematics::Mode::Numeric,
            ClosedForms::Never,
            frame,
        );
        b.build_form(FunctionId::MassMatrix.spec(), &CYCLIC);
    }

    /// An `n`-link spatial chain (general origins and axes), numbers only.
    fn spatial_chain(n: usize) -> crate::robot::Robot {
        let mut s = format!("name: spatial{n}\ngravity: [0.3, -0.2, -9.81]\nlinks:\n");
        for i in 1..=n {
            let x = 0.1 + 0.01 * i as f64;
            s += &format!(
                "  - name: link{i}\n    joint: revolute\n    origin: {{ xyz: [{x}, 0.02, -0.03], rpy: [0.3, {x}, -0.7] }}\n    axis: [0.48, 0.6, 0.64]\n    mass: {}\n    com: [0.05, -0.02, {x}]\n    inertia: {{ ixx: 0.03, iyy: 0.04, izz: 0.05, ixy: 0.001 }}\n",
                1.0 + 0.1 * i as f64
            );
        }
        crate::robot::yaml::parse(&s, "spatial.yaml").unwrap_or_else(|e| panic!("{e}"))
    }

    /// The pool bytes of `dynsym eval`'s functions on an `n`-link spatial chain.
    fn eval_bytes(n: usize) -> usize {
        let robot = spatial_chain(n);
        let mut pool = crate::expr::Pool::new();
        let options = crate::codegen::Options {
            selection: super::select(
                "mass_matrix, coriolis_matrix, coriolis_torque, gravity, inverse_dynamics",
            )
            .unwrap(),
            closed_forms: super::ClosedForms::Never,
            ..crate::codegen::Options::new(crate::kinematics::Mode::Numeric)
        };
        crate::codegen::Functions::with(&mut pool, &robot, &options).unwrap();
        pool.bytes()
    }

    /// What `dynsym eval` builds grows at most like the entries of `D` and `C` (n²), with a
    /// constant that keeps 1,000 links within memory (the joint frames' composite-inertia `D`,
    /// 22 nodes per n², is no longer built past `CUBIC_FORM_MAX_DOF` joints).
    #[test]
    fn the_expressions_of_eval_grow_at_most_like_the_matrices() {
        let sizes: Vec<usize> = [20, 40, 80].map(eval_bytes).to_vec();
        for (k, n) in [20usize, 40, 80].iter().enumerate() {
            let per = sizes[k] / (n * n);
            assert!(per < 20_000, "{n} links: {} bytes, {per} per n²", sizes[k]);
        }
        // With each distinct constant stored once (8-byte terms) the bound holds with room;
        // it failed when every term held its 48-byte number.
        assert!(sizes[2] / (80 * 80) < 3_000, "{sizes:?}");
        for k in 1..3 {
            let ratio = sizes[k] as f64 / sizes[k - 1] as f64;
            assert!(ratio <= 4.0, "x{ratio:.2} from {sizes:?}");
        }
    }

    /// Past the size limit, code generation stops at once with an error that names the function
    /// being built, how large it had grown and the limit, and has built no more than the limit.
    #[test]
    fn a_size_limit_stops_code_generation_with_what_to_do() {
        let robot = spatial_chain(40);
        let limit = eval_bytes(40) / 2;
        let mut pool = crate::expr::Pool::new();
        let options = crate::codegen::Options {
            pool_limit: limit,
            ..crate::codegen::Options::new(crate::kinematics::Mode::Numeric)
        };
        let e = match crate::codegen::Functions::with(&mut pool, &robot, &options) {
            Err(e) => e,
            Ok(_) => panic!("built past the limit"),
        };
        let crate::codegen::Error::TooLarge {
            dof,
            function: Some(function),
            size,
            limit: l,
        } = e
        else {
            panic!("{e:?}")
        };
        assert_eq!((dof, l), (40, limit));
        assert!(size > limit && spec(function).is_some(), "{e}");
        assert!(pool.bytes() <= limit, "{} bytes built", pool.bytes());
        let text = e.to_string();
        for part in [
            "40-joint",
            function,
            "MB",
            "--functions",
            "dynsym eval --rnea",
        ] {
            assert!(text.contains(part), "{part}: {text}");
        }
        // The pool is whole: it builds the functions afresh within the default limit.
        let f = crate::codegen::Functions::new(&mut pool, &robot, crate::kinematics::Mode::Numeric);
        assert!(f.is_ok());
    }

    /// The emitters refuse more statements than they can format, saying how many.
    #[test]
    fn too_many_statements_are_refused_before_emitting() {
        let robot = spatial_chain(20);
        let mut pool = crate::expr::Pool::new();
        let f = crate::codegen::Functions::new(&mut pool, &robot, crate::kinematics::Mode::Numeric)
            .unwrap();
        let programs = f.programs(&pool);
        let total: usize = programs.iter().map(|p| p.stmts.len()).sum();
        assert!(crate::codegen::check_emitted_size_within(20, &programs, total).is_ok());
        let e = crate::codegen::check_emitted_size_within(20, &programs, total - 1).unwrap_err();
        let text = e.to_string();
        let count = format!("{total} statements");
        for part in [count.as_str(), "--functions", "dynsym eval"] {
            assert!(text.contains(part), "{part}: {text}");
        }
    }

    /// A sum of many fused terms is emitted in stretches of at most `MAX_FMA_NESTING` nested
    /// `fma` calls (a 100-link chain's overflowed the stack of the code's parser).
    #[test]
    fn long_fused_sums_nest_a_bounded_depth() {
        let robot = spatial_chain(70);
        let mut pool = crate::expr::Pool::new();
        let options = crate::codegen::Options {
            selection: super::select("kinetic_energy").unwrap(),
            ..crate::codegen::Options::new(crate::kinematics::Mode::Numeric)
        };
        let f = crate::codegen::Functions::with(&mut pool, &robot, &options).unwrap();
        let code = crate::codegen::rust::module_source(&pool, &f, &Default::default()).unwrap();
        assert!(code.contains("partial_sum"));
        // The deepest nesting of `fma(` calls: a stack of open brackets, marked where `fma(`.
        let (mut open, mut depth, mut deepest) = (Vec::new(), 0, 0);
        for (i, c) in code.char_indices() {
            match c {
                '(' => {
                    let fma = code[..i].ends_with("fma");
                    depth += usize::from(fma);
                    deepest = deepest.max(depth);
                    open.push(fma);
                }
                ')' => depth -= usize::from(open.pop().unwrap()),
                _ => {}
            }
        }
        assert!((40..=48).contains(&deepest), "{deepest} nested fma calls");
    }
}
