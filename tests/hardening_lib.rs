//! Issue 15 below the command line: the loaders refuse FIFOs, devices, oversized and deeply
//! nested inputs with clear messages; outputs never replace inputs, device nodes or read-only
//! files and leave no temporary behind on SIGINT/SIGTERM; and every loader returns a `Result`
//! (never panics) on random and mutated bytes, every planner on random queries (proptest;
//! GULLPATH_FUZZ_CASES sets the cases per property, 256 by default).

use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use gullpath::baselines::movingai_check::{load_scen, parse_scen, validate};
use gullpath::map::{
    InputLimits, LoadOptions, MapError, Scenario, UnknownCells, image_map_from_bytes_with,
    input_files, load_map, movingai_map_from_bytes, ros_map_from_yaml,
};
use gullpath::output::{OutputError, OutputSet, live_temporaries};
use proptest::prelude::*;

mod common;
use common::{copies, maps};

/// Runs `f` on a thread and fails (instead of hanging) if it takes more than `secs`.
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(secs))
        .expect("finished in time (did it block?)")
}

fn mkfifo(p: &Path) -> bool {
    std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .is_ok_and(|s| s.success())
}

fn is_root() -> bool {
    std::process::Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| o.stdout.trim_ascii() == b"0")
}

#[test]
fn a_fifo_as_map_or_scenario_is_an_error_not_a_hang() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["m.png", "m.map", "m.yaml", "s.toml", "m.scen"] {
        let fifo = dir.path().join(name);
        if !mkfifo(&fifo) {
            eprintln!("skipped: no mkfifo");
            return;
        }
        let e = within(10, move || {
            if name.ends_with(".toml") {
                Scenario::load(&fifo).unwrap_err().to_string()
            } else if name.ends_with(".scen") {
                load_scen(&fifo, 1 << 20, 8, 8).unwrap_err().to_string()
            } else {
                load_map(&fifo, &LoadOptions::default())
                    .unwrap_err()
                    .to_string()
            }
        });
        assert!(
            e.contains("is a FIFO (named pipe), not a regular file"),
            "{e}"
        );
        assert!(e.contains(name), "{e}");
    }
}

#[test]
fn ros_images_that_are_devices_or_empty_are_named() {
    let dir = copies(&["ros/tb3_sandbox.yaml", "ros/tb3_sandbox.pgm"]);
    let yaml = dir.path().join("tb3_sandbox.yaml");
    let original = std::fs::read_to_string(&yaml).unwrap();
    load_map(&yaml, &LoadOptions::default()).unwrap();
    std::os::unix::fs::symlink("/dev/urandom", dir.path().join("random.pgm")).unwrap();
    for (image, expected) in [
        ("/dev/zero", "/dev/zero is a character device"),
        ("random.pgm", "random.pgm is a character device"),
        ("\"\"", "tb3_sandbox.yaml: the field 'image' is empty"),
        (".", "is a directory"),
    ] {
        let text = original.replace("image: tb3_sandbox.pgm", &format!("image: {image}"));
        std::fs::write(&yaml, text).unwrap();
        let y = yaml.clone();
        let e = within(10, move || {
            load_map(&y, &LoadOptions::default()).unwrap_err()
        });
        assert!(e.to_string().contains(expected), "{image}: {e}");
    }
    // origin: [1e308, …] names the origin with short numbers.
    let text = original.replace("[-10.000000, -10.000000", "[1e308, -10.000000");
    std::fs::write(&yaml, text).unwrap();
    let e = load_map(&yaml, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("origin") && e.contains("(1e308, -10)"), "{e}");
    assert!(e.len() < 300, "{e}");
}

#[test]
fn deep_yaml_and_toml_end_in_milliseconds() {
    let dir = copies(&["ros/tb3_sandbox.yaml", "generated/map_s1.toml"]);
    let yaml = dir.path().join("tb3_sandbox.yaml");
    let toml = dir.path().join("map_s1.toml");
    let deep = "[".repeat(150_000);
    std::fs::write(
        &yaml,
        format!("image: x.pgm\nresolution: 0.1\norigin: {deep}\n"),
    )
    .unwrap();
    std::fs::write(&toml, format!("map = \"map_s1.png\"\nx = {deep}\n")).unwrap();
    let t = Instant::now();
    let e = load_map(&yaml, &LoadOptions::default()).unwrap_err();
    assert!(matches!(e, MapError::TooDeep { line: 3, .. }), "{e}");
    let e = Scenario::load(&toml).unwrap_err();
    assert!(
        e.to_string().contains("map_s1.toml:2: nested more than 64"),
        "{e}"
    );
    assert!(t.elapsed() < Duration::from_secs(1), "{:?}", t.elapsed());
    // A text over the size cap is not read.
    let small = InputLimits {
        max_text_bytes: 100,
        ..InputLimits::default()
    };
    let e = Scenario::load_with(&toml, &small).unwrap_err();
    assert!(
        e.to_string().contains("more than the 100 read at most"),
        "{e}"
    );
}

/// CRC-32 (IEEE) for patching PNG chunks.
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

#[test]
fn a_png_claiming_20000_squared_pixels_is_refused_from_its_header() {
    let dir = copies(&["generated/map_s1.png"]);
    let png = dir.path().join("map_s1.png");
    let mut bytes = std::fs::read(&png).unwrap();
    // IHDR: length (4) "IHDR" (4) width (4) height (4) … at offset 8; CRC over type + data.
    assert_eq!(&bytes[12..16], b"IHDR");
    bytes[16..20].copy_from_slice(&20_000u32.to_be_bytes());
    bytes[20..24].copy_from_slice(&20_000u32.to_be_bytes());
    let crc = crc32(&bytes[12..29]);
    bytes[29..33].copy_from_slice(&crc.to_be_bytes());
    std::fs::write(&png, &bytes).unwrap();
    let t = Instant::now();
    let e = load_map(&png, &LoadOptions::default()).unwrap_err();
    assert!(
        matches!(e, MapError::TooManyPixels { width: 20_000, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("map_s1.png"), "{e}");
    assert!(t.elapsed() < Duration::from_secs(1));
    // The cap can be raised, and lowered.
    let tiny = InputLimits {
        max_pixels: 1000,
        ..InputLimits::default()
    };
    let e = gullpath::map::load_map_with(
        &maps().join("generated/map_s1.png"),
        &LoadOptions::default(),
        &tiny,
    );
    assert!(matches!(e, Err(MapError::TooManyPixels { .. })));
    let bytes_cap = InputLimits {
        max_bytes: 1000,
        ..InputLimits::default()
    };
    let e = gullpath::map::load_map_with(
        &maps().join("generated/map_s1.png"),
        &LoadOptions::default(),
        &bytes_cap,
    );
    assert!(
        matches!(e, Err(MapError::TooLarge { max: 1000, .. })),
        "{e:?}"
    );
}

#[test]
fn moving_ai_tabs_and_byte_order_marks_are_shown() {
    let dir = copies(&["movingai/den312d.map"]);
    let map = dir.path().join("den312d.map");
    let original = std::fs::read(&map).unwrap();
    let mut bom = b"\xef\xbb\xbf".to_vec();
    bom.extend_from_slice(&original);
    std::fs::write(&map, &bom).unwrap();
    let e = load_map(&map, &LoadOptions::default()).unwrap_err();
    assert!(
        e.to_string().contains("den312d.map:1")
            && e.to_string().contains("U+FEFF (byte-order mark)"),
        "{e}"
    );
    let text = String::from_utf8(original).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[10] = lines[10].replacen('T', "\t", 1);
    std::fs::write(&map, lines.join("\n")).unwrap();
    let e = load_map(&map, &LoadOptions::default()).unwrap_err();
    assert!(
        e.to_string().contains("den312d.map:11") && e.to_string().contains("character tab"),
        "{e}"
    );
}

#[test]
fn scen_rows_off_the_map_or_for_another_map_name_the_line() {
    let dir = copies(&["movingai/den312d.map", "movingai/den312d.map.scen"]);
    let scen = dir.path().join("den312d.map.scen");
    let map = load_map(&dir.path().join("den312d.map"), &LoadOptions::default()).unwrap();
    let (w, h) = (map.width(), map.height());
    assert_eq!(
        load_scen(&scen, 1 << 26, w, h).unwrap().len(),
        parse_scen(&std::fs::read_to_string(&scen).unwrap())
            .unwrap()
            .len()
    );
    let text = std::fs::read_to_string(&scen).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let fields: Vec<&str> = lines[3].split('\t').collect();
    let mut row = fields.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    row[5] = h.to_string(); // start y = height: one past the last row
    lines[3] = row.join("\t");
    std::fs::write(&scen, lines.join("\n")).unwrap();
    let e = load_scen(&scen, 1 << 26, w, h).unwrap_err().to_string();
    assert!(
        e.contains("line 4") && e.contains("outside the 65×81 map"),
        "{e}"
    );
    // The same rows against a map of another size.
    let e = validate(&parse_scen(&text).unwrap(), w, h + 1)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 2") && e.contains("65×81 map, the map file is 65×82"),
        "{e}"
    );
    let mut nan = text.lines().map(String::from).collect::<Vec<_>>();
    nan[1] = nan[1].rsplit_once('\t').unwrap().0.to_string() + "\tnan";
    let e = parse_scen(&nan.join("\n")).unwrap_err().to_string();
    assert!(
        e.contains("line 2") && e.contains("optimal length NaN"),
        "{e}"
    );
}

#[test]
fn a_scenario_start_with_three_values_names_the_query() {
    let dir = copies(&["generated/map_s1.toml", "generated/map_s1.png"]);
    let toml = dir.path().join("map_s1.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    std::fs::write(
        &toml,
        text.replacen("start = [53.55, 58.55]", "start = [0.5, 0.5, 99.0]", 1),
    )
    .unwrap();
    let e = Scenario::load(&toml).unwrap_err().to_string();
    assert!(
        e.contains("map_s1.toml")
            && e.contains("query 2 start must be [x, y], got 3 values [0.5, 0.5, 99]"),
        "{e}"
    );
}

#[test]
fn input_files_lists_the_scenario_its_map_and_a_ros_image() {
    let dir = copies(&[
        "ros/tb3_sandbox.yaml",
        "ros/tb3_sandbox.pgm",
        "ros/tb3_sandbox.toml",
    ]);
    let files = input_files(&dir.path().join("tb3_sandbox.toml"));
    let names: Vec<_> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_str().unwrap().to_string())
        .collect();
    assert_eq!(
        names,
        ["tb3_sandbox.toml", "tb3_sandbox.yaml", "tb3_sandbox.pgm"],
        "{files:?}"
    );
    // So the image cannot be an output.
    let mut set = OutputSet::new(&files);
    let e = set
        .claim(&dir.path().join("tb3_sandbox.pgm"), "--figure")
        .unwrap_err();
    assert!(matches!(e, OutputError::SameAsInput { .. }), "{e}");
}

#[test]
fn a_character_device_stays_a_device_after_being_written() {
    if !is_root() {
        eprintln!("skipped: mknod needs root");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let null = dir.path().join("null");
    let made = std::process::Command::new("mknod")
        .args([null.to_str().unwrap(), "c", "1", "3"])
        .status()
        .is_ok_and(|s| s.success());
    if !made {
        eprintln!("skipped: mknod failed (no CAP_MKNOD?)");
        return;
    }
    let mut set = OutputSet::new(&[]);
    let t = set.claim(&null, "--json").unwrap();
    assert!(t.is_direct());
    t.write(b"{}").unwrap();
    // Two outputs may share a device: each is written in full, nothing is replaced.
    let s = set.claim(&null, "--rrd");
    let mut stream = s.unwrap().stream().unwrap();
    std::io::Write::write_all(&mut stream, b"recording").unwrap();
    stream.commit().unwrap();
    let meta = std::fs::symlink_metadata(&null).unwrap();
    assert!(meta.file_type().is_char_device(), "{meta:?}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn a_fifo_output_is_written_not_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.json");
    if !mkfifo(&fifo) {
        eprintln!("skipped: no mkfifo");
        return;
    }
    let f = fifo.clone();
    let reader = std::thread::spawn(move || std::fs::read(f).unwrap());
    let t = OutputSet::new(&[]).claim(&fifo, "--json").unwrap();
    assert!(t.is_direct());
    within(10, move || t.write(b"through the pipe").unwrap());
    assert_eq!(reader.join().unwrap(), b"through the pipe");
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
}

/// The child side of the signal test: writes part of a recording, reports the temporary
/// file's path, and waits to be killed.
#[test]
fn signal_child() {
    let Ok(dir) = std::env::var("GULLPATH_SIGNAL_CHILD_DIR") else {
        return;
    };
    let out = Path::new(&dir).join("r.rrd");
    let t = OutputSet::new(&[]).claim(&out, "--rrd").unwrap();
    let mut s = t.stream().unwrap();
    std::io::Write::write_all(&mut s, b"partial").unwrap();
    let d = OutputSet::new(&[])
        .claim_dir(&Path::new(&dir).join("bench"), "--out")
        .unwrap();
    d.write("results.json", b"{}").unwrap();
    println!("TEMP {}", s.path().unwrap().display());
    println!("TEMP {}", d.path().display());
    std::io::Write::flush(&mut std::io::stdout()).unwrap();
    std::thread::sleep(Duration::from_secs(30));
    panic!("not killed");
}

#[test]
fn sigint_and_sigterm_remove_the_temporary_files() {
    use std::io::BufRead;
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let dir = tempfile::tempdir().unwrap();
        let mut child = std::process::Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "signal_child", "--nocapture", "--test-threads=1"])
            .env("GULLPATH_SIGNAL_CHILD_DIR", dir.path())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let mut temps = Vec::new();
        let mut lines = std::io::BufReader::new(child.stdout.take().unwrap()).lines();
        while temps.len() < 2 {
            let line = lines
                .next()
                .expect("the child reports its temporaries")
                .unwrap();
            // The harness may print "test signal_child ... " before it on the same line.
            if let Some((_, p)) = line.split_once("TEMP ") {
                temps.push(PathBuf::from(p));
            }
        }
        assert!(temps.iter().all(|p| p.exists()), "{temps:?}");
        let status = std::process::Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let exit = child.wait().unwrap();
        assert_eq!(exit.code(), Some(code), "SIG{signal}: {exit:?}");
        assert!(
            temps.iter().all(|p| !p.exists()),
            "SIG{signal}: {temps:?} left"
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
    assert!(live_temporaries().is_empty());
}

// ---------------------------------------------------------------------------------------------
// Robustness: random and mutated bytes to every loader.

const PGM_P5: &[u8] = b"P5\n4 3\n255\n\x00\x10\x80\xff\x00\x10\x80\xff\x00\x10\x80\xff";
const PGM_P2: &[u8] = b"P2\n# c\n3 2\n15\n0 7 15\n15 7 0\n";

fn seeds() -> Vec<(&'static str, Vec<u8>)> {
    let read = |p: &str| std::fs::read(maps().join(p)).unwrap();
    vec![
        ("png", read("generated/map_s1.png")),
        ("pgm", PGM_P5.to_vec()),
        ("pgm", PGM_P2.to_vec()),
        ("yaml", read("ros/tb3_sandbox.yaml")),
        ("map", read("movingai/den312d.map")),
        ("scen", read("movingai/den312d.map.scen")[..2000].to_vec()),
        ("toml", read("generated/map_s1.toml")),
        ("toml", read("generated/map_s2_added.toml")),
    ]
}

/// A small pixel cap keeps each case fast (mutated headers may claim large images).
fn fuzz_limits() -> InputLimits {
    InputLimits {
        max_pixels: 1_000_000,
        ..InputLimits::default()
    }
}

/// Feeds `bytes` to the loader of `kind`; any `Result` is fine, a panic fails the case.
/// Returns whether the input loaded.
fn feed(kind: &str, bytes: &[u8], base: &Path) -> bool {
    let lim = fuzz_limits();
    let p = Path::new("fuzz");
    match kind {
        "png" | "pgm" => {
            image_map_from_bytes_with(p, bytes, 0.1, Default::default(), 128, &lim).is_ok()
        }
        "yaml" => {
            let text = String::from_utf8_lossy(bytes);
            ros_map_from_yaml(p, &text, base, UnknownCells::Obstacle, &lim).is_ok()
        }
        "map" => movingai_map_from_bytes(p, bytes, 1.0, &lim).is_ok(),
        "scen" => parse_scen(&String::from_utf8_lossy(bytes))
            .is_ok_and(|lines| validate(&lines, 65, 81).is_ok()),
        _ => {
            let text = String::from_utf8_lossy(bytes);
            Scenario::from_toml_str(p, &text, base, &lim).is_ok()
        }
    }
}

/// Recomputes the CRC of every whole PNG chunk (length, type, data, CRC) after the signature.
fn fix_png_crcs(bytes: &mut [u8]) {
    let mut at = 8;
    while at + 12 <= bytes.len() {
        let len = u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
        let end = at + 8 + len as usize;
        if end + 4 > bytes.len() {
            break;
        }
        let crc = crc32(&bytes[at + 4..end]);
        bytes[end..end + 4].copy_from_slice(&crc.to_be_bytes());
        at = end + 4;
    }
}

/// One edit of a seed: flip, set, insert or delete a byte, or cut the file.
fn mutate(mut bytes: Vec<u8>, edits: &[(u32, u8, u8)]) -> Vec<u8> {
    for &(at, value, op) in edits {
        if bytes.is_empty() {
            bytes.push(value);
            continue;
        }
        let i = at as usize % bytes.len();
        match op % 6 {
            0 => bytes[i] ^= 1 << (value % 8),
            1 => bytes[i] = value,
            2 => bytes.insert(i, value),
            3 => {
                bytes.remove(i);
            }
            4 => bytes.truncate(i),
            // Structure-heavy bytes: brackets, quotes, digits, newlines.
            _ => bytes.insert(i, b"[{]}\"'\n\t-:.9e#,"[value as usize % 15]),
        }
    }
    bytes
}

fn fuzz_base() -> &'static Path {
    static BASE: std::sync::OnceLock<tempfile::TempDir> = std::sync::OnceLock::new();
    BASE.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("tb3_sandbox.pgm"), PGM_P5).unwrap();
        std::fs::write(dir.path().join("map_s1.png"), PGM_P5).unwrap();
        dir
    })
    .path()
}

static CASES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
/// Mutated inputs that still loaded (the mutations reach past the first checks).
static LOADED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Cases per robustness property: `GULLPATH_FUZZ_CASES`, 256 when unset (CI); run with
/// 10000 or more locally.
fn fuzz_cases() -> u32 {
    std::env::var("GULLPATH_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

fn fuzz_config() -> ProptestConfig {
    ProptestConfig {
        cases: fuzz_cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(fuzz_config())]

    #[test]
    fn mutated_inputs_never_panic(
        seed in 0usize..8,
        edits in prop::collection::vec(any::<(u32, u8, u8)>(), 1..12),
    ) {
        let seeds = seeds();
        let (kind, bytes) = &seeds[seed % seeds.len()];
        let mut bytes = mutate(bytes.clone(), &edits);
        if *kind == "png" {
            // Mutations that keep the chunk checksums right reach the decoder itself.
            fix_png_crcs(&mut bytes);
        }
        let ok = feed(kind, &bytes, fuzz_base());
        let loaded = LOADED.fetch_add(usize::from(ok), std::sync::atomic::Ordering::Relaxed);
        let n = CASES.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        if n.is_multiple_of(2000) {
            eprintln!("mutated_inputs_never_panic: {n} cases, {} still loaded", loaded + usize::from(ok));
        }
    }

    #[test]
    fn random_bytes_never_panic(
        kind in 0usize..6,
        bytes in prop::collection::vec(any::<u8>(), 0..600),
        header in 0usize..7,
    ) {
        // Random bytes behind a real header reach past the format detection.
        let heads: [&[u8]; 7] = [b"", b"\x89PNG\r\n\x1a\n", b"P5\n", b"P2\n", b"type octile\n", b"version 1\n", b"map = "];
        let mut b = heads[header].to_vec();
        b.extend_from_slice(&bytes);
        let kind = ["png", "pgm", "yaml", "map", "scen", "toml"][kind];
        let _ = feed(kind, &b, fuzz_base());
    }
}

// ---------------------------------------------------------------------------------------------
// Robustness: random queries to every planner.

/// A 10 m × 7.5 m map (0.25 m/px) with two blocks and a thin wall.
fn query_map() -> gullpath::map::OccupancyMap {
    gullpath::map::OccupancyMap::from_fn(40, 30, 0.25, |c, r| {
        (8..14).contains(&c) && (5..20).contains(&r)
            || (24..30).contains(&c) && (12..26).contains(&r)
            || c == 35 && r < 18
    })
}

/// A point for a random query: anywhere near the map (also outside it, on pixel corners and
/// centres), or made from the other end (the same point, 1e-7 m off, the same x or y).
fn query_point(
    kind: u8,
    x: f64,
    y: f64,
    other: gullpath::geometry::Point,
) -> gullpath::geometry::Point {
    use gullpath::geometry::Point;
    match kind % 8 {
        0 => Point::new(x.floor() * 0.25, y.floor() * 0.25),
        1 => Point::new((x.floor() + 0.5) * 0.25, (y.floor() + 0.5) * 0.25),
        2 => other,
        3 => other + Point::new(1e-7, 0.0),
        4 => Point::new(other.x, y * 0.25),
        5 => Point::new(x * 0.25, other.y),
        _ => Point::new(x * 0.25, y * 0.25),
    }
}

#[test]
fn random_queries_never_panic_any_planner() {
    use gullpath::baselines::Limits;
    use gullpath::geometry::Point;
    use gullpath::map::{DistanceField, Query};
    use gullpath::pipeline::MethodConfig;
    use gullpath::planner::{CertifyOn, PlanOptions, PlannerSpec};
    use proptest::test_runner::TestRunner;

    let map = query_map();
    let field = DistanceField::new(&map);
    let r = 0.3;
    let mut limits = Limits {
        cell: 0.5,
        ..Limits::default()
    };
    limits.rrt.max_iterations = 300;
    limits.bitstar.max_samples = 300;
    let options = PlanOptions {
        method: MethodConfig::new(r),
        limits,
    };
    let specs = PlannerSpec::parse_list(
        "isoa,soa,exact,astar@0.5,bidir-astar@0.5,dstar-lite@0.5,bfs@0.5,rrt,bitstar",
    )
    .unwrap();
    let models: Vec<_> = specs
        .iter()
        .map(|s| s.prepare(&map, &options).unwrap())
        .collect();
    let certify_on = CertifyOn {
        map: &map,
        field: &field,
    };
    let mut runner = TestRunner::new(fuzz_config());
    let counts: Vec<std::sync::atomic::AtomicUsize> =
        specs.iter().map(|_| Default::default()).collect();
    let found = std::sync::atomic::AtomicUsize::new(0);
    let strategy = (
        0..specs.len(),
        (any::<u8>(), -1.0f64..41.0, -1.0f64..31.0),
        (any::<u8>(), -1.0f64..41.0, -1.0f64..31.0),
        any::<u64>(),
    );
    runner
        .run(&strategy, |(k, (ks, xs, ys), (kg, xg, yg), seed)| {
            let start = query_point(ks, xs, ys, Point::new(ys, xs) * 0.25);
            let goal = query_point(kg, xg, yg, start);
            let query = Query { start, goal };
            let a = specs[k].answer(models[k].as_ref(), &map, certify_on, query, seed, &options);
            counts[k].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            if a.path.is_some() {
                found.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            // A certified answer to a query whose start is its goal has length 0.
            let free = map.clearance(start, 2.0 * r) >= r;
            if gullpath::baselines::same_point(start, goal) && free && a.length.is_some() {
                prop_assert!(
                    a.length.is_some_and(|l| l < 1e-6),
                    "{}: {:?}",
                    specs[k],
                    a.length
                );
                prop_assert!(a.certificate.as_ref().is_some_and(|c| c.certified));
            }
            Ok(())
        })
        .unwrap();
    eprintln!(
        "random_queries_never_panic_any_planner: {} cases, {} with a path ({})",
        counts
            .iter()
            .map(|n| n.load(std::sync::atomic::Ordering::Relaxed))
            .sum::<usize>(),
        found.load(std::sync::atomic::Ordering::Relaxed),
        specs
            .iter()
            .zip(&counts)
            .map(|(s, n)| format!("{s} {}", n.load(std::sync::atomic::Ordering::Relaxed)))
            .collect::<Vec<_>>()
            .join(", ")
    );
}
