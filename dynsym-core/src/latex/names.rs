//! Typesetting of names: parameters (`ac2` → `a_{c,2}`, `Izz2` → `I_{zz,2}`), joint variables
//! (`qd1` → `\dot q_1`), the derived quantities (`d_{12}`, `c_{121}`) and the trigonometric
//! abbreviations of the lecture (`c_1`, `s_2`, `c_{12}`).

/// What a parameter stands for, by its name; it orders the factors of a product (numbers, then
/// masses, then lengths, then inertias, then gravity).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    /// `m`, `m1`, `m_2`: a mass.
    Mass,
    /// Any other parameter: lengths (`a1`, `ac2`, `l1`, `d3`) and the rest.
    Length,
    /// `I…`: a moment or product of inertia (`Izz2`, `Ixy1`).
    Inertia,
    /// `g`: the gravity acceleration.
    Gravity,
}

const GREEK: [&str; 34] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi", "Psi",
    "Omega",
];

/// Splits `ac2` into `("ac", "2")`: the name and its trailing digits.
pub(crate) fn split_index(name: &str) -> (&str, &str) {
    let stem = name.trim_end_matches(|c: char| c.is_ascii_digit());
    (stem, &name[stem.len()..])
}

/// The trailing number of a name (`ac12` → 12), for ordering `m2` before `m10`.
pub(crate) fn index_of(name: &str) -> Option<u64> {
    split_index(name).1.parse().ok()
}

/// What a parameter of this name stands for.
pub fn kind(name: &str) -> Kind {
    let (stem, _) = split_index(name);
    let stem = stem.trim_end_matches('_');
    match stem {
        "m" | "M" => Kind::Mass,
        "g" => Kind::Gravity,
        s if s.starts_with('I') => Kind::Inertia,
        _ => Kind::Length,
    }
}

/// `x` or `x_{ab}`: a subscript with braces only when it needs them.
fn subscript(base: &str, sub: &str) -> String {
    match sub.chars().count() {
        0 => base.to_owned(),
        1 => format!("{base}_{sub}"),
        _ => format!("{base}_{{{sub}}}"),
    }
}

fn escape(text: &str) -> String {
    text.replace('_', r"\_")
}

/// The TeX form of a parameter name: the first letter (or a Greek letter's name) is the base,
/// up to three further letters and the trailing digits the subscript, separated by a comma
/// (`ac2` → `a_{c,2}`, `Izz2` → `I_{zz,2}`, `m1` → `m_1`, `g` → `g`, `theta1` → `\theta_1`).
/// Other names are set upright (`mass_link` → `\mathrm{mass\_link}`).
pub fn parameter(name: &str) -> String {
    let (stem, digits) = split_index(name);
    let stem_clean = stem.trim_end_matches('_');
    if stem_clean.is_empty() {
        return format!(r"\mathrm{{{}}}", escape(name));
    }
    if GREEK.contains(&stem_clean) {
        return subscript(&format!(r"\{stem_clean}"), digits);
    }
    if !stem_clean.chars().all(|c| c.is_ascii_alphabetic()) {
        return format!(r"\mathrm{{{}}}", escape(name));
    }
    let mut chars = stem_clean.chars();
    let first = chars.next().expect("stem is not empty");
    let rest: String = chars.collect();
    if rest.len() > 3 {
        return subscript(&format!(r"\mathrm{{{stem_clean}}}"), digits);
    }
    let sub = match (rest.is_empty(), digits.is_empty()) {
        (true, _) => digits.to_owned(),
        (false, true) => rest,
        (false, false) => format!("{rest},{digits}"),
    };
    subscript(&first.to_string(), &sub)
}

/// A list of 1-based indices as one subscript: `12`, or `1,10` when an index has two digits.
pub(crate) fn indices(ix: &[usize]) -> String {
    let sep = if ix.iter().any(|&i| i >= 10) { "," } else { "" };
    ix.iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(sep)
}

/// An indexed quantity: `d_{12}`, `g_1`, `\tau_1` in TeX; `d12`, `g1`, `tau1` in text.
pub(crate) fn indexed(base: &str, ix: &[usize], tex: bool) -> String {
    let sub = indices(ix);
    if tex {
        subscript(base, &sub)
    } else {
        let base = base.trim_start_matches('\\');
        if sub.contains(',') {
            format!("{base}{}", sub.replace(',', "_"))
        } else {
            format!("{base}{sub}")
        }
    }
}

/// The abbreviation of the sine or cosine of a sum of joint angles: `c_{12}`, `s_2` in TeX,
/// `c12`, `s2` in text; a sum of exactly three angles is written with separators (`c_{2,3,4}`,
/// `c2_3_4`), so that it cannot be read as the Christoffel symbol `c_{234}` (`c234`).
pub fn trig(sine: bool, ix: &[usize], tex: bool) -> String {
    let base = if sine { "s" } else { "c" };
    if ix.len() != 3 {
        return indexed(base, ix, tex);
    }
    let parts: Vec<String> = ix.iter().map(|i| i.to_string()).collect();
    if tex {
        subscript(base, &parts.join(","))
    } else {
        format!("{base}{}", parts.join("_"))
    }
}

/// A joint variable: `q_1`, `\dot q_1`, `\ddot q_1` (order 0, 1, 2) in TeX; `q1`, `qd1`,
/// `qdd1` in text.
pub fn joint(order: usize, index: usize, tex: bool) -> String {
    if tex {
        let accent = ["", r"\dot ", r"\ddot "][order.min(2)];
        format!("{accent}{}", subscript("q", &index.to_string()))
    } else {
        format!("{}{index}", ["q", "qd", "qdd"][order.min(2)])
    }
}

/// Whether a parameter name would read as one of the abbreviations `c1`, `s12`.
pub(crate) fn clashes_with_abbreviation(name: &str) -> bool {
    let (stem, digits) = split_index(name);
    matches!(stem, "c" | "s" | "c_" | "s_") && !digits.is_empty()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_read_like_the_lecture() {
        let cases = [
            ("m1", "m_1"),
            ("m12", "m_{12}"),
            ("ac2", "a_{c,2}"),
            ("Izz2", "I_{zz,2}"),
            ("Ixx", "I_{xx}"),
            ("l1", "l_1"),
            ("g", "g"),
            ("a", "a"),
            ("theta1", r"\theta_1"),
            ("mass_link", r"\mathrm{mass\_link}"),
            ("length2", r"\mathrm{length}_2"),
        ];
        for (name, tex) in cases {
            assert_eq!(parameter(name), tex, "{name}");
        }
    }

    #[test]
    fn kinds_order_masses_first() {
        assert_eq!(kind("m2"), Kind::Mass);
        assert_eq!(kind("ac2"), Kind::Length);
        assert_eq!(kind("Izz1"), Kind::Inertia);
        assert_eq!(kind("g"), Kind::Gravity);
        assert!(Kind::Mass < Kind::Length && Kind::Inertia < Kind::Gravity);
    }

    #[test]
    fn indexed_names() {
        assert_eq!(indexed("d", &[1, 2], true), "d_{12}");
        assert_eq!(indexed("g", &[1], true), "g_1");
        assert_eq!(indexed(r"\tau", &[3], false), "tau3");
        assert_eq!(indexed("c", &[1, 10, 2], true), "c_{1,10,2}");
        assert_eq!(indexed("c", &[1, 10, 2], false), "c1_10_2");
        assert_eq!(trig(false, &[2, 3], false), "c23");
        assert_eq!(trig(true, &[2, 3, 4], false), "s2_3_4");
        assert_eq!(trig(false, &[2, 3, 4], true), "c_{2,3,4}");
        assert_ne!(
            trig(false, &[2, 3, 4], false),
            indexed("c", &[2, 3, 4], false)
        );
        assert_eq!(joint(2, 3, true), r"\ddot q_3");
        assert_eq!(joint(1, 3, false), "qd3");
    }
}
