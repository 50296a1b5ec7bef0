//! Moving AI benchmark maps (`.map`): a header `type octile`, `height H`, `width W`, `map`, then
//! H rows of W characters. `.`, `G` and `S` are passable; `@`, `O`, `T` and `W` are blocked
//! (Sturtevant 2012). CRLF line endings and a missing final newline are accepted.

use std::path::Path;

use super::{MapError, OccupancyMap};
use crate::geometry::Point;

/// Largest map accepted, in cells (a header is not trusted with memory).
const MAX_CELLS: usize = 1 << 28;

pub(crate) fn parse_movingai(
    path: &Path,
    bytes: &[u8],
    resolution: f64,
) -> Result<OccupancyMap, MapError> {
    let bad = |line: usize, reason: String| MapError::MovingAi {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let text = std::str::from_utf8(bytes).map_err(|_| bad(1, "not ASCII text".into()))?;
    let mut lines = text.lines().map(|l| l.trim_end_matches('\r')).enumerate();
    let (mut width, mut height) = (None, None);
    loop {
        let Some((i, line)) = lines.next() else {
            return Err(bad(1, "no 'map' line: the header ended early".into()));
        };
        let mut words = line.split_whitespace();
        match (words.next(), words.next()) {
            (Some("type"), Some(_)) => {}
            (Some("height"), Some(v)) => {
                height = Some(
                    parse_dim(v)
                        .ok_or_else(|| bad(i + 1, format!("height '{v}' is not a whole number")))?,
                )
            }
            (Some("width"), Some(v)) => {
                width = Some(
                    parse_dim(v)
                        .ok_or_else(|| bad(i + 1, format!("width '{v}' is not a whole number")))?,
                )
            }
            (Some("map"), None) => break,
            (None, _) => {}
            _ => return Err(bad(i + 1, format!("unexpected header line '{line}'"))),
        }
    }
    let (Some(width), Some(height)) = (width, height) else {
        return Err(bad(1, "the header needs both 'height' and 'width'".into()));
    };
    let cells = width
        .checked_mul(height)
        .filter(|&c| c <= MAX_CELLS)
        .ok_or_else(|| {
            bad(
                1,
                format!("{width}×{height} cells is more than the {MAX_CELLS} supported"),
            )
        })?;
    let mut occupied = Vec::with_capacity(cells);
    let mut rows = 0;
    for (i, line) in lines {
        if rows == height {
            if line.trim().is_empty() {
                continue;
            }
            return Err(bad(
                i + 1,
                format!("more than the {height} rows the header declares"),
            ));
        }
        if line.chars().count() != width {
            return Err(bad(
                i + 1,
                format!(
                    "row has {} cells, the header says width {width}",
                    line.chars().count()
                ),
            ));
        }
        for ch in line.chars() {
            occupied.push(match ch {
                '.' | 'G' | 'S' => false,
                '@' | 'O' | 'T' | 'W' => true,
                other => return Err(bad(i + 1, format!("unknown terrain character '{other}'"))),
            });
        }
        rows += 1;
    }
    if rows < height {
        return Err(bad(
            rows + 5,
            format!("only {rows} rows, the header says height {height}"),
        ));
    }
    OccupancyMap::new(path, width, height, resolution, Point::ZERO, occupied)
}

fn parse_dim(v: &str) -> Option<usize> {
    v.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crlf_map_without_final_newline() {
        let text = b"type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@T\r\nGS.";
        let m = parse_movingai(Path::new("t.map"), text, 1.0).unwrap();
        assert_eq!(m.occupancy(), &[false, true, true, false, false, false]);
        assert_eq!(m.width_m(), 3.0);
    }

    #[test]
    fn wrong_width_names_the_line() {
        let text = b"type octile\nheight 2\nwidth 3\nmap\n...\n....\n";
        let e = parse_movingai(Path::new("t.map"), text, 1.0).unwrap_err();
        assert!(e.to_string().contains("t.map:6"), "{e}");
        assert!(e.to_string().contains("width 3"), "{e}");
    }

    #[test]
    fn absurd_header_sizes_are_errors_not_panics() {
        let e = parse_movingai(
            Path::new("t.map"),
            b"type octile\nheight 99999999999\nwidth 99999999999\nmap\n",
            1.0,
        );
        assert!(e.unwrap_err().to_string().contains("supported"));
    }

    #[test]
    fn missing_rows_and_bad_characters() {
        let e = parse_movingai(
            Path::new("t.map"),
            b"type octile\nheight 3\nwidth 2\nmap\n..\n",
            1.0,
        );
        assert!(e.unwrap_err().to_string().contains("only 1 rows"));
        let e = parse_movingai(
            Path::new("t.map"),
            b"type octile\nheight 1\nwidth 2\nmap\n.x\n",
            1.0,
        );
        assert!(e.unwrap_err().to_string().contains("'x'"));
    }
}
