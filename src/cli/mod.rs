//! The `gullpath` command line: raw clap arguments, validated into a run in one step.
//! Errors are one line on stderr; exit 2 for bad input, 1 for a planning failure.

/// `writeln!` into a command's stdout text (a `String`: it cannot fail), printed at the end
/// through [`outputs::print`].
macro_rules! say {
    ($out:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($out, $($arg)*);
    }};
}

mod approx;
mod baseline;
mod bench;
mod compare;
mod method_args;
mod movingai;
mod optimizer_args;
mod outputs;
mod plan;
mod progress;
mod query;
mod render;
mod summary;

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use crate::map::{Epsilon, InputLimits, LoadOptions, OccupancyMap, Scenario, UnknownCells};
use crate::units::fmt_num;

/// Graph-based robot path planning after "Graph-based robot optimal path planning with
/// bio-inspired algorithms": map → contours → mDP polygons → configuration space → Maklink
/// graph → Dijkstra route → …
/// Without a subcommand, plans on the built-in default scenario and writes
/// recordings/default.rrd.
#[derive(Debug, Parser)]
#[command(name = "gullpath", version)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the pipeline on a scenario or map (the stages that exist: up to the optimized path).
    Plan(plan::PlanArgs),
    /// The ε sweep of the paper's Tables 1–2: mDP vertices and redundant-area ratio per ε.
    Approx(approx::ApproxArgs),
    /// Plan, add obstacles discovered later, update the Maklink model locally, plan again.
    Replan(plan::ReplanArgs),
    /// Grid A*, bidirectional A*, D* Lite and BFS on a Moving AI benchmark map against its
    /// .scen optima.
    Movingai(movingai::MovingaiArgs),
    /// The paper's evaluation (Tables 1–3): every planner on every scenario, N seeded runs,
    /// as Markdown, CSV and JSON.
    Bench(bench::BenchArgs),
    /// Every planner on one query in one Rerun recording, side by side.
    Compare(compare::CompareArgs),
    /// The paper's figures for one query (Figs. 8–12) as PNG and SVG: polygons per ε, the
    /// Maklink model and paths, the trajectory, convergence, each baseline, planner bars.
    Render(render::RenderArgs),
}

/// Map and robot options shared by the subcommands; each overrides the scenario's value.
#[derive(Debug, Args)]
struct MapArgs {
    /// Scenario .toml, or a map: .png/.jpg/.pgm image, ROS .yaml, Moving AI .map.
    input: PathBuf,
    /// Metres per pixel (images, Moving AI maps; ROS maps carry their own).
    #[arg(long, allow_negative_numbers = true)]
    resolution: Option<f64>,
    /// Robot radius R, metres.
    #[arg(long, allow_hyphen_values = true)]
    robot_radius: Option<f64>,
    /// mDP tolerance ε in metres, or `auto` = the robot diameter (paper §6.1).
    #[arg(long, allow_hyphen_values = true)]
    epsilon: Option<String>,
    /// Plain images: grey values below this are obstacles.
    #[arg(long, allow_negative_numbers = true)]
    threshold: Option<u8>,
    /// ROS maps: how unknown cells count.
    #[arg(long, value_enum)]
    unknown: Option<UnknownCells>,
    #[command(flatten)]
    limits: LimitArgs,
}

/// Caps on what is read (issue 15): a larger input is refused before it is decoded.
#[derive(Debug, Args)]
pub(crate) struct LimitArgs {
    /// Largest map decoded, in pixels (width × height; Moving AI cells).
    #[arg(long, default_value_t = crate::map::DEFAULT_MAX_PIXELS, allow_negative_numbers = true)]
    max_pixels: u64,
    /// Largest map image, .map or .scen file read, in bytes.
    #[arg(long, default_value_t = crate::map::DEFAULT_MAX_INPUT_BYTES, allow_negative_numbers = true)]
    max_bytes: u64,
}

impl LimitArgs {
    fn limits(&self) -> Result<InputLimits, Failure> {
        if self.max_pixels < 4 {
            return Err(bad(format!(
                "--max-pixels must be at least 4 (a 2 × 2 map), got {}",
                self.max_pixels
            )));
        }
        if self.max_bytes == 0 {
            return Err(bad("--max-bytes must be at least 1"));
        }
        Ok(InputLimits {
            max_pixels: self.max_pixels,
            max_bytes: self.max_bytes,
            ..InputLimits::default()
        })
    }
}

/// How a run failed, and so its exit code.
#[derive(Debug)]
pub enum Failure {
    /// Exit 2: a file, flag or value is wrong.
    BadInput(String),
    /// Exit 1: the input is fine but planning failed (no path, not certified).
    Planning(String),
    /// Exit 1: the input is fine but an output could not be written (disk full, permissions).
    Output(String),
    /// Exit 0, quietly: the reader of stdout went away (`gullpath … | head -1`).
    Closed,
}

impl Failure {
    /// The process exit code of this failure.
    pub fn exit_code(&self) -> u8 {
        match self {
            Failure::BadInput(_) => 2,
            Failure::Planning(_) | Failure::Output(_) => 1,
            Failure::Closed => 0,
        }
    }

    fn message(&self) -> &str {
        match self {
            Failure::BadInput(m) | Failure::Planning(m) | Failure::Output(m) => m,
            Failure::Closed => "",
        }
    }
}

impl From<crate::map::MapError> for Failure {
    fn from(e: crate::map::MapError) -> Self {
        Failure::BadInput(e.to_string())
    }
}

impl From<crate::approx::ApproxError> for Failure {
    fn from(e: crate::approx::ApproxError) -> Self {
        Failure::BadInput(e.to_string())
    }
}

impl From<crate::pipeline::PrepareError> for Failure {
    fn from(e: crate::pipeline::PrepareError) -> Self {
        Failure::BadInput(e.to_string())
    }
}

impl From<crate::record::RecordError> for Failure {
    fn from(e: crate::record::RecordError) -> Self {
        match e {
            crate::record::RecordError::Output(e) => e.into(),
            e => Failure::Output(e.to_string()),
        }
    }
}

impl From<crate::render::RenderError> for Failure {
    fn from(e: crate::render::RenderError) -> Self {
        match e {
            crate::render::RenderError::Output(e) => e.into(),
            e => Failure::Output(e.to_string()),
        }
    }
}

fn bad(msg: impl Into<String>) -> Failure {
    Failure::BadInput(msg.into())
}

/// An output that could not be written: exit 1, naming the file.
fn output_failed(path: &std::path::Path, e: impl std::fmt::Display) -> Failure {
    Failure::Output(format!("cannot write {}: {e}", path.display()))
}

/// The one place a failed query becomes a message: the start or goal outside the configuration
/// space is bad input (with the hint that a coarse ε may be the cause), no path is a planning
/// failure.
fn plan_failure(e: crate::pipeline::PlanError, epsilon: f64) -> Failure {
    use crate::pipeline::PlanError;
    match e {
        PlanError::Route(e) => bad(format!(
            "{e}; at ε = {epsilon} m the mDP polygons may cover it: try a smaller --epsilon"
        )),
        PlanError::NoPath { .. } => Failure::Planning(e.to_string()),
        PlanError::Config(e) => bad(format!("--{e}")),
        PlanError::Prepare(e) => bad(e.to_string()),
    }
}

/// Largest robot radius or ε, m: beyond any map this tool can load.
const MAX_LENGTH: f64 = 1e6;

/// A resolution (m/px) the geometry's tolerances hold at, named `name` in the message.
fn check_resolution(name: &str, r: f64) -> Result<(), Failure> {
    let (lo, hi) = crate::map::RESOLUTION_RANGE;
    if r.is_finite() && (lo..=hi).contains(&r) {
        return Ok(());
    }
    let why = if r.is_finite() && r > 0.0 {
        format!("within [{}, {}] m/px", fmt_num(lo), fmt_num(hi))
    } else {
        "a positive number of metres per pixel".to_string()
    };
    Err(bad(format!("{name} must be {why}, got {}", fmt_num(r))))
}

/// A scenario with the command line's overrides applied and checked.
struct Resolved {
    scenario: Scenario,
    robot_radius: f64,
    epsilon: Epsilon,
    load: LoadOptions,
    limits: InputLimits,
}

impl Resolved {
    fn new(scenario: Scenario, args: Option<&MapArgs>) -> Result<Resolved, Failure> {
        let robot_radius = args
            .and_then(|a| a.robot_radius)
            .unwrap_or(scenario.robot_radius);
        if !(robot_radius.is_finite() && (0.0..=MAX_LENGTH).contains(&robot_radius)) {
            return Err(bad(format!(
                "--robot-radius must be a length in [0, {}] m, got {}",
                fmt_num(MAX_LENGTH),
                fmt_num(robot_radius)
            )));
        }
        let epsilon = match args.and_then(|a| a.epsilon.as_deref()) {
            Some(text) => text
                .parse::<Epsilon>()
                .map_err(|e| bad(format!("--epsilon: {e}")))?,
            None => scenario.epsilon,
        };
        let eps = epsilon.resolve(robot_radius);
        if !(eps.is_finite() && eps > 0.0 && eps <= MAX_LENGTH) {
            let why = if epsilon.is_auto() {
                " (auto = robot diameter; give a length when the robot radius is 0)".to_string()
            } else {
                String::new()
            };
            return Err(bad(format!(
                "--epsilon must be a length in (0, {}] m, got {}{why}",
                fmt_num(MAX_LENGTH),
                fmt_num(eps)
            )));
        }
        let flag = args.and_then(|a| a.resolution);
        if let Some(r) = flag {
            check_resolution("--resolution", r)?;
        }
        // A scenario's own resolution is checked by the loader, naming the map.
        let resolution = flag.or(scenario.resolution);
        let limits = match args {
            Some(a) => a.limits.limits()?,
            None => InputLimits::default(),
        };
        let load = LoadOptions {
            threshold: args
                .and_then(|a| a.threshold)
                .or(scenario.threshold)
                .unwrap_or(crate::map::DEFAULT_THRESHOLD),
            unknown: args
                .and_then(|a| a.unknown)
                .or(scenario.unknown)
                .unwrap_or_default(),
            resolution,
        };
        Ok(Resolved {
            scenario,
            robot_radius,
            epsilon,
            load,
            limits,
        })
    }

    /// The method's defaults for this scenario's robot and ε.
    fn method_config(&self) -> crate::pipeline::MethodConfig {
        let mut c = crate::pipeline::MethodConfig::new(self.robot_radius);
        c.epsilon = self.epsilon;
        c.paper = self.scenario.paper;
        c
    }

    /// The scenario (or map) `path` with its own settings, read within `limits`.
    fn read(path: &std::path::Path, limits: &InputLimits) -> Result<Resolved, Failure> {
        let mut resolved = Self::new(Scenario::load_with(path, limits)?, None)?;
        resolved.limits = *limits;
        Ok(resolved)
    }

    fn from_args(args: &MapArgs) -> Result<Resolved, Failure> {
        let scenario = Scenario::load_with(&args.input, &args.limits.limits()?)?;
        Self::new(scenario, Some(args))
    }

    /// Loads and checks the map; returns it with the load time in ms.
    fn load_map(&self) -> Result<(OccupancyMap, f64), Failure> {
        let t = std::time::Instant::now();
        let map = self.scenario.load_map_with(&self.load, &self.limits)?;
        let ms = t.elapsed().as_secs_f64() * 1e3;
        map.check_plannable(&self.scenario.map.label())?;
        Ok((map, ms))
    }
}

/// Parses the command line and runs it; the binary's whole `main`.
pub fn main() -> ExitCode {
    // Before any output exists: Ctrl-C or SIGTERM removes every temporary file.
    if let Err(e) = crate::output::install_signal_cleanup() {
        let _ = writeln!(std::io::stderr(), "warning: {e}");
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                e.exit();
            }
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("bad arguments");
            let _ = writeln!(std::io::stderr(), "{}", first.trim());
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        None => plan::run_default(),
        Some(Command::Plan(args)) => plan::run(&args),
        Some(Command::Approx(args)) => approx::run(&args),
        Some(Command::Replan(args)) => plan::run_replan(&args),
        Some(Command::Movingai(args)) => movingai::run(&args),
        Some(Command::Bench(args)) => bench::run(&args),
        Some(Command::Compare(args)) => compare::run(&args),
        Some(Command::Render(args)) => render::run(&args),
    };
    match result {
        Ok(()) | Err(Failure::Closed) => ExitCode::SUCCESS,
        Err(f) => {
            // Not eprintln!: a closed or full stderr must not panic either.
            let _ = writeln!(std::io::stderr(), "error: {}", one_line(f.message()));
            ExitCode::from(f.exit_code())
        }
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}
