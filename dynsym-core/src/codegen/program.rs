//! Straight-line programs: the nodes reachable from a function's results, one statement each,
//! in id order (children first), with an inspectable text form and operation counts.

use super::prepare::{Hoisted, Split};
use super::{Arg, Function, Functions, Shape};
use crate::expr::{ExprId, Node, Number, Pool, Symbol};
use rustc_hash::FxHashMap;
use std::fmt;

/// A value a statement reads: a temporary, a constant or an input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Operand {
    /// The temporary `t{k}`.
    Temp(u32),
    /// A constant.
    Const(f64),
    /// An input.
    Var(Var),
}

/// An input of a generated function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Var {
    /// Entry `i` of an argument array.
    Arg(Arg, usize),
    /// The parameter of this index (a field of `Params`).
    Param(usize),
    /// The value of this slot of [`Hoisted`], computed from the parameters once (a field of
    /// `Params`).
    Prepared(usize),
    /// π.
    Pi,
}

/// The right-hand side of a statement.
#[derive(Clone, Debug, PartialEq)]
pub enum Rhs {
    /// `constant + Σ coefficient · operand`.
    Sum(f64, Vec<(f64, Operand)>),
    /// `Π operand ^ power` (integer powers, multiplied out; negative powers divide).
    Product(Vec<(Operand, i32)>),
    /// `sin x`.
    Sin(Operand),
    /// `cos x`.
    Cos(Operand),
    /// `sgn x`: 1, −1, or 0 at 0 (and for NaN), branch-free ([`Node::Sign`]).
    Sign(Operand),
}

/// One statement: `t{k} = rhs`, or `(t{s}, t{c}) = sin_cos(x)`.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// `t{0} = rhs`.
    Let(u32, Rhs),
    /// `(t{sin}, t{cos}) = sin_cos(x)`.
    SinCos(u32, u32, Operand),
    /// The sines and cosines of several angles by one vectorised call: per angle the
    /// temporaries of its sine and cosine (where used) and the angle ([`Program::batch_trig`]).
    SinCosAll(Vec<(Option<u32>, Option<u32>, Operand)>),
}

/// Operation counts of a program.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Multiplications.
    pub mul: usize,
    /// Additions and subtractions.
    pub add: usize,
    /// Divisions.
    pub div: usize,
    /// Calls of `sin`, `cos` or `sin_cos` (one per angle).
    pub trig: usize,
}

impl OpCounts {
    /// All arithmetic operations (trigonometric calls not included).
    pub fn arithmetic(&self) -> usize {
        self.mul + self.add + self.div
    }
}

impl std::ops::AddAssign for OpCounts {
    fn add_assign(&mut self, o: OpCounts) {
        self.mul += o.mul;
        self.add += o.add;
        self.div += o.div;
        self.trig += o.trig;
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} mul, {} add, {} div, {} trig",
            self.mul, self.add, self.div, self.trig
        )
    }
}

/// A function as straight-line code.
#[derive(Clone, Debug)]
pub struct Program {
    /// The function's name.
    pub name: &'static str,
    /// Its documentation line.
    pub doc: String,
    /// The form its expressions were built in ([`Function::form`]; empty for a program that is
    /// not a catalogue function's).
    pub form: &'static str,
    /// Its array arguments.
    pub args: Vec<Arg>,
    /// Its result shape.
    pub shape: Shape,
    /// Degrees of freedom.
    pub dof: usize,
    /// What its result's dimensions stand for.
    pub sizes: super::Sizes,
    /// Parameter names, indexed by [`Var::Param`].
    pub params: Vec<String>,
    /// The statements, in order.
    pub stmts: Vec<Stmt>,
    /// The results, row-major for a matrix.
    pub outputs: Vec<Operand>,
}

impl Program {
    /// Schedules one function of `functions`.
    pub fn new(pool: &Pool, functions: &Functions, f: &Function) -> Program {
        Program::with_hoisted(pool, functions, f, &functions.hoisted)
    }

    /// Schedules `f`, reading what `hoisted` holds from `Params` ([`Var::Prepared`]).
    pub(crate) fn with_hoisted(
        pool: &Pool,
        functions: &Functions,
        f: &Function,
        hoisted: &Hoisted,
    ) -> Program {
        let mut vars: FxHashMap<Symbol, Var> = FxHashMap::default();
        for (arg, syms) in &functions.symbols {
            for (i, s) in syms.iter().enumerate() {
                vars.insert(*s, Var::Arg(*arg, i));
            }
        }
        for (i, p) in functions.params.iter().enumerate() {
            vars.insert(p.symbol, Var::Param(i));
        }
        let order = hoisted.reachable(pool, &f.roots);
        let scheduled: rustc_hash::FxHashSet<ExprId> = order.iter().copied().collect();
        let mut operand: FxHashMap<ExprId, Operand> = FxHashMap::default();
        for (id, k) in &hoisted.whole {
            operand.insert(*id, Operand::Var(Var::Prepared(*k)));
        }
        let mut stmts = Vec::new();
        let mut recips: FxHashMap<ExprId, Operand> = FxHashMap::default();
        let mut next = 0u32;
        let mut fresh = || {
            next += 1;
            next - 1
        };
        // Sums by their terms scaled to a leading coefficient of 1: the operand, constant and
        // leading coefficient of the first scheduled.
        let mut sums: FxHashMap<Vec<(ExprId, Number)>, (Operand, Number, Number)> =
            FxHashMap::default();
        // Statements by their right-hand side, so that two nodes that schedule to the same
        // arithmetic (a sum read through an earlier one) are computed once.
        let mut seen: FxHashMap<Vec<u64>, Operand> = FxHashMap::default();
        for &id in &order {
            let node = pool.node(id);
            if let Some(split) = hoisted.split(id) {
                // The parameter-only part read from its slot, the rest computed.
                let op = match split {
                    Split::Mul(k, rest) => {
                        let mut factors = vec![(Operand::Var(Var::Prepared(*k)), 1)];
                        push_factors(
                            &mut factors,
                            rest,
                            &operand,
                            &mut recips,
                            &mut stmts,
                            &mut fresh,
                        );
                        emit(&mut stmts, &mut seen, &mut fresh, Rhs::Product(factors))
                    }
                    Split::Add(k, constant, rest) => {
                        let mut terms: Vec<(f64, Operand)> = k
                            .iter()
                            .map(|k| (1.0, Operand::Var(Var::Prepared(*k))))
                            .collect();
                        terms.extend(rest.iter().map(|(t, c)| (c.to_f64(), operand[t])));
                        emit(
                            &mut stmts,
                            &mut seen,
                            &mut fresh,
                            Rhs::Sum(constant.to_f64(), terms),
                        )
                    }
                };
                operand.insert(id, op);
                continue;
            }
            let op = match node {
                Node::Num(n) => Operand::Const(pool.number(*n).to_f64()),
                Node::Pi => Operand::Var(Var::Pi),
                Node::Sym(s) => match vars.get(s) {
                    Some(v) => Operand::Var(*v),
                    None => panic!(
                        "symbol `{}` is not an input of `{}`",
                        pool.symbol_name(*s),
                        f.name
                    ),
                },
                Node::Sin(x) | Node::Cos(x) => {
                    if let Some(op) = operand.get(&id) {
                        // Defined with its partner by one sin_cos.
                        *op
                    } else {
                        let arg = operand[x];
                        let sin = pool.find(&Node::Sin(*x));
                        let cos = pool.find(&Node::Cos(*x));
                        match (sin, cos) {
                            (Some(s), Some(c))
                                if scheduled.contains(&s) && scheduled.contains(&c) =>
                            {
                                let (ts, tc) = (fresh(), fresh());
                                stmts.push(Stmt::SinCos(ts, tc, arg));
                                operand.insert(s, Operand::Temp(ts));
                                operand.insert(c, Operand::Temp(tc));
                                operand[&id]
                            }
                            _ => {
                                let t = fresh();
                                let rhs = if matches!(node, Node::Sin(_)) {
                                    Rhs::Sin(arg)
                                } else {
                                    Rhs::Cos(arg)
                                };
                                stmts.push(Stmt::Let(t, rhs));
                                Operand::Temp(t)
                            }
                        }
                    }
                }
                Node::Sign(x) => {
                    let t = fresh();
                    stmts.push(Stmt::Let(t, Rhs::Sign(operand[x])));
                    Operand::Temp(t)
                }
                Node::Add(k, ts) => {
                    let k = &pool.number(*k);
                    let ts = &pool.sum_terms(ts);
                    // A sum proportional to an earlier one, up to its constant, reads it:
                    // `k + r·(s − k')` costs one multiplication and one addition at most.
                    let lead = ts[0].1;
                    let key: Vec<(ExprId, Number)> = if ts.len() >= 2 {
                        ts.iter().map(|(t, c)| (*t, *c / lead)).collect()
                    } else {
                        Vec::new()
                    };
                    let earlier = (!key.is_empty()).then(|| sums.get(&key).copied()).flatten();
                    let rhs = match earlier {
                        Some((op, k0, lead0)) => {
                            let r = lead / lead0;
                            let c = *k - r * k0;
                            Rhs::Sum(c.to_f64(), vec![(r.to_f64(), op)])
                        }
                        None => {
                            let terms = ts.iter().map(|(t, c)| (c.to_f64(), operand[t])).collect();
                            Rhs::Sum(k.to_f64(), terms)
                        }
                    };
                    let op = match &rhs {
                        Rhs::Sum(c, terms)
                            if *c == 0.0 && terms.len() == 1 && terms[0].0 == 1.0 =>
                        {
                            terms[0].1
                        }
                        _ => emit(&mut stmts, &mut seen, &mut fresh, rhs),
                    };
                    if earlier.is_none() && !key.is_empty() {
                        sums.insert(key, (op, *k, lead));
                    }
                    op
                }
                Node::Mul(fs) => {
                    let mut factors = Vec::with_capacity(fs.len());
                    push_factors(
                        &mut factors,
                        fs,
                        &operand,
                        &mut recips,
                        &mut stmts,
                        &mut fresh,
                    );
                    emit(&mut stmts, &mut seen, &mut fresh, Rhs::Product(factors))
                }
            };
            operand.insert(id, op);
        }
        Program {
            name: f.name,
            doc: f.doc.clone(),
            form: f.form,
            args: f.args.clone(),
            shape: f.shape,
            dof: functions.dof,
            sizes: functions.sizes(),
            params: functions.params.iter().map(|p| p.name.clone()).collect(),
            stmts,
            outputs: f.roots.iter().map(|r| operand[r]).collect(),
        }
    }

    /// Runs the program, for tests of the scheduling: `args` the argument arrays (by [`Arg`]),
    /// `params` the parameters' values (by [`Var::Param`]), `prepared` the values of
    /// [`Hoisted`]'s slots (what [`Functions::prepare_program`] returns when run); the outputs,
    /// row-major. Sines and cosines are `f64`'s.
    pub fn eval(&self, args: &[(Arg, &[f64])], params: &[f64], prepared: &[f64]) -> Vec<f64> {
        let size = self
            .stmts
            .iter()
            .flat_map(stmt_defs)
            .max()
            .map_or(0, |t| t as usize + 1);
        let mut temps = vec![f64::NAN; size];
        let value = |temps: &[f64], op: &Operand| -> f64 {
            match op {
                Operand::Temp(t) => temps[*t as usize],
                Operand::Const(x) => *x,
                Operand::Var(Var::Pi) => std::f64::consts::PI,
                Operand::Var(Var::Param(i)) => params[*i],
                Operand::Var(Var::Prepared(i)) => prepared[*i],
                Operand::Var(Var::Arg(a, i)) => {
                    args.iter().find(|(b, _)| b == a).expect("the argument").1[*i]
                }
            }
        };
        for st in &self.stmts {
            match st {
                Stmt::SinCos(s, c, x) => {
                    let (sv, cv) = value(&temps, x).sin_cos();
                    temps[*s as usize] = sv;
                    temps[*c as usize] = cv;
                }
                Stmt::SinCosAll(angles) => {
                    for (s, c, x) in angles {
                        let (sv, cv) = value(&temps, x).sin_cos();
                        if let Some(s) = s {
                            temps[*s as usize] = sv;
                        }
                        if let Some(c) = c {
                            temps[*c as usize] = cv;
                        }
                    }
                }
                Stmt::Let(t, rhs) => {
                    let v = match rhs {
                        Rhs::Sin(x) => value(&temps, x).sin(),
                        Rhs::Cos(x) => value(&temps, x).cos(),
                        Rhs::Sign(x) => crate::expr::sign(value(&temps, x)),
                        Rhs::Sum(k, terms) => terms
                            .iter()
                            .fold(*k, |acc, (c, x)| acc + c * value(&temps, x)),
                        Rhs::Product(factors) => factors
                            .iter()
                            .fold(1.0, |acc, (b, e)| acc * value(&temps, b).powi(*e)),
                    };
                    temps[*t as usize] = v;
                }
            }
        }
        self.outputs.iter().map(|o| value(&temps, o)).collect()
    }

    /// The operation counts of the whole program.
    pub fn counts(&self) -> OpCounts {
        let mut c = OpCounts::default();
        for s in &self.stmts {
            c += stmt_counts(s);
        }
        c
    }

    /// Whether every constant the program uses is finite (what the Rust emitter requires).
    pub(crate) fn constants_finite(&self) -> bool {
        let op = |o: &Operand| !matches!(o, Operand::Const(x) if !x.is_finite());
        self.outputs.iter().all(op)
            && self.stmts.iter().all(|s| match s {
                Stmt::SinCos(_, _, x) => op(x),
                Stmt::SinCosAll(angles) => angles.iter().all(|a| op(&a.2)),
                Stmt::Let(_, Rhs::Sin(x) | Rhs::Cos(x) | Rhs::Sign(x)) => op(x),
                Stmt::Let(_, Rhs::Product(fs)) => fs.iter().all(|f| op(&f.0)),
                Stmt::Let(_, Rhs::Sum(k, ts)) => {
                    k.is_finite() && ts.iter().all(|t| t.0.is_finite() && op(&t.1))
                }
            })
    }

    /// Puts the sines and cosines of every angle into one [`Stmt::SinCosAll`], after the
    /// statements the angles need and before the rest (which keep their order). An angle that
    /// depends on a sine or cosine itself keeps its own statement.
    pub fn batch_trig(&mut self) {
        let mut defined: FxHashMap<u32, usize> = FxHashMap::default();
        for (i, s) in self.stmts.iter().enumerate() {
            for d in stmt_defs(s) {
                defined.insert(d, i);
            }
        }
        let is_trig = |s: &Stmt| {
            matches!(
                s,
                Stmt::SinCos(..) | Stmt::SinCosAll(..) | Stmt::Let(_, Rhs::Sin(_) | Rhs::Cos(_))
            )
        };
        // Per statement: needed before the batch (an angle depends on it).
        let mut needed = vec![false; self.stmts.len()];
        let mut angles: Vec<(Option<u32>, Option<u32>, Operand)> = Vec::new();
        let mut batched = vec![false; self.stmts.len()];
        for (i, s) in self.stmts.iter().enumerate() {
            let (sin, cos, x) = match s {
                Stmt::SinCos(ts, tc, x) => (Some(*ts), Some(*tc), *x),
                Stmt::Let(t, Rhs::Sin(x)) => (Some(*t), None, *x),
                Stmt::Let(t, Rhs::Cos(x)) => (None, Some(*t), *x),
                _ => continue,
            };
            // The statements x needs, transitively.
            let mut deps = Vec::new();
            let mut stack: Vec<u32> = match x {
                Operand::Temp(t) => vec![t],
                _ => Vec::new(),
            };
            let mut seen = rustc_hash::FxHashSet::default();
            let mut clean = true;
            while let Some(t) = stack.pop() {
                let k = defined[&t];
                if !seen.insert(k) {
                    continue;
                }
                if is_trig(&self.stmts[k]) {
                    clean = false;
                    break;
                }
                deps.push(k);
                stack.extend(stmt_uses(&self.stmts[k]));
            }
            if !clean {
                continue;
            }
            for k in deps {
                needed[k] = true;
            }
            batched[i] = true;
            angles.push((sin, cos, x));
        }
        if angles.is_empty() {
            return;
        }
        let stmts = std::mem::take(&mut self.stmts);
        let mut before = Vec::new();
        let mut after = Vec::new();
        for (i, s) in stmts.into_iter().enumerate() {
            if batched[i] {
                continue;
            }
            if needed[i] {
                before.push(s);
            } else {
                after.push(s);
            }
        }
        before.push(Stmt::SinCosAll(angles));
        before.extend(after);
        self.stmts = before;
    }
}

/// Appends the factors `fs` of a product to `out`: a negative power reads a reciprocal computed
/// once per base (`recips`).
fn push_factors(
    out: &mut Vec<(Operand, i32)>,
    fs: &[(ExprId, i32)],
    operand: &FxHashMap<ExprId, Operand>,
    recips: &mut FxHashMap<ExprId, Operand>,
    stmts: &mut Vec<Stmt>,
    fresh: &mut impl FnMut() -> u32,
) {
    for (b, e) in fs {
        if *e > 0 {
            out.push((operand[b], *e));
        } else {
            let r = *recips.entry(*b).or_insert_with(|| {
                let t = fresh();
                stmts.push(Stmt::Let(t, Rhs::Product(vec![(operand[b], -1)])));
                Operand::Temp(t)
            });
            out.push((r, -*e));
        }
    }
}

/// Appends `t = rhs` unless an identical statement exists, and returns the operand holding it.
fn emit(
    stmts: &mut Vec<Stmt>,
    seen: &mut FxHashMap<Vec<u64>, Operand>,
    fresh: &mut impl FnMut() -> u32,
    rhs: Rhs,
) -> Operand {
    let key = rhs_key(&rhs);
    if let Some(op) = seen.get(&key) {
        return *op;
    }
    let t = fresh();
    stmts.push(Stmt::Let(t, rhs));
    seen.insert(key, Operand::Temp(t));
    Operand::Temp(t)
}

/// A right-hand side as words, equal exactly when the arithmetic is (bitwise constants).
fn rhs_key(rhs: &Rhs) -> Vec<u64> {
    fn operand(out: &mut Vec<u64>, op: &Operand) {
        match op {
            Operand::Temp(t) => out.extend([0, u64::from(*t)]),
            Operand::Const(x) => out.extend([1, x.to_bits()]),
            Operand::Var(Var::Pi) => out.push(2),
            Operand::Var(Var::Param(i)) => out.extend([3, *i as u64]),
            Operand::Var(Var::Prepared(i)) => out.extend([8, *i as u64]),
            Operand::Var(Var::Arg(a, i)) => out.extend([4 + *a as u64, *i as u64]),
        }
    }
    let mut out = Vec::new();
    match rhs {
        Rhs::Sum(k, terms) => {
            out.extend([0, k.to_bits()]);
            for (c, x) in terms {
                out.push(c.to_bits());
                operand(&mut out, x);
            }
        }
        Rhs::Product(factors) => {
            out.push(1);
            for (b, e) in factors {
                operand(&mut out, b);
                out.push(u64::from(e.cast_unsigned()));
            }
        }
        Rhs::Sin(x) => {
            out.push(2);
            operand(&mut out, x);
        }
        Rhs::Cos(x) => {
            out.push(3);
            operand(&mut out, x);
        }
        Rhs::Sign(x) => {
            out.push(4);
            operand(&mut out, x);
        }
    }
    out
}

/// The temporaries a statement defines.
pub(crate) fn stmt_defs(s: &Stmt) -> Vec<u32> {
    match s {
        Stmt::Let(t, _) => vec![*t],
        Stmt::SinCos(a, b, _) => vec![*a, *b],
        Stmt::SinCosAll(angles) => angles.iter().flat_map(|a| [a.0, a.1]).flatten().collect(),
    }
}

/// The temporaries a statement reads.
pub(crate) fn stmt_uses(s: &Stmt) -> Vec<u32> {
    let ops: Vec<&Operand> = match s {
        Stmt::SinCos(_, _, x) | Stmt::Let(_, Rhs::Sin(x) | Rhs::Cos(x) | Rhs::Sign(x)) => {
            vec![x]
        }
        Stmt::SinCosAll(angles) => angles.iter().map(|a| &a.2).collect(),
        Stmt::Let(_, Rhs::Product(fs)) => fs.iter().map(|f| &f.0).collect(),
        Stmt::Let(_, Rhs::Sum(_, ts)) => ts.iter().map(|t| &t.1).collect(),
    };
    ops.into_iter()
        .filter_map(|o| match o {
            Operand::Temp(t) => Some(*t),
            _ => None,
        })
        .collect()
}

/// The operations of one statement.
pub(crate) fn stmt_counts(s: &Stmt) -> OpCounts {
    let mut c = OpCounts::default();
    match s {
        Stmt::SinCos(..) => c.trig = 1,
        Stmt::SinCosAll(angles) => c.trig = angles.len(),
        Stmt::Let(_, Rhs::Sin(_) | Rhs::Cos(_)) => c.trig = 1,
        // Two comparisons, converted, and one subtraction.
        Stmt::Let(_, Rhs::Sign(_)) => c.add = 1,
        Stmt::Let(_, Rhs::Sum(k, terms)) => {
            c.add = terms.len() - 1 + usize::from(*k != 0.0);
            c.mul = terms.iter().filter(|(coef, _)| coef.abs() != 1.0).count();
        }
        Stmt::Let(_, Rhs::Product(factors)) => {
            let (mut num, mut den) = (0usize, 0usize);
            for (_, e) in factors {
                if *e > 0 {
                    num += *e as usize;
                } else {
                    den += e.unsigned_abs() as usize;
                }
            }
            c.mul = num.saturating_sub(1) + den.saturating_sub(1);
            c.div = usize::from(den > 0);
        }
    }
    c
}

impl fmt::Display for Operand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Operand::Temp(t) => write!(f, "t{t}"),
            Operand::Const(x) => write!(f, "{x:?}"),
            Operand::Var(Var::Pi) => f.write_str("pi"),
            Operand::Var(Var::Param(i)) => write!(f, "p{i}"),
            Operand::Var(Var::Prepared(i)) => write!(f, "k{i}"),
            Operand::Var(Var::Arg(a, i)) => write!(f, "{}{}", a.name(), i + 1),
        }
    }
}

impl fmt::Display for Program {
    /// The text form: one statement a line (`t3 = sin(q1)`), then the outputs.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "fn {} ({}; {} statements",
            self.name,
            self.counts(),
            self.stmts.len()
        )?;
        if self.form.is_empty() {
            writeln!(f, ")")?;
        } else {
            writeln!(f, "; form: {})", self.form)?;
        }
        // A parameter by its name, or as `p.NAME` where the name reads as one of the text's own
        // (`tau1`, `beta2`, `t3`, `k0`): the text stays unambiguous.
        let param = |op: &Operand| match op {
            Operand::Var(Var::Param(i)) => {
                let name = &self.params[*i];
                let own = ["qdd", "qd", "q", "tau", "beta", "t", "k", "p"]
                    .iter()
                    .any(|p| {
                        name.strip_prefix(p).is_some_and(|rest| {
                            !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit())
                        })
                    });
                if own || name == "pi" {
                    format!("p.{name}")
                } else {
                    name.clone()
                }
            }
            other => other.to_string(),
        };
        for s in &self.stmts {
            match s {
                Stmt::SinCos(ts, tc, x) => writeln!(f, "  (t{ts}, t{tc}) = sin_cos({})", param(x))?,
                Stmt::SinCosAll(angles) => {
                    let name =
                        |t: &Option<u32>| t.map_or_else(|| "_".to_owned(), |t| format!("t{t}"));
                    let outs: Vec<String> = angles
                        .iter()
                        .map(|a| format!("({}, {})", name(&a.0), name(&a.1)))
                        .collect();
                    let xs: Vec<String> = angles.iter().map(|a| param(&a.2)).collect();
                    writeln!(
                        f,
                        "  [{}] = sin_cos_all([{}])",
                        outs.join(", "),
                        xs.join(", ")
                    )?;
                }
                Stmt::Let(t, rhs) => {
                    write!(f, "  t{t} = ")?;
                    match rhs {
                        Rhs::Sin(x) => write!(f, "sin({})", param(x))?,
                        Rhs::Cos(x) => write!(f, "cos({})", param(x))?,
                        Rhs::Sign(x) => write!(f, "sgn({})", param(x))?,
                        Rhs::Product(fs) => {
                            let parts: Vec<String> = fs
                                .iter()
                                .map(|(b, e)| {
                                    if *e == 1 {
                                        param(b)
                                    } else {
                                        format!("{}^{e}", param(b))
                                    }
                                })
                                .collect();
                            write!(f, "{}", parts.join("*"))?;
                        }
                        Rhs::Sum(k, terms) => {
                            for (i, (c, x)) in terms.iter().enumerate() {
                                let sign = if *c < 0.0 {
                                    "-"
                                } else if i == 0 {
                                    ""
                                } else {
                                    "+"
                                };
                                let sep = if i == 0 { "" } else { " " };
                                let mag = c.abs();
                                if mag == 1.0 {
                                    write!(
                                        f,
                                        "{sep}{sign}{}{}",
                                        if i == 0 { "" } else { " " },
                                        param(x)
                                    )?;
                                } else {
                                    write!(
                                        f,
                                        "{sep}{sign}{}{mag:?}*{}",
                                        if i == 0 { "" } else { " " },
                                        param(x)
                                    )?;
                                }
                            }
                            if *k != 0.0 {
                                write!(f, " {} {:?}", if *k < 0.0 { "-" } else { "+" }, k.abs())?;
                            }
                        }
                    }
                    writeln!(f)?;
                }
            }
        }
        let outs: Vec<String> = self.outputs.iter().map(param).collect();
        writeln!(f, "  return [{}]", outs.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::{OpCounts, Program};
    use crate::codegen::prepare::Hoisted;
    use crate::codegen::{Arg, Frame, Function, Functions, Shape};
    use crate::expr::{Number, Pool};

    /// One function of `roots` over the joint angles `x`, `y`.
    fn program(
        pool: &mut Pool,
        roots: impl FnOnce(&mut Pool, [crate::expr::ExprId; 2]) -> Vec<crate::expr::ExprId>,
    ) -> Program {
        let (sx, sy) = (pool.symbol("q1"), pool.symbol("q2"));
        let vars = [pool.sym(sx), pool.sym(sy)];
        let roots = roots(pool, vars);
        let functions = Functions {
            robot: "test".into(),
            dof: 2,
            params: Vec::new(),
            symbols: vec![(Arg::Q, vec![sx, sy])],
            functions: vec![Function {
                name: "f",
                doc: String::new(),
                args: vec![Arg::Q],
                shape: Shape::VECTOR,
                trait_name: "",
                form: "",
                roots,
            }],
            frame: Frame {
                link: 0,
                name: String::new(),
                point: [0.0; 3],
                rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            },
            hoisted: Hoisted::none(),
            base: None,
            standard: 20,
        };
        Program::new(pool, &functions, &functions.functions[0])
    }

    #[test]
    fn a_sum_proportional_to_an_earlier_one_reads_it() {
        let mut pool = Pool::new();
        let p = program(&mut pool, |pool, [x, y]| {
            let a = {
                let (x2, y3) = (pool.scale(x, Number::int(2)), pool.scale(y, Number::int(3)));
                pool.add(x2, y3)
            };
            // 4x + 6y + 1 = 2·a + 1, and −2x − 3y + 5 = 5 − a.
            let b = {
                let t = pool.scale(a, Number::int(2));
                let one = pool.int(1);
                pool.add(t, one)
            };
            let c = {
                let t = pool.neg(a);
                let five = pool.int(5);
                pool.add(t, five)
            };
            vec![a, b, c]
        });
        // a: 2 mul + 1 add; b: 1 mul + 1 add; c: 1 add (instead of 6 mul + 5 add).
        assert_eq!(
            p.counts(),
            OpCounts {
                mul: 3,
                add: 3,
                div: 0,
                trig: 0
            },
            "{p}"
        );
    }
}
