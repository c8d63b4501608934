//! A symbolic field too large to expand (issue 8, row 11), as a user meets it: `derive`, `latex`
//! and `text` (the closed forms) stop at once with the field's line and column and `--numeric`;
//! the numeric derivation, `eval` (compact forms, issue 9), `eval --rnea` and the code generator
//! work.

use crate::common::dynsym;

const ROBOT: &str = r#"name: power
parameters: { a: 0.5, b: 0.25, c: 0.125, d: 0.0625, e: 0.03125, g: 9.81 }
gravity: [0, "-g", 0]
links:
  - name: link1
    joint: revolute
    dh: { a: 1, alpha: 0, d: 0 }
    mass: 1
    com: ["(a + b + c + d + e)^16", 0, 0]
  - name: link2
    joint: revolute
    dh: { a: 1, alpha: 0, d: 0 }
    mass: 1
    com: [-0.5, 0, 0]
"#;

#[test]
fn an_oversized_symbolic_field_is_located_and_numeric_mode_works() {
    let dir = crate::common::scratch("budget-test");
    let file = dir.join("power.yaml");
    std::fs::write(&file, ROBOT).unwrap();
    let path = file.to_str().unwrap();
    for args in [
        vec!["derive", path],
        vec!["latex", path],
        vec!["text", path],
    ] {
        // Refused by the loader (the field's place), before any derivation.
        let out = dynsym().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        for part in [
            "power.yaml:9:11",
            "link `link1` com[0]",
            "more than 1000 terms",
            "--numeric",
        ] {
            assert!(err.contains(part), "{args:?}: {part}: {err}");
        }
    }
    for args in [
        vec!["derive", path, "--numeric", "--counts"],
        vec!["eval", path, "--q", "0.1,0.2"],
        vec!["eval", path, "--q", "0.1,0.2", "--numeric"],
        vec!["eval", path, "--q", "0.1,0.2", "--rnea"],
        vec!["rust", path],
    ] {
        let out = dynsym().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        assert!(!out.stdout.is_empty(), "{args:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
