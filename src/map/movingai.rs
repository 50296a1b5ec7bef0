//! Moving AI benchmark maps (`.map`): a header `type octile`, `height H`, `width W`, `map`, then
//! H rows of W characters. `.`, `G` and `S` are passable; `@`, `O`, `T` and `W` are blocked
//! (Sturtevant 2012). CRLF line endings and a missing final newline are accepted.

use std::path::Path;

use super::{InputLimits, MapError, OccupancyMap};
use crate::geometry::Point;

/// A character as a reader should see it in a message: `'x'`, or what an invisible one is
/// (`tab`, `U+FEFF (byte-order mark)`, `U+0007 (control character)`).
pub(crate) fn describe_char(c: char) -> String {
    match c {
        '\t' => "tab".into(),
        ' ' => "space".into(),
        '\u{feff}' => "U+FEFF (byte-order mark)".into(),
        '\u{a0}' => "U+00A0 (no-break space)".into(),
        c if c.is_control() => format!("U+{:04X} (control character)", c as u32),
        c if c.is_whitespace() => format!("U+{:04X} (white space)", c as u32),
        c => format!("'{c}'"),
    }
}

/// A Moving AI map from the bytes of a `.map` file; at most `limits.max_pixels` cells.
pub fn movingai_map_from_bytes(
    path: &Path,
    bytes: &[u8],
    resolution: f64,
    limits: &InputLimits,
) -> Result<OccupancyMap, MapError> {
    let bad = |line: usize, reason: String| MapError::MovingAi {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let max_cells = usize::try_from(limits.max_pixels).unwrap_or(usize::MAX);
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        bad(line, format!("not ASCII text (byte 0x{:02X})", bytes[at]))
    })?;
    if text.starts_with('\u{feff}') {
        return Err(bad(
            1,
            "the file starts with U+FEFF (byte-order mark); save it without one".into(),
        ));
    }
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
            _ => {
                return Err(bad(
                    i + 1,
                    format!("unexpected header line \"{}\"", line.escape_debug()),
                ));
            }
        }
    }
    let (Some(width), Some(height)) = (width, height) else {
        return Err(bad(1, "the header needs both 'height' and 'width'".into()));
    };
    let cells = width
        .checked_mul(height)
        .filter(|&c| c <= max_cells)
        .ok_or_else(|| {
            bad(
                1,
                format!("{width}×{height} cells is more than the {max_cells} supported"),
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
        if let Some((col, ch)) = line
            .chars()
            .enumerate()
            .find(|(_, c)| !matches!(c, '.' | 'G' | 'S' | '@' | 'O' | 'T' | 'W'))
        {
            return Err(bad(
                i + 1,
                format!(
                    "unknown terrain character {} in column {}",
                    describe_char(ch),
                    col + 1
                ),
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
        // Every character is a known terrain (checked above): passable or blocked.
        occupied.extend(line.chars().map(|ch| matches!(ch, '@' | 'O' | 'T' | 'W')));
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

    fn parse_movingai(path: &Path, bytes: &[u8], res: f64) -> Result<OccupancyMap, MapError> {
        movingai_map_from_bytes(path, bytes, res, &InputLimits::default())
    }

    #[test]
    fn tabs_and_byte_order_marks_are_named() {
        let e = parse_movingai(
            Path::new("t.map"),
            b"\xef\xbb\xbftype octile\nheight 1\nwidth 2\nmap\n..\n",
            1.0,
        );
        assert!(
            e.unwrap_err()
                .to_string()
                .contains("U+FEFF (byte-order mark)")
        );
        let e = parse_movingai(
            Path::new("t.map"),
            b"type octile\nheight 1\nwidth 2\nmap\n.\t\n",
            1.0,
        );
        let e = e.unwrap_err().to_string();
        assert!(
            e.contains("t.map:5") && e.contains("character tab in column 2"),
            "{e}"
        );
        let e = parse_movingai(Path::new("t.map"), b"type octile\nhei\tght 1\n", 1.0);
        assert!(e.unwrap_err().to_string().contains("\"hei\\tght 1\""));
        let e = parse_movingai(
            Path::new("t.map"),
            b"type octile\nheight 1\nwidth 2\nmap\n.\xff\n",
            1.0,
        );
        assert!(
            e.unwrap_err()
                .to_string()
                .contains("t.map:5: bad Moving AI map: not ASCII text (byte 0xFF)")
        );
    }

    #[test]
    fn crlf_map_without_final_newline() {
        let text = b"type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@T\r\nGS.";
        let m = parse_movingai(Path::new("t.map"), text, 1.0).unwrap();
        assert_eq!(
            m.occupancy().to_vec(),
            &[false, true, true, false, false, false]
        );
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
