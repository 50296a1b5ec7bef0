//! ROS map_server maps: a YAML file naming an image, its resolution and origin, and the
//! thresholds that turn grey values into free / occupied / unknown cells.
//!
//! With `negate: 0` a pixel of grey `v` has occupancy probability `p = (255 − v) / 255`
//! (`p = v / 255` with `negate: 1`); it is occupied if `p > occupied_thresh`, free if
//! `p < free_thresh`, unknown otherwise (the map_server rules for `trinary` and `scale`).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::image_file::decode_grey;
use super::input::{TextFormat, check_nesting, read_input, read_text};
use super::{InputLimits, MapError, OccupancyMap, UnknownCells};
use crate::geometry::Point;
use crate::units::{fmt_num, fmt_nums};

#[derive(Debug, Deserialize)]
struct RosMapYaml {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    #[serde(default)]
    negate: Flag,
    #[serde(default = "default_occupied")]
    occupied_thresh: f64,
    #[serde(default = "default_free")]
    free_thresh: f64,
    #[serde(default)]
    mode: Option<String>,
}

/// map_server writes `negate` as 0/1; some tools write true/false.
#[derive(Debug, Deserialize, Default)]
#[serde(untagged)]
enum Flag {
    #[default]
    Unset,
    Int(i64),
    Bool(bool),
}

fn default_occupied() -> f64 {
    0.65
}
fn default_free() -> f64 {
    0.196
}

pub(crate) fn load_ros_map(
    path: &Path,
    unknown: UnknownCells,
    limits: &InputLimits,
) -> Result<OccupancyMap, MapError> {
    let text = read_text(path, limits, |reason| bad(path, reason))?;
    let base = path.parent().unwrap_or_else(|| Path::new("."));
    ros_map_from_yaml(path, &text, base, unknown, limits)
}

fn bad(path: &Path, reason: String) -> MapError {
    MapError::Ros {
        path: path.to_path_buf(),
        reason,
    }
}

/// Parses ROS map YAML text (size and nesting checked before parsing).
fn parse_yaml(path: &Path, text: &str, limits: &InputLimits) -> Result<RosMapYaml, MapError> {
    if text.len() as u64 > limits.max_text_bytes {
        return Err(MapError::TooLarge {
            path: path.to_path_buf(),
            bytes: text.len() as u64,
            max: limits.max_text_bytes,
        });
    }
    check_nesting(path, text, TextFormat::Yaml, limits.max_nesting)?;
    let y: RosMapYaml =
        serde_yaml_ng::from_str(text).map_err(|e| bad(path, one_line(&e.to_string())))?;
    if y.image.trim().is_empty() {
        return Err(MapError::EmptyField {
            path: path.to_path_buf(),
            field: "image",
            hint: "it must name the map image beside the YAML (e.g. image: map.pgm)",
        });
    }
    Ok(y)
}

fn one_line(s: &str) -> String {
    let s: String = s.split_whitespace().collect::<Vec<_>>().join(" ");
    // A hostile document can make the parser quote a long stretch of it.
    if s.chars().count() > 300 {
        s.chars().take(300).collect::<String>() + "…"
    } else {
        s
    }
}

/// The image file a ROS map YAML names, resolved beside the YAML.
pub(crate) fn image_path(path: &Path, limits: &InputLimits) -> Result<PathBuf, MapError> {
    let text = read_text(path, limits, |reason| bad(path, reason))?;
    let y = parse_yaml(path, &text, limits)?;
    Ok(path
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join(&y.image))
}

/// A ROS map from its YAML `text` (`path` names it in errors); the image it names is read from
/// `base` (the YAML's folder), as a regular file within `limits`.
pub fn ros_map_from_yaml(
    path: &Path,
    text: &str,
    base: &Path,
    unknown: UnknownCells,
    limits: &InputLimits,
) -> Result<OccupancyMap, MapError> {
    let bad = |reason: String| bad(path, reason);
    let y = parse_yaml(path, text, limits)?;
    let negate = match y.negate {
        Flag::Unset | Flag::Int(0) | Flag::Bool(false) => false,
        Flag::Int(1) | Flag::Bool(true) => true,
        Flag::Int(n) => return Err(bad(format!("negate must be 0 or 1, got {n}"))),
    };
    if y.origin.len() < 2 || y.origin.len() > 3 || y.origin.iter().any(|v| !v.is_finite()) {
        return Err(bad(format!(
            "origin must be [x, y, yaw] with finite numbers, got {}",
            fmt_nums(&y.origin)
        )));
    }
    if y.origin.get(2).is_some_and(|yaw| yaw.abs() > 1e-12) {
        return Err(bad(format!(
            "origin yaw {} is not supported: only unrotated maps",
            fmt_num(y.origin[2])
        )));
    }
    let thresholds_ok = (0.0..=1.0).contains(&y.free_thresh)
        && (0.0..=1.0).contains(&y.occupied_thresh)
        && y.free_thresh <= y.occupied_thresh;
    if !thresholds_ok {
        return Err(bad(format!(
            "need 0 ≤ free_thresh ≤ occupied_thresh ≤ 1, got {} and {}",
            fmt_num(y.free_thresh),
            fmt_num(y.occupied_thresh)
        )));
    }
    match y.mode.as_deref() {
        None | Some("trinary") | Some("scale") => {}
        Some(other) => return Err(bad(format!("mode '{other}' is not supported"))),
    }
    let image_path = base.join(&y.image);
    let bytes = read_input(&image_path, limits.max_bytes)?;
    let grey = decode_grey(&image_path, &bytes, limits)?;
    let occupied = grey
        .as_raw()
        .iter()
        .map(|&v| {
            let v = f64::from(v);
            let p = if negate {
                v / 255.0
            } else {
                (255.0 - v) / 255.0
            };
            if p > y.occupied_thresh {
                true
            } else if p < y.free_thresh {
                false
            } else {
                unknown == UnknownCells::Obstacle
            }
        })
        .collect();
    OccupancyMap::new(
        path,
        grey.width() as usize,
        grey.height() as usize,
        y.resolution,
        Point::new(y.origin[0], y.origin[1]),
        occupied,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_map(dir: &Path, yaml: &str, pgm: Option<&[u8]>) -> std::path::PathBuf {
        let yaml_path = dir.join("m.yaml");
        std::fs::write(&yaml_path, yaml).unwrap();
        if let Some(pgm) = pgm {
            std::fs::write(dir.join("m.pgm"), pgm).unwrap();
        }
        yaml_path
    }

    const PGM: &[u8] = b"P5\n3 2\n255\n\x00\xcd\xfe\xfe\xfe\xfe";

    #[test]
    fn thresholds_origin_and_unknown() {
        let dir = tempfile::tempdir().unwrap();
        let yaml = "image: m.pgm\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
        let p = write_map(dir.path(), yaml, Some(PGM));
        let m = load_ros_map(&p, UnknownCells::Obstacle, &InputLimits::default()).unwrap();
        // 0 → occupied, 205 → unknown (obstacle), 254 → free.
        assert_eq!(&m.occupancy().to_vec()[..3], &[true, true, false]);
        assert_eq!(m.origin(), Point::new(-1.0, 2.0));
        assert_eq!(m.resolution(), 0.05);
        let m = load_ros_map(&p, UnknownCells::Free, &InputLimits::default()).unwrap();
        assert_eq!(&m.occupancy().to_vec()[..3], &[true, false, false]);
    }

    #[test]
    fn negate_flips_grey() {
        let dir = tempfile::tempdir().unwrap();
        let yaml = "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n";
        let p = write_map(dir.path(), yaml, Some(PGM));
        let m = load_ros_map(&p, UnknownCells::Free, &InputLimits::default()).unwrap();
        assert_eq!(&m.occupancy().to_vec()[..3], &[false, true, true]);
    }

    #[test]
    fn missing_image_names_the_image() {
        let dir = tempfile::tempdir().unwrap();
        let yaml = "image: nowhere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
        let p = write_map(dir.path(), yaml, None);
        let e = load_ros_map(&p, UnknownCells::Obstacle, &InputLimits::default()).unwrap_err();
        assert!(e.to_string().contains("nowhere.pgm"), "{e}");
    }

    #[test]
    fn hostile_image_fields_and_origins_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let lim = InputLimits::default();
        let load = |yaml: &str| {
            let p = write_map(dir.path(), yaml, Some(PGM));
            load_ros_map(&p, UnknownCells::Obstacle, &lim)
                .unwrap_err()
                .to_string()
        };
        let e = load("image: \"\"\nresolution: 0.1\norigin: [0, 0, 0]\n");
        assert!(
            e.contains("m.yaml") && e.contains("'image' is empty"),
            "{e}"
        );
        let e = load("image: /dev/zero\nresolution: 0.1\norigin: [0, 0, 0]\n");
        assert!(e.contains("/dev/zero is a character device"), "{e}");
        std::os::unix::fs::symlink("/dev/urandom", dir.path().join("rand.pgm")).unwrap();
        let e = load("image: rand.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
        assert!(e.contains("rand.pgm is a character device"), "{e}");
        let e = load("image: m.pgm\nresolution: 0.1\norigin: [1e308, 0, 0]\n");
        assert!(e.contains("origin") && e.contains("(1e308, 0)"), "{e}");
        let e = load("image: m.pgm\nresolution: 1e-300\norigin: [0, 0, 0, 0]\n");
        assert!(e.contains("[0, 0, 0, 0]"), "{e}");
        let e = load(&format!(
            "image: m.pgm\nresolution: 0.1\norigin: {}\n",
            "[".repeat(150_000)
        ));
        assert!(e.contains("nested more than 64"), "{e}");
    }
}
