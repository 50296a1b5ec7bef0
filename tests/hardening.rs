//! Issue 15 on the command line: one regression test per numbered defect of the issue
//! (`caseNN_…`), each on temporary copies of files from `maps/`, running the built binary.
//! Every run must end (a timeout fails the test), never panic, and exit 0, 1 or 2.

use std::io::Read;
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// What one run of the binary did.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
    secs: f64,
}

/// The binary with `args` in `dir`.
fn command(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gullpath"));
    c.args(args).current_dir(dir);
    c
}

/// Waits for `child` at most `secs` (then kills it and fails), collecting its output.
fn finish(mut child: Child, secs: u64, what: &str) -> Run {
    let t = Instant::now();
    let mut out = child.stdout.take();
    let mut err = child.stderr.take();
    let readers = std::thread::spawn(move || {
        let mut o = String::new();
        let mut e = String::new();
        if let Some(s) = out.as_mut() {
            let _ = s.read_to_string(&mut o);
        }
        if let Some(s) = err.as_mut() {
            let _ = s.read_to_string(&mut e);
        }
        (o, e)
    });
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if t.elapsed() > Duration::from_secs(secs) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what}: still running after {secs} s");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let (stdout, stderr) = readers.join().unwrap();
    let run = Run {
        code: status.code().unwrap_or(-1),
        stdout,
        stderr,
        secs: t.elapsed().as_secs_f64(),
    };
    assert!(
        !run.stderr.contains("panicked"),
        "{what}: panicked: {}",
        run.stderr
    );
    run
}

/// [`finish`], and the exit code must be 0, 1 or 2.
fn finish_checked(child: Child, secs: u64, what: &str) -> Run {
    let run = finish(child, secs, what);
    assert!(
        (0..=2).contains(&run.code),
        "{what}: exit {} ({})",
        run.code,
        run.stderr
    );
    run
}

/// Runs the binary with `args` in `dir` (60 s at most).
fn run(dir: &Path, args: &[&str]) -> Run {
    let child = command(dir, args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    finish_checked(child, 60, &format!("{args:?}"))
}

/// Runs and expects exit 2 with a one-line message mentioning every one of `mentions`.
fn refused(dir: &Path, args: &[&str], mentions: &[&str]) -> Run {
    let r = run(dir, args);
    assert_eq!(r.code, 2, "{args:?}: exit {}: {}", r.code, r.stderr);
    assert_eq!(
        r.stderr.trim_end().lines().count(),
        1,
        "{args:?}: {}",
        r.stderr
    );
    for m in mentions {
        assert!(r.stderr.contains(m), "{args:?}: {:?} lacks {m:?}", r.stderr);
    }
    r
}

mod common;
use common::{copies, maps};

fn s1() -> tempfile::TempDir {
    copies(&["generated/map_s1.toml", "generated/map_s1.png"])
}

/// The names in `dir` (sorted), hidden ones included.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| o.stdout.trim_ascii() == b"0")
}

fn mknod(path: &Path, major: u32, minor: u32) -> bool {
    Command::new("mknod")
        .arg(path)
        .args(["c", &major.to_string(), &minor.to_string()])
        .status()
        .is_ok_and(|s| s.success())
}

fn is_char_device(p: &Path) -> bool {
    std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_char_device())
}

/// A query on map_s1 that every planner answers quickly.
const START: &str = "5.05,3.05";
const GOAL: &str = "30.05,3.05";

#[test]
fn case01_output_cannot_overwrite_input() {
    let dir = s1();
    let d = dir.path();
    std::fs::copy(d.join("map_s1.png"), d.join("victim.png")).unwrap();
    let before: Vec<(String, Vec<u8>)> = names(d)
        .into_iter()
        .map(|n| (n.clone(), std::fs::read(d.join(&n)).unwrap()))
        .collect();
    let q = ["--start", START, "--goal", GOAL];
    for (args, mention) in [
        (
            vec!["plan", "victim.png", "--json", "victim.png"],
            "--json victim.png is the input",
        ),
        (
            vec!["plan", "victim.png", "--rrd", "victim.png"],
            "--rrd victim.png",
        ),
        (
            vec!["plan", "victim.png", "--figure", "victim.png"],
            "--figure victim.png",
        ),
        (
            vec!["plan", "map_s1.toml", "--json", "map_s1.toml"],
            "is the input",
        ),
        // The scenario's map is an input too, also under another name.
        (
            vec!["plan", "map_s1.toml", "--rrd", "./sub/../map_s1.png"],
            "is the input",
        ),
        (
            vec![
                "approx",
                "victim.png",
                "--eps",
                "1..2:1",
                "--csv",
                "victim.png",
            ],
            "--csv",
        ),
        (
            vec!["compare", "map_s1.toml", "--rrd", "map_s1.toml"],
            "--rrd map_s1.toml",
        ),
        (
            vec!["render", "map_s1.toml", "--out", "map_s1.png"],
            "--out map_s1.png",
        ),
        (
            vec!["bench", "map_s1.toml", "--out", "map_s1.toml"],
            "--out map_s1.toml",
        ),
        (
            vec!["plan", "map_s1.toml", "--json", "x.json", "--rrd", "x.json"],
            "are the same file",
        ),
    ] {
        let mut args = args;
        if args[0] == "plan" && args[1] == "victim.png" {
            args.extend(q);
        }
        refused(d, &args, &[mention, "nothing was written"]);
    }
    let after: Vec<(String, Vec<u8>)> = names(d)
        .into_iter()
        .map(|n| (n.clone(), std::fs::read(d.join(&n)).unwrap()))
        .collect();
    assert!(
        before == after,
        "a file changed or appeared: {:?}",
        names(d)
    );
    // A symbolic link to an input is the input.
    std::os::unix::fs::symlink("map_s1.png", d.join("link.json")).unwrap();
    refused(
        d,
        &["plan", "map_s1.toml", "--json", "link.json"],
        &["is the input"],
    );
    assert_eq!(
        std::fs::read(d.join("map_s1.png")).unwrap(),
        std::fs::read(maps().join("generated/map_s1.png")).unwrap()
    );
}

#[test]
fn case02_device_outputs_stay_devices() {
    let dir = s1();
    let d = dir.path();
    let q = ["--start", START, "--goal", GOAL];
    let mut args = vec![
        "plan",
        "map_s1.toml",
        "--json",
        "/dev/null",
        "--rrd",
        "/dev/null",
    ];
    args.extend(q);
    let r = run(d, &args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(is_char_device(Path::new("/dev/null")));
    for flag in ["--json", "--rrd"] {
        let mut args = vec!["plan", "map_s1.toml", flag, "/dev/full"];
        args.extend(q);
        let r = run(d, &args);
        assert_eq!(r.code, 1, "{flag} /dev/full: {}", r.stderr);
        assert!(r.stderr.contains("No space left"), "{}", r.stderr);
        assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
        assert!(is_char_device(Path::new("/dev/full")));
    }
    assert_eq!(
        names(d),
        ["map_s1.png", "map_s1.toml"],
        "no temporaries left"
    );
    // Device nodes of our own (root only): written in place, still devices afterwards.
    if !is_root() {
        eprintln!("case02: skipped the mknod part (needs root)");
        return;
    }
    let (null, full) = (d.join("null"), d.join("full"));
    if !(mknod(&null, 1, 3) && mknod(&full, 1, 7)) {
        eprintln!("case02: skipped the mknod part (mknod failed: no CAP_MKNOD?)");
        return;
    }
    let mut args = vec!["plan", "map_s1.toml", "--json", "null", "--rrd", "null"];
    args.extend(q);
    let r = run(d, &args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut args = vec!["plan", "map_s1.toml", "--json", "full"];
    args.extend(q);
    let r = run(d, &args);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(is_char_device(&null) && is_char_device(&full));
    assert_eq!(names(d), ["full", "map_s1.png", "map_s1.toml", "null"]);
}

#[test]
fn case03_read_only_outputs_are_refused() {
    let dir = s1();
    let d = dir.path();
    for name in ["ro.json", "ro.rrd", "ro.svg", "ro.csv"] {
        std::fs::write(d.join(name), b"keep").unwrap();
        std::fs::set_permissions(d.join(name), std::fs::Permissions::from_mode(0o444)).unwrap();
    }
    let q = ["--start", START, "--goal", GOAL];
    for (flag, file) in [
        ("--json", "ro.json"),
        ("--rrd", "ro.rrd"),
        ("--figure", "ro.svg"),
    ] {
        let mut args = vec!["plan", "map_s1.toml", flag, file];
        args.extend(q);
        refused(d, &args, &[flag, "read-only (mode 0444)"]);
    }
    refused(
        d,
        &[
            "approx",
            "map_s1.toml",
            "--eps",
            "1..2:1",
            "--csv",
            "ro.csv",
        ],
        &["--csv ro.csv is read-only"],
    );
    for name in ["ro.json", "ro.rrd", "ro.svg", "ro.csv"] {
        let p = d.join(name);
        assert_eq!(std::fs::read(&p).unwrap(), b"keep");
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o444, "{name}");
    }
}

/// Runs `args` with stdout a pipe whose reader is gone (or reads one line first).
fn closed_stdout(dir: &Path, args: &[&str], read_first_line: bool) -> Run {
    let mut child = command(dir, args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = child.stdout.take().unwrap();
    if read_first_line {
        let mut byte = [0u8; 1];
        while stdout.read(&mut byte).is_ok_and(|n| n == 1) && byte[0] != b'\n' {}
    }
    drop(stdout);
    finish_checked(child, 60, &format!("{args:?} with a closed stdout"))
}

#[test]
fn case04_broken_pipes_and_full_stdout_end_cleanly() {
    let dir = s1();
    let d = dir.path();
    let q = ["--start", START, "--goal", GOAL];
    // `plan … | head -1`, `plan … | true`, `gullpath | true`: exit 0 quietly.
    let mut plan = vec!["plan", "map_s1.toml"];
    plan.extend(q);
    for first_line in [true, false] {
        let r = closed_stdout(d, &plan, first_line);
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert_eq!(r.stderr, "");
    }
    let r = closed_stdout(d, &[], false);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(d.join("recordings/default.rrd").is_file());
    let m = maps().join("movingai");
    let (map, scen) = (m.join("den312d.map"), m.join("den312d.map.scen"));
    let movingai = [
        "movingai",
        map.to_str().unwrap(),
        scen.to_str().unwrap(),
        "--limit",
        "20",
    ];
    assert_eq!(closed_stdout(d, &movingai, false).code, 0);
    // `bench … | true`: the files are written before stdout.
    let bench = [
        "bench",
        "map_s1.toml",
        "--runs",
        "1",
        "--planners",
        "astar",
        "--prep-repeats",
        "1",
        "--table-eps",
        "1..2:1",
        "--out",
        "b",
    ];
    let r = closed_stdout(d, &bench, false);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for f in [
        "results.md",
        "results.csv",
        "results.json",
        "table1.md",
        "planners_map_s1.png",
    ] {
        assert!(
            d.join("b").join(f).is_file(),
            "{f} missing: {:?}",
            names(&d.join("b"))
        );
    }
    // `> /dev/full`: one line on stderr, exit 1.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let child = command(d, &plan)
        .stdout(full)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let r = finish_checked(child, 60, "plan > /dev/full");
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert_eq!(
        r.stderr.trim_end(),
        "error: cannot write to stdout: No space left on device (os error 28)"
    );
}

#[test]
fn case05_no_hang_no_unbounded_read() {
    let dir = copies(&[
        "ros/tb3_sandbox.yaml",
        "ros/tb3_sandbox.pgm",
        "generated/map_s1.png",
        "generated/map_s1.toml",
    ]);
    let d = dir.path();
    // Deeply nested YAML and TOML: refused before parsing.
    let deep = "[".repeat(150_000);
    std::fs::write(
        d.join("deep.yaml"),
        format!("image: x.pgm\nresolution: 0.1\norigin: {deep}\n"),
    )
    .unwrap();
    std::fs::write(
        d.join("deep.toml"),
        format!("map = \"map_s1.png\"\nx = {deep}\n"),
    )
    .unwrap();
    for f in ["deep.yaml", "deep.toml"] {
        let r = refused(d, &["plan", f], &[f, "nested more than 64 levels"]);
        assert!(r.secs < 5.0, "{f}: {} s", r.secs);
    }
    // A FIFO as the map: refused from its metadata, never opened for a blocking read.
    let fifo = d.join("fifo.png");
    if Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        let r = refused(d, &["plan", "fifo.png"], &["fifo.png is a FIFO"]);
        assert!(r.secs < 5.0);
    }
    // `image: /dev/zero` (or a link to /dev/urandom) is not read.
    let yaml = std::fs::read_to_string(d.join("tb3_sandbox.yaml")).unwrap();
    std::os::unix::fs::symlink("/dev/urandom", d.join("random.pgm")).unwrap();
    for image in ["/dev/zero", "random.pgm"] {
        std::fs::write(d.join("dev.yaml"), yaml.replace("tb3_sandbox.pgm", image)).unwrap();
        refused(d, &["plan", "dev.yaml"], &[image, "is a character device"]);
    }
    // A small PNG claiming 20000 × 20000 pixels: refused from its header, naming the cap.
    let mut png = std::fs::read(d.join("map_s1.png")).unwrap();
    png[16..20].copy_from_slice(&20_000u32.to_be_bytes());
    png[20..24].copy_from_slice(&20_000u32.to_be_bytes());
    let crc = crc32(&png[12..29]);
    png[29..33].copy_from_slice(&crc.to_be_bytes());
    std::fs::write(d.join("huge.png"), &png).unwrap();
    let r = refused(
        d,
        &["plan", "huge.png"],
        &["huge.png", "20000×20000", "100000000", "--max-pixels"],
    );
    assert!(r.secs < 5.0, "{} s", r.secs);
    // The cap is a flag: 1100 × 700 = 770,000 pixels pass at 770,000, not at 769,999.
    let q = ["--start", START, "--goal", GOAL, "--planner", "astar"];
    let mut args = vec!["plan", "map_s1.png", "--max-pixels", "770000"];
    args.extend(q);
    assert_eq!(run(d, &args).code, 0);
    refused(
        d,
        &["plan", "map_s1.png", "--max-pixels", "769999"],
        &["more than the 769999"],
    );
}

/// CRC-32 (IEEE) for patching a PNG chunk.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

const PLANNERS: [&str; 7] = [
    "maklink",
    "astar",
    "bidir-astar",
    "dstar-lite",
    "bfs",
    "rrt",
    "bitstar",
];

#[test]
fn case06_start_equal_to_goal_is_a_zero_length_path() {
    let dir = s1();
    let d = dir.path();
    for goal in [START, "5.0500001,3.05"] {
        for planner in PLANNERS {
            let args = [
                "plan",
                "map_s1.toml",
                "--start",
                START,
                "--goal",
                goal,
                "--planner",
                planner,
                "--json",
                "out.json",
            ];
            let r = run(d, &args);
            assert_eq!(r.code, 0, "{planner} {goal}: {}", r.stderr);
            for bad in ["NaN", "-0.000", "inf %"] {
                assert!(
                    !r.stdout.contains(bad),
                    "{planner} {goal}: {bad} in\n{}",
                    r.stdout
                );
            }
            assert!(r.stdout.contains("over 1 samples") && r.stdout.contains("certified"));
            let json: serde_json::Value =
                serde_json::from_slice(&std::fs::read(d.join("out.json")).unwrap()).unwrap();
            let t = &json["trajectory"];
            assert_eq!(t["length_m"], 0.0, "{planner}");
            assert_eq!(t["certified"], true, "{planner}");
            assert_eq!(t["points"].as_array().unwrap().len(), 1, "{planner}");
            // The one point's own clearance certifies it (3.05 m to the bottom wall).
            assert_eq!(t["certificate"]["samples"], 1);
            let c = t["certificate"]["min_clearance_m"].as_f64().unwrap();
            assert!((c - 3.05).abs() < 1e-9, "{planner}: {c}");
        }
    }
}

#[test]
fn case07_bitstar_with_start_and_goal_on_one_axis() {
    let dir = s1();
    for (start, goal) in [("5.05,3.05", "30.05,3.05"), ("3.05,10.05", "3.05,30.05")] {
        let args = [
            "plan",
            "map_s1.toml",
            "--start",
            start,
            "--goal",
            goal,
            "--planner",
            "bitstar",
        ];
        let r = run(dir.path(), &args);
        assert_eq!(r.code, 0, "{start} → {goal}: {}", r.stderr);
        assert!(r.stdout.contains("certified"), "{}", r.stdout);
    }
}

#[test]
fn case08_movingai_scen_rows_must_fit_the_map() {
    let dir = copies(&["movingai/den312d.map", "movingai/den312d.map.scen"]);
    let d = dir.path();
    let text = std::fs::read_to_string(d.join("den312d.map.scen")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Rewrites field `k` of line 4 (the third row).
    let with = |k: usize, value: &str| {
        let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        let mut f: Vec<&str> = lines[3].split('\t').collect();
        f[k] = value;
        out[3] = f.join("\t");
        out.join("\n")
    };
    for (k, value, mention) in [
        (5, "81", "start (10, 81) is outside the 65×81 map"),
        (6, "65", "goal (65, "),
        (8, "nan", "optimal length NaN"),
        (
            3,
            "82",
            "the line is for a 65×82 map, the map file is 65×81",
        ),
    ] {
        std::fs::write(d.join("bad.scen"), with(k, value)).unwrap();
        let r = refused(
            d,
            &["movingai", "den312d.map", "bad.scen"],
            &["line 4", mention],
        );
        assert!(r.secs < 5.0);
    }
    // Another map's .scen.
    std::fs::copy(
        maps().join("movingai/Berlin_0_256.map.scen"),
        d.join("berlin.scen"),
    )
    .unwrap();
    refused(
        d,
        &["movingai", "den312d.map", "berlin.scen"],
        &["line 2", "256×256"],
    );
    // Optima printed with 3 decimals (truncated, as some generators do) still match.
    let mut worst = 0.0f64;
    let three: Vec<String> = lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 || l.trim().is_empty() {
                return l.to_string();
            }
            let mut f: Vec<String> = l.split('\t').map(String::from).collect();
            let v: f64 = f[8].parse().unwrap();
            let t = (v * 1000.0).floor() / 1000.0;
            worst = worst.max(v - t);
            f[8] = format!("{t:.3}");
            f.join("\t")
        })
        .collect();
    assert!(
        worst > 5e-4,
        "some optimum loses more than half a digit: {worst}"
    );
    std::fs::write(d.join("three.scen"), three.join("\n")).unwrap();
    let r = run(d, &["movingai", "den312d.map", "three.scen"]);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
}

#[test]
fn case09_scenario_points_have_exactly_two_numbers() {
    let dir = s1();
    let d = dir.path();
    let text = std::fs::read_to_string(d.join("map_s1.toml")).unwrap();
    let bad = text.replacen("start = [53.55, 58.55]", "start = [0.5, 0.5, 99.0]", 1);
    std::fs::write(d.join("three.toml"), bad).unwrap();
    refused(
        d,
        &["plan", "three.toml"],
        &[
            "three.toml",
            "query 2 start must be [x, y], got 3 values [0.5, 0.5, 99]",
        ],
    );
}

#[test]
fn case10_negative_and_extreme_numbers_get_our_messages() {
    let dir = copies(&[
        "generated/map_s1.toml",
        "generated/map_s1.png",
        "ros/tb3_sandbox.yaml",
        "ros/tb3_sandbox.pgm",
        "movingai/den312d.map",
        "movingai/den312d.map.scen",
    ]);
    let d = dir.path();
    let r = refused(
        d,
        &["plan", "map_s1.png", "--resolution", "-1"],
        &["--resolution must be a positive number of metres per pixel, got -1"],
    );
    assert!(!r.stderr.contains("unexpected argument"));
    for (args, mention) in [
        (vec!["plan", "map_s1.toml", "--query", "-1"], "--query"),
        (
            vec!["plan", "map_s1.toml", "--robot-radius", "-1"],
            "--robot-radius must be",
        ),
        (vec!["bench", "map_s1.toml", "--shard", "-1/2"], "--shard"),
        (
            vec![
                "movingai",
                "den312d.map",
                "den312d.map.scen",
                "--limit",
                "-1",
            ],
            "--limit",
        ),
    ] {
        let r = refused(d, &args, &[mention]);
        assert!(
            !r.stderr.contains("unexpected argument '-1"),
            "{args:?}: {}",
            r.stderr
        );
    }
    // Extreme values: short numbers, and the message names the flag or field.
    let r = refused(
        d,
        &["plan", "map_s1.png", "--resolution", "1e-300"],
        &["--resolution", "1e-300"],
    );
    assert!(r.stderr.len() < 200, "{} characters", r.stderr.len());
    refused(
        d,
        &["plan", "map_s1.png", "--resolution", "1e300"],
        &["--resolution", "1e300"],
    );
    let yaml = std::fs::read_to_string(d.join("tb3_sandbox.yaml")).unwrap();
    std::fs::write(
        d.join("far.yaml"),
        yaml.replace("[-10.000000, -10.000000", "[1e308, -10.000000"),
    )
    .unwrap();
    let r = refused(d, &["plan", "far.yaml"], &["far.yaml", "origin", "1e308"]);
    assert!(r.stderr.len() < 300);
    std::fs::write(
        d.join("empty.yaml"),
        yaml.replace("image: tb3_sandbox.pgm", "image: \"\""),
    )
    .unwrap();
    refused(
        d,
        &["plan", "empty.yaml"],
        &["empty.yaml", "'image' is empty"],
    );
    // A tab and a byte-order mark in a .map are shown as what they are.
    let map = std::fs::read_to_string(d.join("den312d.map")).unwrap();
    let mut rows: Vec<String> = map.lines().map(String::from).collect();
    rows[10] = rows[10].replacen('T', "\t", 1);
    std::fs::write(d.join("tab.map"), rows.join("\n")).unwrap();
    refused(d, &["plan", "tab.map"], &["tab.map:11", "character tab"]);
    std::fs::write(d.join("bom.map"), format!("\u{feff}{map}")).unwrap();
    refused(
        d,
        &["plan", "bom.map"],
        &["bom.map:1", "U+FEFF (byte-order mark)"],
    );
}

#[test]
fn case11_replan_validates_added_obstacles_alike_for_every_planner() {
    let dir = s1();
    let d = dir.path();
    let q = ["--start", START, "--goal", GOAL];
    for planner in ["maklink", "dstar-lite"] {
        for (polygon, mention) in [
            ("60,40;64,44;64,40;60,44", "is not a simple polygon"),
            ("60,40;64,40;60,40", "is not a simple polygon"),
            ("4,2;6,2;6,4;4,4", "covers the start"),
            ("29,2;31,2;31,4;29,4", "covers the goal"),
        ] {
            let mut args = vec![
                "replan",
                "map_s1.toml",
                "--planner",
                planner,
                "--add-obstacle",
                polygon,
            ];
            args.extend(q);
            refused(d, &args, &["--add-obstacle 0", mention]);
        }
        let mut args = vec![
            "replan",
            "map_s1.toml",
            "--planner",
            planner,
            "--add-obstacle",
            "60,40;64,40;64,44;60,44",
        ];
        args.extend(q);
        let r = run(d, &args);
        assert_eq!(r.code, 0, "{planner}: {}", r.stderr);
    }
}

/// Polls `dir` until a name starting with `prefix` and ending in `.part` appears.
fn wait_for_temporary(dir: &Path, prefix: &str, child: &mut Child) -> Option<PathBuf> {
    let t = Instant::now();
    while t.elapsed() < Duration::from_secs(60) {
        if let Some(n) = names(dir)
            .into_iter()
            .find(|n| n.starts_with(prefix) && n.ends_with(".part"))
        {
            return Some(dir.join(n));
        }
        if child.try_wait().unwrap().is_some() {
            return None;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    None
}

fn interrupt(child: &Child) {
    let ok = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

#[test]
fn case12_sigint_leaves_no_temporary_and_no_mixed_results() {
    let dir = s1();
    let d = dir.path();
    // A recording being written: a long ε sweep recorded step by step.
    let mut child = command(
        d,
        &[
            "approx",
            "map_s1.toml",
            "--eps",
            "0.1..3:0.0005",
            "--rrd",
            "sweep.rrd",
        ],
    )
    .stdout(Stdio::null())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    let temp =
        wait_for_temporary(d, ".gullpath-", &mut child).expect("the recording's temporary file");
    interrupt(&child);
    let r = finish(child, 30, "approx after SIGINT");
    assert_eq!(r.code, 130, "{}", r.stderr);
    assert!(!temp.exists(), "{temp:?} left behind");
    assert_eq!(
        names(d),
        ["map_s1.png", "map_s1.toml"],
        "no .part file, no recording"
    );
    // A bench interrupted: the previous run's folder is untouched, nothing of the new one.
    let bench = |runs: &str| {
        command(
            d,
            &[
                "bench",
                "map_s1.toml",
                "--runs",
                runs,
                "--planners",
                "isoa",
                "--prep-repeats",
                "1",
                "--table-eps",
                "1..2:1",
                "--out",
                "results",
                "--seed",
                runs,
            ],
        )
    };
    let r = finish_checked(
        bench("1")
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
        60,
        "bench",
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let snapshot = |dir: &Path| -> Vec<(String, Vec<u8>)> {
        names(dir)
            .into_iter()
            .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
            .collect()
    };
    let before = snapshot(&d.join("results"));
    assert!(
        before
            .iter()
            .any(|(n, _)| n == gullpath::output::MANIFEST_NAME)
    );
    let mut child = bench("2000")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let temp = wait_for_temporary(d, ".results.gullpath-", &mut child)
        .expect("the bench's temporary folder");
    std::thread::sleep(Duration::from_millis(300));
    interrupt(&child);
    let r = finish(child, 30, "bench after SIGINT");
    assert_eq!(r.code, 130, "{}", r.stderr);
    assert!(!temp.exists(), "{temp:?} left behind");
    assert_eq!(
        snapshot(&d.join("results")),
        before,
        "the old results changed"
    );
    assert_eq!(names(d), ["map_s1.png", "map_s1.toml", "results"]);
}
