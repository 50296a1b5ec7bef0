//! Issue 13's must-shows on a map built for them: two 1 m blocks 1.3 m apart (0.1 m/px), for a
//! robot of R = 0.5 m. The gap is open in the pixel model (1.3 m > 2R + 1 px) but the paper's
//! ε = 2R closes it. The default plan goes through it and stays within the exact bracket;
//! `--paper` goes round; a start in the gap (free in the pixel model, inside the paper's
//! configuration space) is planned by default (exit 0) and rejected with `--paper` (exit 2).

use std::path::Path;
use std::process::Command;

use gullpath::geometry::Point;
use gullpath::map::{OccupancyMap, Query};
use gullpath::pipeline::{MethodConfig, NoObserver, PlanError, PrepareOptions, plan, prepare_with};

/// Blocks [3, 4] × [3, 4] m and [5.3, 6.3] × [3, 4] m in a 10 m × 6 m room.
fn occupied(c: usize, r: usize) -> bool {
    (20..30).contains(&r) && ((30..40).contains(&c) || (53..63).contains(&c))
}

fn map() -> OccupancyMap {
    OccupancyMap::from_fn(100, 60, 0.1, occupied)
}

fn run(paper: bool, q: Query) -> Result<f64, PlanError> {
    let map = map();
    let mut config = MethodConfig::new(0.5);
    config.paper = paper;
    let options = PrepareOptions {
        paper,
        keep_free: vec![q.start, q.goal],
        // The queries need none of the stages' polygons.
        lean: true,
    };
    let prepared = prepare_with(&map, config.epsilon_m(), 0.5, &options).unwrap();
    let run = plan(&prepared, &map, q, &config, &mut NoObserver)?;
    assert!(run.smoothed.certificate.certified);
    Ok(run.smoothed.trajectory.length())
}

#[test]
fn the_default_plan_goes_through_the_gap_the_papers_epsilon_closes() {
    // Straight up through the gap: 4.3 m.
    let q = Query {
        start: Point::new(4.65, 1.0),
        goal: Point::new(4.65, 5.3),
    };
    let default = run(false, q).unwrap();
    let paper = run(true, q).unwrap();
    assert!(default <= 4.3 * 1.005, "default {default} m");
    assert!(
        paper > 5.0,
        "paper {paper} m: it should go round the blocks"
    );
    // The exact bracket agrees: the true optimum is the straight line.
    let exact = gullpath::reference::ExactReference::new(&map(), 0.5)
        .unwrap()
        .query(q.start, q.goal)
        .unwrap();
    assert!(exact.lower_m <= 4.3 + 1e-9 && exact.upper_m >= 4.3 - 1e-9);
    assert!(default >= exact.lower_m);
}

#[test]
fn a_start_in_the_redundant_area_is_planned_by_default() {
    // In the gap: 0.65 m from both blocks (free for R = 0.5 in the pixel model), inside the
    // paper's grown polygons.
    let q = Query {
        start: Point::new(4.65, 3.5),
        goal: Point::new(1.0, 1.0),
    };
    assert!(run(false, q).is_ok());
    assert!(matches!(run(true, q), Err(PlanError::Route(_))));

    // The same through the command line: exit 0 by default, 2 with --paper.
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("gap.png");
    let img = image::GrayImage::from_fn(100, 60, |c, r| {
        image::Luma([if occupied(c as usize, r as usize) {
            0
        } else {
            255
        }])
    });
    img.save(&png).unwrap();
    let cli = |extra: &[&str]| {
        let mut args = vec![
            "plan",
            png.to_str().unwrap(),
            "--resolution",
            "0.1",
            "--robot-radius",
            "0.5",
            "--start",
            "4.65,3.5",
            "--goal",
            "1,1",
        ];
        args.extend_from_slice(extra);
        Command::new(env!("CARGO_BIN_EXE_gullpath"))
            .args(&args)
            .current_dir(Path::new(dir.path()))
            .output()
            .unwrap()
            .status
            .code()
    };
    assert_eq!(cli(&[]), Some(0));
    assert_eq!(cli(&["--paper"]), Some(2));
}

#[test]
fn tighten_is_timed_only_when_it_runs_and_is_counted_in_the_method_total() {
    use gullpath::pipeline::Timing;
    let map = map();
    let q = Query {
        start: Point::new(4.65, 1.0),
        goal: Point::new(4.65, 5.3),
    };
    for paper in [false, true] {
        let mut config = MethodConfig::new(0.5);
        config.paper = paper;
        let prepared = config.prepare(&map).unwrap();
        let run = plan(&prepared, &map, q, &config, &mut NoObserver).unwrap();
        let t = run.timing;
        let timing = Timing::method(1.0, &prepared.timing, Some(&t));
        if paper {
            // Stage 5b did not run: no time, not listed (the JSON has no `tighten`).
            assert!(run.tightened.is_none());
            assert_eq!(t.tighten, 0.0);
            assert_eq!(timing.tighten, None);
        } else {
            assert!(run.tightened.is_some());
            assert_eq!(timing.tighten, Some(t.tighten));
        }
        let stages = t.route + t.optimize + t.tighten + t.smooth + t.certify;
        assert_eq!(t.total(), stages);
        assert_eq!(timing.total, 1.0 + prepared.timing.total() + stages);
        assert_eq!(
            timing.reference, None,
            "the references are never method time"
        );
    }
}

/// Blocks [3, 4] × [2, 3] m and [4.5, 5.5] × [3.9, 4.9] m (0.1 m/px): their facing corners
/// (4, 3) and (4.5, 3.9) are √(0.5² + 0.9²) = 1.0296 m apart, 0.148 px more than 2R for
/// R = 0.5 m. No pixel centre between them has clearance R + ½ px, so only the saddle test of
/// stage 2b sees this passage (depot's first query runs through one like it).
fn diagonal_corners(c: usize, r: usize) -> bool {
    let (x, y) = (c as f64 + 0.5, 60.0 - r as f64 - 0.5);
    ((30.0..40.0).contains(&x) && (20.0..30.0).contains(&y))
        || ((45.0..55.0).contains(&x) && (39.0..49.0).contains(&y))
}

#[test]
fn a_passage_less_than_a_pixel_wider_than_the_robot_is_kept_open() {
    let map = OccupancyMap::from_fn(100, 60, 0.1, diagonal_corners);
    let r = 0.5;
    // Across the bottleneck at (4.25, 3.45), perpendicular to the corners' offset (0.5, 0.9).
    let s = Point::new(4.25, 3.45);
    let u = Point::new(0.9, -0.5).normalize();
    let q = Query {
        start: s - u * 2.5,
        goal: s + u * 2.5,
    };
    let mut lengths = Vec::new();
    for paper in [false, true] {
        let mut config = MethodConfig::new(r);
        config.paper = paper;
        let prepared = config.prepare(&map).unwrap();
        if !paper {
            let refinement = prepared.refinement.as_ref().unwrap();
            assert_eq!(refinement.sub_pixel_refined, 1, "{refinement:?}");
            assert_eq!(refinement.sub_pixel_unresolved, 0);
        }
        let run = plan(&prepared, &map, q, &config, &mut NoObserver).unwrap();
        assert!(run.smoothed.certificate.certified);
        lengths.push(run.smoothed.trajectory.length());
    }
    let exact = gullpath::reference::ExactReference::new(&map, r)
        .unwrap()
        .query(q.start, q.goal)
        .unwrap();
    // The true optimum is the straight line through the bottleneck.
    assert!((exact.upper_m - 5.0).abs() < 1e-6, "{exact:?}");
    assert!(
        lengths[0] <= exact.upper_m * 1.005,
        "default {} m",
        lengths[0]
    );
    assert!(lengths[0] >= exact.lower_m);
    assert!(
        lengths[1] > 5.3,
        "paper {} m: it should go round",
        lengths[1]
    );
}
