//! The bad-input corpus: every case must exit with code 2, print a first line naming the file
//! and the key (and the line where there is one), never panic, and write no output file.
//!
//! Cases (design file, through `gravcomp evaluate`):
//!  1 missing key                 2 misspelled key              3 wrong type (string)
//!  4 negative length             5 zero length                 6 negative payload mass
//!  7 l1 ≥ l                      8 pose range above 360°       9 reversed pose range
//! 10 zero grid step             11 negative grid step         12 NaN
//! 13 infinite EI                14 malformed TOML             15 unknown table
//! 16 no tuned payload           17 two tuned payloads         18 empty l1 range
//! 19 rod below the guide        20 springs_per_side_max 0     21 both stiffness and part
//! 22 bad objective              23 move outside pose range    24 zero move duration
//! 25 unknown profile            26 absurd pose grid (1e9)     27 continuous > peak torque
//! 28 negative pose start        29 integer field as float     30 file missing

mod common;
use common::*;
use std::path::Path;

struct Case {
    name: &'static str,
    /// (line to find, replacement); an empty `find` appends the replacement.
    edit: (&'static str, &'static str),
    key: &'static str,
    has_line: bool,
}

const CASES: &[Case] = &[
    Case {
        name: "missing key",
        edit: ("length_m = 2.02\n", ""),
        key: "link.length_m",
        has_line: true,
    },
    Case {
        name: "misspelled key",
        edit: ("length_m = 2.02", "lenght_m = 2.02"),
        key: "link.lenght_m",
        has_line: true,
    },
    Case {
        name: "wrong type",
        edit: ("length_m = 2.02", "length_m = \"2.02\""),
        key: "link.length_m",
        has_line: true,
    },
    Case {
        name: "negative length",
        edit: ("length_m = 2.02", "length_m = -2.02"),
        key: "link.length_m",
        has_line: true,
    },
    Case {
        name: "zero length",
        edit: ("length_m = 2.02", "length_m = 0.0"),
        key: "link.length_m",
        has_line: true,
    },
    Case {
        name: "negative mass",
        edit: ("mass_kg = 1.83", "mass_kg = -1.83"),
        key: "payload[0].mass_kg",
        has_line: true,
    },
    Case {
        name: "l1 >= l",
        edit: ("\nl1_m = 0.250", "\nl1_m = 2.5"),
        key: "compensator.l1_m",
        has_line: true,
    },
    Case {
        name: "pose above 360",
        edit: ("to_deg = 270.0", "to_deg = 370.0"),
        key: "poses.to_deg",
        has_line: true,
    },
    Case {
        name: "reversed poses",
        edit: ("to_deg = 270.0", "to_deg = 80.0"),
        key: "poses.to_deg",
        has_line: true,
    },
    Case {
        name: "zero step",
        edit: ("step_deg = 1.0", "step_deg = 0.0"),
        key: "poses.step_deg",
        has_line: true,
    },
    Case {
        name: "negative step",
        edit: ("step_deg = 1.0", "step_deg = -1.0"),
        key: "poses.step_deg",
        has_line: true,
    },
    Case {
        name: "NaN",
        edit: (
            "flexural_rigidity_n_m2 = 841.78",
            "flexural_rigidity_n_m2 = nan",
        ),
        key: "link.flexural_rigidity_n_m2",
        has_line: true,
    },
    Case {
        name: "infinite",
        edit: (
            "flexural_rigidity_n_m2 = 841.78",
            "flexural_rigidity_n_m2 = inf",
        ),
        key: "link.flexural_rigidity_n_m2",
        has_line: true,
    },
    Case {
        name: "malformed TOML",
        edit: ("[motor]", "[motor"),
        key: "motor",
        has_line: true,
    },
    Case {
        name: "unknown table",
        edit: ("", "\n[extra]\nfoo = 1\n"),
        key: "extra",
        has_line: true,
    },
    Case {
        name: "no tuned payload",
        edit: ("tuned = true", ""),
        key: "payload",
        has_line: false,
    },
    Case {
        name: "two tuned payloads",
        edit: ("mass_kg = 2.43", "mass_kg = 2.43\ntuned = true"),
        key: "payload",
        has_line: false,
    },
    Case {
        name: "empty l1 range",
        edit: ("l1_max_m = 0.60", "l1_max_m = 0.05"),
        key: "search.l1_max_m",
        has_line: true,
    },
    Case {
        name: "rod below guide",
        edit: ("rod_height_limit_m = 1.5", "rod_height_limit_m = 0.12"),
        key: "search.rod_height_limit_m",
        has_line: true,
    },
    Case {
        name: "zero spring count",
        edit: ("springs_per_side_max = 3", "springs_per_side_max = 0"),
        key: "search.springs_per_side_max",
        has_line: true,
    },
    Case {
        name: "stiffness and part",
        edit: ("\nl1_m = 0.250", "\nl1_m = 0.250\npart_number = \"X\""),
        key: "compensator.stiffness_total_n_per_m",
        has_line: true,
    },
    Case {
        name: "bad objective",
        edit: ("objective = \"max\"", "objective = \"mean\""),
        key: "search.objective",
        has_line: true,
    },
    Case {
        name: "move outside poses",
        edit: ("to_deg = 135.0", "to_deg = 30.0"),
        key: "move[0].to_deg",
        has_line: true,
    },
    Case {
        name: "zero duration",
        edit: ("duration_s = 2.0", "duration_s = 0.0"),
        key: "move[0].duration_s",
        has_line: true,
    },
    Case {
        name: "unknown profile",
        edit: ("profile = \"poly7\"", "profile = \"cubic\""),
        key: "move[0].profile",
        has_line: true,
    },
    Case {
        name: "absurd pose grid",
        edit: ("step_deg = 1.0", "step_deg = 1e-7"),
        key: "poses.step_deg",
        has_line: true,
    },
    Case {
        name: "continuous above peak",
        edit: (
            "continuous_torque_n_m = 108.0",
            "continuous_torque_n_m = 200.0",
        ),
        key: "motor.continuous_torque_n_m",
        has_line: true,
    },
    Case {
        name: "negative pose",
        edit: ("from_deg = 90.0", "from_deg = -10.0"),
        key: "poses.from_deg",
        has_line: true,
    },
    Case {
        name: "float count",
        edit: ("springs_per_side_min = 1", "springs_per_side_min = 1.5"),
        key: "search.springs_per_side_min",
        has_line: true,
    },
];

fn design_text() -> String {
    std::fs::read_to_string(repo_file("designs/cambera2018.toml")).unwrap()
}

fn check_first_line(stderr: &str, file: &Path, key: &str, has_line: bool, what: &str) {
    assert!(!stderr.contains("panicked"), "{what}: panic\n{stderr}");
    let first = stderr.lines().next().unwrap_or("");
    let name = file.file_name().unwrap().to_str().unwrap();
    assert!(
        first.contains(name),
        "{what}: first line does not name the file: {first}"
    );
    assert!(
        first.contains(key),
        "{what}: first line does not name `{key}`: {first}"
    );
    if has_line {
        let after = &first[first.find(name).unwrap() + name.len()..];
        let line_col = after
            .strip_prefix(':')
            .and_then(|r| r.split(':').next())
            .unwrap_or("");
        assert!(
            line_col.parse::<usize>().is_ok(),
            "{what}: no line number: {first}"
        );
    }
}

#[test]
fn design_file_corpus() {
    let dir = tempfile::tempdir().unwrap();
    let base = design_text();
    for case in CASES {
        let (find, replace) = case.edit;
        let text = if find.is_empty() {
            format!("{base}{replace}")
        } else {
            assert!(
                base.contains(find),
                "{}: `{find}` not in the design file",
                case.name
            );
            base.replacen(find, replace, 1)
        };
        let path = dir.path().join("bad_design.toml");
        std::fs::write(&path, text).unwrap();
        let out = bin().arg("evaluate").arg(&path).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}: exit code\n{stderr}",
            case.name
        );
        check_first_line(&stderr, &path, case.key, case.has_line, case.name);
    }
}

#[test]
fn a_missing_design_file_is_bad_input() {
    let out = bin()
        .args(["evaluate", "no/such/design.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr
            .lines()
            .next()
            .unwrap()
            .contains("no/such/design.toml"),
        "{stderr}"
    );
}

#[test]
fn errors_show_the_line_with_a_caret() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("d.toml");
    std::fs::write(
        &path,
        design_text().replace("length_m = 2.02", "length_m = -2.02"),
    )
    .unwrap();
    let out = bin().arg("evaluate").arg(&path).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("length_m = -2.02"), "{stderr}");
    let caret = stderr
        .lines()
        .find(|l| l.contains('^'))
        .expect("a caret line");
    let code = stderr
        .lines()
        .find(|l| l.contains("length_m = -2.02"))
        .unwrap();
    assert_eq!(caret.find('^'), code.find("-2.02"), "caret under the value");
}
