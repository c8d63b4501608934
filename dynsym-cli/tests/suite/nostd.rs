//! `--libm`: `dynsym rust` and `dynsym crate` emit code whose only calls into the platform are
//! the `libm` crate's, and the crate is `#![no_std]`, depends on `libm` and passes its tests.

use crate::common;

use std::process::Command;

fn robot(name: &str) -> String {
    format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"))
}

fn dynsym(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_dynsym"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "dynsym {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn rust_libm_calls_only_libm() {
    // planar_rr's closed forms have lone `sin`s and `cos`s as well as `sin_cos`; one platform
    // call per angle (`--trig std`: the default batched trigonometry calls nothing).
    let std_text =
        String::from_utf8(dynsym(&["rust", &robot("planar_rr"), "--trig", "std"]).stdout).unwrap();
    let libm_text =
        String::from_utf8(dynsym(&["rust", &robot("planar_rr"), "--libm", "--trig", "std"]).stdout)
            .unwrap();
    assert!(std_text.contains("x.sin_cos()"), "{std_text}");
    assert!(std_text.contains(".sin()") && std_text.contains(".cos()"));
    assert!(libm_text.contains("::libm::sincos(x)"), "{libm_text}");
    assert!(libm_text.contains("::libm::sin(") && libm_text.contains("::libm::cos("));
    for std_call in [".sin_cos()", ".sin()", ".cos()"] {
        assert!(!libm_text.contains(std_call), "{std_call} in\n{libm_text}");
    }
    // Otherwise the same code, but for the multiply–add, which libm's build never fuses.
    assert!(libm_text.contains("fn fma(a: f64, b: f64, c: f64) -> f64 {\n    a * b + c\n}"));
    let (std_text, libm_text) = (without_fma(&std_text), without_fma(&libm_text));
    let normalise = |t: &str| {
        t.replace("::libm::sincos(x)", "x.sin_cos()")
            .replace("::libm::sin(", "SIN(")
            .replace("::libm::cos(", "COS(")
    };
    assert_eq!(normalise(&libm_text), regex_free_calls(&std_text));
}

/// The text without the item `fn fma` and its doc and attribute lines.
fn without_fma(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with("fn fma("))
        .expect("an fma helper");
    let mut first = start;
    while first > 0 && (lines[first - 1].starts_with("///") || lines[first - 1].starts_with("#[")) {
        first -= 1;
    }
    let end = start
        + lines[start..]
            .iter()
            .position(|l| *l == "}")
            .expect("its end");
    let mut out: Vec<&str> = lines[..first].to_vec();
    out.extend(&lines[end + 1..]);
    out.join("\n") + "\n"
}

/// `x.sin()` as `SIN(x)`, for comparing with the libm form (operands here are single tokens:
/// a temporary, `q[i]` or a constant).
fn regex_free_calls(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let mut line = line.to_owned();
        for (method, func) in [(".sin()", "SIN("), (".cos()", "COS(")] {
            while let Some(end) = line.find(method) {
                let start = line[..end].rfind([' ', '(']).map_or(0, |i| i + 1);
                let operand = line[start..end].to_owned();
                line.replace_range(start..end + method.len(), &format!("{func}{operand})"));
            }
        }
        out.push_str(&line);
        out.push('\n');
    }
    out
}

#[test]
fn crate_libm_is_no_std_and_passes_its_tests() {
    let dir = common::scratch("crate-libm");
    let krate = dir.join("planar-rr");
    dynsym(&[
        "crate",
        &robot("planar_rr"),
        "--libm",
        "--trig",
        "std",
        "-o",
        krate.to_str().unwrap(),
    ]);
    let cargo_toml = std::fs::read_to_string(krate.join("Cargo.toml")).unwrap();
    assert!(
        cargo_toml.contains("[dependencies]\nlibm = \"0.2\"\n"),
        "{cargo_toml}"
    );
    let lib = std::fs::read_to_string(krate.join("src/lib.rs")).unwrap();
    assert!(lib.contains("#![no_std]"), "{lib}");
    assert!(lib.contains("::libm::sincos(x)"));
    let readme = std::fs::read_to_string(krate.join("README.md")).unwrap();
    assert!(
        readme.contains("`#![no_std]`, depending only on `libm`"),
        "{readme}"
    );
    common::assert_crate_tests_pass(&krate, &dir.join("target"));
    // Without --libm the crate still depends on nothing.
    let plain = dir.join("plain");
    dynsym(&["crate", &robot("planar_rr"), "-o", plain.to_str().unwrap()]);
    let cargo_toml = std::fs::read_to_string(plain.join("Cargo.toml")).unwrap();
    assert!(cargo_toml.contains("[dependencies]\n\n"), "{cargo_toml}");
    assert!(
        !std::fs::read_to_string(plain.join("src/lib.rs"))
            .unwrap()
            .contains("no_std")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// By default every angle goes through the module's own vectorised `sin_cos`: no call into the
/// platform at all, with or without `--libm`.
#[test]
fn batched_trigonometry_calls_no_platform_function() {
    for extra in [&[][..], &["--libm"][..]] {
        let mut args = vec!["rust", "--numeric"];
        let file = robot("puma560");
        args.push(&file);
        args.extend_from_slice(extra);
        let text = String::from_utf8(dynsym(&args).stdout).unwrap();
        assert!(text.contains("mod trig {"), "{text}");
        assert!(text.contains("trig::sin_cos(&["), "{text}");
        for call in [
            ".sin_cos()",
            ".sin()",
            ".cos()",
            "::libm::",
            "fn sin_cos(x: f64)",
        ] {
            assert!(!text.contains(call), "{call} with {extra:?}");
        }
        assert!(
            text.contains("at most 2²⁰"),
            "the finiteness note states the range"
        );
    }
}

/// `--libm` with the default batched trigonometry calls nothing of libm: the crate is
/// `#![no_std]` and depends on nothing (it added an unused `libm` dependency).
#[test]
fn crate_libm_depends_on_libm_only_where_its_code_calls_it() {
    let dir = common::scratch("crate-libm-batched");
    let krate = dir.join("planar-rr");
    dynsym(&[
        "crate",
        &robot("planar_rr"),
        "--libm",
        "-o",
        krate.to_str().unwrap(),
    ]);
    let cargo_toml = std::fs::read_to_string(krate.join("Cargo.toml")).unwrap();
    assert!(cargo_toml.contains("[dependencies]\n\n"), "{cargo_toml}");
    assert!(!cargo_toml.contains("libm"), "{cargo_toml}");
    let lib = std::fs::read_to_string(krate.join("src/lib.rs")).unwrap();
    assert!(
        lib.contains("#![no_std]") && !lib.contains("::libm::"),
        "{lib}"
    );
    let readme = std::fs::read_to_string(krate.join("README.md")).unwrap();
    assert!(
        readme.contains("`#![no_std]`, with no dependencies"),
        "{readme}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
