//! The command line on bad input: one line on stderr naming the problem, exit code 2, no panic;
//! and on good input: exit 0 with the JSON of design.md §5.

use std::path::{Path, PathBuf};
use std::process::Command;

fn gullpath(args: &[&str], dir: &Path) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gullpath"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn png(path: &Path, w: u32, h: u32, grey: u8) {
    image::GrayImage::from_pixel(w, h, image::Luma([grey]))
        .save(path)
        .unwrap();
}

fn assert_bad(args: &[&str], dir: &Path, mentions: &str) {
    let (code, _, err) = gullpath(args, dir);
    assert_eq!(code, 2, "{args:?}: exit {code}, stderr {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: stderr not one line: {err}"
    );
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(
        err.contains(mentions),
        "{args:?}: '{err}' does not mention '{mentions}'"
    );
}

#[test]
fn bad_files_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("text.png"), "not an image").unwrap();
    png(&d.join("one.png"), 1, 1, 0);
    png(&d.join("black.png"), 10, 10, 0);
    png(&d.join("white.png"), 10, 10, 255);
    std::fs::write(
        d.join("lost.yaml"),
        "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n",
    )
    .unwrap();
    std::fs::write(
        d.join("wide.map"),
        "type octile\nheight 2\nwidth 3\nmap\n...\n....\n",
    )
    .unwrap();
    std::fs::write(
        d.join("bad.toml"),
        "map = \"white.png\"\nrobot_radios = 1\n",
    )
    .unwrap();
    assert_bad(&["plan", "missing.png"], d, "missing.png");
    assert_bad(&["plan", "text.png"], d, "text.png");
    assert_bad(&["plan", "one.png"], d, "1×1");
    assert_bad(&["plan", "black.png"], d, "no free space");
    assert_bad(&["plan", "white.png"], d, "no obstacle");
    assert_bad(&["plan", "lost.yaml"], d, "gone.pgm");
    assert_bad(&["plan", "wide.map"], d, "width 3");
    assert_bad(&["plan", "bad.toml"], d, "robot_radios");
    assert_bad(
        &["approx", "missing.png", "--eps", "1..2"],
        d,
        "missing.png",
    );
}

#[test]
fn bad_parameters_are_one_line_errors() {
    let r = root();
    let map = "maps/generated/map_s1.png";
    assert_bad(&["plan", map, "--epsilon", "0"], &r, "epsilon");
    assert_bad(&["plan", map, "--epsilon", "-1"], &r, "epsilon");
    assert_bad(&["plan", map, "--epsilon", "nan"], &r, "epsilon");
    assert_bad(&["plan", map, "--epsilon", "big"], &r, "epsilon");
    assert_bad(&["plan", map, "--robot-radius", "-1"], &r, "robot-radius");
    assert_bad(
        &["plan", map, "--robot-radius", "0", "--epsilon", "auto"],
        &r,
        "epsilon",
    );
    assert_bad(&["plan", map, "--resolution", "0"], &r, "resolution");
    assert_bad(
        &["plan", map, "--start", "500,500", "--goal", "10,10"],
        &r,
        "outside",
    );
    // (15, 45) lies in the large obstacle at the top left of map_s1.
    assert_bad(
        &["plan", map, "--start", "15,45", "--goal", "60,10"],
        &r,
        "inside an obstacle",
    );
    assert_bad(
        &["plan", map, "--start", "1,x", "--goal", "60,10"],
        &r,
        "--start",
    );
    assert_bad(
        &["plan", "maps/generated/map_s1.toml", "--query", "9"],
        &r,
        "--query",
    );
    assert_bad(&["approx", map, "--eps", "2..1"], &r, "--eps");
    assert_bad(
        &["approx", map, "--eps", "1..2", "--obstacle", "99"],
        &r,
        "--obstacle",
    );
    assert_bad(&["plan", map, "--no-such-flag"], &r, "no-such-flag");
    assert_bad(
        &["plan", "maps/generated/map_s1.toml", "--corridors", "0"],
        &r,
        "--corridors",
    );
    assert_bad(
        &[
            "plan",
            "maps/generated/map_s1.toml",
            "--corridors",
            "100000",
        ],
        &r,
        "--corridors",
    );
    assert_bad(
        &["replan", "maps/generated/map_s1.toml"],
        &r,
        "obstacles to add",
    );
    let s1 = "maps/generated/map_s1.toml";
    for (flag, value) in [
        ("--optimizer", "simplex"),
        ("--population", "0"),
        ("--iterations", "0"),
        ("--iterations", "1e9"),
        ("--fc", "nan"),
        ("--spiral-v", "inf"),
        ("--inertia", "0.9"),
        ("--inertia", "0.9:x"),
        ("--inertia", "5:0.4"),
        ("--mutation-sigma", "0"),
        ("--mutation-sigma", "2"),
        ("--mutation-trials", "99999"),
        ("--block-share", "1.5"),
    ] {
        assert_bad(&["plan", s1, flag, value], &r, flag);
    }
    assert_bad(&["plan", s1, "--population=-3"], &r, "--population");
    for (flag, value) in [
        ("--max-curvature", "0"),
        ("--max-curvature", "-1"),
        ("--max-curvature", "nan"),
        ("--start-heading", "inf"),
        ("--goal-heading", "nan"),
        ("--goal-heading", "north"),
        ("--planner", "dijkstra"),
        ("--cell", "0"),
        ("--cell", "nan"),
        ("--cell", "1000"),
        ("--max-samples", "0"),
        ("--max-samples", "10000000"),
    ] {
        assert_bad(&["plan", s1, flag, value], &r, flag);
    }
    assert_bad(&["plan", s1, "--seed=-1"], &r, "--seed");
    assert_bad(
        &[
            "plan",
            s1,
            "--population",
            "100000",
            "--iterations",
            "1000000",
        ],
        &r,
        "evaluations",
    );
}

#[test]
fn plan_writes_a_certified_trajectory_with_headings() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("t.json");
    let (code, out, err) = gullpath(
        &[
            "plan",
            "maps/generated/map_s1.toml",
            "--query",
            "1",
            "--max-curvature",
            "1.5",
            "--start-heading",
            "0",
            "--goal-heading=-1.5708",
            "--json",
            json.to_str().unwrap(),
        ],
        &root(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("certified"), "{out}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let t = &v["trajectory"];
    assert_eq!(t["certified"], true);
    assert_eq!(t["max_curvature_limit"], 1.5);
    assert!(t["max_curvature"].as_f64().unwrap() <= 1.5);
    assert!(t["min_clearance_m"].as_f64().unwrap() >= 0.5);
    assert_eq!(t["start_heading"], 0.0);
    let pts = t["points"].as_array().unwrap();
    assert_eq!(pts.first(), Some(&v["start"]));
    assert_eq!(pts.last(), Some(&v["goal"]));
    let vis = v["reference"]["visibility_optimum_m"].as_f64().unwrap();
    assert!(t["length_m"].as_f64().unwrap() <= 1.05 * vis);
    for key in ["smooth", "certify"] {
        assert!(v["timing_ms"][key].as_f64().unwrap() >= 0.0, "{key}");
    }
    let stages: Vec<&str> = v["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(stages.last(), Some(&"certify"));
}

#[test]
fn every_baseline_plans_a_certified_path() {
    let dir = tempfile::tempdir().unwrap();
    for planner in [
        "astar",
        "bidir-astar",
        "dstar-lite",
        "bfs",
        "rrt",
        "bitstar",
    ] {
        let json = dir.path().join(format!("{planner}.json"));
        let rrd = dir.path().join(format!("{planner}.rrd"));
        let (code, out, err) = gullpath(
            &[
                "plan",
                "maps/generated/map_s3.toml",
                "--query",
                "1",
                "--planner",
                planner,
                "--json",
                json.to_str().unwrap(),
                "--rrd",
                rrd.to_str().unwrap(),
            ],
            &root(),
        );
        assert_eq!(code, 0, "{planner}: {err}");
        assert!(out.contains("certified"), "{planner}: {out}");
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
        assert_eq!(v["planner"], planner);
        assert_eq!(v["trajectory"]["certified"], true);
        assert_eq!(v["trajectory"]["smoothed"], false);
        assert!(v["trajectory"]["min_clearance_m"].as_f64().unwrap() >= 0.5);
        assert!(v["baseline"]["plan_ms"].as_f64().unwrap() >= 0.0);
        assert!(v["reference"]["visibility_optimum_m"].as_f64().is_some());
        assert!(std::fs::metadata(&rrd).unwrap().len() > 1000);
    }
}

#[test]
fn dstar_lite_replans_after_the_added_obstacle() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("d.json");
    let (code, out, err) = gullpath(
        &[
            "replan",
            "maps/generated/map_s2_added.toml",
            "--planner",
            "dstar-lite",
            "--json",
            json.to_str().unwrap(),
        ],
        &root(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("D* Lite repair"), "{out}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let r = &v["baseline"]["replan"];
    assert_eq!(r["added_obstacles"], 1);
    assert_eq!(r["certified"], true);
    assert!(r["blocked_cells"].as_u64().unwrap() > 0);
    assert!(r["length_m"].as_f64().unwrap() > v["baseline"]["length_m"].as_f64().unwrap());
    let (code, _, err) = gullpath(
        &[
            "replan",
            "maps/generated/map_s2_added.toml",
            "--planner",
            "rrt",
        ],
        &root(),
    );
    assert_eq!(code, 2, "{err}");
}

#[test]
fn movingai_check_matches_the_scen_optima() {
    let (code, out, err) = gullpath(
        &[
            "movingai",
            "maps/movingai/den312d.map",
            "maps/movingai/den312d.map.scen",
            "--limit",
            "30",
        ],
        &root(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("astar") && out.contains("dstar-lite"), "{out}");
    // A .scen whose optimum is wrong makes it exit 1.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("maps/movingai/den312d.map.scen")).unwrap();
    let mut lines: Vec<String> = text.lines().take(3).map(String::from).collect();
    let mut f: Vec<String> = lines[1].split('\t').map(String::from).collect();
    f[8] = "999.0".into();
    lines[1] = f.join("\t");
    let bad = dir.path().join("bad.scen");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let (code, _, err) = gullpath(
        &[
            "movingai",
            "maps/movingai/den312d.map",
            bad.to_str().unwrap(),
        ],
        &root(),
    );
    assert_eq!(code, 1, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let (code, _, err) = gullpath(
        &["movingai", "maps/movingai/den312d.map", "Cargo.toml"],
        &root(),
    );
    assert_eq!(code, 2, "{err}");
}

#[test]
fn every_optimizer_writes_the_optimized_path() {
    let dir = tempfile::tempdir().unwrap();
    let mut lengths = Vec::new();
    for optimizer in ["isoa", "soa", "exact"] {
        let json = dir.path().join(format!("{optimizer}.json"));
        let (code, out, err) = gullpath(
            &[
                "plan",
                "maps/generated/map_s2.toml",
                "--query",
                "4",
                "--optimizer",
                optimizer,
                "--seed",
                "3",
                "--json",
                json.to_str().unwrap(),
            ],
            &root(),
        );
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("optimize"), "{out}");
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
        let o = &v["optimized"];
        assert_eq!(o["optimizer"], optimizer);
        assert_eq!(v["seed"], 3);
        let pts = o["points"].as_array().unwrap();
        assert_eq!(pts.first(), Some(&v["start"]));
        assert_eq!(pts.last(), Some(&v["goal"]));
        let length = o["length_m"].as_f64().unwrap();
        let optimum = o["corridor_optimum_m"].as_f64().unwrap();
        let vis = v["reference"]["visibility_optimum_m"].as_f64().unwrap();
        assert!(length >= optimum - 1e-9 && length >= vis * (1.0 - 1e-9));
        let corridors = o["corridors"].as_array().unwrap();
        assert_eq!(corridors.len(), 4);
        // Each corridor ran, or was left out because its exact optimum could not win.
        let mut ran = 0;
        for c in corridors {
            match (c["length_m"].as_f64(), c["left_out_at_m"].as_f64()) {
                (Some(l), None) => {
                    assert!(l >= length);
                    ran += 1;
                }
                (None, Some(at)) => {
                    assert!(c["corridor_optimum_m"].as_f64().unwrap() >= at && at >= length);
                    assert_eq!(c["evaluations"], 0);
                }
                other => panic!("{other:?}"),
            }
        }
        assert!(ran >= 1);
        if optimizer == "exact" {
            assert_eq!(
                ran, 1,
                "the exact optimiser needs only the shortest optimum"
            );
        }
        let curve = o["best_per_iteration"].as_array().unwrap();
        if optimizer == "exact" {
            assert!(curve.is_empty());
            assert_eq!(length, optimum);
        } else {
            assert_eq!(curve.len(), 100);
            let last = curve.last().unwrap().as_f64().unwrap();
            assert!((last - length).abs() < 1e-9);
        }
        assert!(v["timing_ms"]["optimize"].as_f64().unwrap() >= 0.0);
        lengths.push(length);
    }
    // iSOA within 1 % of the exact answer, SOA well behind it.
    assert!(lengths[0] <= lengths[2] * 1.01, "{lengths:?}");
    assert!(lengths[1] > lengths[0], "{lengths:?}");
}

#[test]
fn plan_writes_the_design_json() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("out.json");
    let rrd = dir.path().join("out.rrd");
    let (code, out, err) = gullpath(
        &[
            "plan",
            "maps/generated/map_s2.toml",
            "--json",
            json.to_str().unwrap(),
            "--rrd",
            rrd.to_str().unwrap(),
        ],
        &root(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("contours"), "{out}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["status"], "ok");
    assert_eq!(v["map"]["width_m"], 110.0);
    assert_eq!(v["epsilon"], 1.0);
    assert_eq!(v["epsilon_auto"], true);
    let obstacles = v["obstacles"].as_array().unwrap();
    assert!(obstacles.len() >= 5);
    for o in obstacles {
        assert!(o["polygon"].as_array().unwrap().len() >= 3);
        assert!(o["dp_vertices"].as_u64().unwrap() >= 2);
        assert!(o["redundant_area_ratio"].as_f64().unwrap() > 0.0);
    }
    for key in ["load", "contours", "approx", "total"] {
        assert!(v["timing_ms"][key].as_f64().unwrap() >= 0.0, "{key}");
    }
    assert!(std::fs::metadata(&rrd).unwrap().len() > 10_000);
    // Without --json the report leaves the geometry out, yet the summary counts the same.
    let lines = v["maklink"]["lines"].as_array().unwrap().len();
    let cells = v["maklink"]["cells"].as_u64().unwrap();
    assert!(lines > 0);
    let (code, plain, err) = gullpath(&["plan", "maps/generated/map_s2.toml"], &root());
    assert_eq!(code, 0, "{err}");
    assert!(plain.contains(&format!(" {lines} lines")), "{plain}");
    assert!(plain.contains(&format!(" {cells} cells")), "{plain}");
    assert!(out.contains(&format!(" {lines} lines")), "{out}");
    // Nothing half-written is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".part"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn approx_sweep_writes_csv_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("s.csv");
    let json = dir.path().join("s.json");
    let (code, out, err) = gullpath(
        &[
            "approx",
            "maps/generated/map_s1.toml",
            "--eps",
            "0.5..1.5:0.5",
            "--obstacle",
            "0",
            "--csv",
            csv.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ],
        &root(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("stable mDP vertex count"), "{out}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 3 * 2);
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["rows"].as_array().unwrap().len(), 3);
    assert_eq!(v["obstacle"], 0);
}

#[test]
fn default_run_works_from_any_directory() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = gullpath(&[], dir.path());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("recordings/default.rrd"), "{out}");
    assert!(dir.path().join("recordings/default.rrd").exists());
}

#[test]
fn replan_updates_the_model_locally_and_avoids_the_new_obstacle() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("r.json");
    let (code, out, err) = gullpath(
        &[
            "replan",
            "maps/generated/map_s2_added.toml",
            "--json",
            json.to_str().unwrap(),
        ],
        &root(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("local update"), "{out}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let r = &v["replan"];
    assert_eq!(r["status"], "ok");
    let cancelled = r["update"]["cancelled_cells"].as_u64().unwrap();
    assert!(cancelled > 0 && cancelled < v["maklink"]["cells"].as_u64().unwrap() / 4);
    // The new route keeps R = 0.5 m from the added 3 × 3.5 m box at (47, 35).
    let pts: Vec<(f64, f64)> = r["route"]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    for w in pts.windows(2) {
        for s in 0..=100 {
            let t = s as f64 / 100.0;
            let (x, y) = (
                w[0].0 + (w[1].0 - w[0].0) * t,
                w[0].1 + (w[1].1 - w[0].1) * t,
            );
            let dx = (47.0 - x).max(x - 50.0).max(0.0);
            let dy = (35.0 - y).max(y - 38.5).max(0.0);
            assert!(
                (dx * dx + dy * dy).sqrt() >= 0.5,
                "route point ({x}, {y}) too close"
            );
        }
    }
    // The first route went through the box; the new one is longer.
    assert!(r["route"]["length_m"].as_f64().unwrap() > v["route"]["length_m"].as_f64().unwrap());
}

#[test]
fn disconnected_start_and_goal_is_no_path_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    // 8 × 4 m at 0.1 m/px with a full-height wall in the middle.
    let mut img = image::GrayImage::from_pixel(80, 40, image::Luma([255]));
    for y in 0..40 {
        for x in 38..42 {
            img.put_pixel(x, y, image::Luma([0]));
        }
    }
    let map = dir.path().join("split.png");
    img.save(&map).unwrap();
    let json = dir.path().join("out.json");
    let (code, _, err) = gullpath(
        &[
            "plan",
            map.to_str().unwrap(),
            "--robot-radius",
            "0.3",
            "--start",
            "1,2",
            "--goal",
            "7,2",
            "--json",
            json.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("no path"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1);
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["status"], "no_path");
    assert!(v.get("route").is_none());
}

#[test]
fn compare_takes_method_configurations() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("compare.rrd");
    let (code, out, err) = gullpath(
        &[
            "compare",
            "maps/scenario3.toml",
            "--planners",
            "isoa,isoa@0.2,exact,astar",
            "--rrd",
            rrd.to_str().unwrap(),
        ],
        &root(),
    );
    assert_eq!(code, 0, "{err}");
    for name in ["| isoa |", "| isoa@0.2 |", "| exact |", "| astar |"] {
        assert!(out.contains(name), "{name} not in\n{out}");
    }
    assert!(std::fs::metadata(&rrd).unwrap().len() > 10_000);
}
