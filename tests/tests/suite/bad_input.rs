//! Bad robot descriptions: each is rejected with `Error::Invalid` at the exact line and column of
//! the offending YAML node, with a message naming what is wrong and, where the loader gives one,
//! a help saying how to fix it. Every case is a small change to the valid [`BASE`] robot.

use dynsym_core::robot::{self, Diagnostic, Error};

/// A valid one-link robot; the cases below each break one thing in it. Its lines:
///
/// ```text
///  1 name: base
///  2 parameters:
///  3   m1: 1.0
///  4   a1: 0.5
///  5   g: 9.81
///  6 gravity: [0, 0, -g]
///  7 links:
///  8   - name: link1
///  9     joint: revolute
/// 10     dh: { a: a1, alpha: 0, d: 0 }
/// 11     mass: m1
/// 12     com: [0, 0, 0]
/// 13     inertia: { ixx: 0.1, iyy: 0.1, izz: 0.1 }
/// ```
const BASE: &str = "\
name: base
parameters:
  m1: 1.0
  a1: 0.5
  g: 9.81
gravity: [0, 0, -g]
links:
  - name: link1
    joint: revolute
    dh: { a: a1, alpha: 0, d: 0 }
    mass: m1
    com: [0, 0, 0]
    inertia: { ixx: 0.1, iyy: 0.1, izz: 0.1 }
";

/// The generic help of errors found by the YAML parser.
const FORMAT_HELP: &str = "see robots/README.md for the format";

/// [`BASE`] with `from`, which must occur exactly once, replaced by `to`.
fn base_with(from: &str, to: &str) -> String {
    assert_eq!(
        BASE.matches(from).count(),
        1,
        "`{from}` is not unique in BASE"
    );
    BASE.replacen(from, to, 1)
}

/// [`BASE`] with a second link appended.
fn base_and(link: &str) -> String {
    format!("{BASE}{link}")
}

/// The diagnostic of a description that must be rejected as invalid.
fn expect_error(yaml: &str) -> Diagnostic {
    match robot::yaml::parse(yaml, "bad.yaml") {
        Ok(_) => panic!("accepted a bad description:\n{yaml}"),
        Err(Error::Invalid(d)) => {
            assert_eq!(d.file, "bad.yaml");
            *d
        }
        Err(e) => panic!("expected Error::Invalid, got {e:?}"),
    }
}

/// Asserts the position, that the message contains each of `message`, and that the help
/// contains each of `help` (`None`: the loader gives no help).
#[track_caller]
fn check(d: &Diagnostic, at: (u64, u64), message: &[&str], help: Option<&[&str]>) {
    assert_eq!((d.line, d.column), at, "wrong position: {d}");
    for m in message {
        assert!(d.message.contains(m), "message lacks `{m}`: {d}");
    }
    match (help, &d.help) {
        (None, None) => {}
        (None, Some(h)) => panic!("unexpected help `{h}`: {d}"),
        (Some(_), None) => panic!("no help: {d}"),
        (Some(want), Some(h)) => {
            for w in want {
                assert!(h.contains(w), "help lacks `{w}`: {d}");
            }
        }
    }
}

#[test]
fn the_base_robot_is_valid() {
    let robot = robot::yaml::parse(BASE, "base.yaml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot.links.len(), 1);
}

#[test]
fn the_diagnostic_displays_file_line_column_and_help() {
    let d = expect_error(&base_with("mass: m1", "mass: mass1"));
    assert_eq!(
        d.to_string(),
        "bad.yaml:11:11: unknown parameter `mass1` in link `link1` mass\n  \
         help: declare `mass1` under `parameters:` with its value"
    );
}

// ----- malformed YAML -----

#[test]
fn unclosed_bracket_mid_document() {
    // The parser notices only at the `:` of the next key; the help points at the `[`.
    let d = expect_error(&base_with("gravity: [0, 0, -g]", "gravity: [0, 0, -g"));
    check(
        &d,
        (7, 6),
        &["':'"],
        Some(&["the `[` at line 6, column 10 is still open", "`]`"]),
    );
}

#[test]
fn unclosed_bracket_at_end_of_file() {
    let d = expect_error(&base_with(
        "com: [0, 0, 0]\n    inertia: { ixx: 0.1, iyy: 0.1, izz: 0.1 }\n",
        "com: [0, 0, 0\n",
    ));
    check(
        &d,
        (12, 10),
        &["unclosed bracket '['"],
        Some(&[FORMAT_HELP]),
    );
}

#[test]
fn bad_indentation() {
    // `joint` indented deeper than `name`: a mapping inside the scalar `link1`.
    let d = expect_error(&base_with("    joint: revolute", "      joint: revolute"));
    check(
        &d,
        (9, 12),
        &["mapping values are not allowed"],
        Some(&[FORMAT_HELP]),
    );
}

#[test]
fn duplicate_key() {
    let d = expect_error(&base_with("    mass: m1\n", "    mass: m1\n    mass: 2\n"));
    check(
        &d,
        (12, 5),
        &["duplicate mapping key `mass`"],
        Some(&["only once"]),
    );
    assert!(!d.message.contains("DuplicateKeyPolicy"), "{d}");
}

// ----- unknown fields -----

#[test]
fn unknown_top_level_field() {
    let d = expect_error(&base_with("name: base\n", "name: base\nauthor: me\n"));
    check(
        &d,
        (2, 1),
        &["unknown field `author`", "`links`"],
        Some(&[FORMAT_HELP]),
    );
}

#[test]
fn unknown_link_field() {
    let d = expect_error(&base_with(
        "    mass: m1\n",
        "    colour: red\n    mass: m1\n",
    ));
    check(
        &d,
        (11, 5),
        &["unknown field `colour`", "`inertia`"],
        Some(&[FORMAT_HELP]),
    );
}

#[test]
fn unknown_dh_field() {
    let d = expect_error(&base_with("alpha: 0,", "alpah: 0,"));
    check(
        &d,
        (10, 18),
        &["unknown field `alpah`", "`alpha`"],
        Some(&[FORMAT_HELP]),
    );
}

#[test]
fn unknown_inertia_field() {
    let d = expect_error(&base_with("izz: 0.1 }", "izz: 0.1, izx: 0 }"));
    check(
        &d,
        (13, 46),
        &["unknown field `izx`", "`ixz`"],
        Some(&[FORMAT_HELP]),
    );
}

#[test]
fn unknown_origin_field() {
    let d = expect_error(&base_with(
        "    dh: { a: a1, alpha: 0, d: 0 }",
        "    origin: { xyz: [0, 0, 0], rpx: [0, 0, 0] }\n    axis: [0, 0, 1]",
    ));
    check(
        &d,
        (10, 31),
        &["unknown field `rpx`", "`rpy`"],
        Some(&[FORMAT_HELP]),
    );
}

// ----- missing fields: located at the mapping that lacks them -----

#[test]
fn missing_mass() {
    let d = expect_error(&base_with("    mass: m1\n", ""));
    check(&d, (8, 5), &["missing field `mass`"], Some(&[FORMAT_HELP]));
}

#[test]
fn missing_com() {
    let d = expect_error(&base_with("    com: [0, 0, 0]\n", ""));
    check(&d, (8, 5), &["missing field `com`"], Some(&[FORMAT_HELP]));
}

#[test]
fn missing_gravity() {
    let d = expect_error(&base_with("gravity: [0, 0, -g]\n", ""));
    check(
        &d,
        (1, 1),
        &["missing field `gravity`"],
        Some(&[FORMAT_HELP]),
    );
}

#[test]
fn missing_links() {
    let yaml = &BASE[..BASE.find("links:").unwrap()];
    let d = expect_error(yaml);
    check(&d, (1, 1), &["missing field `links`"], Some(&[FORMAT_HELP]));
}

#[test]
fn missing_robot_name() {
    let d = expect_error(&base_with("name: base\n", ""));
    check(&d, (1, 1), &["missing field `name`"], Some(&[FORMAT_HELP]));
}

#[test]
fn missing_link_name() {
    let d = expect_error(&base_with("  - name: link1\n    joint:", "  - joint:"));
    check(&d, (8, 5), &["missing field `name`"], Some(&[FORMAT_HELP]));
}

// ----- expressions -----

#[test]
fn unknown_parameter() {
    let d = expect_error(&base_with("mass: m1", "mass: mass1"));
    check(
        &d,
        (11, 11),
        &["unknown parameter `mass1`", "link `link1` mass"],
        Some(&["declare `mass1` under `parameters:`"]),
    );
}

#[test]
fn unknown_parameter_near_miss_suggests_the_declared_one() {
    let d = expect_error(&base_with("mass: m1", "mass: 2*m2"));
    check(
        &d,
        (11, 13),
        &["unknown parameter `m2`"],
        Some(&["did you mean `m1`?"]),
    );
}

#[test]
fn expression_position_counts_the_opening_quote() {
    // `    mass: "2*m2"`: the quote is column 11, `m2` column 14.
    let d = expect_error(&base_with("mass: m1", "mass: \"2*m2\""));
    check(
        &d,
        (11, 14),
        &["unknown parameter `m2`"],
        Some(&["did you mean `m1`?"]),
    );
    let d = expect_error(&base_with("mass: m1", "mass: '2*m2'"));
    check(
        &d,
        (11, 14),
        &["unknown parameter `m2`"],
        Some(&["did you mean `m1`?"]),
    );
}

#[test]
fn expression_position_in_a_scalar_over_two_lines() {
    // A quoted scalar folded over two lines, and a block scalar: `m2` / `m3` start line 12.
    let d = expect_error(&base_with("mass: m1", "mass: \"m1 +\n      m2\""));
    check(&d, (12, 7), &["unknown parameter `m2`"], Some(&["`m1`"]));
    let d = expect_error(&base_with("mass: m1", "mass: |\n      m1 + m3"));
    check(&d, (12, 12), &["unknown parameter `m3`"], Some(&["`m1`"]));
}

#[test]
fn expression_position_counts_characters_and_skips_escapes() {
    // `µ` is two bytes but one column; `\t` is two columns but one character.
    let d = expect_error(&base_with("mass: m1", "mass: \"µ + m1\""));
    check(
        &d,
        (11, 12),
        &["unexpected `µ`"],
        Some(&["numeric fields allow"]),
    );
    let d = expect_error(&base_with("mass: m1", "mass: \"m1 +\\t m2\""));
    check(&d, (11, 19), &["unknown parameter `m2`"], Some(&["`m1`"]));
    // A non-breaking space (two bytes) is white space; `m2` is column 17.
    let d = expect_error(&base_with("mass: m1", "mass: \"m1\u{a0}+ m2\""));
    check(&d, (11, 17), &["unknown parameter `m2`"], Some(&["`m1`"]));
}

#[test]
fn expression_position_with_windows_line_ends() {
    let d = expect_error(&base_with("mass: m1", "mass: \"2*m2\"").replace('\n', "\r\n"));
    check(&d, (11, 14), &["unknown parameter `m2`"], Some(&["`m1`"]));
}

#[test]
fn expression_ends_too_early() {
    // `    dh: { a: "a1 +", ...`: the error is at the end of the text, the closing quote.
    let d = expect_error(&base_with("a: a1,", "a: \"a1 +\","));
    check(
        &d,
        (10, 19),
        &["ends too early", "link `link1` dh.a `a1 +`"],
        Some(&["operand"]),
    );
}

#[test]
fn expression_with_a_non_integer_exponent() {
    let d = expect_error(&base_with("mass: m1", "mass: \"2 ^ x\""));
    check(
        &d,
        (11, 16),
        &["exponent after `^` must be an integer", "`2 ^ x`"],
        Some(&["a1^2"]),
    );
}

#[test]
fn expression_with_a_huge_exponent() {
    let d = expect_error(&base_with("mass: m1", "mass: \"m1^99999999999\""));
    check(
        &d,
        (11, 15),
        &["exponent `99999999999` after `^` is too large"],
        Some(&["from -16 to 16"]),
    );
    // Powers are expanded symbolically, so even a representable exponent has a limit.
    let d = expect_error(&base_with("mass: m1", "mass: \"m1^17\""));
    check(
        &d,
        (11, 15),
        &["exponent `17` after `^` is too large"],
        Some(&["from -16 to 16"]),
    );
}

#[test]
fn expression_whose_monomials_pass_the_degree_bound() {
    // Eight nested 16th powers: m1^(2^32), which wrapped the algebra's i32 exponents to 0.
    let overflow = "((((((((m1)^16)^16)^16)^16)^16)^16)^16)^16";
    let yaml = base_with("mass: m1", &format!("mass: \"{overflow}\"")).replacen(
        "m1: 1.0",
        "m1: 1.0000000001",
        1,
    );
    for symbolic in [false, true] {
        let Err(Error::Invalid(d)) = robot::yaml::parse_with(&yaml, "bad.yaml", symbolic) else {
            panic!("accepted m1^(2^32)")
        };
        check(
            &d,
            (11, 11),
            &[
                "link `link1` mass has monomials of degree 4294967296",
                "the most a field may have is 64",
            ],
            Some(&["a parameter of its own"]),
        );
    }
    // Degrees of factors add (monomials cancel exactly, as the algebra does, at their highest
    // partial product); a reciprocal of a sum, π and a sine count as factors.
    for (mass, degree) in [
        ("m1^16 * m1^16 * m1^16 * m1^16 * a1", 65),
        ("(pi * a1)^16 / (m1 + a1)^16 * sin(m1)^16 * a1^16 * m1", 81),
        // Monomials cancel, but m1^256 is formed on the way.
        ("((m1)^16)^16 / ((m1)^16)^16", 256),
    ] {
        let d = expect_error(&base_with("mass: m1", &format!("mass: \"{mass}\"")));
        check(
            &d,
            (11, 11),
            &[&format!("mass has monomials of degree {degree}")],
            Some(&["smaller exponent"]),
        );
    }
    // At the bound: loads, and the core API derives it.
    let yaml = base_with("mass: m1", "mass: \"(m1^16)^4\"");
    let robot = robot::yaml::parse_with(&yaml, "ok.yaml", true).unwrap();
    let mut pool = dynsym_core::expr::Pool::new();
    let dynamics = dynsym_core::lagrange::derive(&mut pool, &robot, Default::default()).unwrap();
    assert!(pool.to_text(dynamics.mass_matrix[0][0]).contains("m1^64"));
    assert_eq!(robot::MAX_FIELD_DEGREE, 64);
}

#[test]
fn expression_with_an_unclosed_parenthesis() {
    let d = expect_error(&base_with("mass: m1", "mass: \"(a1\""));
    check(
        &d,
        (11, 15),
        &["missing `)`", "`(a1`"],
        Some(&["matching `)`"]),
    );
}

#[test]
fn expression_nested_too_deeply_is_an_error_not_a_stack_overflow() {
    let n = 100_000;
    let deep = format!("mass: \"{}m1{}\"", "(".repeat(n), ")".repeat(n));
    let d = expect_error(&base_with("mass: m1", &deep));
    // The 200th `(` opens at column 12 + 199; the 201st, where the limit is hit, is next.
    check(&d, (11, 212), &["levels deep"], Some(&["simpler"]));
    assert!(d.message.len() < 200, "the message echoes the whole text");
    // A flat sum is not nesting (a balanced tree): it loads, with its value.
    let long = format!("mass: m1{}", " + m1".repeat(n));
    let robot = robot::yaml::parse(&base_with("mass: m1", &long), "long.yaml").unwrap();
    assert_eq!(robot.value(&robot.links[0].mass), (n + 1) as f64);
}

#[test]
fn empty_expression() {
    let d = expect_error(&base_with("mass: m1", "mass: \"\""));
    check(
        &d,
        (11, 11),
        &["an empty expression in link `link1` mass"],
        Some(&["write a number"]),
    );
    assert!(!d.message.contains("``"), "{d}");
}

#[test]
fn joint_variable_inside_an_expression() {
    // `    dh: { a: "2*q", ...`: `q` is column 17.
    let d = expect_error(&base_with("a: a1,", "a: \"2*q\","));
    check(
        &d,
        (10, 17),
        &["`q` (the joint variable)", "link `link1` dh.a"],
        Some(&["offset"]),
    );
}

#[test]
fn joint_coordinate_inside_an_expression() {
    let d = expect_error(&base_with("mass: m1", "mass: 2*q1"));
    check(
        &d,
        (11, 13),
        &["`q1`", "joint coordinate"],
        Some(&["constants"]),
    );
}

// ----- parameters -----

#[test]
fn parameter_default_is_not_a_number() {
    let d = expect_error(&base_with("a1: 0.5", "a1: m1/2"));
    check(
        &d,
        (4, 7),
        &["parameter `a1`", "`m1/2`", "not a number"],
        Some(&["plain number"]),
    );
}

#[test]
fn reserved_parameter_name_q1() {
    let d = expect_error(&base_with("a1: 0.5", "q1: 0.5"));
    check(
        &d,
        (4, 3),
        &["`q1` is reserved"],
        Some(&["joint coordinates"]),
    );
}

#[test]
fn reserved_parameter_name_pi() {
    let d = expect_error(&base_with("a1: 0.5", "pi: 3.14"));
    check(&d, (4, 3), &["`pi` is reserved"], Some(&["built in"]));
}

#[test]
fn invalid_parameter_name() {
    let d = expect_error(&base_with("a1: 0.5", "1a: 0.5"));
    check(
        &d,
        (4, 3),
        &["`1a` is not a valid parameter name"],
        Some(&["starting with a letter"]),
    );
}

#[test]
fn duplicate_parameter() {
    let d = expect_error(&base_with("  g: 9.81\n", "  g: 9.81\n  m1: 2.0\n"));
    check(
        &d,
        (6, 3),
        &["duplicate mapping key `m1`"],
        Some(&["only once"]),
    );
}

// ----- links and masses -----

#[test]
fn duplicate_link_name() {
    let d = expect_error(&base_and(
        "  - name: link1\n    joint: revolute\n    dh: {}\n    mass: 1\n    com: [0, 0, 0]\n",
    ));
    check(
        &d,
        (14, 11),
        &["a second link named `link1`"],
        Some(&["unique name"]),
    );
}

#[test]
fn empty_links() {
    let yaml = format!("{}links: []\n", &BASE[..BASE.find("links:").unwrap()]);
    let d = expect_error(&yaml);
    check(
        &d,
        (7, 8),
        &["`links` is empty", "at least one link"],
        Some(&["list the links"]),
    );
}

#[test]
fn zero_total_mass() {
    // Located at the link list (its first `-`).
    let d = expect_error(&base_with("mass: m1", "mass: 0"));
    check(
        &d,
        (8, 3),
        &["total mass is 0", "must be positive"],
        Some(&["positive `mass`"]),
    );
}

#[test]
fn negative_mass() {
    let d = expect_error(&base_with("mass: m1", "mass: -2*m1"));
    check(
        &d,
        (11, 11),
        &["link `link1` has a negative mass (-2)"],
        Some(&["zero or positive"]),
    );
}

// ----- non-finite values -----

#[test]
fn nan_in_a_field() {
    let d = expect_error(&base_with("mass: m1", "mass: .nan"));
    check(
        &d,
        (11, 11),
        &["link `link1` mass is NaN", "finite"],
        Some(&[".nan/.inf"]),
    );
}

#[test]
fn infinity_in_a_field() {
    let d = expect_error(&base_with("com: [0, 0, 0]", "com: [0, -.inf, 0]"));
    check(
        &d,
        (12, 14),
        &["link `link1` com[1] is -inf", "finite"],
        Some(&[".nan/.inf"]),
    );
    // A literal too large for a float is infinite too.
    let d = expect_error(&base_with("com: [0, 0, 0]", "com: [0, 0, 1e999]"));
    check(&d, (12, 17), &["com[2] is inf"], Some(&[".nan/.inf"]));
}

#[test]
fn nan_parameter() {
    let d = expect_error(&base_with("a1: 0.5", "a1: .nan"));
    check(
        &d,
        (4, 7),
        &["parameter `a1` is NaN", "finite"],
        Some(&["finite number"]),
    );
}

#[test]
fn division_by_zero() {
    let d = expect_error(&base_with("com: [0, 0, 0]", "com: [0, 0, \"1/0\"]"));
    check(
        &d,
        (12, 17),
        &["link `link1` com[2] is inf"],
        Some(&["division by zero"]),
    );
}

// ----- values too large (issue 8, row 1) -----

#[test]
fn a_field_beyond_max_magnitude() {
    // Finite, but m·r² would overflow: refused at the field, naming it. A centre of mass is a
    // length, bounded by MAX_LENGTH.
    let d = expect_error(&base_with("com: [0, 0, 0]", "com: [1e200, 0, 0]"));
    check(
        &d,
        (12, 11),
        &["link `link1` com[0] is 1e200", "beyond ±1e3"],
        Some(&["SI units", "at most 1e3 m", "at most 1e12"]),
    );
    // Just beyond the bound, in an expression over parameters (at their defaults).
    let d = expect_error(&base_with("mass: m1", "mass: \"m1 * 2e12\""));
    check(
        &d,
        (11, 11),
        &["link `link1` mass is 2e12", "beyond ±1e12"],
        Some(&["at most 1e12"]),
    );
    let d = expect_error(&base_with("com: [0, 0, 0]", "com: [0, -1.5e3, 0]"));
    check(
        &d,
        (12, 14),
        &["com[1] is -1.5e3"],
        Some(&["at most 1e3 m"]),
    );
    // The bounds themselves are allowed.
    robot::yaml::parse(&base_with("com: [0, 0, 0]", "com: [0, 0, 1e3]"), "ok.yaml")
        .expect("1e3 m is within the bound");
    robot::yaml::parse(&base_with("mass: m1", "mass: 1e12"), "ok.yaml")
        .expect("1e12 kg is within the bound");
}

#[test]
fn lengths_and_angles_beyond_their_bounds() {
    // A kilometre-long DH offset would cost the mass matrix its digits (m·d² cancels).
    let d = expect_error(&base_with("d: 0 }", "d: 4294967296 }"));
    check(
        &d,
        (10, 31),
        &["link `link1` dh.d is 4.294967296e9", "beyond ±1e3"],
        Some(&["at most 1e3 m"]),
    );
    let d = expect_error(&base_with("alpha: 0", "alpha: 1e5"));
    check(
        &d,
        (10, 25),
        &["link `link1` dh.alpha is 1e5", "beyond ±1e3"],
        Some(&["1e3 rad"]),
    );
}

#[test]
fn intermediate_results_and_trigonometric_arguments_are_bounded() {
    // The value is finite, but the algebra folds every intermediate: each must be too.
    let d = expect_error(&base_with("mass: m1", "mass: \"1/1e309 + m1\""));
    check(
        &d,
        (11, 11),
        &["link `link1` mass", "an intermediate result is inf"],
        Some(&["every intermediate result"]),
    );
    let d = expect_error(&base_with("mass: m1", "mass: \"(m1 + 1e300*1e300)^-1\""));
    check(&d, (11, 11), &["intermediate result"], Some(&["SI units"]));
    let d = expect_error(&base_with("mass: m1", "mass: \"m1 + 1e20 - 1e20\""));
    check(
        &d,
        (11, 11),
        &["(1e20) is beyond ±1e12"],
        Some(&["SI units"]),
    );
    // A subnormal number's reciprocal overflows: refused, as is any non-zero value below 1e-100.
    let d = expect_error(&base_with("mass: m1", "mass: \"1e-320\""));
    check(
        &d,
        (11, 11),
        &["(1e-320) is below 1e-100"],
        Some(&["SI units"]),
    );
    let d = expect_error(&base_with(
        "gravity: [0, 0, -g]",
        "gravity: [0, 0, \"-g*4.9e-324\"]",
    ));
    check(
        &d,
        (6, 17),
        &["gravity[2]", "below 1e-100"],
        Some(&["SI units"]),
    );
    // sin of a huge angle has no reliable value.
    let d = expect_error(&base_with("mass: m1", "mass: \"m1 + sin(1e5)^2\""));
    check(
        &d,
        (11, 11),
        &["the argument 1e5 of sin/cos is beyond ±1e3 rad"],
        Some(&["SI units"]),
    );
    robot::yaml::parse(
        &base_with("mass: m1", "mass: \"m1 + sin(1e3)^2\""),
        "ok.yaml",
    )
    .expect("sin(1e3) is within the bound");
}

#[test]
fn a_field_that_cancels_when_expanded_is_refused() {
    // (g - 9)^16 at g = 9.81 is 0.034; expanded in g its monomials reach 1e20.
    let d = expect_error(&base_with("mass: m1", "mass: \"(g - 9)^16\""));
    check(
        &d,
        (11, 11),
        &["link `link1` mass cancels when expanded", "times larger"],
        Some(&["without the cancellation"]),
    );
    // A difference at the default values that is exactly zero, or mildly cancelling, is fine.
    robot::yaml::parse(
        &base_with("com: [0, 0, 0]", "com: [a1 - a1, 0, (a1 - 0.4)^2]"),
        "ok.yaml",
    )
    .expect("no real cancellation");
}

#[test]
fn a_parameter_beyond_max_magnitude() {
    let d = expect_error(&base_with("a1: 0.5", "a1: -3e15"));
    check(
        &d,
        (4, 7),
        &["parameter `a1` is -3e15", "beyond ±1e12"],
        Some(&["at most 1e12"]),
    );
    // The gravity vector is a field like any other.
    let d = expect_error(&base_with(
        "gravity: [0, 0, -g]",
        "gravity: [0, 0, \"-g*1e12\"]",
    ));
    check(
        &d,
        (6, 17),
        &["gravity[2] is -9.81e12"],
        Some(&["at most 1e12"]),
    );
}

// ----- parameter names as Rust fields (issue 8, row 8) -----

#[test]
fn parameter_names_that_are_rust_keywords() {
    // Strict (2015), `self`/`Self`, 2018's `async`/`dyn`/`try`, 2024's `gen`, reserved `yield`
    // and `_`: each is refused at its key, with a rename suggested.
    for name in [
        "self", "Self", "fn", "type", "async", "dyn", "try", "gen", "yield", "abstract", "_",
    ] {
        let d = expect_error(&base_with("a1: 0.5", &format!("{name}: 0.5")));
        check(
            &d,
            (4, 3),
            &[&format!("parameter `{name}` is a Rust keyword"), "`Params`"],
            Some(&["rename it", &format!("`{name}_value`")]),
        );
    }
    // `self` and `self_` once shared one field; now `self_` is an ordinary name, and so are the
    // weak keywords, which are identifiers where a field stands.
    for name in ["self_", "union", "raw", "safe", "macro_rules", "r#x"] {
        let text = base_with("  g: 9.81\n", &format!("  g: 9.81\n  {name}: 0.5\n"));
        match robot::yaml::parse(&text, "ok.yaml") {
            Ok(r) => assert!(r.parameters.iter().any(|p| p.name == name), "{name}"),
            // `r#x` is not an identifier at all.
            Err(Error::Invalid(d)) => {
                assert_eq!(name, "r#x", "{d}");
                check(
                    &d,
                    (6, 3),
                    &["not a valid parameter name"],
                    Some(&["letters"]),
                );
            }
            Err(e) => panic!("{name}: {e}"),
        }
    }
}

// ----- inertia -----

#[test]
fn inertia_not_positive_semi_definite() {
    // Principal moments 0.1 - 0.2, 0.1 + 0.2 and 0.1.
    let d = expect_error(&base_with("izz: 0.1 }", "izz: 0.1, ixy: 0.2 }"));
    check(
        &d,
        (13, 14),
        &["link `link1`", "not positive semi-definite"],
        Some(&["signs", "ixy = −∫xy dm"]),
    );
}

#[test]
fn inertia_breaking_the_triangle_inequality() {
    let bad = base_with("izz: 0.1 }", "izz: 0.3 }");
    let d = expect_error(&bad);
    check(
        &d,
        (13, 14),
        &["link `link1`", "triangle inequality"],
        Some(&["check_triangle_inequality: false"]),
    );
    // The escape hatch the help names is accepted ...
    let allowed = bad.replace(
        "    mass: m1\n",
        "    mass: m1\n    check_triangle_inequality: false\n",
    );
    let robot = robot::yaml::parse(&allowed, "ok.yaml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot.links.len(), 1);
    // ... but does not also waive positive semi-definiteness.
    let d = expect_error(&allowed.replace("izz: 0.3 }", "izz: 0.1, ixy: 0.2 }"));
    check(
        &d,
        (14, 14),
        &["not positive semi-definite"],
        Some(&["signs"]),
    );
}

// ----- joints -----

#[test]
fn unsupported_joint_fixed() {
    let d = expect_error(&base_with("joint: revolute", "joint: fixed"));
    check(
        &d,
        (9, 12),
        &["link `link1`: unsupported joint type `fixed`"],
        Some(&["merge this link's mass and inertia into its parent"]),
    );
}

#[test]
fn unsupported_joint_continuous() {
    let d = expect_error(&base_with("joint: revolute", "joint: continuous"));
    check(
        &d,
        (9, 12),
        &["unsupported joint type `continuous`"],
        Some(&["`revolute` here"]),
    );
}

#[test]
fn unsupported_joint_spherical() {
    let d = expect_error(&base_with("joint: revolute", "joint: spherical"));
    check(
        &d,
        (9, 12),
        &["unsupported joint type `spherical`"],
        Some(&["one-degree-of-freedom `revolute` and `prismatic`"]),
    );
}

#[test]
fn prismatic_joint_given_theta_as_its_variable() {
    // `    dh: { a: a1, alpha: 0, theta: q }`: `q` is column 35.
    let d = expect_error(&base_with(
        "joint: revolute\n    dh: { a: a1, alpha: 0, d: 0 }",
        "joint: prismatic\n    dh: { a: a1, alpha: 0, theta: q }",
    ));
    check(
        &d,
        (10, 35),
        &["prismatic joint's DH variable is `d`, not `theta`"],
        Some(&["give `theta` its constant value", "`d: q`"]),
    );
}

#[test]
fn revolute_joint_given_a_constant_theta() {
    // `    dh: { a: a1, alpha: 0, d: 0, theta: 0.1 }`: `0.1` is column 41.
    let d = expect_error(&base_with("d: 0 }", "d: 0, theta: 0.1 }"));
    check(
        &d,
        (10, 41),
        &["`theta` of a revolute joint is its variable q, not a constant"],
        Some(&["`theta: q`", "`offset`"]),
    );
}

#[test]
fn link_with_two_placements() {
    // Located at the second placement.
    let d = expect_error(&base_with(
        "    mass: m1\n",
        "    origin: { xyz: [0, 0, 0] }\n    mass: m1\n",
    ));
    check(
        &d,
        (11, 13),
        &["2 joint placements (`dh` and `origin`)", "exactly one"],
        Some(&["keep one of them"]),
    );
}

#[test]
fn link_without_placement() {
    // Located at the link's name.
    let d = expect_error(&base_with("    dh: { a: a1, alpha: 0, d: 0 }\n", ""));
    check(
        &d,
        (8, 11),
        &[
            "link `link1` has no joint placement",
            "`dh`, `mdh` or `origin`",
        ],
        Some(&["`dh` is standard DH"]),
    );
}

#[test]
fn axis_on_a_dh_joint() {
    let d = expect_error(&base_with(
        "    mass: m1\n",
        "    axis: [0, 0, 1]\n    mass: m1\n",
    ));
    check(
        &d,
        (11, 11),
        &["`axis` belongs with `origin`"],
        Some(&["remove `axis`"]),
    );
}

#[test]
fn origin_without_axis() {
    let d = expect_error(&base_with(
        "    dh: { a: a1, alpha: 0, d: 0 }",
        "    origin: { xyz: [0, 0, 0.1] }",
    ));
    check(
        &d,
        (10, 13),
        &["placed by `origin` needs an `axis`"],
        Some(&["axis: [0, 0, 1]"]),
    );
}

#[test]
fn non_unit_axis() {
    let d = expect_error(&base_with(
        "    dh: { a: a1, alpha: 0, d: 0 }",
        "    origin: { xyz: [0, 0, 0.1] }\n    axis: [0, 0, 2]",
    ));
    check(
        &d,
        (11, 11),
        &["axis has length 2", "unit vector"],
        Some(&["divide each entry by the length"]),
    );
}

// ----- vectors -----

#[test]
fn com_with_two_entries() {
    let d = expect_error(&base_with("com: [0, 0, 0]", "com: [0, 0]"));
    check(
        &d,
        (12, 10),
        &["link `link1`: `com` has 2 entries; it needs 3"],
        Some(&["write `com: [x, y, z]`"]),
    );
}

#[test]
fn gravity_with_four_entries() {
    let d = expect_error(&base_with("gravity: [0, 0, -g]", "gravity: [0, 0, -g, 0]"));
    check(
        &d,
        (6, 10),
        &["`gravity` has 4 entries; it needs 3"],
        Some(&["write `gravity: [x, y, z]`"]),
    );
}

#[test]
fn origin_xyz_with_one_entry() {
    let d = expect_error(&base_with(
        "    dh: { a: a1, alpha: 0, d: 0 }",
        "    origin: { xyz: [1] }\n    axis: [0, 0, 1]",
    ));
    check(
        &d,
        (10, 20),
        &["`origin.xyz` has 1 entry; it needs 3"],
        Some(&["write `xyz: [x, y, z]`"]),
    );
}

// ----- files -----

#[test]
fn load_reports_a_missing_file_and_an_unknown_format() {
    let dir = dynsym_tests::scratch("bad-input");

    let missing = dir.join("no_such_robot.yaml");
    let e = robot::load(&missing).unwrap_err();
    let shown = e.to_string();
    match e {
        Error::Io { path, source } => {
            assert_eq!(path, missing);
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
            assert!(shown.contains(&missing.display().to_string()), "{shown}");
        }
        other => panic!("expected Error::Io, got {other:?}"),
    }

    let text = dir.join("robot.txt");
    std::fs::write(&text, BASE).unwrap();
    let result = robot::load(&text);
    std::fs::remove_dir_all(&dir).unwrap();
    let e = result.unwrap_err();
    let shown = e.to_string();
    match e {
        Error::UnknownFormat { path } => {
            assert_eq!(path, text);
            assert!(shown.contains(&text.display().to_string()), "{shown}");
            assert!(shown.contains(".yaml"), "{shown}");
        }
        other => panic!("expected Error::UnknownFormat, got {other:?}"),
    }
}

// ----- joint terms -----

#[test]
fn negative_friction_or_armature() {
    for (key, unit) in [
        ("armature", "kg m²"),
        ("viscous", "N m s/rad"),
        ("coulomb", "N m"),
    ] {
        let d = expect_error(&base_with(
            "    inertia: { ixx: 0.1, iyy: 0.1, izz: 0.1 }\n",
            &format!("    inertia: {{ ixx: 0.1, iyy: 0.1, izz: 0.1 }}\n    {key}: -0.5\n"),
        ));
        check(
            &d,
            (14, 5 + key.len() as u64 + 2),
            &[&format!("link `link1` {key} is negative (-0.5)")],
            Some(&["zero or positive", unit]),
        );
    }
}

#[test]
fn friction_naming_an_unknown_parameter() {
    let d = expect_error(&base_with(
        "    inertia: { ixx: 0.1, iyy: 0.1, izz: 0.1 }\n",
        "    inertia: { ixx: 0.1, iyy: 0.1, izz: 0.1 }\n    viscous: fv\n",
    ));
    assert_eq!((d.line, d.column), (14, 14), "{d}");
    assert!(d.message.contains("fv"), "{d}");
}

#[test]
fn joint_terms_read_back_as_written() {
    let text = base_with(
        "    inertia: { ixx: 0.1, iyy: 0.1, izz: 0.1 }\n",
        "    inertia: { ixx: 0.1, iyy: 0.1, izz: 0.1 }\n    armature: 0.2\n    coulomb: 2 * m1\n",
    );
    let robot = robot::yaml::parse(&text, "ok.yaml").unwrap();
    let j = &robot.links[0].joint.dynamics;
    assert_eq!(robot.value(j.armature.as_ref().unwrap()), 0.2);
    assert!(j.viscous.is_none());
    assert_eq!(robot.value(j.coulomb.as_ref().unwrap()), 2.0);
    // Written and read back: the same robot.
    let written = robot::yaml_write::to_yaml(&robot, &Default::default());
    assert!(
        written.contains("    armature: 0.2\n    coulomb: \"2 * m1\"\n"),
        "{written}"
    );
    assert_eq!(robot::yaml::parse(&written, "again.yaml").unwrap(), robot);
}
