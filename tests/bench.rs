//! `gullpath bench` end to end on the project's Scenario 3 (one query, two obstacles added
//! after the first plan): the tables and files it writes, the numbers it must get right,
//! determinism across reruns and across shards, and its bad-input errors.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn gullpath(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gullpath"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const PLANNERS: &str = "isoa,exact,astar@0.5,dstar-lite@0.5,rrt,bitstar";

fn bench(out: &Path, extra: &[&str]) -> String {
    let out_s = out.to_str().unwrap();
    let mut args = vec![
        "bench",
        "maps/scenario3.toml",
        "--runs",
        "2",
        "--planners",
        PLANNERS,
        "--prep-repeats",
        "1",
        "--max-samples",
        "3000",
        "--out",
        out_s,
    ];
    args.extend_from_slice(extra);
    let (code, stdout, err) = gullpath(&args);
    assert_eq!(code, 0, "bench failed: {err}");
    stdout
}

fn results(dir: &Path) -> Value {
    let text = std::fs::read(dir.join("results.json")).expect("results.json written");
    serde_json::from_slice(&text).expect("valid JSON")
}

/// (planner, phase, run) → length, for every run.
fn lengths(v: &Value) -> Vec<(String, String, u64, Option<f64>)> {
    v["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["planner"].as_str().unwrap().to_string(),
                r["phase"].as_str().unwrap().to_string(),
                r["run"].as_u64().unwrap(),
                r["length_m"].as_f64(),
            )
        })
        .collect()
}

fn row<'a>(v: &'a Value, planner: &str, phase: &str) -> &'a Value {
    v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["planner"] == planner && r["phase"] == phase)
        .unwrap_or_else(|| panic!("no row for {planner} {phase}"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gullpath-bench-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn bench_reports_every_phase_and_is_reproducible_across_reruns_and_shards() {
    let a = tmp("a");
    let stdout = bench(&a, &[]);
    for f in [
        "results.md",
        "results.csv",
        "results.json",
        "table1.md",
        "table1.csv",
        "table2.md",
        "table2.csv",
    ] {
        assert!(a.join(f).is_file(), "{f} missing");
    }
    assert!(stdout.contains("| isoa |") && stdout.contains("Per query:"));
    let md = std::fs::read_to_string(a.join("results.md")).unwrap();
    assert_eq!(md, stdout, "results.md is what was printed");
    let csv = std::fs::read_to_string(a.join("results.csv")).unwrap();
    let v = results(&a);
    assert_eq!(
        csv.lines().count(),
        v["rows"].as_array().unwrap().len() + 1,
        "one CSV line per row"
    );
    // 6 planners × 2 runs to plan and from scratch; 3 that replan (isoa, exact, D* Lite) × 2.
    assert_eq!(v["runs"].as_array().unwrap().len(), 6 * 2 * 2 + 3 * 2);

    // The method keeps clearance and, against the exact optimum's upper bound in the pixel
    // model, is never below it by more than the bracket's width (≤ 0.05 %). Before the
    // obstacles appear it is within 0.5 % of it; after, on the updated map, within 3 % (2.8 %
    // measured: the best class is not among the 4 whose midpoint routes are shortest).
    for (phase, bound) in [("plan", 0.5), ("scratch", 3.0)] {
        for planner in ["isoa", "exact"] {
            let r = row(&v, planner, phase);
            assert_eq!(r["success_rate"], 1.0, "{planner} {phase}: {r}");
            assert!(r["min_clearance_m"].as_f64().unwrap() >= 0.5);
            let gap = r["gap_mean_percent"].as_f64().unwrap();
            assert!(
                (-0.05..bound).contains(&gap),
                "{planner} {phase}: gap {gap}"
            );
        }
    }
    // The obstacle lies on the first route: the path after it is longer, whichever way it is
    // found, and the local update finds as short a path as planning from scratch (±1 %).
    let plan = row(&v, "exact", "plan")["length_mean_m"].as_f64().unwrap();
    let replan = row(&v, "exact", "replan")["length_mean_m"]
        .as_f64()
        .unwrap();
    let scratch = row(&v, "exact", "scratch")["length_mean_m"]
        .as_f64()
        .unwrap();
    assert!(
        replan > plan + 1.0 && scratch > plan + 1.0,
        "{plan} {replan} {scratch}"
    );
    assert!(
        (replan / scratch - 1.0).abs() < 0.01,
        "{replan} vs {scratch}"
    );
    assert_eq!(row(&v, "exact", "replan")["success_rate"], 1.0);
    // D* Lite's repair gives a certified path at 0.5 m cells.
    assert_eq!(row(&v, "dstar-lite@0.5", "replan")["success_rate"], 1.0);
    // Preparation and planning are timed apart.
    assert!(
        row(&v, "exact", "plan")["prepare_ms_median"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    assert_eq!(row(&v, "bitstar", "plan")["prepare_ms_median"], 0.0);

    // Same seeds, same lengths, bit for bit.
    let b = tmp("b");
    bench(&b, &[]);
    assert_eq!(lengths(&v), lengths(&results(&b)));

    // Two shards merged equal the single run.
    let (s0, s1, m) = (tmp("s0"), tmp("s1"), tmp("m"));
    bench(&s0, &["--shard", "0/2"]);
    bench(&s1, &["--shard", "1/2"]);
    let part = results(&s1);
    assert!(lengths(&part).len() < lengths(&v).len());
    let (code, _, err) = gullpath(&[
        "bench",
        "--merge",
        s0.to_str().unwrap(),
        s1.to_str().unwrap(),
        "--out",
        m.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let merged = results(&m);
    assert_eq!(lengths(&v), lengths(&merged));
    assert_eq!(
        v["rows"].as_array().unwrap().len(),
        merged["rows"].as_array().unwrap().len()
    );
    assert!(m.join("table1.md").is_file(), "tables travel with shard 0");
    // Merging a shard twice is refused.
    let (code, _, err) = gullpath(&[
        "bench",
        "--merge",
        s0.to_str().unwrap(),
        s0.to_str().unwrap(),
        "--out",
        m.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("given twice"), "{err}");
    for d in [a, b, s0, s1, m] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn bench_rejects_bad_input_with_one_line() {
    let out = tmp("bad");
    let out_s = out.to_str().unwrap();
    let not_json = out.join("x.json");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(&not_json, "{").unwrap();
    let cases: [(&[&str], &str); 8] = [
        (
            &[
                "bench",
                "maps/scenario3.toml",
                "--runs",
                "0",
                "--out",
                out_s,
            ],
            "--runs",
        ),
        (
            &[
                "bench",
                "maps/scenario3.toml",
                "--planners",
                "isoa,dijkstra",
                "--out",
                out_s,
            ],
            "dijkstra",
        ),
        (
            &[
                "bench",
                "maps/scenario3.toml",
                "--planners",
                "rrt@1",
                "--out",
                out_s,
            ],
            "@CELL",
        ),
        (
            &[
                "bench",
                "maps/scenario3.toml",
                "--shard",
                "2/2",
                "--out",
                out_s,
            ],
            "--shard",
        ),
        (
            &[
                "bench",
                "maps/scenario3.toml",
                "--threads",
                "0",
                "--out",
                out_s,
            ],
            "--threads",
        ),
        (&["bench", "maps/nope.toml", "--out", out_s], "nope.toml"),
        (
            &["bench", "maps/generated/map_s1.png", "--out", out_s],
            "no [[query]]",
        ),
        (
            &[
                "bench",
                "--merge",
                not_json.to_str().unwrap(),
                "--out",
                out_s,
            ],
            "x.json",
        ),
    ];
    for (args, mentions) in cases {
        let (code, _, err) = gullpath(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(mentions), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn compare_writes_one_recording_with_every_planner() {
    let dir = tmp("compare");
    std::fs::create_dir_all(&dir).unwrap();
    let rrd = dir.join("c.rrd");
    let (code, stdout, err) = gullpath(&[
        "compare",
        "maps/scenario1.toml",
        "--query",
        "2",
        "--planners",
        "isoa,exact,astar@0.5,rrt",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::metadata(&rrd).unwrap().len() > 10_000);
    for p in ["| isoa |", "| exact |", "| astar@0.5 |", "| rrt |"] {
        assert!(stdout.contains(p), "{p} missing from {stdout}");
    }
    // The method's answer is certified.
    let exact = stdout.lines().find(|l| l.starts_with("| exact |")).unwrap();
    assert!(exact.contains("| yes |"), "{exact}");
    for (args, mentions) in [
        (
            vec!["compare", "maps/scenario1.toml", "--planners", "x", "--rrd"],
            "--planners",
        ),
        (
            vec!["compare", "maps/scenario1.toml", "--query", "9", "--rrd"],
            "--query 9",
        ),
    ] {
        let mut args = args;
        args.push(rrd.to_str().unwrap());
        let (code, _, err) = gullpath(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains(mentions) && err.trim_end().lines().count() == 1,
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}
