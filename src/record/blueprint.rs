//! The blueprints stored in each recording: which views show which entities.
//!
//! A plan recording opens on tabs: the overview (every stage at once, the plots, the
//! configuration and the log, as before) and one tab per stage, each a 2D view of the map, the
//! start and goal and only that stage's entities ([`tabs`]), so the tab is the step. The stage-5
//! and stage-6 tabs have their plot beside the map; a plot follows the time panel's timeline
//! (Rerun 0.36.3 has no per-view timeline), so they read best with the time panel on
//! `iteration` and `arc_length_mm`. The context every stage view draws (map, start, goal) is
//! static and the stages' geometry is also on those timelines (see `stages.rs`), so each tab
//! draws whichever timeline is selected.
//!
//! `GULLPATH_BLUEPRINT_TAB=KEY` (a hidden switch for `ci/stage_shots.sh`) makes tab `KEY`
//! ([`Tab::key`]: `overview`, `0`, `2`, `2c`, `3`, `4`, `5`, `6`, `7`, `baseline`) the active
//! one, puts the time panel on that tab's timeline and collapses the side panels.

use rerun::RecordingStream;
use rerun::blueprint::components::{PanelState, PlayState};
use rerun::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Grid, Horizontal,
    SelectionPanel, Spatial2DView, Tabs, TextDocumentView, TextLogView, TimePanel, TimeSeriesView,
    Vertical,
};

use super::{entity, planner_entity, timeline};
use crate::pipeline::Prepared;

/// The environment variable that picks the active tab.
pub const TAB_ENV: &str = "GULLPATH_BLUEPRINT_TAB";

/// What a recording holds, and so which tabs its blueprint has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind<'a> {
    /// `plan` and the default run: stages 0–6.
    Plan,
    /// `replan`: stages 0–6 and the replan (7–8).
    Replan,
    /// `plan --planner NAME`: stages 0–3 (the model drawn for reference) and the baseline.
    Baseline(&'a str),
    /// `approx --rrd`: the contours and the polygons per ε.
    Approx,
}

/// The counts the stage tabs' names carry, from the prepared map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Counts {
    pub obstacles: usize,
    pub contour_points: usize,
    pub epsilon: f64,
    pub dp_vertices: usize,
    pub mdp_vertices: usize,
    pub redundant_ratio: f64,
    pub robot_radius: f64,
    pub cspace_polygons: usize,
    pub cspace_vertices: usize,
    pub lines: usize,
    pub cells: usize,
    pub edges: usize,
}

impl Counts {
    pub fn of(p: &Prepared) -> Counts {
        let (mdp_vertices, redundant_ratio) = crate::approx::totals(&p.approx);
        Counts {
            obstacles: p.obstacles.len(),
            contour_points: p.obstacles.iter().map(|o| o.contour_points()).sum(),
            epsilon: p.epsilon,
            dp_vertices: p.approx.iter().map(|a| a.dp_vertices()).sum(),
            mdp_vertices,
            redundant_ratio,
            robot_radius: p.cspace.robot_radius,
            cspace_polygons: p.cspace.obstacles.len(),
            cspace_vertices: p
                .cspace
                .obstacles
                .iter()
                .map(|o| o.polygon.vertex_count())
                .sum(),
            lines: p.maklink.lines.len(),
            cells: p.maklink.cells.len(),
            edges: p.maklink.edge_count(),
        }
    }
}

/// A plot beside a stage's map view.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    pub name: &'static str,
    /// The plotted subtree (`/plots/...`).
    pub origin: &'static str,
}

/// One tab of a plan recording's blueprint.
#[derive(Debug, Clone, PartialEq)]
pub struct Tab {
    /// How `GULLPATH_BLUEPRINT_TAB` and `ci/stage_shots.sh` name it: the stage number (`2c` the
    /// configuration space, `7` a replan's update), `overview` or `baseline`.
    pub key: &'static str,
    pub name: String,
    /// The map view's query expressions (`+ /world/map`, `+ /world/mdp/**`, …).
    pub contents: Vec<String>,
    pub plot: Option<Plot>,
    /// The timeline the tab reads best on.
    pub timeline: &'static str,
}

impl Tab {
    /// Whether the tab's map view or plot shows the entity at `path` (no leading slash).
    pub fn shows(&self, path: &str) -> bool {
        covers(&self.contents, "/", path)
            || self
                .plot
                .as_ref()
                .is_some_and(|p| covers(&["$origin/**".to_string()], p.origin, path))
    }
}

/// Whether query expressions (`+ /a/b`, `+ /a/**`, `- /a/c/**`, `$origin`) include the entity
/// at `path`: some `+` rule matches and no `-` rule does (the subset of Rerun's rules used
/// here).
pub fn covers(contents: &[String], origin: &str, path: &str) -> bool {
    let path = format!("/{}", path.trim_start_matches('/'));
    let origin = origin.trim_end_matches('/');
    let matches = |rule: &str| {
        let rule = rule.replace("$origin", origin);
        let rule = if rule.starts_with("//") {
            &rule[1..]
        } else {
            &rule
        };
        match rule.strip_suffix("/**") {
            Some(prefix) => {
                prefix.is_empty() || path == prefix || path.starts_with(&format!("{prefix}/"))
            }
            None => path == rule,
        }
    };
    let mut included = false;
    for c in contents {
        let c = c.trim();
        if let Some(rule) = c.strip_prefix('-') {
            if matches(rule.trim()) {
                return false;
            }
        } else if matches(c.strip_prefix('+').unwrap_or(c).trim()) {
            included = true;
        }
    }
    included
}

fn inc(path: &str) -> String {
    format!("+ /{path}")
}

fn tree(path: &str) -> String {
    format!("+ /{path}/**")
}

/// What every stage view draws under its own entities: the y-flip of `world`, the map, start
/// and goal.
fn context() -> Vec<String> {
    [entity::WORLD, entity::MAP, entity::START, entity::GOAL]
        .into_iter()
        .map(inc)
        .collect()
}

fn stage_tab(key: &'static str, name: String, own: &[String]) -> Tab {
    let mut contents = context();
    contents.extend(own.iter().cloned());
    Tab {
        key,
        name,
        contents,
        plot: None,
        timeline: timeline::STAGE,
    }
}

/// The tabs of a recording of `kind`, the overview first; `counts` name the stages' sizes.
pub fn tabs(kind: Kind<'_>, counts: Option<&Counts>) -> Vec<Tab> {
    let cspace = tree(entity::CSPACE);
    let maklink = tree("world/maklink");
    let mut out = vec![Tab {
        key: "overview",
        name: "overview".into(),
        contents: vec![tree(entity::WORLD)],
        plot: None,
        timeline: timeline::STAGE,
    }];
    out.push(stage_tab(
        "0",
        match counts {
            Some(c) => format!(
                "0–1 contours: {} obstacles, {} points",
                c.obstacles, c.contour_points
            ),
            None => "0–1 map & contours".into(),
        },
        &[tree(entity::CONTOURS)],
    ));
    let mut polygons = stage_tab(
        "2",
        match counts {
            Some(c) => format!(
                "2 DP/mDP ε = {} m: {} / {} vertices, +{:.1} % area",
                c.epsilon,
                c.dp_vertices,
                c.mdp_vertices,
                c.redundant_ratio * 100.0
            ),
            None => "2 DP / mDP per ε (epsilon_step timeline)".into(),
        },
        &[tree(entity::DP), tree(entity::MDP)],
    );
    if kind == Kind::Approx {
        polygons.timeline = timeline::EPSILON_STEP;
        out.push(polygons);
        return out;
    }
    out.push(polygons);
    out.push(stage_tab(
        "2c",
        match counts {
            Some(c) => format!(
                "2 c-space R = {} m: {} polygons",
                c.robot_radius, c.cspace_polygons
            ),
            None => "2 c-space".into(),
        },
        std::slice::from_ref(&cspace),
    ));
    out.push(stage_tab(
        "3",
        match counts {
            Some(c) => format!("3 Maklink: {} lines, {} cells", c.lines, c.cells),
            None => "3 Maklink".into(),
        },
        &[cspace.clone(), maklink.clone()],
    ));
    if let Kind::Baseline(name) = kind {
        out.push(stage_tab(
            "baseline",
            format!("baseline {name}: path, search range"),
            &[cspace.clone(), tree("world/baselines")],
        ));
        return out;
    }
    out.push(stage_tab(
        "4",
        "4 route & corridors".into(),
        &[cspace.clone(), tree(entity::ROUTE), tree(entity::REFERENCE)],
    ));
    out.push(Tab {
        plot: Some(Plot {
            name: "convergence (m)",
            origin: "/plots/optimize",
        }),
        timeline: timeline::ITERATION,
        ..stage_tab(
            "5",
            "5 optimiser (iteration)".into(),
            &[
                cspace.clone(),
                inc(entity::ROUTE),
                tree("world/optimize"),
                inc(entity::OPTIMIZED),
                inc(entity::TIGHTENED),
            ],
        )
    });
    out.push(Tab {
        plot: Some(Plot {
            name: "curvature (1/m)",
            origin: "/plots/trajectory",
        }),
        timeline: timeline::ARC_LENGTH,
        ..stage_tab(
            "6",
            "6 trajectory (arc_length_mm)".into(),
            &[
                cspace.clone(),
                inc(entity::TIGHTENED),
                tree(entity::TRAJECTORY),
            ],
        )
    });
    if kind == Kind::Replan {
        out.push(stage_tab(
            "7",
            "7–8 replan".into(),
            &[
                cspace,
                inc(entity::ADDED_OBSTACLES),
                maklink,
                tree(entity::ROUTE),
            ],
        ));
    }
    out
}

/// The tab `GULLPATH_BLUEPRINT_TAB` asks for, if any (a warning on stderr for an unknown key).
fn requested_tab(tabs: &[Tab]) -> Option<usize> {
    let key = std::env::var(TAB_ENV).ok()?;
    let found = tabs.iter().position(|t| t.key == key);
    if found.is_none() {
        let keys: Vec<&str> = tabs.iter().map(|t| t.key).collect();
        eprintln!(
            "warning: {TAB_ENV}={key}: this recording has no such tab ({})",
            keys.join(", ")
        );
    }
    found
}

/// A container's blueprint path (`/container/<uuid>`). Rerun 0.36.3 keeps a container's id
/// private (only a view's path is public), so it is read from the container's `Debug` text,
/// whose first field is the id; `None` if that ever changes.
fn container_path(container: &impl std::fmt::Debug) -> Option<String> {
    let text = format!("{container:?}");
    let start = text.find("id: ")? + 4;
    let id = text.get(start..start + 36)?;
    let ok = id.char_indices().all(|(i, c)| match i {
        8 | 13 | 18 | 23 => c == '-',
        _ => c.is_ascii_hexdigit(),
    });
    ok.then(|| format!("/container/{id}"))
}

/// A tab as a blueprint item, with its path (for the active tab).
fn tab_item(tab: &Tab, kind: Kind<'_>) -> (ContainerLike, Option<String>) {
    let map = Spatial2DView::new(tab.name.as_str())
        .with_origin("/")
        .with_contents(tab.contents.clone());
    if tab.key == "overview" {
        let mut side: Vec<ContainerLike> = vec![
            TextDocumentView::new("configuration")
                .with_origin(format!("/{}", entity::CONFIGURATION))
                .into(),
        ];
        if kind != Kind::Approx {
            side.push(
                TimeSeriesView::new("convergence (m)")
                    .with_origin("/plots/optimize")
                    .into(),
            );
            side.push(
                TimeSeriesView::new("curvature (1/m)")
                    .with_origin("/plots/trajectory")
                    .into(),
            );
        }
        side.push(
            TextLogView::new("log")
                .with_origin(format!("/{}", entity::LOG))
                .into(),
        );
        let h = Horizontal::new([map.into(), Vertical::new(side).into()])
            .with_name("overview")
            .with_column_shares([3.0, 1.0]);
        let path = container_path(&h);
        return (h.into(), path);
    }
    match &tab.plot {
        None => {
            let item: ContainerLike = map.into();
            let path = match &item {
                ContainerLike::View(v) => Some(v.blueprint_path().to_string()),
                _ => None,
            };
            (item, path)
        }
        Some(plot) => {
            let h = Horizontal::new([
                map.into(),
                TimeSeriesView::new(plot.name)
                    .with_origin(plot.origin)
                    .into(),
            ])
            .with_name(tab.name.as_str())
            .with_column_shares([2.0, 1.0]);
            let path = container_path(&h);
            (h.into(), path)
        }
    }
}

/// The blueprint of a recording of `kind`: the tabs of [`tabs`], the time panel on `stage`
/// (collapsed to its controls, the cursor at the end), the selection panel collapsed; with `GULLPATH_BLUEPRINT_TAB`,
/// that tab active on its own timeline and the blueprint panel collapsed too.
pub fn send_blueprint(
    rec: &RecordingStream,
    kind: Kind<'_>,
    counts: Option<&Counts>,
) -> rerun::RecordingStreamResult<()> {
    let tabs = tabs(kind, counts);
    let active = requested_tab(&tabs);
    let mut paths = Vec::new();
    let mut items = Vec::new();
    for t in &tabs {
        let (item, path) = tab_item(t, kind);
        items.push(item);
        paths.push(path);
    }
    let mut root = Tabs::new(items);
    if let Some(path) = active.and_then(|i| paths[i].clone()) {
        root = root.with_active_tab(path);
    }
    let timeline = active.map_or(timeline::STAGE, |i| tabs[i].timeline);
    let side = if active.is_some() {
        PanelState::Collapsed
    } else {
        PanelState::Expanded
    };
    Blueprint::new(root)
        .with_blueprint_panel(BlueprintPanel::new().with_state(side))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
        .with_time_panel(
            TimePanel::new()
                .with_timeline(timeline)
                .with_play_state(PlayState::Following)
                .with_state(PanelState::Collapsed),
        )
        .send(rec, BlueprintActivation::default())
}

/// One planner of a `compare` recording: its name and whether the method prepared its own
/// model (another ε than the scenario's), logged under its own subtree.
#[derive(Debug, Clone, Copy)]
pub struct ComparePlanner<'a> {
    pub name: &'a str,
    pub own_cspace: bool,
}

/// The `compare` blueprint: every planner's own view of the same map side by side (a grid),
/// one view with all the paths together, and the summary table and log. A method
/// configuration with its own ε shows its own configuration space instead of the scenario's.
pub fn send_compare_blueprint(
    rec: &RecordingStream,
    planners: &[ComparePlanner<'_>],
) -> rerun::RecordingStreamResult<()> {
    let context = |own_cspace: bool| {
        let mut c = context();
        if !own_cspace {
            c.push(tree(entity::CSPACE));
        }
        c
    };
    let views: Vec<_> = planners
        .iter()
        .map(|p| {
            let mut contents = context(p.own_cspace);
            contents.push(tree(&planner_entity(p.name)));
            Spatial2DView::new(p.name)
                .with_origin("/")
                .with_contents(contents)
                .into()
        })
        .collect();
    let mut all = context(false);
    all.extend(
        planners
            .iter()
            .map(|p| format!("+ /{}/path", planner_entity(p.name))),
    );
    Blueprint::new(
        Horizontal::new([
            Grid::new(views).into(),
            Vertical::new([
                Spatial2DView::new("all paths")
                    .with_origin("/")
                    .with_contents(all)
                    .into(),
                TextDocumentView::new("summary")
                    .with_origin("/summary")
                    .into(),
                TextLogView::new("log").with_origin("/log").into(),
            ])
            .with_row_shares([2.0, 1.0, 1.0])
            .into(),
        ])
        .with_column_shares([3.0, 1.2]),
    )
    .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
    .send(rec, BlueprintActivation::default())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn counts() -> Counts {
        Counts {
            obstacles: 5,
            contour_points: 812,
            epsilon: 1.0,
            dp_vertices: 30,
            mdp_vertices: 34,
            redundant_ratio: 0.21,
            robot_radius: 0.5,
            cspace_polygons: 5,
            cspace_vertices: 60,
            lines: 40,
            cells: 20,
            edges: 100,
        }
    }

    /// Every entity stages.rs logs (with `{k}` = 0 and the children it logs), and the timeline
    /// its tab is meant for.
    const STAGE_ENTITIES: &[&str] = &[
        entity::CONTOURS,
        "world/contours/0",
        "world/dp/0",
        "world/mdp/0",
        "world/cspace/0",
        entity::CSPACE_WORKSPACE,
        entity::MAKLINK_LINES,
        entity::MAKLINK_CELLS,
        entity::MAKLINK_GRAPH,
        "world/maklink/graph/nodes",
        entity::ROUTE,
        entity::ROUTE_ALTERNATIVES,
        entity::ROUTE_OPTIMUM,
        entity::REFERENCE,
        entity::EXACT_REFERENCE,
        entity::OPTIMIZE_POPULATION,
        entity::OPTIMIZE_BEST,
        entity::OPTIMIZED,
        entity::TIGHTENED,
        "world/optimize/compare/soa",
        "plots/optimize/compare/soa",
        entity::PLOT_BEST_LENGTH,
        entity::PLOT_CORRIDOR_OPTIMUM,
        entity::TRAJECTORY,
        entity::TRAJECTORY_CONTROL_POINTS,
        "world/trajectory/control_points/polygons",
        entity::TRAJECTORY_BOUNDS,
        entity::TRAJECTORY_FALLBACKS,
        entity::TRAJECTORY_WORST,
        entity::PLOT_CURVATURE,
        entity::PLOT_CURVATURE_LIMIT,
    ];

    #[test]
    fn query_rules() {
        let c = vec!["+ /world/map".to_string(), "+ /world/mdp/**".to_string()];
        assert!(covers(&c, "/", "world/map"));
        assert!(!covers(&c, "/", "world/map/x"));
        assert!(covers(&c, "/", "world/mdp"));
        assert!(covers(&c, "/", "world/mdp/3"));
        assert!(!covers(&c, "/", "world/mdpx"));
        let c = vec!["+ /world/**".to_string(), "- /world/dp/**".to_string()];
        assert!(covers(&c, "/", "world/route"));
        assert!(!covers(&c, "/", "world/dp/0"));
        let c = vec!["$origin/**".to_string()];
        assert!(covers(&c, "/plots/optimize", "plots/optimize/best_length"));
        assert!(!covers(&c, "/plots/optimize", "plots/trajectory/curvature"));
    }

    #[test]
    fn every_stage_has_a_tab_and_every_stage_entity_a_stage_view() {
        let t = tabs(Kind::Plan, Some(&counts()));
        let keys: Vec<&str> = t.iter().map(|t| t.key).collect();
        assert_eq!(keys, ["overview", "0", "2", "2c", "3", "4", "5", "6"]);
        for path in STAGE_ENTITIES {
            let stage_tabs: Vec<&str> = t[1..]
                .iter()
                .filter(|t| t.shows(path))
                .map(|t| t.key)
                .collect();
            assert!(!stage_tabs.is_empty(), "{path} is in no stage tab");
            assert!(t[0].shows(path) || path.starts_with("plots/"), "{path}");
        }
        // Each stage view draws the map, start and goal, and no other stage's own entities.
        for tab in &t[1..] {
            for p in [entity::MAP, entity::START, entity::GOAL, entity::WORLD] {
                assert!(tab.shows(p), "{} does not show {p}", tab.key);
            }
        }
        let only = |path: &str| -> Vec<&str> {
            t[1..]
                .iter()
                .filter(|t| t.shows(path))
                .map(|t| t.key)
                .collect()
        };
        assert_eq!(only("world/contours/0"), ["0"]);
        assert_eq!(only("world/mdp/0"), ["2"]);
        assert_eq!(only(entity::MAKLINK_LINES), ["3"]);
        assert_eq!(only(entity::OPTIMIZE_POPULATION), ["5"]);
        assert_eq!(only(entity::PLOT_BEST_LENGTH), ["5"]);
        assert_eq!(only(entity::TRAJECTORY_BOUNDS), ["6"]);
        assert_eq!(only(entity::PLOT_CURVATURE), ["6"]);
        // The plots' tabs read on their own timelines.
        assert_eq!(t[6].timeline, timeline::ITERATION);
        assert_eq!(t[7].timeline, timeline::ARC_LENGTH);
        // ε and the vertex counts are in the polygons tab's name.
        assert!(t[2].name.contains("ε = 1 m"), "{}", t[2].name);
        assert!(t[2].name.contains("30 / 34 vertices"), "{}", t[2].name);
    }

    #[test]
    fn replan_baseline_and_approx_tabs() {
        let t = tabs(Kind::Replan, None);
        assert_eq!(t.last().unwrap().key, "7");
        assert!(t.last().unwrap().shows(entity::ADDED_OBSTACLES));
        let t = tabs(Kind::Baseline("astar"), None);
        let last = t.last().unwrap();
        assert_eq!(last.key, "baseline");
        assert!(last.shows("world/baselines/astar/path"));
        assert!(last.shows("world/baselines/astar/visited"));
        let t = tabs(Kind::Approx, None);
        let keys: Vec<&str> = t.iter().map(|t| t.key).collect();
        assert_eq!(keys, ["overview", "0", "2"]);
    }

    #[test]
    fn a_container_tab_has_a_path() {
        let tabs = tabs(Kind::Plan, Some(&counts()));
        for tab in &tabs {
            let (_, path) = tab_item(tab, Kind::Plan);
            let path = path.unwrap_or_else(|| panic!("tab {} has no path", tab.key));
            assert!(
                path.starts_with("/container/") || path.starts_with("/view/"),
                "{path}"
            );
            assert_eq!(path.rsplit('/').next().unwrap().len(), 36, "{path}");
        }
    }
}
