//! The standing against the any-angle anchor (design.md §9, issue 14): the `polyanya` crate fed
//! gullpath's own configuration space, on scenarios 1–3 and the ROS scenarios, every query.
//!
//! - Per map: Polyanya's mesh build (our c-space free polygons → constrained Delaunay mesh →
//!   merged, baked) vs the default method's preparation of the decoded map
//!   (`MethodConfig::prepare`: contours … Maklink, indexes, exact model), decoding beside it.
//! - Per query: Polyanya's path vs the whole `pipeline::plan` with `--optimizer exact` (route,
//!   exact corridor optimum, tightening, smoothing, certification; never the references) and
//!   with the default iSOA.
//! - Lengths: Polyanya's against the visibility optimum of the same c-space
//!   (`pipeline::cspace_optimum`); the bench panics when they differ by more than
//!   [`LENGTH_REL_TOL`].
//!
//! - Per exact query, by stage: the times the timed runs report of themselves, so that the
//!   search (route + exact optimiser: what Polyanya's query does on the same polygons) stands
//!   apart from the pixel-true tightening, the smoothing and the certification.
//! - Issue 14's targets, on scenarios 1–3: the median query ratios and each map's preparation
//!   ratio, beside the targets.
//!
//! Every number is a criterion benchmark (group `anchors_map` / `anchors_query`); the per-call
//! times those benchmarks measure are kept, and their medians make the table printed at the end
//! of the same run.
//!
//! **Polyanya's units and tolerances.** It works in `f32` (glam 0.33 `Vec2`); metres go in as
//! they are (the maps span ≤ 110 m, where an f32 step is ≤ 7.6 µm, so rounding the polygons'
//! corners moves a path by micrometres, relative length ≤ 1e-7 per corner). Its internal
//! tolerances are absolute in those units: `EPSILON = 1e-4` m² on a cross product for "on the
//! edge's line" (a point within 1e-4/L m of an edge of length L: 10 µm for a 10 m edge, 1 mm
//! for the 10 cm edges of the grown corners' fans), 1e-6 m² on squared distances for
//! coincident points (1 mm), and `search_delta = 0.1` m with 2 steps for snapping a
//! query point onto the mesh (also in `point_in_mesh`). That would silently move a start that is
//! off the mesh, so it is switched off here (delta 0, 1 step: a point is located exactly or not
//! at all). Its path length is an f32 sum; the check below uses it as returned.

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::{BenchmarkGroup, Criterion, SamplingMode, criterion_group, criterion_main};
use gullpath::approx::Cspace;
use gullpath::geometry::{Point, Polygon};
use gullpath::map::{OccupancyMap, Query, Scenario};
use gullpath::optimize::Optimizer;
use gullpath::pipeline::{
    MethodConfig, MethodRun, NoObserver, Prepared, QueryTiming, cspace_optimum, plan,
};
use polyanya::{Mesh, Triangulation};

/// Polyanya's length against the visibility optimum: relative difference allowed (f32 corners
/// and an f32 sum, see the module docs).
const LENGTH_REL_TOL: f64 = 1e-6;

/// The scenarios measured, relative to `maps/`.
const SCENARIOS: [&str; 7] = [
    "scenario1.toml",
    "scenario2.toml",
    "scenario3.toml",
    "ros/depot.toml",
    "ros/smoothers_world.toml",
    "ros/tb3_sandbox.toml",
    "ros/willow.toml",
];

/// One scenario, loaded and prepared once.
struct Case {
    name: String,
    path: PathBuf,
    scenario: Scenario,
    map: OccupancyMap,
    default: MethodConfig,
    exact: MethodConfig,
    prepared: Prepared,
    meshes: Vec<Mesh>,
}

/// Per-call times (s) of one benchmark, as criterion ran it.
type Samples = RefCell<Vec<f64>>;

/// The times of one map's and its queries' benchmarks.
#[derive(Default)]
struct MapTimes {
    decode: Samples,
    prepare: Samples,
    mesh: Samples,
    queries: Vec<QueryTimes>,
}

#[derive(Default)]
struct QueryTimes {
    polyanya: Samples,
    exact: Samples,
    default: Samples,
    /// The stage times the exact runs reported of themselves (`MethodRun::timing`).
    exact_stages: RefCell<Vec<QueryTiming>>,
}

/// A Polyanya point (glam 0.33, f32) from ours.
fn vec2(p: Point) -> glam_polyanya::Vec2 {
    glam_polyanya::Vec2::new(p.x as f32, p.y as f32)
}

/// One free component as a geo polygon in f32 (its exterior is the mesh's outer edge, its
/// holes the obstacles).
fn geo_f32(p: &Polygon) -> polyanya::geo::Polygon<f32> {
    let ring = |r: &[Point]| {
        polyanya::geo::LineString::from(
            r.iter()
                .map(|q| (q.x as f32, q.y as f32))
                .collect::<Vec<_>>(),
        )
    };
    polyanya::geo::Polygon::new(ring(&p.exterior), p.holes.iter().map(|h| ring(h)).collect())
}

/// Polyanya's navigation meshes of the c-space: one per connected free component (a Polyanya
/// mesh has one outer edge), triangulated, merged once and baked as its docs recommend.
fn build_meshes(cspace: &Cspace) -> Vec<Mesh> {
    cspace
        .free
        .iter()
        .map(|component| {
            let mut mesh = Triangulation::from_geo_polygon(geo_f32(component)).as_navmesh();
            mesh.merge_polygons();
            mesh.bake();
            mesh.set_search_delta(0.0).set_search_steps(1);
            mesh
        })
        .collect()
}

/// Polyanya's shortest path for `q`: the mesh holding the start, then its search.
fn polyanya_path(meshes: &[Mesh], q: Query) -> Option<polyanya::Path> {
    let (s, g) = (vec2(q.start), vec2(q.goal));
    meshes
        .iter()
        .find(|m| m.point_in_mesh(s))
        .and_then(|m| m.path(s, g))
}

fn load(path: &Path) -> Case {
    let scenario = Scenario::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let map = scenario
        .load_map(&scenario.load_options())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut default = MethodConfig::new(scenario.robot_radius);
    default.epsilon = scenario.epsilon;
    let mut exact = default;
    exact.optimizer = Optimizer::Exact;
    let prepared = default
        .prepare(&map)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let meshes = build_meshes(&prepared.cspace);
    Case {
        name: scenario.name.clone(),
        path: path.to_path_buf(),
        scenario,
        map,
        default,
        exact,
        prepared,
        meshes,
    }
}

/// Benchmarks `f` as `id` in `group`, recording every timed call's duration in `samples`.
fn timed<R>(
    group: &mut BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: &str,
    samples: &Samples,
    mut f: impl FnMut() -> R,
) {
    group.bench_function(id, |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            let mut s = samples.borrow_mut();
            for _ in 0..iters {
                let t = Instant::now();
                std::hint::black_box(f());
                let d = t.elapsed();
                total += d;
                s.push(d.as_secs_f64());
            }
            total
        })
    });
}

/// The median of `s` in milliseconds and how many calls it is over.
fn median_ms(s: &Samples) -> (f64, usize) {
    let mut v = s.borrow().clone();
    if v.is_empty() {
        return (f64::NAN, 0);
    }
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2] * 1e3, v.len())
}

/// Runs the benchmarks of one case.
fn bench_case(c: &mut Criterion, case: &Case, times: &mut MapTimes) {
    let mut group = c.benchmark_group("anchors_map");
    group.sampling_mode(SamplingMode::Flat);
    timed(
        &mut group,
        &format!("{}/decode", case.name),
        &times.decode,
        || case.scenario.load_map(&case.scenario.load_options()),
    );
    timed(
        &mut group,
        &format!("{}/prepare", case.name),
        &times.prepare,
        || case.default.prepare(&case.map),
    );
    timed(
        &mut group,
        &format!("{}/polyanya_mesh", case.name),
        &times.mesh,
        || build_meshes(&case.prepared.cspace),
    );
    group.finish();

    let mut group = c.benchmark_group("anchors_query");
    group.sampling_mode(SamplingMode::Flat);
    for (qi, &q) in case.scenario.queries.iter().enumerate() {
        let t = QueryTimes::default();
        let id = |what: &str| format!("{}_q{qi}/{what}", case.name);
        timed(&mut group, &id("polyanya"), &t.polyanya, || {
            polyanya_path(&case.meshes, q)
        });
        let run = |config: &MethodConfig| -> MethodRun {
            plan(&case.prepared, &case.map, q, config, &mut NoObserver)
                .unwrap_or_else(|e| panic!("{} q{qi}: {e}", case.path.display()))
        };
        timed(&mut group, &id("exact"), &t.exact, || {
            let r = run(&case.exact);
            t.exact_stages.borrow_mut().push(r.timing);
            r
        });
        timed(
            &mut group,
            &id("default"),
            &t.default,
            || run(&case.default),
        );
        times.queries.push(t);
    }
    group.finish();
}

/// One query's lengths: Polyanya's, the visibility optimum, the exact optimiser's path.
struct Lengths {
    polyanya: Option<f64>,
    visibility: Option<f64>,
    exact_optimizer: f64,
    certified: bool,
}

fn lengths(case: &Case, q: Query) -> Lengths {
    let run = plan(&case.prepared, &case.map, q, &case.exact, &mut NoObserver)
        .unwrap_or_else(|e| panic!("{}: {e}", case.path.display()));
    Lengths {
        polyanya: polyanya_path(&case.meshes, q).map(|p| f64::from(p.length)),
        visibility: cspace_optimum(&case.prepared, q)
            .ok()
            .flatten()
            .map(|p| p.length),
        exact_optimizer: run.best().length,
        certified: run.smoothed.certificate.certified,
    }
}

fn anchors(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
    let cases: Vec<Case> = SCENARIOS.iter().map(|s| load(&dir.join(s))).collect();
    let mut times: Vec<MapTimes> = Vec::new();
    for case in &cases {
        let mut t = MapTimes::default();
        bench_case(c, case, &mut t);
        times.push(t);
    }
    print_table(&cases, &times);
}

/// Prints the summary and panics when a length disagrees.
fn print_table(cases: &[Case], times: &[MapTimes]) {
    let calls: Vec<usize> = times
        .iter()
        .flat_map(|t| {
            [&t.decode, &t.prepare, &t.mesh]
                .into_iter()
                .chain(
                    t.queries
                        .iter()
                        .flat_map(|q| [&q.polyanya, &q.exact, &q.default]),
                )
                .map(|s| median_ms(s).1)
        })
        .collect();
    let (lo, hi) = (
        calls.iter().min().copied().unwrap_or(0),
        calls.iter().max().copied().unwrap_or(0),
    );
    println!();
    println!(
        "anchors: medians over {lo}–{hi} timed calls each (criterion's warm-up and samples), ms"
    );
    println!();
    println!(
        "{:<16} {:>6} {:>9} {:>10} {:>10} {:>8}",
        "map", "comps", "decode", "prepare", "pa_mesh", "prep/pa"
    );
    for (case, t) in cases.iter().zip(times) {
        let (decode, prep, mesh) = (
            median_ms(&t.decode).0,
            median_ms(&t.prepare).0,
            median_ms(&t.mesh).0,
        );
        println!(
            "{:<16} {:>6} {:>9.3} {:>10.3} {:>10.3} {:>7.2}×",
            case.name,
            case.meshes.len(),
            decode,
            prep,
            mesh,
            prep / mesh
        );
    }
    println!();
    println!(
        "{:<20} {:>9} {:>9} {:>9} {:>7} {:>7} {:>11} {:>11} {:>9} {:>9} {:>5}",
        "query",
        "pa",
        "exact",
        "default",
        "ex/pa",
        "def/pa",
        "pa_len_m",
        "vis_len_m",
        "rel_diff",
        "exopt_%",
        "cert"
    );
    let mut bad = Vec::new();
    let (mut ex_ratios, mut def_ratios, mut pa_all) = (Vec::new(), Vec::new(), Vec::new());
    for (case, t) in cases.iter().zip(times) {
        for (qi, (&q, qt)) in case.scenario.queries.iter().zip(&t.queries).enumerate() {
            let (pa, ex, def) = (
                median_ms(&qt.polyanya).0,
                median_ms(&qt.exact).0,
                median_ms(&qt.default).0,
            );
            let l = lengths(case, q);
            let name = format!("{}_q{qi}", case.name);
            let rel = match (l.polyanya, l.visibility) {
                (Some(p), Some(v)) => (p - v).abs() / v.max(1e-9),
                _ => f64::NAN,
            };
            if rel.is_nan() || rel > LENGTH_REL_TOL {
                bad.push(format!(
                    "{name}: Polyanya {:?} m vs visibility optimum {:?} m",
                    l.polyanya, l.visibility
                ));
            }
            let gap = l
                .visibility
                .map_or(f64::NAN, |v| (l.exact_optimizer / v - 1.0) * 100.0);
            println!(
                "{:<20} {:>9.4} {:>9.3} {:>9.3} {:>6.1}× {:>6.1}× {:>11.6} {:>11.6} {:>9.1e} {:>9.4} {:>5}",
                name,
                pa,
                ex,
                def,
                ex / pa,
                def / pa,
                l.polyanya.unwrap_or(f64::NAN),
                l.visibility.unwrap_or(f64::NAN),
                rel,
                gap,
                if l.certified { "yes" } else { "NO" }
            );
            ex_ratios.push(ex / pa);
            def_ratios.push(def / pa);
            pa_all.push(pa);
        }
    }
    println!();
    println!(
        "over the {} queries: median Polyanya query {:.4} ms; median ratio exact/Polyanya {:.1}×, default/Polyanya {:.1}×",
        pa_all.len(),
        median(pa_all.clone()),
        median(ex_ratios),
        median(def_ratios)
    );
    println!(
        "lengths: Polyanya vs visibility optimum within {LENGTH_REL_TOL:e} relative on {} of {} queries",
        pa_all.len() - bad.len(),
        pa_all.len()
    );
    println!(
        "(exopt_%: the exact optimiser's path over its corridors vs the visibility optimum; pa_mesh: one mesh per free component)"
    );
    print_stages(cases, times);
    print_targets(cases, times);
    assert!(
        bad.is_empty(),
        "Polyanya and the visibility optimum disagree on the same c-space:\n{}",
        bad.join("\n")
    );
}

/// The median of `v` (NaN when empty).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

/// One exact query's stage medians, ms.
struct StageMedians {
    route: f64,
    optimize: f64,
    /// Route + optimise (the median of their sums): the search Polyanya's query does on the
    /// same polygons.
    search: f64,
    tighten: f64,
    smooth: f64,
    certify: f64,
}

impl StageMedians {
    fn of(stages: &[QueryTiming]) -> Self {
        let of = |f: fn(&QueryTiming) -> f64| median(stages.iter().map(f).collect());
        Self {
            route: of(|t| t.route),
            optimize: of(|t| t.optimize),
            search: of(|t| t.route + t.optimize),
            tighten: of(|t| t.tighten),
            smooth: of(|t| t.smooth),
            certify: of(|t| t.certify),
        }
    }
}

/// Where the exact query's time goes, by the stage times each timed run reported.
fn print_stages(cases: &[Case], times: &[MapTimes]) {
    println!();
    println!(
        "exact query by stage: medians of the timed runs' own stage times, ms (search = route + \
         optimise, what Polyanya's query does on the same polygons; tighten, smooth and certify \
         make the pixel-true path, its curvature-bounded trajectory and its certificate)"
    );
    println!(
        "{:<20} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "query", "route", "optimize", "search", "tighten", "smooth", "certify", "search/pa"
    );
    for (case, t) in cases.iter().zip(times) {
        for (qi, qt) in t.queries.iter().enumerate() {
            let s = StageMedians::of(&qt.exact_stages.borrow());
            let pa = median_ms(&qt.polyanya).0;
            println!(
                "{:<20} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>8.1}×",
                format!("{}_q{qi}", case.name),
                s.route,
                s.optimize,
                s.search,
                s.tighten,
                s.smooth,
                s.certify,
                s.search / pa
            );
        }
    }
}

/// The scenarios issue 14's anchor targets are stated on.
const TARGET_MAPS: [&str; 3] = ["scenario1", "scenario2", "scenario3"];

/// Issue 14's anchor targets on scenarios 1–3: median per-query ratios and per-map
/// preparation ratios against Polyanya, beside the targets.
fn print_targets(cases: &[Case], times: &[MapTimes]) {
    let (mut ex, mut def, mut search, mut prep) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (case, t) in cases.iter().zip(times) {
        if !TARGET_MAPS.contains(&case.name.as_str()) {
            continue;
        }
        prep.push((
            case.name.as_str(),
            median_ms(&t.prepare).0 / median_ms(&t.mesh).0,
        ));
        for qt in &t.queries {
            let pa = median_ms(&qt.polyanya).0;
            ex.push(median_ms(&qt.exact).0 / pa);
            def.push(median_ms(&qt.default).0 / pa);
            search.push(StageMedians::of(&qt.exact_stages.borrow()).search / pa);
        }
    }
    println!();
    println!(
        "issue 14's targets, scenarios 1–3 ({} queries): median exact/Polyanya {:.1}× (target ≤ 6×), \
         default/Polyanya {:.1}× (≤ 25×); the exact search alone {:.1}×",
        ex.len(),
        median(ex),
        median(def),
        median(search)
    );
    let prep: Vec<String> = prep
        .iter()
        .map(|(name, r)| format!("{name} {r:.1}×"))
        .collect();
    println!(
        "preparation/Polyanya's mesh build: {} (target ≤ 2×)",
        prep.join(", ")
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(500));
    targets = anchors
}
criterion_main!(benches);
