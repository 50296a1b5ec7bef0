//! Figures (issue 7, item 4) on the project's own maps: `gullpath render` writes every figure
//! as a PNG that decodes at the size its SVG declares, with the map and coloured drawing in
//! it, and an SVG with the title and metre axes as text; `plan --figure` writes the main
//! figure, and a bad extension is a one-line error with exit code 2; the map is upright and
//! the drawing lies on it.

use std::path::{Path, PathBuf};
use std::process::Command;

use gullpath::geometry::Point;
use gullpath::map::{OccupancyMap, Scenario};
use gullpath::pipeline::{MethodConfig, NoObserver, evaluate, plan, prepare};
use gullpath::render::{self, PlanFigure, PlannerBar, Target};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn gullpath(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gullpath"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const ROUTE: [u8; 3] = [20, 60, 220];
const OPTIMIZED: [u8; 3] = [200, 0, 40];
const TRAJECTORY: [u8; 3] = [0, 150, 60];
const MDP: [u8; 3] = [0, 170, 220];
const DP: [u8; 3] = [170, 60, 200];

/// The SVG's declared width and height.
fn svg_size(svg: &str) -> (u32, u32) {
    let head = &svg[svg.find("<svg").expect("an <svg> element")..];
    let attr = |name: &str| -> u32 {
        let key = format!("{name}=\"");
        let at = head.find(&key).expect("svg size attribute") + key.len();
        head[at..at + head[at..].find('"').unwrap()]
            .parse()
            .unwrap()
    };
    (attr("width"), attr("height"))
}

/// All text of the SVG's `<text>` elements.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

fn count(img: &image::RgbImage, rgb: [u8; 3]) -> usize {
    img.pixels().filter(|p| p.0 == rgb).count()
}

fn coloured(img: &image::RgbImage) -> usize {
    img.pixels()
        .filter(|p| {
            let [r, g, b] = p.0;
            r.max(g).max(b) - r.min(g).min(b) > 60
        })
        .count()
}

/// `STEM.EXT` (not `with_extension`, which would eat the ".0" of `polygons_eps1.0`).
fn ext(stem: &Path, ext: &str) -> PathBuf {
    PathBuf::from(format!("{}.{ext}", stem.display()))
}

/// Checks a PNG/SVG pair; returns the decoded PNG.
fn check_pair(stem: &Path, title_part: &str, map_figure: bool) -> image::RgbImage {
    let png = ext(stem, "png");
    let svg_path = ext(stem, "svg");
    let img = image::open(&png)
        .unwrap_or_else(|e| panic!("{}: {e}", png.display()))
        .to_rgb8();
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg_size(&svg), img.dimensions(), "{}", png.display());
    let (w, h) = img.dimensions();
    assert!(
        (1000..=1600).contains(&w) && (500..=1000).contains(&h),
        "{w}×{h}"
    );
    let texts = svg_texts(&svg);
    assert!(
        texts.iter().any(|t| t.contains(title_part)),
        "{}: no title '{title_part}' in {texts:?}",
        svg_path.display()
    );
    let white = count(&img, [255, 255, 255]);
    assert!(
        white > (w * h) as usize / 20,
        "{}: background",
        png.display()
    );
    assert!(coloured(&img) > 500, "{}: nothing coloured", png.display());
    if map_figure {
        for axis in ["x (m)", "y (m)"] {
            assert!(
                texts.iter().any(|t| t == axis),
                "{}: {axis}",
                svg_path.display()
            );
        }
        // The map raster is embedded once per panel, as a PNG.
        assert!(svg.contains("<image") && svg.contains("data:image/png;base64,"));
        let grey = render::raster::OBSTACLE_GREY;
        assert!(
            count(&img, [grey; 3]) > 1000,
            "{}: no obstacle pixels",
            png.display()
        );
    }
    img
}

#[test]
fn render_writes_every_figure_of_scenario_1() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("figures");
    let out_s = out.to_str().unwrap();
    let (code, stdout, stderr) = gullpath(&[
        "render",
        "maps/scenario1.toml",
        "--out",
        out_s,
        "--eps",
        "1,2",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let stems = [
        ("polygons_eps1.0", "ε = 1 m", true),
        ("polygons_eps2.0", "ε = 2 m", true),
        ("maklink", "Fig. 11(a)", true),
        ("trajectory", "Fig. 11(b)", true),
        ("convergence", "Fig. 12(c)", false),
        ("baseline_astar", "astar path", true),
        ("baseline_bidir-astar", "bidir-astar", true),
        ("baseline_dstar-lite", "dstar-lite", true),
        ("baseline_bfs", "bfs", true),
        ("baseline_rrt", "rrt", true),
        ("baseline_bitstar", "bitstar", true),
        ("planners", "planning time", false),
    ];
    let listed: Vec<&str> = stdout.lines().collect();
    for (stem, title, map_figure) in stems {
        let stem = out.join(stem);
        for ext in ["png", "svg"] {
            let p = format!("{}.{ext}", stem.display());
            assert!(listed.contains(&p.as_str()), "{p} not listed in {stdout}");
        }
        let img = check_pair(&stem, title, map_figure);
        match stem.file_name().and_then(|s| s.to_str()) {
            Some("maklink") => {
                assert!(count(&img, ROUTE) > 200, "the Dijkstra route is drawn");
                assert!(count(&img, OPTIMIZED) > 200, "the optimized path is drawn");
            }
            Some("trajectory") => assert!(count(&img, TRAJECTORY) > 200),
            Some("polygons_eps1.0") => assert!(count(&img, MDP) > 200),
            _ => {}
        }
    }
    let n = std::fs::read_dir(&out).unwrap().count();
    assert_eq!(
        n,
        2 * stems.len() + 1,
        "no stray files (temporaries are renamed), and the run's manifest"
    );
    let manifest = std::fs::read_to_string(out.join(gullpath::output::MANIFEST_NAME)).unwrap();
    assert_eq!(
        manifest.lines().filter(|l| !l.starts_with('#')).count(),
        2 * stems.len()
    );
}

#[test]
fn plan_figure_writes_the_main_figure_in_the_format_asked() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["main.png", "sub/main.svg"] {
        let path = dir.path().join(name);
        let (code, stdout, stderr) = gullpath(&[
            "plan",
            "maps/generated/map_s2.toml",
            "--query",
            "1",
            "--figure",
            path.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{stderr}");
        assert!(
            stdout.contains(&format!("figure: {}", path.display())),
            "{stdout}"
        );
        assert!(path.is_file());
        let other = path.with_extension(if name.ends_with("png") { "svg" } else { "png" });
        assert!(!other.exists(), "only the format asked for");
    }
    let img = image::open(dir.path().join("main.png")).unwrap().to_rgb8();
    assert!(count(&img, ROUTE) > 100 && count(&img, TRAJECTORY) > 100);
    let svg = std::fs::read_to_string(dir.path().join("sub/main.svg")).unwrap();
    assert!(
        svg_texts(&svg)
            .iter()
            .any(|t| t.contains("map_s2: Maklink model"))
    );
}

#[test]
fn bad_figure_paths_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    for (args, mentions) in [
        (vec!["--figure", "out.jpg"], "must end in .png or .svg"),
        (vec!["--figure", "out"], "must end in .png or .svg"),
        (
            vec!["--figure", "out.png", "--planner", "astar"],
            "gullpath render",
        ),
    ] {
        let mut all = vec!["plan", "maps/scenario1.toml"];
        all.extend(args.iter().copied());
        let (code, _, err) = gullpath(&all);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(mentions), "{err}");
    }
    for (args, mentions) in [
        (vec!["--eps", "0,1"], "--eps"),
        (vec!["--query", "9"], "--query 9"),
    ] {
        let out = dir.path().join("r");
        let mut all = vec![
            "render",
            "maps/scenario1.toml",
            "--out",
            out.to_str().unwrap(),
        ];
        all.extend(args.iter().copied());
        let (code, _, err) = gullpath(&all);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(mentions), "{err}");
    }
}

/// A 200 × 100 px map at 0.1 m/px (20 m × 10 m) with one block in the image's top-left
/// corner: rows 10..30, columns 20..60, i.e. x ∈ [2, 6] m, y ∈ [7, 9] m.
fn corner_map() -> OccupancyMap {
    let (w, h) = (200, 100);
    let mut occ = vec![false; w * h];
    for row in 10..30 {
        for col in 20..60 {
            occ[row * w + col] = true;
        }
    }
    OccupancyMap::new(Path::new("corner"), w, h, 0.1, Point::ZERO, occ).unwrap()
}

#[test]
fn the_map_is_upright_and_the_polygons_lie_on_it() {
    let map = corner_map();
    let prepared = prepare(&map, 0.3, 0.2).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("corner.png");
    let written =
        render::polygons(&map, &prepared, "corner", &Target::file(&path).unwrap()).unwrap();
    assert_eq!(written, vec![path.clone()]);
    let img = image::open(&path).unwrap().to_rgb8();
    let frame = render::frame::map_layout(map.bounds(), 0).main;
    let at = |x: f64, y: f64| {
        let (c, r) = frame.to_backend(Point::new(x, y));
        img.get_pixel(c as u32, r as u32).0
    };
    let grey = [render::raster::OBSTACLE_GREY; 3];
    // The block's centre (4, 8) is grey; its mirror image (4, 2) is free: the map is upright.
    assert_eq!(at(4.0, 8.0), grey);
    assert_eq!(at(4.0, 2.0), [255, 255, 255]);
    assert_eq!(at(15.0, 8.0), [255, 255, 255]);
    // The polygon outlines (mDP solid, DP dashed over it: both are the block's edges here)
    // run along the block's edges.
    let k = frame.scale().x;
    let near_mdp = |x: f64, y: f64| {
        let (c, r) = frame.to_backend(Point::new(x, y));
        (-3..=3).any(|d: i32| {
            let p = img.get_pixel(c as u32, (r + d) as u32).0;
            let q = img.get_pixel((c + d) as u32, r as u32).0;
            [MDP, DP].contains(&p) || [MDP, DP].contains(&q)
        })
    };
    assert!(k > 20.0, "{k} px/m");
    for (x, y) in [(4.0, 9.0), (4.0, 7.0), (2.0, 8.0), (6.0, 8.0)] {
        assert!(near_mdp(x, y), "no polygon outline near ({x}, {y})");
    }
    assert!(!near_mdp(4.0, 5.0));
}

#[test]
fn library_figures_on_a_generated_map() {
    let scenario = Scenario::load(&root().join("maps/generated/map_s3.toml")).unwrap();
    let map = scenario.load_map(&scenario.load_options()).unwrap();
    let r = scenario.robot_radius;
    let q = scenario.queries[0];
    let mut config = MethodConfig::new(r);
    config.epsilon = scenario.epsilon;
    config.corridors = 2;
    config.seed = 3;
    let prepared = prepare(&map, config.epsilon_m(), r).unwrap();
    let run = plan(&prepared, &map, q, &config, &mut NoObserver).unwrap();
    let evaluation = evaluate(&prepared, q, &run.routes);
    let smoothed = run.smoothed.clone();
    let fig = PlanFigure {
        map: &map,
        prepared: &prepared,
        query: q,
        routes: &run.routes,
        evaluation: Some(&evaluation),
        optimized: Some(&run.optimized),
    };
    let dir = tempfile::tempdir().unwrap();
    let t = std::time::Instant::now();
    let files = render::trajectory(
        &fig,
        &smoothed,
        "map_s3 trajectory",
        &Target::both(&dir.path().join("t")),
    )
    .unwrap();
    let ms = t.elapsed().as_secs_f64() * 1e3;
    assert_eq!(files.len(), 2);
    check_pair(&dir.path().join("t"), "map_s3 trajectory", true);
    // A 1100 × 700 px map figure, both formats, well under a second (release; debug is slower).
    let limit = if cfg!(debug_assertions) {
        20_000.0
    } else {
        1000.0
    };
    assert!(ms < limit, "{ms} ms");

    let rows = vec![
        PlannerBar {
            planner: "isoa".into(),
            length_m: 101.5,
            length_std_m: 0.8,
            plan_ms: 2.5,
        },
        PlannerBar {
            planner: "astar".into(),
            length_m: 110.2,
            length_std_m: 0.0,
            plan_ms: 0.3,
        },
        PlannerBar {
            planner: "bitstar".into(),
            length_m: 104.0,
            length_std_m: 2.1,
            plan_ms: 250.0,
        },
    ];
    let stem = dir.path().join("bars");
    let files = render::planner_bars(&rows, "bench bars", &stem).unwrap();
    assert_eq!(files, vec![ext(&stem, "png"), ext(&stem, "svg")]);
    let img = check_pair(&stem, "bench bars", false);
    let astar = gullpath::palette::baseline_colour(gullpath::baselines::Baseline::Astar);
    assert!(img.pixels().any(|p| {
        // Bars are drawn at 85 % opacity over white.
        let mix = |c: u8| (c as f64 * 0.85 + 255.0 * 0.15).round() as i32;
        p.0.iter()
            .zip(astar)
            .all(|(&a, b)| (a as i32 - mix(b)).abs() <= 1)
    }));
    // One planner (one bar per panel) still makes a chart.
    let one = dir.path().join("one");
    render::planner_bars(&rows[..1], "one bar", &one).unwrap();
    check_pair(&one, "one bar", false);
    // An empty chart is refused, not drawn.
    assert!(render::planner_bars(&[], "x", &stem).is_err());
}
