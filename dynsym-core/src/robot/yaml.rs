//! The YAML loader: parses a description with serde-saphyr (exact line and column), then
//! validates it into a [`Robot`]. The format is documented in `robots/README.md`.
//!
//! This is the only module that knows the YAML library; everything after it takes a `&Robot`.

use super::error::{Diagnostic, Error};
use super::model::{
    DhParams, FixedFrame, Inertia, JOINT_TERMS, Joint, JointDynamics, JointFrame, JointKind, Link,
    MAX_ANGLE, MAX_LENGTH, MAX_MAGNITUDE, MIN_MAGNITUDE, Parameter, Quantity, Robot,
};
use super::quantity;
use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde_saphyr::{Location, MessageFormatter, Spanned, UserMessageFormatter};
use std::fmt;

/// Relative tolerance of the inertia checks (positive semi-definite, triangle inequality): the
/// URDF loader's, one constant, so that what `dynsym convert` writes from a published file
/// reads back.
pub(crate) use super::urdf::INERTIA_TOLERANCE;
/// Tolerance on the length of a joint axis: `| |axis| − 1 | ≤` this.
pub(crate) const AXIS_TOLERANCE: f64 = 1e-9;

/// Parses and validates a YAML description; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Robot, Error> {
    parse_with(text, file, false)
}

/// [`parse`], for a derivation that keeps parameters symbolic (`symbolic`): then a field whose
/// expanded form has more than `super::MAX_FIELD_TERMS` terms is an error at its place.
pub fn parse_with(text: &str, file: &str, symbolic: bool) -> Result<Robot, Error> {
    // Non-finite numbers (`.nan`, `.inf`, `1e999`) reach the validator, which names the field.
    let options = serde_saphyr::options! {
        non_finite_float_policy: serde_saphyr::NonFiniteFloatPolicy::PassThrough,
    };
    let raw: RawRobot = serde_saphyr::from_str_with_options(text, options).map_err(|e| {
        let (line, column) = e.location().map_or((0, 0), |l| (l.line(), l.column()));
        let mut original = &e;
        while let serde_saphyr::Error::AliasError { error, .. }
        | serde_saphyr::Error::WithSnippet { error, .. } = original
        {
            original = error;
        }
        // The user-facing wording: no advice about the library's options.
        let message = UserMessageFormatter.format_message(original);
        let message = strip_location(&message);
        let help = match original {
            serde_saphyr::Error::DuplicateMappingKey { .. } => {
                "a key may appear only once in a mapping: remove or rename the repeated one".into()
            }
            _ => match open_bracket_before(text, line, column) {
                // The parser notices an unclosed `[` or `{` only at a later line.
                Some((c, l, k)) => format!(
                    "the `{c}` at line {l}, column {k} is still open here: close it with `{}`",
                    if c == '[' { ']' } else { '}' }
                ),
                None => "see robots/README.md for the format".into(),
            },
        };
        invalid(file, line, column, message, Some(help))
    })?;
    Validator {
        file,
        text,
        symbolic,
        constants: false,
    }
    .robot(raw)
}

/// The innermost flow bracket (`[` or `{`, with its line and column) still open at `line`,
/// `column` of `text` and opened on an earlier line: the likely cause of a syntax error there.
/// A light scan: quoted scalars and comments are skipped; block scalars are not recognised,
/// so this only feeds a hint.
fn open_bracket_before(text: &str, line: u64, column: u64) -> Option<(char, u64, u64)> {
    if line == 0 {
        return None;
    }
    let mut open: Vec<(char, u64, u64)> = Vec::new();
    let (mut l, mut k) = (1u64, 0u64);
    let mut quote: Option<char> = None;
    let mut escaped = false;
    let mut comment = false;
    let mut prev = '\n';
    for c in text.chars() {
        if c == '\n' {
            (l, k) = (l + 1, 0);
            comment = false;
            prev = c;
            continue;
        }
        k += 1;
        if (l, k) >= (line, column) {
            break;
        }
        if comment {
            continue;
        }
        match quote {
            Some('"') if escaped => escaped = false,
            Some('"') if c == '\\' => escaped = true,
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None => match c {
                '#' if prev.is_whitespace() => comment = true,
                '"' | '\'' if prev.is_whitespace() || matches!(prev, '[' | '{' | ',' | ':') => {
                    quote = Some(c)
                }
                '[' | '{' => open.push((c, l, k)),
                ']' | '}' => {
                    open.pop();
                }
                _ => {}
            },
        }
        prev = c;
    }
    open.pop().filter(|&(_, l, _)| l < line)
}

/// serde-saphyr appends " at line L, column C" to its messages; the diagnostic has its own.
fn strip_location(message: &str) -> String {
    let first = message.lines().next().unwrap_or(message);
    match first.rfind(" at line ") {
        Some(i) => first[..i].to_owned(),
        None => first.to_owned(),
    }
}

/// A field's text for a message: at most 60 characters.
fn abbreviate(text: &str) -> String {
    const MAX: usize = 60;
    if text.chars().count() <= MAX {
        text.to_owned()
    } else {
        let head: String = text.chars().take(MAX - 1).collect();
        format!("{head}…")
    }
}

/// The help of a value beyond [`MAX_MAGNITUDE`].
fn too_large_help() -> String {
    format!(
        "values are in SI units (m, kg, kg·m², rad): lengths and angles at most {MAX_LENGTH:e} m and {MAX_ANGLE:e} rad, every other value and every intermediate result at most {MAX_MAGNITUDE:e} in magnitude and, unless zero, at least {MIN_MAGNITUDE:e}, so that derived quantities such as m·r² stay finite and accurate: check the units or a misplaced exponent"
    )
}

fn invalid(file: &str, line: u64, column: u64, message: String, help: Option<String>) -> Error {
    Error::Invalid(Box::new(Diagnostic {
        file: file.to_owned(),
        line,
        column,
        message,
        help,
    }))
}

// ----- the raw, unvalidated form -----

/// A numeric field as written: a number or an expression string.
#[derive(Clone, Debug)]
enum RawScalar {
    Number(f64),
    Text(String),
}

impl<'de> Deserialize<'de> for RawScalar {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = RawScalar;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or an expression such as \"a1/2\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawScalar, E> {
                Ok(RawScalar::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawScalar, E> {
                Ok(RawScalar::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawScalar, E> {
                Ok(RawScalar::Number(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawScalar, E> {
                Ok(RawScalar::Text(v.to_owned()))
            }
        }
        d.deserialize_any(V)
    }
}

type Scalar = Spanned<RawScalar>;

/// The `parameters` map, in file order.
#[derive(Debug, Default)]
struct RawParams(Vec<(Spanned<String>, Scalar)>);

impl<'de> Deserialize<'de> for RawParams {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawParams;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map of parameter names to numbers")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawParams, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<Spanned<String>, Scalar>()? {
                    out.push((k, v));
                }
                Ok(RawParams(out))
            }
            fn visit_unit<E: de::Error>(self) -> Result<RawParams, E> {
                Ok(RawParams::default())
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    name: Spanned<String>,
    #[serde(default)]
    parameters: Option<Spanned<RawParams>>,
    gravity: Spanned<Vec<Scalar>>,
    links: Spanned<Vec<RawLink>>,
    #[serde(default)]
    frames: Option<Spanned<Vec<RawFrame>>>,
}

/// One entry of `frames:`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFrame {
    name: Spanned<String>,
    /// A link's name, `base`, or null (`~`: the immobile base, whatever the links are named).
    link: Spanned<Option<String>>,
    xyz: Option<Spanned<Vec<Scalar>>>,
    rpy: Option<Spanned<Vec<Scalar>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    name: Spanned<String>,
    /// The link its joint hangs from: an earlier link's name, `base` or null (`~`: the
    /// immobile base); absent: the link before it (the base for the first).
    #[serde(default, deserialize_with = "present")]
    parent: Option<Spanned<Option<String>>>,
    joint: Spanned<String>,
    dh: Option<Spanned<RawDh>>,
    mdh: Option<Spanned<RawDh>>,
    origin: Option<Spanned<RawOrigin>>,
    axis: Option<Spanned<Vec<Scalar>>>,
    offset: Option<Scalar>,
    mass: Scalar,
    com: Spanned<Vec<Scalar>>,
    inertia: Option<Spanned<RawInertia>>,
    check_triangle_inequality: Option<bool>,
    armature: Option<Scalar>,
    viscous: Option<Scalar>,
    coulomb: Option<Scalar>,
}

/// A field that is there, null (`~`) included: `Some` (absent, `#[serde(default)]` gives `None`).
fn present<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Spanned<Option<String>>>, D::Error> {
    Spanned::<Option<String>>::deserialize(d).map(Some)
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDh {
    a: Option<Scalar>,
    alpha: Option<Scalar>,
    d: Option<Scalar>,
    theta: Option<Scalar>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOrigin {
    xyz: Option<Spanned<Vec<Scalar>>>,
    rpy: Option<Spanned<Vec<Scalar>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInertia {
    ixx: Option<Scalar>,
    iyy: Option<Scalar>,
    izz: Option<Scalar>,
    ixy: Option<Scalar>,
    ixz: Option<Scalar>,
    iyz: Option<Scalar>,
}

// ----- validation -----

/// Names a numeric field may not take as a parameter name.
fn reserved(name: &str) -> bool {
    let coordinate = ["qdd", "qd", "q"].iter().any(|p| {
        name.strip_prefix(p)
            .is_some_and(|rest| !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit()))
    });
    coordinate || matches!(name, "pi" | "q" | "sin" | "cos")
}

/// Whether `name` is a Rust keyword in any edition (2015 to 2024): strict (`fn`, `self`, `Self`),
/// reserved (`abstract`, `yield`), 2018's `async`, `await`, `dyn`, `try`, 2024's `gen`, or `_`.
/// Weak keywords (`union`, `raw`, `safe`, `macro_rules`) are ordinary identifiers where a field
/// name stands, so they are allowed. Parameter names become the fields of the generated
/// `Params` unchanged, so no two can collide.
pub(crate) fn is_rust_keyword(name: &str) -> bool {
    const KEYWORDS: [&str; 53] = [
        "_", "abstract", "as", "async", "await", "become", "box", "break", "const", "continue",
        "crate", "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if",
        "impl", "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv",
        "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true",
        "try", "type", "typeof", "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
    ];
    KEYWORDS.contains(&name)
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Whether `a` is at most two edits from `b` (a near miss worth suggesting): lengths that
/// differ by more rule it out before the quadratic distance is computed.
fn within_two_edits(a: &str, b: &str) -> bool {
    a.chars().count().abs_diff(b.chars().count()) <= 2 && edit_distance(a, b) <= 2
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for j in 0..b.len() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != b[j]))
                .min(row[j] + 1)
                .min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

struct Validator<'a> {
    file: &'a str,
    /// The source, to locate a position inside a scalar.
    text: &'a str,
    /// Whether fields must fit the symbolic derivation ([`parse_with`]).
    symbolic: bool,
    /// Whether fields are constants, naming no parameter (a frame's pose).
    constants: bool,
}

/// The parameters declared so far, for resolving names.
struct Scope {
    names: Vec<String>,
    values: Vec<f64>,
    /// Each name's index in `names`.
    index: rustc_hash::FxHashMap<String, usize>,
}

impl Validator<'_> {
    fn at(&self, loc: &Location, message: String, help: Option<String>) -> Error {
        invalid(self.file, loc.line(), loc.column(), message, help)
    }

    /// The line and column of byte `offset` of a scalar's value `value`, the scalar starting at
    /// `loc`. The value differs from its source by quotes, escapes, folded line breaks and
    /// block indicators, so its characters are matched in order against the source; where that
    /// fails (or the source position is unknown) the scalar's own position is given.
    fn position_in(&self, loc: &Location, value: &str, offset: usize) -> (u64, u64) {
        let fallback = (loc.line(), loc.column());
        let span = loc.span();
        let Some(start) = span.byte_offset().and_then(|b| usize::try_from(b).ok()) else {
            return fallback;
        };
        let end = span
            .byte_len()
            .and_then(|l| usize::try_from(l).ok())
            .map_or(self.text.len(), |l| start.saturating_add(l))
            .min(self.text.len());
        let Some(source) = self.text.get(start..end) else {
            return fallback;
        };
        // Byte position in `source` just after the last matched character.
        let mut pos = 0;
        for (i, c) in value.char_indices() {
            // A character written as an escape is not in the source: it is skipped.
            let found = source[pos..].find(c).map(|j| pos + j);
            if i >= offset {
                // Where the offending character sits.
                return self.line_column(loc, start, start + found.unwrap_or(pos));
            }
            if let Some(j) = found {
                pos = j + c.len_utf8();
            }
        }
        // The offset is the end of the value.
        self.line_column(loc, start, start + pos)
    }

    /// The line and column of byte `at` of the source, counting from `loc` at byte `start`.
    fn line_column(&self, loc: &Location, start: usize, at: usize) -> (u64, u64) {
        let between = &self.text[start..at];
        match between.rfind('\n') {
            None => (loc.line(), loc.column() + between.chars().count() as u64),
            Some(nl) => (
                loc.line() + between.matches('\n').count() as u64,
                1 + between[nl + 1..].chars().count() as u64,
            ),
        }
    }

    fn robot(&self, raw: RawRobot) -> Result<Robot, Error> {
        let name = raw.name.value.trim().to_owned();
        if name.is_empty() {
            return Err(self.at(
                &raw.name.referenced,
                "the robot's `name` is empty".into(),
                None,
            ));
        }
        let scope = self.parameters(raw.parameters)?;
        let gravity = self.vector3(&raw.gravity, None, "gravity", &scope, MAX_MAGNITUDE)?;
        if raw.links.value.is_empty() {
            return Err(self.at(
                &raw.links.referenced,
                "`links` is empty: a robot needs at least one link".into(),
                Some("list the links from the base to the tip, each with its joint".into()),
            ));
        }
        let mut links: Vec<Link> = Vec::new();
        let mut link_lines: Vec<u64> = Vec::new();
        let mut link_index: rustc_hash::FxHashMap<String, usize> = Default::default();
        let mut total_mass = 0.0;
        for raw_link in raw.links.value {
            link_lines.push(raw_link.name.referenced.line());
            if let Some(&prev) = link_index.get(&raw_link.name.value) {
                return Err(self.at(
                    &raw_link.name.referenced,
                    format!("a second link named `{}`", links[prev].name),
                    Some("give every link a unique name".into()),
                ));
            }
            let parent = self.parent(&raw_link, &links, &link_index)?;
            link_index.insert(raw_link.name.value.clone(), links.len());
            let mut link = self.link(raw_link, &scope)?;
            link.parent = parent;
            total_mass += link.mass.eval(&scope.values);
            links.push(link);
        }
        if total_mass <= 0.0 {
            return Err(self.at(
                &raw.links.referenced,
                format!("the robot's total mass is {total_mass}: it must be positive"),
                Some("give at least one link a positive `mass`".into()),
            ));
        }
        let frames = match raw.frames {
            Some(raw) => self.frames(raw.value, &links, &link_index, &link_lines, &scope)?,
            None => Vec::new(),
        };
        let parameters = scope
            .names
            .into_iter()
            .zip(scope.values)
            .map(|(name, value)| Parameter { name, value })
            .collect();
        Ok(Robot {
            name,
            parameters,
            gravity,
            links,
            frames,
        })
    }

    /// The `frames:` list: each attached to a link or the base, its name unique and no link's,
    /// its pose constant.
    /// The index of a link's `parent` among the links before it (`None`: the base), the link
    /// before it when the description names none.
    fn parent(
        &self,
        raw: &RawLink,
        links: &[Link],
        link_index: &rustc_hash::FxHashMap<String, usize>,
    ) -> Result<Option<usize>, Error> {
        let Some(parent) = &raw.parent else {
            return Ok(links.len().checked_sub(1));
        };
        let name = &raw.name.value;
        let Some(p) = parent.value.as_deref() else {
            return Ok(None);
        };
        if let Some(&i) = link_index.get(p) {
            return Ok(Some(i));
        }
        if p == "base" {
            return Ok(None);
        }
        let (message, help) = if p == name {
            (
                format!("link `{name}` names itself as its `parent`"),
                "`parent` is an earlier link's name, or `base` (or `~`) for the immobile base"
                    .to_owned(),
            )
        } else if let Some(near) = links
            .iter()
            .map(|k| k.name.as_str())
            .filter(|k| within_two_edits(k, p))
            .min_by_key(|k| edit_distance(k, p))
        {
            (
                format!("link `{name}`: its `parent` `{p}` is not a link listed before it"),
                format!(
                    "did you mean `{near}`? A parent is listed before its children; `base` (or `~`) is the immobile base"
                ),
            )
        } else {
            (
                format!("link `{name}`: its `parent` `{p}` is not a link listed before it"),
                "list every link after its parent (its joint hangs from it), or give `base` (or `~`) for the immobile base".to_owned(),
            )
        };
        Err(self.at(&parent.referenced, message, Some(help)))
    }

    fn frames(
        &self,
        raw: Vec<RawFrame>,
        links: &[Link],
        link_index: &rustc_hash::FxHashMap<String, usize>,
        link_lines: &[u64],
        scope: &Scope,
    ) -> Result<Vec<FixedFrame>, Error> {
        let mut frames: Vec<(FixedFrame, u64)> = Vec::new();
        let mut frame_lines: rustc_hash::FxHashMap<String, u64> = Default::default();
        for f in raw {
            let name = f.name.value.clone();
            let loc = &f.name.referenced;
            if name.trim().is_empty() {
                return Err(self.at(
                    loc,
                    "a frame's `name` is empty".into(),
                    Some("name the frame, for example `name: tool0`".into()),
                ));
            }
            if let Some(&i) = link_index.get(&name) {
                return Err(self.at(
                    loc,
                    format!(
                        "frame `{name}` has the name of a link (line {}): a link's own frame is named by the link already",
                        link_lines[i]
                    ),
                    Some("rename the frame; a frame at the link's origin needs no entry".into()),
                ));
            }
            if let Some(line) = frame_lines.get(&name) {
                return Err(self.at(
                    loc,
                    format!("a second frame named `{name}` (the first at line {line})"),
                    Some("give every frame a unique name".into()),
                ));
            }
            let link = match f.link.value.as_deref() {
                None => None,
                Some(l) => match link_index.get(l).copied() {
                    Some(i) => Some(i),
                    None if l == "base" => None,
                    None => {
                        let near = links
                            .iter()
                            .map(|k| k.name.as_str())
                            .filter(|k| within_two_edits(k, l))
                            .min_by_key(|k| edit_distance(k, l));
                        let help = match near {
                            Some(k) => format!(
                                "did you mean `{k}`? `link` is a link's `name`, or `base` for the immobile base"
                            ),
                            None => format!(
                                "`link` is a link's `name` (`{}` … `{}`), or `base` for the immobile base",
                                links[0].name,
                                links[links.len() - 1].name
                            ),
                        };
                        return Err(self.at(
                            &f.link.referenced,
                            format!(
                                "frame `{name}` is attached to link `{l}`, which is not defined"
                            ),
                            Some(help),
                        ));
                    }
                },
            };
            let constants = Validator {
                constants: true,
                ..*self
            };
            let xyz = constants.frame_vector(&f.xyz, &name, "xyz", scope, MAX_LENGTH)?;
            let rpy = constants.frame_vector(&f.rpy, &name, "rpy", scope, MAX_ANGLE)?;
            frame_lines.insert(name.clone(), loc.line());
            frames.push((
                FixedFrame {
                    name,
                    link,
                    xyz,
                    rotation: super::model::rpy_rotation(rpy),
                },
                loc.line(),
            ));
        }
        Ok(frames.into_iter().map(|(f, _)| f).collect())
    }

    /// A frame's `xyz` or `rpy` (zero if absent): three constant numbers, each finite and at
    /// most `max` in magnitude.
    fn frame_vector(
        &self,
        raw: &Option<Spanned<Vec<Scalar>>>,
        frame: &str,
        field: &str,
        scope: &Scope,
        max: f64,
    ) -> Result<[f64; 3], Error> {
        let Some(raw) = raw else {
            return Ok([0.0; 3]);
        };
        if raw.value.len() != 3 {
            let n = raw.value.len();
            return Err(self.at(
                &raw.referenced,
                format!(
                    "frame `{frame}`: `{field}` has {n} {}; it needs 3",
                    if n == 1 { "entry" } else { "entries" }
                ),
                Some(if field == "xyz" {
                    "write `xyz: [x, y, z]` (m)".into()
                } else {
                    "write `rpy: [roll, pitch, yaw]` (rad, R = Rz(yaw) Ry(pitch) Rx(roll))".into()
                }),
            ));
        }
        let mut out = [0.0; 3];
        for (i, r) in raw.value.iter().enumerate() {
            let what = format!("frame `{frame}` {field}[{i}]");
            let q = self.quantity(r, &what, scope, max)?;
            out[i] = q.eval(&[]);
        }
        Ok(out)
    }

    fn parameters(&self, raw: Option<Spanned<RawParams>>) -> Result<Scope, Error> {
        let mut scope = Scope {
            names: Vec::new(),
            values: Vec::new(),
            index: rustc_hash::FxHashMap::default(),
        };
        let Some(raw) = raw else { return Ok(scope) };
        for (key, value) in raw.value.0 {
            let name = key.value.as_str();
            if !is_identifier(name) {
                return Err(self.at(
                    &key.referenced,
                    format!("`{name}` is not a valid parameter name"),
                    Some("use letters, digits and underscores, starting with a letter".into()),
                ));
            }
            if reserved(name) {
                return Err(self.at(
                    &key.referenced,
                    format!("`{name}` is reserved and cannot name a parameter"),
                    Some(
                        "q1, qd1, qdd1, … are the joint coordinates; pi, sin and cos are built in"
                            .into(),
                    ),
                ));
            }
            if is_rust_keyword(name) {
                return Err(self.at(
                    &key.referenced,
                    format!("parameter `{name}` is a Rust keyword (in some edition), so it cannot name a field of the generated `Params`"),
                    Some(format!("rename it, for example to `{name}_value` or `{name}1`, here and where the fields use it")),
                ));
            }
            if scope.index.contains_key(name) {
                return Err(self.at(
                    &key.referenced,
                    format!("parameter `{name}` is declared twice"),
                    None,
                ));
            }
            let v = match &value.value {
                RawScalar::Number(v) => *v,
                RawScalar::Text(t) => {
                    return Err(self.at(
                        &value.referenced,
                        format!("parameter `{name}` has the value `{t}`, which is not a number"),
                        Some("a parameter's default value must be a plain number".into()),
                    ));
                }
            };
            if !v.is_finite() {
                return Err(self.at(
                    &value.referenced,
                    format!("parameter `{name}` is {v}: values must be finite numbers"),
                    Some("give the parameter a finite number".into()),
                ));
            }
            if v.abs() > MAX_MAGNITUDE {
                return Err(self.at(
                    &value.referenced,
                    format!("parameter `{name}` is {v:e}, beyond ±{MAX_MAGNITUDE:e}"),
                    Some(too_large_help()),
                ));
            }
            scope.index.insert(name.to_owned(), scope.names.len());
            scope.names.push(name.to_owned());
            scope.values.push(v);
        }
        Ok(scope)
    }

    /// A numeric field: parsed, resolved against the parameters, and finite at their values.
    fn quantity(
        &self,
        raw: &Scalar,
        what: &str,
        scope: &Scope,
        max: f64,
    ) -> Result<Quantity, Error> {
        let loc = &raw.referenced;
        let q = match &raw.value {
            RawScalar::Number(v) => Quantity::Number(*v),
            RawScalar::Text(text) => {
                let resolve = |name: &str| -> Result<usize, (String, Option<String>)> {
                    if self.constants {
                        let what = if scope.index.contains_key(name) {
                            format!("{what} uses parameter `{name}`")
                        } else {
                            format!("`{name}` in {what} is not a number")
                        };
                        return Err((
                            format!("{what}: a frame's pose is made of constants"),
                            Some("write numbers, `pi` and arithmetic of them (`0.2/2`, `pi/2`); parameters are not allowed in `frames`".into()),
                        ));
                    }
                    if let Some(&i) = scope.index.get(name) {
                        return Ok(i);
                    }
                    if name == "q" {
                        return Err((
                            format!("`q` (the joint variable) in {what}: it may only stand alone as a DH joint's variable entry"),
                            Some("a numeric field is a constant; a constant part of the joint variable belongs in `offset`".into()),
                        ));
                    }
                    if reserved(name) {
                        return Err((
                            format!("`{name}` in {what} is a joint coordinate, not a parameter"),
                            Some("numeric fields are constants: use numbers and parameters".into()),
                        ));
                    }
                    let near = scope
                        .names
                        .iter()
                        .filter(|n| within_two_edits(n, name))
                        .min_by_key(|n| edit_distance(n, name));
                    let help = match near {
                        Some(n) => format!(
                            "did you mean `{n}`? Otherwise declare `{name}` under `parameters:`"
                        ),
                        None => format!("declare `{name}` under `parameters:` with its value"),
                    };
                    Err((format!("unknown parameter `{name}` in {what}"), Some(help)))
                };
                quantity::parse(text, &resolve).map_err(|e| {
                    // The text is where it is defined (for an alias, at its anchor).
                    let (line, column) = self.position_in(&raw.defined, text, e.offset);
                    let message = if e.from_resolve {
                        e.message
                    } else if text.trim().is_empty() {
                        format!("{} in {what}", e.message)
                    } else {
                        format!("{} in {what} `{}`", e.message, abbreviate(text))
                    };
                    invalid(self.file, line, column, message, e.help)
                })?
            }
        };
        let degree = quantity::degree(&q);
        if degree > super::MAX_FIELD_DEGREE {
            return Err(self.at(
                loc,
                format!(
                    "{what} has monomials of degree {degree} in its parameters (the exponents of nested powers multiply, the degrees of factors add); the most a field may have is {}",
                    super::MAX_FIELD_DEGREE
                ),
                Some("write the power with a smaller exponent, or declare its value as a parameter of its own (`m1_power: 1.54` under `parameters:`) and use that".into()),
            ));
        }
        let v = q.eval(&scope.values);
        if !v.is_finite() {
            return Err(self.at(
                loc,
                format!("{what} is {v}: values must be finite numbers"),
                Some("check for a division by zero or a .nan/.inf".into()),
            ));
        }
        if v.abs() > max {
            return Err(self.at(
                loc,
                format!("{what} is {v:e}, beyond ±{max:e}"),
                Some(too_large_help()),
            ));
        }
        if let Some(why) = quantity::out_of_range(&q, &scope.values, MAX_MAGNITUDE, MAX_ANGLE) {
            return Err(self.at(loc, format!("{what}: {why}"), Some(too_large_help())));
        }
        let loss = quantity::expansion_loss(&q, &scope.values);
        if loss > quantity::MAX_EXPANSION_LOSS {
            return Err(self.at(
                loc,
                format!(
                    "{what} cancels when expanded: with its parameters kept as symbols its monomials are {loss:.1e} times larger than its rounding as written, so the closed forms would lose most of their digits"
                ),
                Some("rewrite the field without the cancellation, for example by making the difference that is raised to a power a parameter of its own".into()),
            ));
        }
        if self.symbolic && quantity::expands_beyond(&q, super::MAX_FIELD_TERMS) {
            return Err(self.at(
                loc,
                format!(
                    "{what} expands to more than {} terms, too many for the symbolic closed forms",
                    super::MAX_FIELD_TERMS
                ),
                Some(quantity::EXPANSION_HELP.into()),
            ));
        }
        Ok(q)
    }

    fn optional(
        &self,
        raw: &Option<Scalar>,
        what: &str,
        scope: &Scope,
        max: f64,
    ) -> Result<Quantity, Error> {
        match raw {
            Some(r) => self.quantity(r, what, scope, max),
            None => Ok(Quantity::zero()),
        }
    }

    /// A three-vector: `field` is its key (`com`, `origin.xyz`), `link` the link it belongs to.
    fn vector3(
        &self,
        raw: &Spanned<Vec<Scalar>>,
        link: Option<&str>,
        field: &str,
        scope: &Scope,
        max: f64,
    ) -> Result<[Quantity; 3], Error> {
        let what = match link {
            Some(link) => format!("link `{link}` {field}"),
            None => field.to_owned(),
        };
        if raw.value.len() != 3 {
            let n = raw.value.len();
            let entries = if n == 1 { "entry" } else { "entries" };
            let key = field.rsplit('.').next().unwrap_or(field);
            let message = match link {
                Some(link) => format!("link `{link}`: `{field}` has {n} {entries}; it needs 3"),
                None => format!("`{field}` has {n} {entries}; it needs 3"),
            };
            return Err(self.at(
                &raw.referenced,
                message,
                Some(format!("write `{key}: [x, y, z]`")),
            ));
        }
        let mut out = [Quantity::zero(), Quantity::zero(), Quantity::zero()];
        for (i, r) in raw.value.iter().enumerate() {
            out[i] = self.quantity(r, &format!("{what}[{i}]"), scope, max)?;
        }
        Ok(out)
    }

    /// Whether a DH entry is written as the joint variable `q`.
    fn is_variable(raw: &Option<Scalar>) -> bool {
        matches!(raw, Some(Spanned { value: RawScalar::Text(t), .. }) if t.trim() == "q")
    }

    fn dh(
        &self,
        raw: &Spanned<RawDh>,
        kind: JointKind,
        link: &str,
        scope: &Scope,
    ) -> Result<DhParams, Error> {
        let r = &raw.value;
        let (variable, constant, var_name, const_name) = match kind {
            JointKind::Revolute => (&r.theta, &r.d, "theta", "d"),
            JointKind::Prismatic => (&r.d, &r.theta, "d", "theta"),
        };
        let kind_name = match kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        if Self::is_variable(constant) {
            let loc = constant.as_ref().map_or(&raw.referenced, |c| &c.referenced);
            return Err(self.at(
                loc,
                format!("link `{link}`: a {kind_name} joint's DH variable is `{var_name}`, not `{const_name}`"),
                Some(format!(
                    "give `{const_name}` its constant value, and leave `{var_name}` out or write `{var_name}: q`"
                )),
            ));
        }
        if let Some(v) = variable
            && !Self::is_variable(variable)
        {
            return Err(self.at(
                &v.referenced,
                format!("link `{link}`: `{var_name}` of a {kind_name} joint is its variable q, not a constant"),
                Some(format!("leave `{var_name}` out or write `{var_name}: q`; put a constant part in `offset`")),
            ));
        }
        let a = self.optional(&r.a, &format!("link `{link}` dh.a"), scope, MAX_LENGTH)?;
        let alpha = self.optional(
            &r.alpha,
            &format!("link `{link}` dh.alpha"),
            scope,
            MAX_ANGLE,
        )?;
        let max = match kind {
            JointKind::Revolute => MAX_LENGTH,
            JointKind::Prismatic => MAX_ANGLE,
        };
        let constant = self.optional(
            constant,
            &format!("link `{link}` dh.{const_name}"),
            scope,
            max,
        )?;
        let (d, theta) = match kind {
            JointKind::Revolute => (constant, Quantity::zero()),
            JointKind::Prismatic => (Quantity::zero(), constant),
        };
        Ok(DhParams { a, alpha, d, theta })
    }

    fn link(&self, raw: RawLink, scope: &Scope) -> Result<Link, Error> {
        let name = raw.name.value.clone();
        let kind = match raw.joint.value.trim() {
            "revolute" => JointKind::Revolute,
            "prismatic" => JointKind::Prismatic,
            other => {
                let help = match other {
                    "continuous" => {
                        "a continuous joint is `revolute` here (joint limits play no part in dynamics)"
                    }
                    "fixed" => {
                        "a fixed joint adds no coordinate: merge this link's mass and inertia into its parent"
                    }
                    _ => "dynsym supports one-degree-of-freedom `revolute` and `prismatic` joints",
                };
                return Err(self.at(
                    &raw.joint.referenced,
                    format!("link `{name}`: unsupported joint type `{other}`"),
                    Some(help.into()),
                ));
            }
        };
        let mut placements: Vec<(&str, &Location)> = [
            ("dh", raw.dh.as_ref().map(|p| &p.referenced)),
            ("mdh", raw.mdh.as_ref().map(|p| &p.referenced)),
            ("origin", raw.origin.as_ref().map(|p| &p.referenced)),
        ]
        .into_iter()
        .filter_map(|(key, loc)| loc.map(|l| (key, l)))
        .collect();
        placements.sort_by_key(|(_, l)| (l.line(), l.column()));
        if placements.is_empty() {
            return Err(self.at(
                &raw.name.referenced,
                format!(
                    "link `{name}` has no joint placement; it needs exactly one of `dh`, `mdh` or `origin`"
                ),
                Some("`dh` is standard DH, `mdh` modified DH, `origin` (with `axis`) a general placement".into()),
            ));
        }
        if placements.len() > 1 {
            let keys: Vec<String> = placements.iter().map(|(k, _)| format!("`{k}`")).collect();
            return Err(self.at(
                placements[1].1,
                format!(
                    "link `{name}` has {} joint placements ({}); it needs exactly one",
                    placements.len(),
                    keys.join(" and ")
                ),
                Some("keep one of them: `dh` is standard DH, `mdh` modified DH, `origin` (with `axis`) a general placement".into()),
            ));
        }
        if raw.origin.is_none()
            && let Some(axis) = &raw.axis
        {
            return Err(self.at(
                &axis.referenced,
                format!("link `{name}`: `axis` belongs with `origin`; a DH joint's axis is z"),
                Some("remove `axis`, or place the joint with `origin` instead".into()),
            ));
        }
        let frame = if let Some(dh) = &raw.dh {
            JointFrame::Dh(self.dh(dh, kind, &name, scope)?)
        } else if let Some(mdh) = &raw.mdh {
            JointFrame::ModifiedDh(self.dh(mdh, kind, &name, scope)?)
        } else {
            let origin = raw.origin.as_ref().expect("one placement is present");
            let zero3 = || [Quantity::zero(), Quantity::zero(), Quantity::zero()];
            let xyz = match &origin.value.xyz {
                Some(v) => self.vector3(v, Some(&name), "origin.xyz", scope, MAX_LENGTH)?,
                None => zero3(),
            };
            let rpy = match &origin.value.rpy {
                Some(v) => self.vector3(v, Some(&name), "origin.rpy", scope, MAX_ANGLE)?,
                None => zero3(),
            };
            let Some(raw_axis) = &raw.axis else {
                return Err(self.at(
                    &origin.referenced,
                    format!("link `{name}`: a joint placed by `origin` needs an `axis`"),
                    Some(
                        "add for example `axis: [0, 0, 1]` (a unit vector in the joint frame)"
                            .into(),
                    ),
                ));
            };
            let axis = self.vector3(raw_axis, Some(&name), "axis", scope, MAX_MAGNITUDE)?;
            let len = axis
                .iter()
                .map(|a| a.eval(&scope.values).powi(2))
                .sum::<f64>()
                .sqrt();
            if (len - 1.0).abs() > AXIS_TOLERANCE {
                return Err(self.at(
                    &raw_axis.referenced,
                    format!(
                        "link `{name}`: the joint axis has length {len}; it must be a unit vector"
                    ),
                    Some("divide each entry by the length".into()),
                ));
            }
            JointFrame::Origin { xyz, rpy, axis }
        };
        let offset_max = match kind {
            JointKind::Revolute => MAX_ANGLE,
            JointKind::Prismatic => MAX_LENGTH,
        };
        let offset = self.optional(
            &raw.offset,
            &format!("link `{name}` offset"),
            scope,
            offset_max,
        )?;
        let mass = self.quantity(
            &raw.mass,
            &format!("link `{name}` mass"),
            scope,
            MAX_MAGNITUDE,
        )?;
        let m = mass.eval(&scope.values);
        if m < 0.0 {
            return Err(self.at(
                &raw.mass.referenced,
                format!("link `{name}` has a negative mass ({m})"),
                Some("a mass is zero or positive, in kilograms".into()),
            ));
        }
        let mut dynamics = JointDynamics::default();
        let raws = [&raw.armature, &raw.viscous, &raw.coulomb];
        for ((field, (key, _)), r) in dynamics.fields_mut().into_iter().zip(JOINT_TERMS).zip(raws) {
            let Some(r) = r else { continue };
            let what = format!("link `{name}` {key}");
            let q = self.quantity(r, &what, scope, MAX_MAGNITUDE)?;
            let v = q.eval(&scope.values);
            if v < 0.0 {
                let unit = match (key, kind) {
                    ("armature", JointKind::Revolute) => "kg m²",
                    ("armature", JointKind::Prismatic) => "kg",
                    ("viscous", JointKind::Revolute) => "N m s/rad",
                    ("viscous", JointKind::Prismatic) => "N s/m",
                    (_, JointKind::Revolute) => "N m",
                    (_, JointKind::Prismatic) => "N",
                };
                return Err(self.at(
                    &r.referenced,
                    format!("{what} is negative ({v})"),
                    Some(format!(
                        "`{key}` is zero or positive, in {unit}: friction takes power out and a rotor adds inertia"
                    )),
                ));
            }
            *field = Some(q);
        }
        let com = self.vector3(&raw.com, Some(&name), "com", scope, MAX_LENGTH)?;
        let inertia = match &raw.inertia {
            None => Inertia::zero(),
            Some(i) => {
                let r = &i.value;
                let w = |field: &str| format!("link `{name}` inertia.{field}");
                let inertia = Inertia {
                    ixx: self.optional(&r.ixx, &w("ixx"), scope, MAX_MAGNITUDE)?,
                    iyy: self.optional(&r.iyy, &w("iyy"), scope, MAX_MAGNITUDE)?,
                    izz: self.optional(&r.izz, &w("izz"), scope, MAX_MAGNITUDE)?,
                    ixy: self.optional(&r.ixy, &w("ixy"), scope, MAX_MAGNITUDE)?,
                    ixz: self.optional(&r.ixz, &w("ixz"), scope, MAX_MAGNITUDE)?,
                    iyz: self.optional(&r.iyz, &w("iyz"), scope, MAX_MAGNITUDE)?,
                };
                self.check_inertia(
                    &inertia,
                    &i.referenced,
                    &name,
                    scope,
                    raw.check_triangle_inequality != Some(false),
                )?;
                inertia
            }
        };
        Ok(Link {
            name,
            // The caller's: the link before it.
            parent: None,
            joint: Joint {
                kind,
                frame,
                offset,
                dynamics,
            },
            mass,
            com,
            inertia,
        })
    }

    fn check_inertia(
        &self,
        inertia: &Inertia,
        loc: &Location,
        link: &str,
        scope: &Scope,
        triangle: bool,
    ) -> Result<(), Error> {
        let m = inertia.matrix();
        let matrix = crate::vecmath::Mat3::from_fn(|i, j| m[i][j].eval(&scope.values));
        let mut p = crate::vecmath::symmetric_eigenvalues(&matrix);
        p.sort_by(f64::total_cmp);
        let scale = p[2].abs().max(f64::MIN_POSITIVE);
        if p[0] < -INERTIA_TOLERANCE * scale {
            return Err(self.at(
                loc,
                format!(
                    "link `{link}`: the inertia tensor is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})",
                    p[0], p[1], p[2]
                ),
                Some("check the signs: off-diagonal entries are ixy = −∫xy dm (as in URDF), and ixx, iyy, izz are positive".into()),
            ));
        }
        if triangle && p[2] > (p[0] + p[1]) * (1.0 + INERTIA_TOLERANCE) + INERTIA_TOLERANCE * scale
        {
            return Err(self.at(
                loc,
                format!(
                    "link `{link}`: the principal moments {:.6e}, {:.6e}, {:.6e} break the triangle inequality (the largest exceeds the sum of the others), which no rigid body can",
                    p[0], p[1], p[2]
                ),
                Some("check the values; for published data that are known to break it, add `check_triangle_inequality: false` to the link".into()),
            ));
        }
        Ok(())
    }
}
