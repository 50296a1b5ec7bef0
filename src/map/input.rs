//! Reading input files safely (issue 15): only regular files are read (a FIFO or a device is an
//! error found from the metadata before opening, and the open itself never blocks), reads are
//! capped in bytes, images in pixels (from the header, before decoding), and YAML / TOML text in
//! size and nesting depth (before parsing, so 150,000 `[` end in milliseconds).

use std::io::Read;
use std::path::Path;

use super::MapError;

/// Largest input file read (a map image, a Moving AI `.map`, a `.scen`), bytes: 256 MiB.
pub const DEFAULT_MAX_INPUT_BYTES: u64 = 256 << 20;
/// Largest map decoded, pixels (or Moving AI cells): 100 Mpx (a 10,000 × 10,000 image).
pub const DEFAULT_MAX_PIXELS: u64 = 100_000_000;
/// Largest YAML or TOML text read (a ROS map YAML, a scenario), bytes: 16 MiB.
pub const DEFAULT_MAX_TEXT_BYTES: u64 = 16 << 20;
/// Deepest nesting of `[` / `{` (or YAML indentation levels) accepted in YAML and TOML text.
pub const DEFAULT_MAX_NESTING: usize = 64;

/// Caps on what the loaders read. [`InputLimits::default`] uses the `DEFAULT_*` constants; a
/// command-line flag may raise [`InputLimits::max_pixels`] or [`InputLimits::max_bytes`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InputLimits {
    /// Bytes of an image, a `.map` or a `.scen` file.
    pub max_bytes: u64,
    /// Pixels of an image (width × height from its header) or cells of a `.map`.
    pub max_pixels: u64,
    /// Bytes of a YAML or TOML text.
    pub max_text_bytes: u64,
    /// Nesting depth of a YAML or TOML text.
    pub max_nesting: usize,
}

impl Default for InputLimits {
    fn default() -> Self {
        Self {
            max_bytes: DEFAULT_MAX_INPUT_BYTES,
            max_pixels: DEFAULT_MAX_PIXELS,
            max_text_bytes: DEFAULT_MAX_TEXT_BYTES,
            max_nesting: DEFAULT_MAX_NESTING,
        }
    }
}

/// What a non-regular file is, for messages ("a FIFO", "a character device", …).
pub fn file_kind(ft: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_file() {
        "a regular file"
    } else if ft.is_dir() {
        "a directory"
    } else if ft.is_fifo() {
        "a FIFO (named pipe)"
    } else if ft.is_char_device() {
        "a character device"
    } else if ft.is_block_device() {
        "a block device"
    } else if ft.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Reads the regular file `path` (symbolic links followed), at most `max_bytes` of it.
///
/// The file type is checked from the metadata before opening; the open uses `O_NONBLOCK`, so
/// even a file swapped for a FIFO in between cannot block, and the opened handle is checked
/// again. The read stops one byte past the cap, so a file that grows (or lies about its size,
/// like files in /proc) cannot exhaust memory.
pub fn read_input(path: &Path, max_bytes: u64) -> Result<Vec<u8>, MapError> {
    use std::os::unix::fs::OpenOptionsExt;
    let io = |source: std::io::Error| MapError::Io {
        path: path.to_path_buf(),
        source,
    };
    let not_regular = |ft: std::fs::FileType| MapError::NotRegular {
        path: path.to_path_buf(),
        kind: file_kind(ft),
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(not_regular(meta.file_type()));
    }
    let too_large = |bytes: u64| MapError::TooLarge {
        path: path.to_path_buf(),
        bytes,
        max: max_bytes,
    };
    if meta.len() > max_bytes {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(not_regular(meta.file_type()));
    }
    let mut bytes = Vec::with_capacity(meta.len().min(max_bytes) as usize);
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// Reads a UTF-8 text file (YAML, TOML) with the text caps: at most `limits.max_text_bytes`.
/// `bad` turns a reason into the format's own error (so the message names the format).
pub(crate) fn read_text(
    path: &Path,
    limits: &InputLimits,
    bad: impl Fn(String) -> MapError,
) -> Result<String, MapError> {
    let bytes = read_input(path, limits.max_text_bytes)?;
    String::from_utf8(bytes).map_err(|e| {
        bad(format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Which text format [`check_nesting`] reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextFormat {
    /// Flow collections (`[`, `{`) and block nesting (indentation, `- ` items).
    Yaml,
    /// Arrays and inline tables (`[`, `{`) and dotted keys (`a.b.c`).
    Toml,
}

/// Rejects `text` whose nesting is deeper than `max_depth`, before a parser sees it (parsers
/// take time superlinear in the depth, or recurse). An over-estimate is fine: real YAML and
/// TOML inputs nest a few levels. Quoted strings and comments are skipped. Returns the
/// 1-based line where the limit is first exceeded in the error.
pub fn check_nesting(
    path: &Path,
    text: &str,
    format: TextFormat,
    max_depth: usize,
) -> Result<(), MapError> {
    let too_deep = |line: usize| MapError::TooDeep {
        path: path.to_path_buf(),
        line,
        max: max_depth,
    };
    let mut flow = 0usize;
    let mut block: Vec<usize> = Vec::new();
    // Inside a string that spans lines (TOML `"""` / `'''`, YAML quoted scalars).
    let mut open_quote: Option<&str> = None;
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let bytes = line.as_bytes();
        let mut k = 0;
        // Block structure (YAML): the indentation and `- ` items of a line outside flow.
        if format == TextFormat::Yaml && flow == 0 && open_quote.is_none() {
            let indent = bytes.iter().take_while(|&&b| b == b' ').count();
            let rest = line[indent..].trim_end();
            if !rest.is_empty() && !rest.starts_with('#') {
                let mut col = indent;
                let mut cols = vec![col];
                let mut r = rest;
                while r == "-" || r.starts_with("- ") || r.starts_with("? ") {
                    let step = 1 + r[1..].len() - r[1..].trim_start_matches(' ').len();
                    col += step;
                    r = &r[step.min(r.len())..];
                    cols.push(col);
                }
                for c in cols {
                    while block.last().is_some_and(|&t| t > c) {
                        block.pop();
                    }
                    if block.last() != Some(&c) {
                        block.push(c);
                    }
                }
                if block.len() > max_depth {
                    return Err(too_deep(line_no));
                }
            }
        }
        // TOML dotted keys: the dots of a key (before `=`) or of a table header.
        if format == TextFormat::Toml && flow == 0 && open_quote.is_none() {
            let t = line.trim_start();
            let key = if t.starts_with('[') {
                t.split(']').next().unwrap_or("")
            } else {
                t.split('=').next().unwrap_or("")
            };
            if !key.starts_with('#') && key.matches('.').count() + 1 > max_depth {
                return Err(too_deep(line_no));
            }
        }
        while k < bytes.len() {
            if let Some(q) = open_quote {
                if bytes[k..].starts_with(q.as_bytes()) {
                    k += q.len();
                    open_quote = None;
                } else if bytes[k] == b'\\' && q.starts_with('"') {
                    k += 2;
                } else {
                    k += 1;
                }
                continue;
            }
            match bytes[k] {
                b'#' if format == TextFormat::Toml || k == 0 || bytes[k - 1] == b' ' => break,
                b'"' | b'\'' => {
                    let triple = &bytes[k..(k + 3).min(bytes.len())];
                    let q: &str = match (format, triple) {
                        (TextFormat::Toml, b"\"\"\"") => "\"\"\"",
                        (TextFormat::Toml, b"'''") => "'''",
                        _ if bytes[k] == b'"' => "\"",
                        _ => "'",
                    };
                    // A YAML apostrophe inside a plain word (don't) is not a quote.
                    let plain_apostrophe = format == TextFormat::Yaml
                        && bytes[k] == b'\''
                        && k > 0
                        && bytes[k - 1].is_ascii_alphanumeric();
                    if !plain_apostrophe {
                        open_quote = Some(q);
                    }
                    k += q.len();
                }
                b'[' | b'{' => {
                    flow += 1;
                    if flow + block.len() > max_depth {
                        return Err(too_deep(line_no));
                    }
                    k += 1;
                }
                b']' | b'}' => {
                    flow = flow.saturating_sub(1);
                    k += 1;
                }
                _ => k += 1,
            }
        }
        // Single-quoted and basic strings end at the line's end in TOML.
        if format == TextFormat::Toml && matches!(open_quote, Some("\"") | Some("'")) {
            open_quote = None;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    fn depth_ok(text: &str, format: TextFormat) -> bool {
        check_nesting(Path::new("t"), text, format, DEFAULT_MAX_NESTING).is_ok()
    }

    #[test]
    fn real_inputs_pass_the_nesting_check() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
        let mut n = 0;
        for dir in ["", "ros", "generated", "movingai"] {
            for e in std::fs::read_dir(root.join(dir)).unwrap() {
                let p = e.unwrap().path();
                let format = match p.extension().and_then(|e| e.to_str()) {
                    Some("yaml") => TextFormat::Yaml,
                    Some("toml") => TextFormat::Toml,
                    _ => continue,
                };
                let text = std::fs::read_to_string(&p).unwrap();
                check_nesting(&p, &text, format, 8).unwrap();
                n += 1;
            }
        }
        assert!(n >= 10, "{n} files");
        assert!(depth_ok(
            "a:\n  b:\n    - [1, {c: [2]}]\n    - d\n",
            TextFormat::Yaml
        ));
        assert!(depth_ok("s = \"[[[[[[[\"\n# {{{{{{\n", TextFormat::Toml));
    }

    #[test]
    fn deep_nesting_is_rejected_quickly() {
        let t = Instant::now();
        let deep = "[".repeat(150_000);
        for format in [TextFormat::Yaml, TextFormat::Toml] {
            let e = check_nesting(Path::new("d"), &deep, format, 64).unwrap_err();
            assert!(e.to_string().contains("nested more than 64"), "{e}");
        }
        let dashes = "- ".repeat(100) + "x\n";
        assert!(!depth_ok(&dashes, TextFormat::Yaml));
        let indent: String = (0..100)
            .map(|k| format!("{}k{k}:\n", " ".repeat(k)))
            .collect();
        assert!(!depth_ok(&indent, TextFormat::Yaml));
        let dotted = format!("{} = 1\n", vec!["a"; 100].join("."));
        assert!(!depth_ok(&dotted, TextFormat::Toml));
        assert!(!depth_ok(
            &format!("x = {}\n", "{a = ".repeat(70)),
            TextFormat::Toml
        ));
        assert!(t.elapsed().as_secs_f64() < 1.0);
    }

    #[test]
    fn fifos_and_devices_are_not_read() {
        let e = read_input(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert!(e.to_string().contains("character device"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("f.png");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let e = read_input(&fifo, 1 << 20).unwrap_err();
            assert!(e.to_string().contains("FIFO"), "{e}");
        }
        let e = read_input(dir.path(), 1 << 20).unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
        let big = dir.path().join("big");
        std::fs::write(&big, vec![0u8; 2000]).unwrap();
        let e = read_input(&big, 1000).unwrap_err();
        assert!(e.to_string().contains("2000 bytes"), "{e}");
        assert_eq!(read_input(&big, 2000).unwrap().len(), 2000);
    }
}
