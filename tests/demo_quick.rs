//! `cycletune demo --quick` through the library entry point: the acceptance items of the demo
//! (Table 8's ordering, the undeclared payload, the temperature limits) on its structured
//! result, and the CSV and SVG files it writes.

use cycletune::demo::{DemoOptions, DemoReport, Role, run_demo};
use cycletune::gateway::Progress;

/// Tolerance of the "complete algorithm within 1 % of the model-based optimum" item [-].
const OPTIMUM_TOLERANCE: f64 = 0.01;

fn quick_demo(dir: &std::path::Path) -> DemoReport {
    run_demo(&DemoOptions {
        quick: true,
        out_dir: dir.to_path_buf(),
        progress: Progress::Silent,
    })
    .expect("the quick demo runs")
}

/// Checks that `text` is well-formed XML as far as an SVG writer can get it wrong: every
/// element closed in order, attributes quoted, no stray `<` or `&`.
fn assert_well_formed(text: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = text;
    while let Some(start) = rest.find('<') {
        let between = &rest[..start];
        assert!(!between.contains('>'), "stray '>' in text {between:?}");
        for (i, _) in between.match_indices('&') {
            let entity = &between[i..];
            assert!(
                ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"]
                    .iter()
                    .any(|e| entity.starts_with(e)),
                "bare '&' in text {between:?}"
            );
        }
        let end = rest[start..].find('>').expect("tag is closed") + start;
        let tag = &rest[start + 1..end];
        assert!(!tag.contains('<'), "'<' inside a tag: {tag:?}");
        assert_eq!(
            tag.matches('"').count() % 2,
            0,
            "unbalanced quotes in {tag:?}"
        );
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.trim()),
                "mismatched </{name}>"
            );
        } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
            let name = tag.split_whitespace().next().expect("element name");
            stack.push(name.to_string());
        }
        rest = &rest[end + 1..];
    }
    assert!(rest.trim().is_empty(), "text after the root element");
    assert!(stack.is_empty(), "unclosed elements {stack:?}");
}

/// Number of (x, y) points of every `class="data"` polyline.
fn data_points(svg: &str) -> Vec<usize> {
    svg.lines()
        .filter(|l| l.contains(r#"class="data""#))
        .map(|l| {
            let points = l
                .split(r#"points=""#)
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            points
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    assert!(x.parse::<f64>().unwrap().is_finite());
                    assert!(y.parse::<f64>().unwrap().is_finite());
                })
                .count()
        })
        .collect()
}

#[test]
fn quick_demo_shows_the_acceptance_items_and_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let report = quick_demo(dir.path());
    let names: Vec<&str> = report.scenarios.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["simple-task", "pick-and-place"]);

    let simple = &report.scenarios[0];
    let bzb = simple.session(Role::OptimizedBangZeroBang).unwrap();
    let optimum = simple.session(Role::OptimalSpline).unwrap();
    let complete = simple.session(Role::CompleteAlgorithm).unwrap();
    assert!(bzb.cycle_time_s < bzb.nominal_cycle_time_s, "{bzb:?}");
    assert!(optimum.cycle_time_s < bzb.cycle_time_s);
    assert!(
        (complete.cycle_time_s / optimum.cycle_time_s - 1.0).abs() <= OPTIMUM_TOLERANCE,
        "complete {} s vs model-based optimum {} s",
        complete.cycle_time_s,
        optimum.cycle_time_s
    );
    // The pause is in every measured cycle, told to the model or not.
    assert!(complete.cycle_time_s > cycletune::demo::SIMPLE_TASK_PAUSE_S);
    // The same algorithm with convex motions reaches the same optimum.
    let convex = simple.session(Role::ConvexAlgorithm).unwrap();
    assert!(
        (convex.cycle_time_s / optimum.cycle_time_s - 1.0).abs() <= OPTIMUM_TOLERANCE,
        "convex {} s vs model-based optimum {} s",
        convex.cycle_time_s,
        optimum.cycle_time_s
    );

    let pick = &report.scenarios[1];
    let bare = pick.session(Role::OptimizedBangZeroBang).unwrap();
    let loaded = pick.session(Role::PayloadBangZeroBang).unwrap();
    assert!(bare.cycle_time_s < bare.nominal_cycle_time_s);
    assert!(
        loaded.cycle_time_s > bare.cycle_time_s,
        "with the payload {} s, without {} s",
        loaded.cycle_time_s,
        bare.cycle_time_s
    );

    for scenario in &report.scenarios {
        for session in &scenario.sessions {
            assert!(
                session.temperature_excess_k() <= 0.0,
                "{} / {:?} over its limit by {} K",
                scenario.name,
                session.role,
                session.temperature_excess_k()
            );
            // One CSV row per evaluation, numeric where a value is given.
            let csv = std::fs::read_to_string(&session.csv).unwrap();
            let mut lines = csv.lines();
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            assert_eq!(header[3], "cycle_time_s");
            let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
            assert_eq!(rows.len(), session.history.len());
            for (row, history) in rows.iter().zip(&session.history) {
                assert_eq!(row.len(), header.len());
                assert_eq!(row[0].parse::<usize>().unwrap(), history.evaluation);
                if let Some(t) = history.cycle_time_s {
                    assert_eq!(row[3].parse::<f64>().unwrap(), t);
                }
            }
        }
        let svg = std::fs::read_to_string(&scenario.svg).unwrap();
        assert!(svg.starts_with("<svg"));
        assert_well_formed(&svg);
        let points = data_points(&svg);
        // Two polylines per session (cycle time, temperature), each with its evaluations.
        assert_eq!(points.len(), 2 * scenario.sessions.len());
        assert!(points.iter().all(|n| *n >= 2), "{points:?}");
        assert_eq!(
            svg.matches(r#"class="limit""#).count(),
            scenario.sessions.len()
        );
        // Both panels label the evaluation axis from 0, with the same ticks.
        let ticks = svg.matches(r#"class="tick""#).count();
        assert!(ticks >= 4 && ticks % 2 == 0, "{ticks} ticks");
        assert!(svg.contains(r#"text-anchor="middle">0</text>"#));
    }
}

#[test]
fn the_well_formedness_check_rejects_broken_svg() {
    for broken in ["<svg><g></svg>", "<svg a=\"1></svg>", "<svg>a & b</svg>"] {
        assert!(std::panic::catch_unwind(|| assert_well_formed(broken)).is_err());
    }
}
