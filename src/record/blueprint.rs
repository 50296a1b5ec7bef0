//! The blueprints stored in each recording: which views show which entities.

use rerun::RecordingStream;

use super::{planner_entity, timeline};

/// The `compare` blueprint: every planner's own view of the same map side by side (a grid),
/// one view with all the paths together, and the summary table and log.
pub fn send_compare_blueprint(
    rec: &RecordingStream,
    names: &[&str],
) -> rerun::RecordingStreamResult<()> {
    use rerun::blueprint::{
        Blueprint, BlueprintActivation, Grid, Horizontal, Spatial2DView, TextDocumentView,
        TextLogView, Vertical,
    };
    let context = [
        "/world",
        "/world/map",
        "/world/cspace/**",
        "/world/start",
        "/world/goal",
    ];
    let views: Vec<_> = names
        .iter()
        .map(|n| {
            let own = format!("{}/**", planner_entity(n));
            let mut contents: Vec<String> = context.iter().map(|s| s.to_string()).collect();
            contents.push(format!("/{own}"));
            Spatial2DView::new(*n)
                .with_origin("/")
                .with_contents(contents)
                .into()
        })
        .collect();
    let mut all: Vec<String> = context.iter().map(|s| s.to_string()).collect();
    all.extend(names.iter().map(|n| format!("/{}/path", planner_entity(n))));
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
    .send(rec, BlueprintActivation::default())
}

pub fn send_blueprint(rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
    use rerun::blueprint::{
        Blueprint, BlueprintActivation, Horizontal, Spatial2DView, TextLogView, TimeSeriesView,
        Vertical,
    };
    Blueprint::new(
        Horizontal::new([
            Spatial2DView::new("map")
                .with_origin("/")
                .with_contents(["/world/**"])
                .into(),
            Vertical::new([
                TimeSeriesView::new("convergence (m)")
                    .with_origin("/plots/optimize")
                    .into(),
                TimeSeriesView::new("curvature (1/m)")
                    .with_origin("/plots/trajectory")
                    .into(),
                TextLogView::new("log").with_origin("/log").into(),
            ])
            .with_row_shares([1.0, 1.0, 1.0])
            .into(),
        ])
        .with_column_shares([3.0, 1.0]),
    )
    .with_time_panel(rerun::blueprint::TimePanel::new().with_timeline(timeline::STAGE))
    .send(rec, BlueprintActivation::default())
}
