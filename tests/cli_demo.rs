//! The `cycletune` binary: `demo --quick --out DIR` exits 0, prints its report in words for
//! people (stop reasons, what binds each motion, counted from 1) and writes one SVG per scenario
//! and one CSV per session; bad options are refused.

use std::process::Command;

#[test]
fn demo_quick_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_cycletune"))
        .args(["demo", "--quick", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "pick-and-place-optimized-bang-zero-bang.csv",
            "pick-and-place-payload-bang-zero-bang.csv",
            "pick-and-place.svg",
            "simple-task-complete-algorithm-convex.csv",
            "simple-task-complete-algorithm.csv",
            "simple-task-optimal-spline.csv",
            "simple-task-optimized-bang-zero-bang.csv",
            "simple-task.svg",
        ]
    );
    let stdout = String::from_utf8(output.stdout).unwrap();
    assert!(stdout.contains("complete algorithm vs model-based optimum"));
    assert!(stdout.contains("convex vs spline motions"));
    // Words for people, not Rust's debug text: stop reasons as the API names them, motions,
    // joints and thermal points counted from 1.
    assert!(!stdout.contains("Some("), "{stdout}");
    assert!(
        stdout.lines().all(|line| line == line.trim_end()),
        "no line ends in blanks: {stdout}"
    );
    let stops: Vec<&str> = stdout
        .lines()
        .filter_map(|line| line.trim().strip_prefix("stopped ("))
        .collect();
    assert_eq!(stops.len(), 6, "one stop line per session: {stdout}");
    for stop in stops {
        let reason = stop.split(')').next().unwrap();
        assert!(
            !reason.is_empty() && reason.chars().all(|c| c.is_ascii_lowercase() || c == ' '),
            "{reason:?} in {stdout}"
        );
    }
    let limited: Vec<&str> = stdout
        .lines()
        .filter_map(|line| line.trim().strip_prefix("limited by "))
        .collect();
    assert_eq!(limited.len(), 6, "{stdout}");
    for line in limited {
        assert!(line.starts_with("M1: "), "{line}");
        assert!(
            !line.contains("M0") && !line.contains("J0") && !line.contains("P0"),
            "{line}"
        );
    }
    // The CSV names the purpose of each evaluation as the API's history does.
    let csv = std::fs::read_to_string(dir.path().join("simple-task-optimal-spline.csv")).unwrap();
    let purposes: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|line| line.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(purposes[0], "nominal", "{csv}");
    for purpose in purposes {
        assert!(
            [
                "nominal", "start", "retreat", "optimize", "confirm", "guard"
            ]
            .contains(&purpose),
            "{purpose:?}"
        );
    }
}

#[test]
fn bindings_read_for_people_counted_from_one() {
    use cycletune::demo::binding_words;
    use cycletune::session::{Binding, JointQuantity, ScaleBound};
    assert_eq!(
        binding_words(&Binding::ThermalLimit { point: 0 }),
        "thermal limit P1"
    );
    assert_eq!(
        binding_words(&Binding::JointLimit {
            quantity: JointQuantity::Deceleration,
            joint: 2
        }),
        "J3 deceleration limit"
    );
    assert_eq!(
        binding_words(&Binding::UserBound {
            bound: ScaleBound::MaxScale,
            scale: 1.5
        }),
        "max_scale 1.5"
    );
    assert_eq!(binding_words(&Binding::None), "nothing (could go faster)");
}

#[test]
fn unknown_demo_options_are_refused() {
    let output = Command::new(env!("CARGO_BIN_EXE_cycletune"))
        .args(["demo", "--fast"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("--fast"));
}
