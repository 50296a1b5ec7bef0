//! Scenario files (design.md §3): a map, the robot, the mDP tolerance, queries, and obstacles
//! discovered later. CLI flags override what a file says.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::input::{TextFormat, check_nesting, read_text};
use super::{
    InputLimits, LoadOptions, MapError, OccupancyMap, UnknownCells, image_map_from_bytes_with,
    load_map_with,
};
use crate::geometry::Point;
use crate::units::fmt_nums;

/// The built-in default scenario, compiled into the binary so `gullpath` runs from any directory.
const BUILTIN_TOML: &str = include_str!("../../maps/default.toml");
/// The map the built-in scenario names (`generated/map_s1.png`).
const BUILTIN_MAP_NAME: &str = "generated/map_s1.png";
const BUILTIN_MAP: &[u8] = include_bytes!("../../maps/generated/map_s1.png");

/// Robot radius when neither the scenario nor the command line gives one, m.
pub const DEFAULT_ROBOT_RADIUS: f64 = 0.5;

/// The mDP tolerance ε: a length, or `auto` = the robot diameter (the paper's coupling of ε to
/// the robot size, §6.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Epsilon {
    Auto,
    Metres(f64),
}

impl Epsilon {
    /// The tolerance in metres for a robot of radius `robot_radius`.
    pub fn resolve(self, robot_radius: f64) -> f64 {
        match self {
            Epsilon::Auto => 2.0 * robot_radius,
            Epsilon::Metres(e) => e,
        }
    }

    pub fn is_auto(self) -> bool {
        self == Epsilon::Auto
    }
}

impl std::str::FromStr for Epsilon {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.eq_ignore_ascii_case("auto") {
            return Ok(Epsilon::Auto);
        }
        s.parse::<f64>()
            .map(Epsilon::Metres)
            .map_err(|_| format!("'{s}' is neither a length in metres nor 'auto'"))
    }
}

/// Where a scenario's map comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum MapSource {
    File(PathBuf),
    /// Compiled into the binary.
    Embedded {
        name: &'static str,
        bytes: &'static [u8],
    },
}

impl MapSource {
    /// The path used in messages.
    pub fn label(&self) -> PathBuf {
        match self {
            MapSource::File(p) => p.clone(),
            MapSource::Embedded { name, .. } => PathBuf::from(format!("<built-in>/{name}")),
        }
    }
}

/// One start/goal pair, in world metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Query {
    pub start: Point,
    pub goal: Point,
}

impl Query {
    /// The query from `start` to `goal`.
    pub const fn new(start: Point, goal: Point) -> Query {
        Query { start, goal }
    }
}

/// A scenario: everything a planning run needs besides the algorithm parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub name: String,
    pub map: MapSource,
    /// m/px for images and Moving AI maps (ROS maps carry their own).
    pub resolution: Option<f64>,
    pub robot_radius: f64,
    pub epsilon: Epsilon,
    pub threshold: Option<u8>,
    pub unknown: Option<UnknownCells>,
    pub queries: Vec<Query>,
    /// Polygons (counter-clockwise or not) that appear after the first plan (Scenario 3).
    pub added_obstacles: Vec<Vec<Point>>,
    /// Run the paper's pipeline as published (`paper = true`): one ε for every obstacle, no
    /// refinement, no tightening.
    pub paper: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: Option<String>,
    map: String,
    resolution: Option<f64>,
    robot_radius: Option<f64>,
    epsilon: Option<EpsilonField>,
    threshold: Option<u8>,
    unknown: Option<UnknownCells>,
    #[serde(default)]
    paper: bool,
    #[serde(default)]
    query: Vec<QueryFile>,
    #[serde(default)]
    added_obstacle: Vec<AddedObstacleFile>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum EpsilonField {
    Metres(f64),
    Word(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct QueryFile {
    // Vectors, not [f64; 2]: a third value must be an error, not dropped.
    start: Vec<f64>,
    goal: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AddedObstacleFile {
    polygon: Vec<Vec<f64>>,
}

impl Scenario {
    /// A plain map file used as a scenario with default values and no queries.
    pub fn for_map(path: &Path) -> Scenario {
        Scenario {
            name: path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("map")
                .to_string(),
            map: MapSource::File(path.to_path_buf()),
            resolution: None,
            robot_radius: DEFAULT_ROBOT_RADIUS,
            epsilon: Epsilon::Auto,
            threshold: None,
            unknown: None,
            queries: vec![],
            added_obstacles: vec![],
            paper: false,
        }
    }

    /// A scenario `.toml` file, or any map file as [`Scenario::for_map`].
    pub fn load(path: &Path) -> Result<Scenario, MapError> {
        Self::load_with(path, &InputLimits::default())
    }

    /// [`Scenario::load`] with explicit input limits (a regular file; text size and nesting).
    pub fn load_with(path: &Path, limits: &InputLimits) -> Result<Scenario, MapError> {
        let is_toml = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        if !is_toml {
            return Ok(Scenario::for_map(path));
        }
        let text = read_text(path, limits, |reason| MapError::Scenario {
            path: path.to_path_buf(),
            reason,
        })?;
        let base = path.parent().unwrap_or_else(|| Path::new("."));
        Self::from_toml_str(path, &text, base, limits)
    }

    /// A scenario from TOML `text` (`path` names it in errors), its map resolved beside `base`;
    /// the text's size and nesting are checked before parsing.
    pub fn from_toml_str(
        path: &Path,
        text: &str,
        base: &Path,
        limits: &InputLimits,
    ) -> Result<Scenario, MapError> {
        if text.len() as u64 > limits.max_text_bytes {
            return Err(MapError::TooLarge {
                path: path.to_path_buf(),
                bytes: text.len() as u64,
                max: limits.max_text_bytes,
            });
        }
        check_nesting(path, text, TextFormat::Toml, limits.max_nesting)?;
        Self::from_toml(path, text, |map| MapSource::File(base.join(map)))
    }

    /// The built-in default scenario (map compiled into the binary).
    pub fn builtin() -> Scenario {
        Self::from_toml(Path::new("<built-in>/default.toml"), BUILTIN_TOML, |map| {
            if map == BUILTIN_MAP_NAME {
                MapSource::Embedded {
                    name: BUILTIN_MAP_NAME,
                    bytes: BUILTIN_MAP,
                }
            } else {
                MapSource::File(PathBuf::from(map))
            }
        })
        .expect("the built-in scenario is valid (checked by a unit test)")
    }

    fn from_toml(
        path: &Path,
        text: &str,
        resolve_map: impl Fn(&str) -> MapSource,
    ) -> Result<Scenario, MapError> {
        let bad = |reason: String| MapError::Scenario {
            path: path.to_path_buf(),
            reason,
        };
        let file: ScenarioFile = toml::from_str(text).map_err(|e| bad(one_line(&e.to_string())))?;
        let epsilon = match file.epsilon {
            None => Epsilon::Auto,
            Some(EpsilonField::Metres(e)) => Epsilon::Metres(e),
            Some(EpsilonField::Word(w)) => w
                .parse()
                .map_err(|e: String| bad(format!("epsilon: {e}")))?,
        };
        let point = |xy: &[f64], what: &dyn Fn() -> String| -> Result<Point, MapError> {
            if xy.len() != 2 {
                return Err(bad(format!(
                    "{} must be [x, y], got {} value{} {}",
                    what(),
                    xy.len(),
                    if xy.len() == 1 { "" } else { "s" },
                    fmt_nums(xy)
                )));
            }
            let p = Point::new(xy[0], xy[1]);
            if p.is_finite() {
                Ok(p)
            } else {
                Err(bad(format!(
                    "{} {} is not a finite point",
                    what(),
                    fmt_nums(xy)
                )))
            }
        };
        let queries = file
            .query
            .iter()
            .enumerate()
            .map(|(k, q)| {
                Ok(Query {
                    start: point(&q.start, &|| format!("query {} start", k + 1))?,
                    goal: point(&q.goal, &|| format!("query {} goal", k + 1))?,
                })
            })
            .collect::<Result<Vec<_>, MapError>>()?;
        let added_obstacles = file
            .added_obstacle
            .iter()
            .enumerate()
            .map(|(k, o)| {
                if o.polygon.len() < 3 {
                    return Err(bad(format!(
                        "added_obstacle {k} has {} points, a polygon needs at least 3",
                        o.polygon.len()
                    )));
                }
                o.polygon
                    .iter()
                    .enumerate()
                    .map(|(j, xy)| point(xy, &|| format!("added_obstacle {k} point {}", j + 1)))
                    .collect()
            })
            .collect::<Result<Vec<_>, MapError>>()?;
        Ok(Scenario {
            name: file.name.unwrap_or_else(|| {
                path.file_stem()
                    .and_then(|s| s.to_str())
                    .unwrap_or("scenario")
                    .to_string()
            }),
            map: resolve_map(&file.map),
            resolution: file.resolution,
            robot_radius: file.robot_radius.unwrap_or(DEFAULT_ROBOT_RADIUS),
            epsilon,
            threshold: file.threshold,
            unknown: file.unknown,
            queries,
            added_obstacles,
            paper: file.paper,
        })
    }

    /// The load options the scenario itself asks for (its resolution, threshold and unknown
    /// rule, defaults elsewhere).
    pub fn load_options(&self) -> LoadOptions {
        LoadOptions {
            threshold: self.threshold.unwrap_or(super::DEFAULT_THRESHOLD),
            unknown: self.unknown.unwrap_or_default(),
            resolution: self.resolution,
        }
    }

    /// Reads the scenario's map with `opts` (whose fields, when set by the caller, win over the
    /// scenario's own).
    pub fn load_map(&self, opts: &LoadOptions) -> Result<OccupancyMap, MapError> {
        self.load_map_with(opts, &InputLimits::default())
    }

    /// [`Scenario::load_map`] with explicit input limits.
    pub fn load_map_with(
        &self,
        opts: &LoadOptions,
        limits: &InputLimits,
    ) -> Result<OccupancyMap, MapError> {
        match &self.map {
            MapSource::File(path) => load_map_with(path, opts, limits),
            MapSource::Embedded { name, bytes } => image_map_from_bytes_with(
                Path::new(name),
                bytes,
                opts.resolution.unwrap_or(super::DEFAULT_IMAGE_RESOLUTION),
                Point::ZERO,
                opts.threshold,
                limits,
            ),
        }
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_scenario_parses_and_loads() {
        let s = Scenario::builtin();
        assert!(!s.queries.is_empty());
        let m = s.load_map(&s.load_options()).unwrap();
        assert_eq!((m.width(), m.height()), (1100, 700));
    }

    #[test]
    fn epsilon_accepts_number_or_auto() {
        let t = |eps: &str| {
            Scenario::from_toml(
                Path::new("t.toml"),
                &format!("map = \"m.png\"\nrobot_radius = 0.4\nepsilon = {eps}\n"),
                |m| MapSource::File(m.into()),
            )
        };
        assert_eq!(t("1.5").unwrap().epsilon, Epsilon::Metres(1.5));
        assert_eq!(t("\"auto\"").unwrap().epsilon.resolve(0.4), 0.8);
        assert!(t("\"big\"").unwrap_err().to_string().contains("'big'"));
    }

    #[test]
    fn unknown_keys_and_short_polygons_are_rejected() {
        let parse = |text: &str| {
            Scenario::from_toml(Path::new("t.toml"), text, |m| MapSource::File(m.into()))
        };
        assert!(parse("map = \"m.png\"\nrobot_radios = 1\n").is_err());
        let e = parse("map = \"m.png\"\n[[added_obstacle]]\npolygon = [[0.0, 0.0], [1.0, 0.0]]\n");
        assert!(e.unwrap_err().to_string().contains("at least 3"));
    }

    #[test]
    fn a_third_coordinate_names_the_query() {
        let parse = |text: &str| {
            Scenario::from_toml(Path::new("t.toml"), text, |m| MapSource::File(m.into()))
        };
        let q = "map = \"m.png\"\n[[query]]\nstart = [1.0, 1.0]\ngoal = [2.0, 2.0]\n[[query]]\n";
        let e = parse(&format!("{q}start = [0.5, 0.5, 99.0]\ngoal = [3.0, 3.0]\n")).unwrap_err();
        let e = e.to_string();
        assert!(
            e.contains("t.toml")
                && e.contains("query 2 start must be [x, y], got 3 values [0.5, 0.5, 99]"),
            "{e}"
        );
        let e = parse(&format!("{q}start = [0.5, 0.5]\ngoal = [3.0]\n")).unwrap_err();
        assert!(
            e.to_string()
                .contains("query 2 goal must be [x, y], got 1 value [3]"),
            "{e}"
        );
        let e = parse(
            "map = \"m.png\"\n[[added_obstacle]]\npolygon = [[0.0, 0.0], [1.0, 0.0], [1.0]]\n",
        );
        assert!(
            e.unwrap_err()
                .to_string()
                .contains("added_obstacle 0 point 3")
        );
        assert_eq!(
            parse(&format!("{q}start = [0.5, 0.5]\ngoal = [3.0, 3.0]\n"))
                .unwrap()
                .queries
                .len(),
            2
        );
    }

    #[test]
    fn deep_toml_is_refused_before_parsing() {
        let t = std::time::Instant::now();
        let text = format!("map = \"m.png\"\nx = {}", "[".repeat(150_000));
        let lim = InputLimits::default();
        let e = Scenario::from_toml_str(Path::new("d.toml"), &text, Path::new("."), &lim);
        assert!(
            e.unwrap_err()
                .to_string()
                .contains("d.toml:2: nested more than 64")
        );
        assert!(t.elapsed().as_secs_f64() < 1.0);
    }
}
