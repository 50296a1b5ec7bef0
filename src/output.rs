//! The one way a command writes a file (issue 15): never over an input, never over another
//! output, never over a read-only file, never replacing a device node, never a half-written
//! file, and no temporary file left behind by Ctrl-C.
//!
//! A command first builds an [`OutputSet`] from every file it reads, then claims each output
//! path with the flag that named it ([`OutputSet::claim`]). A claim is refused (nothing
//! written) when the path is the same file as an input or another output (same canonical path,
//! or the same (device, inode): hard links and symbolic links count), when it is an existing
//! read-only file (even for root), or when it is a directory, block device or socket.
//!
//! What a claimed [`OutputTarget`] does:
//! - a regular file, or a path that does not exist yet: written atomically — a temporary file
//!   `.gullpath-XXXXXX.part` in the same folder, synced, then renamed over the target. An
//!   existing file keeps its permission bits; a new one gets 0666 minus the umask (as if
//!   created by `>`). A symbolic link is followed: its target is replaced, the link stays.
//! - a character device (`/dev/null`, `/dev/full`, a tty), a FIFO, or `-` (stdout): written
//!   directly, never replaced (the device node stays a device).
//!
//! Temporary files and folders are listed in a process-wide registry; the first one installs a
//! SIGINT/SIGTERM handler thread (signal-hook) that removes every live one and exits with
//! 128 + the signal (130 for SIGINT, 143 for SIGTERM).
//!
//! Stdout: [`stdout_write`] / [`stdout_line`] (or [`QuietPipe`] around any writer) report a
//! reader that went away (EPIPE) as [`OutputError::Closed`], which a command treats as a normal,
//! quiet end (exit 0). Write files before stdout, so `cmd | head -1` still leaves the files.
//!
//! Folders ([`OutputSet::claim_dir`], `bench --out DIR`): see [`OutputDir`].

use std::io::Write;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::map::file_kind;

/// The file listing one complete run's files in an [`OutputDir`].
pub const MANIFEST_NAME: &str = "gullpath-manifest.txt";

/// Why an output cannot be written. All but [`OutputError::Io`] and [`OutputError::Closed`] are
/// found by the claim, before anything is written: bad input (exit 2).
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{flag} {path} is the input {input}; choose another output path (nothing was written)")]
    SameAsInput {
        flag: String,
        path: PathBuf,
        input: PathBuf,
    },
    #[error(
        "{flag} {path} and {other_flag} {other} are the same file; give each output its own path (nothing was written)"
    )]
    SameAsOutput {
        flag: String,
        path: PathBuf,
        other_flag: String,
        other: PathBuf,
    },
    #[error(
        "{flag} {path} is read-only (mode {mode:04o}); make it writable or choose another path (nothing was written)"
    )]
    ReadOnly {
        flag: String,
        path: PathBuf,
        mode: u32,
    },
    #[error(
        "{flag} {path} is {kind}; an output must be a regular file, a character device, a FIFO or - (stdout)"
    )]
    Unsupported {
        flag: String,
        path: PathBuf,
        kind: &'static str,
    },
    #[error("{flag} {path} is {kind}; it must be a folder, or a path that does not exist yet")]
    NotAFolder {
        flag: String,
        path: PathBuf,
        kind: &'static str,
    },
    #[error("{flag} {path}: cannot write: {source}")]
    Io {
        flag: String,
        path: PathBuf,
        source: std::io::Error,
    },
    /// Stdout could not be written (`> /dev/full`).
    #[error("cannot write to stdout: {0}")]
    Stdout(std::io::Error),
    /// The reader of stdout (or of a FIFO) went away: a normal, quiet end (exit 0).
    #[error("the reader of the output closed it")]
    Closed,
}

impl OutputError {
    /// Whether this is [`OutputError::Closed`] (exit 0 quietly).
    pub fn is_closed(&self) -> bool {
        matches!(self, OutputError::Closed)
    }

    /// Whether the claim refused the path (bad input, exit 2), as opposed to an I/O failure
    /// while writing or a closed reader.
    pub fn is_refusal(&self) -> bool {
        !matches!(
            self,
            OutputError::Io { .. } | OutputError::Stdout(_) | OutputError::Closed
        )
    }
}

/// Whether `e` means the reader went away (EPIPE).
pub fn is_broken_pipe(e: &std::io::Error) -> bool {
    e.kind() == std::io::ErrorKind::BrokenPipe
}

/// Writes one line to stdout, for the examples' tables ([`crate::outln!`]): a reader that
/// went away (`… | head`) ends the program normally (exit 0), another write error ends it
/// with a one-line message and exit 1, never a panic as `println!` would.
pub fn write_stdout_line(line: std::fmt::Arguments) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(format_args!("{line}\n")) {
        if is_broken_pipe(&e) {
            std::process::exit(0);
        }
        eprintln!("error: writing to stdout: {e}");
        std::process::exit(1);
    }
}

/// `println!` for the examples, through [`write_stdout_line`]: a closed stdout is a normal end.
#[macro_export]
macro_rules! outln {
    () => {
        $crate::output::write_stdout_line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::output::write_stdout_line(format_args!($($arg)*))
    };
}

// ---------------------------------------------------------------------------------------------
// Identities: the same file under any name.

/// Where a path leads, for comparing files: its canonical path (symbolic links resolved; for a
/// path that does not exist, its canonical folder plus its name) and, for an existing file, its
/// (device, inode).
#[derive(Debug, Clone, PartialEq, Eq)]
struct Identity {
    canonical: PathBuf,
    inode: Option<(u64, u64)>,
}

impl Identity {
    fn of(path: &Path) -> Identity {
        Identity {
            canonical: resolve(path, 0),
            inode: std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino())),
        }
    }

    fn same(&self, other: &Identity) -> bool {
        self.canonical == other.canonical
            || matches!((self.inode, other.inode), (Some(a), Some(b)) if a == b)
    }
}

/// The canonical form of `path`, also when it (or a link's target) does not exist yet.
fn resolve(path: &Path, depth: usize) -> PathBuf {
    if let Ok(c) = std::fs::canonicalize(path) {
        return c;
    }
    // A dangling symbolic link: where it points.
    if depth < 40
        && let Ok(target) = std::fs::read_link(path)
    {
        let parent = path.parent().unwrap_or_else(|| Path::new("."));
        return resolve(&parent.join(target), depth + 1);
    }
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    match (absolute.parent(), absolute.file_name()) {
        (Some(parent), Some(name)) if depth < 4096 => resolve(parent, depth + 1).join(name),
        _ => normalise(&absolute),
    }
}

/// `a/./b/../c` → `a/c` (lexically; only for parts that do not exist).
fn normalise(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// The registry of live temporary files, removed on SIGINT / SIGTERM.

struct Live {
    id: u64,
    path: PathBuf,
    dir: bool,
}

static LIVE: Mutex<Vec<Live>> = Mutex::new(Vec::new());
static NEXT_ID: AtomicU64 = AtomicU64::new(0);
static HANDLER: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();

/// Installs (once) the thread that, on SIGINT or SIGTERM, removes every live temporary file or
/// folder and exits with 130 or 143. Registering the first temporary file installs it too;
/// a command may call this first thing to make the behaviour independent of timing.
pub fn install_signal_cleanup() -> Result<(), String> {
    HANDLER
        .get_or_init(|| {
            use signal_hook::consts::{SIGINT, SIGTERM};
            let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])
                .map_err(|e| format!("cannot install the signal handler: {e}"))?;
            std::thread::Builder::new()
                .name("gullpath-signals".into())
                .spawn(move || {
                    if let Some(sig) = signals.forever().next() {
                        remove_live_temporaries();
                        std::process::exit(128 + sig);
                    }
                })
                .map(|_| ())
                .map_err(|e| format!("cannot start the signal thread: {e}"))
        })
        .clone()
}

/// Removes every live temporary file and folder now (the signal handler's work).
pub fn remove_live_temporaries() {
    let live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    for l in live.iter() {
        let _ = if l.dir {
            std::fs::remove_dir_all(&l.path)
        } else {
            std::fs::remove_file(&l.path)
        };
    }
}

/// The temporary files and folders alive now (for tests and diagnostics).
pub fn live_temporaries() -> Vec<PathBuf> {
    let live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    live.iter().map(|l| l.path.clone()).collect()
}

/// A registry entry; dropping it unregisters (declare it after the temporary it guards, so the
/// file is removed first).
struct Registered(u64);

impl Registered {
    fn new(path: &Path, dir: bool) -> Registered {
        let _ = install_signal_cleanup();
        let id = NEXT_ID.fetch_add(1, Ordering::Relaxed);
        LIVE.lock().unwrap_or_else(|e| e.into_inner()).push(Live {
            id,
            path: path.to_path_buf(),
            dir,
        });
        Registered(id)
    }
}

impl Drop for Registered {
    fn drop(&mut self) {
        LIVE.lock()
            .unwrap_or_else(|e| e.into_inner())
            .retain(|l| l.id != self.0);
    }
}

// ---------------------------------------------------------------------------------------------
// The set of inputs and claimed outputs.

/// Every file a command reads and every output it has claimed.
#[derive(Debug, Default)]
pub struct OutputSet {
    inputs: Vec<(PathBuf, Identity)>,
    outputs: Vec<(String, PathBuf, Identity)>,
    /// The flag and path that claimed stdout.
    stdout: Option<(String, PathBuf)>,
}

/// How a claimed output is written.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Kind {
    Stdout,
    /// A character device or FIFO, opened for writing, never created, truncated or replaced.
    Direct(PathBuf),
    /// A temporary file beside `dest`, renamed over it; `mode` is an existing file's.
    Atomic {
        dest: PathBuf,
        mode: Option<u32>,
    },
}

/// A claimed output path; write it with [`OutputTarget::write`] or [`OutputTarget::stream`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputTarget {
    path: PathBuf,
    flag: String,
    kind: Kind,
}

impl OutputSet {
    /// The set for a command that reads `inputs` (files that do not exist are skipped: their
    /// loader reports them). Use [`crate::map::input_files`] to list a scenario's files.
    pub fn new(inputs: &[PathBuf]) -> OutputSet {
        let mut set = OutputSet::default();
        for p in inputs {
            set.add_input(p);
        }
        set
    }

    /// Adds one more input (e.g. a file found while loading).
    pub fn add_input(&mut self, path: &Path) {
        if path.as_os_str() != "-" && std::fs::symlink_metadata(path).is_ok() {
            self.inputs.push((path.to_path_buf(), Identity::of(path)));
        }
    }

    /// Claims `path` (named by `flag` in messages, e.g. `--json`) as an output.
    pub fn claim(&mut self, path: &Path, flag: &str) -> Result<OutputTarget, OutputError> {
        let flag_s = flag.to_string();
        let id = Identity::of(path);
        // `/dev/stdout` (stdout redirected to a file, or a pipe) is stdout: not a file to
        // replace behind the shell's back, and nothing else is printed there.
        if path.as_os_str() == "-" || (id.inode.is_some() && id.inode == stdout_file()) {
            if path.as_os_str() != "-" {
                self.check_distinct(path, flag, &id)?;
            }
            if let Some((other_flag, other)) = &self.stdout {
                return Err(OutputError::SameAsOutput {
                    flag: flag_s,
                    path: path.into(),
                    other_flag: other_flag.clone(),
                    other: other.clone(),
                });
            }
            self.stdout = Some((flag_s.clone(), path.to_path_buf()));
            return Ok(OutputTarget {
                path: path.into(),
                flag: flag_s,
                kind: Kind::Stdout,
            });
        }
        self.check_distinct(path, flag, &id)?;
        let kind = classify(path, flag)?;
        self.outputs.push((flag_s.clone(), path.to_path_buf(), id));
        Ok(OutputTarget {
            path: path.to_path_buf(),
            flag: flag_s,
            kind,
        })
    }

    fn check_distinct(&self, path: &Path, flag: &str, id: &Identity) -> Result<(), OutputError> {
        if let Some((input, _)) = self.inputs.iter().find(|(_, i)| i.same(id)) {
            return Err(OutputError::SameAsInput {
                flag: flag.into(),
                path: path.into(),
                input: input.clone(),
            });
        }
        // Two outputs may share a character device (`--json /dev/null --rrd /dev/null`):
        // each is written in full, and nothing is replaced.
        let device = std::fs::metadata(path).is_ok_and(|m| m.file_type().is_char_device());
        if let Some((other_flag, other, _)) =
            self.outputs.iter().find(|(_, _, o)| !device && o.same(id))
        {
            return Err(OutputError::SameAsOutput {
                flag: flag.into(),
                path: path.into(),
                other_flag: other_flag.clone(),
                other: other.clone(),
            });
        }
        Ok(())
    }

    /// Claims the folder `path` (e.g. `bench --out DIR`): an existing folder, or a path that does
    /// not exist yet. The files are written into a temporary folder beside it and moved into
    /// place by [`OutputDir::commit`].
    pub fn claim_dir(&mut self, path: &Path, flag: &str) -> Result<OutputDir, OutputError> {
        let io = |source: std::io::Error| OutputError::Io {
            flag: flag.into(),
            path: path.into(),
            source,
        };
        let id = Identity::of(path);
        self.check_distinct(path, flag, &id)?;
        match std::fs::metadata(path) {
            Ok(m) if !m.is_dir() => {
                return Err(OutputError::NotAFolder {
                    flag: flag.into(),
                    path: path.into(),
                    kind: file_kind(m.file_type()),
                });
            }
            Ok(m) if m.permissions().mode() & 0o222 == 0 => {
                return Err(OutputError::ReadOnly {
                    flag: flag.into(),
                    path: path.into(),
                    mode: m.permissions().mode() & 0o7777,
                });
            }
            _ => {}
        }
        let dest = id.canonical.clone();
        let parent = dest
            .parent()
            .unwrap_or_else(|| Path::new("/"))
            .to_path_buf();
        std::fs::create_dir_all(&parent).map_err(io)?;
        let name = dest
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let temp = tempfile::Builder::new()
            .prefix(&format!(".{name}.gullpath-"))
            .suffix(".part")
            .tempdir_in(&parent)
            .map_err(io)?;
        let registered = Registered::new(temp.path(), true);
        self.outputs.push((flag.into(), path.to_path_buf(), id));
        Ok(OutputDir {
            path: path.to_path_buf(),
            flag: flag.into(),
            dest,
            temp,
            _registered: registered,
            inputs: self
                .inputs
                .iter()
                .map(|(p, i)| (p.clone(), i.clone()))
                .collect(),
        })
    }
}

/// The (device, inode) of stdout when it is a regular file (`cmd > out.txt`) or a pipe (not a
/// character device: `--json /dev/null --rrd /dev/null > /dev/null` stays two outputs).
fn stdout_file() -> Option<(u64, u64)> {
    use std::os::fd::AsFd;
    let fd = std::io::stdout().as_fd().try_clone_to_owned().ok()?;
    let meta = std::fs::File::from(fd).metadata().ok()?;
    (meta.is_file() || meta.file_type().is_fifo()).then(|| (meta.dev(), meta.ino()))
}

/// How `path` is written: refuses read-only files and unsupported kinds.
fn classify(path: &Path, flag: &str) -> Result<Kind, OutputError> {
    let unsupported = |kind: &'static str| OutputError::Unsupported {
        flag: flag.into(),
        path: path.into(),
        kind,
    };
    match std::fs::metadata(path) {
        Ok(m) => {
            let ft = m.file_type();
            let mode = m.permissions().mode() & 0o7777;
            let writable = mode & 0o222 != 0;
            if !(ft.is_file() || ft.is_char_device() || ft.is_fifo()) {
                return Err(unsupported(file_kind(ft)));
            }
            if !writable {
                return Err(OutputError::ReadOnly {
                    flag: flag.into(),
                    path: path.into(),
                    mode,
                });
            }
            if ft.is_file() {
                Ok(Kind::Atomic {
                    dest: resolve(path, 0),
                    mode: Some(mode),
                })
            } else {
                Ok(Kind::Direct(path.to_path_buf()))
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Kind::Atomic {
            dest: resolve(path, 0),
            mode: None,
        }),
        Err(source) => Err(OutputError::Io {
            flag: flag.into(),
            path: path.into(),
            source,
        }),
    }
}

impl OutputTarget {
    /// The path as the user gave it.
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// The flag that named it.
    pub fn flag(&self) -> &str {
        &self.flag
    }
    pub fn is_stdout(&self) -> bool {
        self.kind == Kind::Stdout
    }
    /// Written in place (a character device or a FIFO), not through a temporary file.
    pub fn is_direct(&self) -> bool {
        matches!(self.kind, Kind::Direct(_))
    }

    fn io(&self, source: std::io::Error) -> OutputError {
        if is_broken_pipe(&source) && !matches!(self.kind, Kind::Atomic { .. }) {
            return OutputError::Closed;
        }
        OutputError::Io {
            flag: self.flag.clone(),
            path: self.path.clone(),
            source,
        }
    }

    /// Writes the whole output: atomically for a regular file, directly otherwise.
    pub fn write(&self, bytes: &[u8]) -> Result<(), OutputError> {
        let mut s = self.stream()?;
        s.write_all(bytes).map_err(|e| self.io(e))?;
        s.commit()
    }

    /// An output written in pieces (a recording): write through [`std::io::Write`], or hand
    /// [`OutputStream::path`] to a library that opens the file itself (not both), then
    /// [`OutputStream::commit`]. Dropped without a commit, the temporary file is removed and
    /// the target is left as it was.
    pub fn stream(&self) -> Result<OutputStream, OutputError> {
        let (temp, registered) = match &self.kind {
            Kind::Atomic { dest, mode } => {
                let dir = dest.parent().unwrap_or_else(|| Path::new("/"));
                std::fs::create_dir_all(dir).map_err(|e| self.io(e))?;
                let temp = tempfile::Builder::new()
                    .prefix(".gullpath-")
                    .suffix(".part")
                    // A new file: 0666 minus the umask, like the shell's `>`.
                    .permissions(std::fs::Permissions::from_mode(0o666))
                    .tempfile_in(dir)
                    .map_err(|e| self.io(e))?;
                if let Some(mode) = mode {
                    std::fs::set_permissions(temp.path(), std::fs::Permissions::from_mode(*mode))
                        .map_err(|e| self.io(e))?;
                }
                let registered = Registered::new(temp.path(), false);
                (Some(temp), Some(registered))
            }
            _ => (None, None),
        };
        Ok(OutputStream {
            target: self.clone(),
            temp,
            direct: None,
            _registered: registered,
        })
    }
}

/// An output being written; see [`OutputTarget::stream`].
pub struct OutputStream {
    target: OutputTarget,
    temp: Option<tempfile::NamedTempFile>,
    direct: Option<std::fs::File>,
    // After `temp`: the file is removed before it is unregistered.
    _registered: Option<Registered>,
}

impl OutputStream {
    /// The file to write: the temporary file (atomic targets) or the device / FIFO itself;
    /// `None` for stdout.
    pub fn path(&self) -> Option<&Path> {
        match &self.target.kind {
            Kind::Stdout => None,
            Kind::Direct(p) => Some(p),
            Kind::Atomic { .. } => self.temp.as_ref().map(|t| t.path()),
        }
    }

    pub fn target(&self) -> &OutputTarget {
        &self.target
    }

    /// Finishes the output: flushes, and renames a temporary file over the target.
    pub fn commit(mut self) -> Result<(), OutputError> {
        self.flush().map_err(|e| self.target.io(e))?;
        if let Some(temp) = self.temp.take() {
            temp.as_file().sync_all().map_err(|e| self.target.io(e))?;
            let Kind::Atomic { dest, .. } = &self.target.kind else {
                unreachable!("only atomic targets have a temporary file")
            };
            temp.persist(dest).map_err(|e| self.target.io(e.error))?;
        }
        Ok(())
    }
}

impl Write for OutputStream {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if let Some(t) = &mut self.temp {
            return t.write(buf);
        }
        match &self.target.kind {
            Kind::Stdout => std::io::stdout().lock().write(buf),
            Kind::Direct(p) => {
                if self.direct.is_none() {
                    // Opened only now: a FIFO blocks here until it has a reader, like `>`.
                    self.direct = Some(std::fs::OpenOptions::new().write(true).open(p)?);
                }
                self.direct.as_mut().map_or(Ok(0), |f| f.write(buf))
            }
            Kind::Atomic { .. } => Ok(0),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if let Some(t) = &mut self.temp {
            return t.flush();
        }
        match (&self.target.kind, &mut self.direct) {
            (Kind::Stdout, _) => std::io::stdout().lock().flush(),
            (_, Some(f)) => f.flush(),
            _ => Ok(()),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Folders.

/// A claimed output folder. Write the run's files into [`OutputDir::path`] (a temporary folder
/// `.NAME.gullpath-XXXXXX.part` beside the target), then [`OutputDir::commit`]:
///
/// - the run's file list is written to [`MANIFEST_NAME`] in the folder;
/// - if the target does not exist (or is an empty folder) the temporary folder is renamed to
///   it: all files appear at once;
/// - otherwise the old manifest is removed first, each file is renamed into place (replacing
///   a file of the same name; each rename is atomic), the files the old manifest listed that
///   this run did not write are removed, and the new manifest is renamed in last.
///
/// So a folder holds one complete run exactly when it holds a manifest, and the manifest lists
/// that run's files; a run killed while committing leaves no manifest (files not in a
/// manifest are from an interrupted or earlier run). Files never listed in a manifest (written
/// by hand) are left alone. Dropped without a commit (or on SIGINT/SIGTERM) the temporary
/// folder is removed and the target is untouched.
pub struct OutputDir {
    path: PathBuf,
    flag: String,
    dest: PathBuf,
    temp: tempfile::TempDir,
    _registered: Registered,
    inputs: Vec<(PathBuf, Identity)>,
}

impl OutputDir {
    /// The temporary folder to write the files into.
    pub fn path(&self) -> &Path {
        self.temp.path()
    }

    /// The folder as the user gave it.
    pub fn target(&self) -> &Path {
        &self.path
    }

    /// Where the file `name` (relative, e.g. `results.json` or `figures/a.png`) goes in the
    /// temporary folder; its folders are created.
    pub fn file(&self, name: &str) -> Result<PathBuf, OutputError> {
        let rel = Path::new(name);
        if rel.is_absolute()
            || rel
                .components()
                .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
        {
            return Err(self.io(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("'{name}' is not a plain relative file name"),
            )));
        }
        let p = self.temp.path().join(rel);
        if let Some(dir) = p.parent() {
            std::fs::create_dir_all(dir).map_err(|e| self.io(e))?;
        }
        Ok(p)
    }

    /// Writes the file `name` into the temporary folder.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let p = self.file(name)?;
        std::fs::write(&p, bytes).map_err(|e| self.io(e))
    }

    fn io(&self, source: std::io::Error) -> OutputError {
        OutputError::Io {
            flag: self.flag.clone(),
            path: self.path.clone(),
            source,
        }
    }

    /// Moves the run's files into place (see [`OutputDir`]). Refuses (nothing moved) when a
    /// destination file is an input.
    pub fn commit(self) -> Result<(), OutputError> {
        let mut files = Vec::new();
        list_files(self.temp.path(), Path::new(""), &mut files).map_err(|e| self.io(e))?;
        files.retain(|f| f != Path::new(MANIFEST_NAME));
        files.sort();
        for f in &files {
            let dest = self.dest.join(f);
            let id = Identity::of(&dest);
            if let Some((input, _)) = self.inputs.iter().find(|(_, i)| i.same(&id)) {
                return Err(OutputError::SameAsInput {
                    flag: self.flag.clone(),
                    path: self.path.join(f),
                    input: input.clone(),
                });
            }
        }
        let mut manifest = String::from(
            "# gullpath: the files of one complete run, written together; a file of this folder\n# not listed here is from an earlier or interrupted run.\n",
        );
        for f in &files {
            manifest.push_str(&f.to_string_lossy());
            manifest.push('\n');
        }
        std::fs::write(self.temp.path().join(MANIFEST_NAME), manifest).map_err(|e| self.io(e))?;
        let empty = std::fs::read_dir(&self.dest).map(|mut d| d.next().is_none());
        match empty {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Ok(true) => std::fs::remove_dir(&self.dest).map_err(|e| self.io(e))?,
            Ok(false) => return self.merge(&files),
            Err(e) => return Err(self.io(e)),
        }
        let temp = self.temp.keep();
        let moved = std::fs::rename(&temp, &self.dest);
        if moved.is_err() {
            let _ = std::fs::remove_dir_all(&temp);
        }
        moved.map_err(|e| OutputError::Io {
            flag: self.flag.clone(),
            path: self.path.clone(),
            source: e,
        })?;
        // Temporaries are 0700; a finished folder is readable like one made by mkdir.
        let _ = std::fs::set_permissions(&self.dest, std::fs::Permissions::from_mode(0o755));
        Ok(())
    }

    /// Into an existing, non-empty folder: file by file, manifest last.
    fn merge(self, files: &[PathBuf]) -> Result<(), OutputError> {
        let io = |e| self.io(e);
        let manifest = self.dest.join(MANIFEST_NAME);
        let previous: Vec<PathBuf> = std::fs::read_to_string(&manifest)
            .map(|t| {
                t.lines()
                    .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
                    .map(PathBuf::from)
                    .collect()
            })
            .unwrap_or_default();
        match std::fs::remove_file(&manifest) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(io(e)),
            _ => {}
        }
        for f in files {
            let to = self.dest.join(f);
            if let Some(dir) = to.parent() {
                std::fs::create_dir_all(dir).map_err(io)?;
            }
            std::fs::rename(self.temp.path().join(f), &to).map_err(io)?;
        }
        for old in previous.iter().filter(|p| !files.contains(p)) {
            let plain = old.components().all(|c| matches!(c, Component::Normal(_)));
            let p = self.dest.join(old);
            let id = Identity::of(&p);
            if plain && !self.inputs.iter().any(|(_, i)| i.same(&id)) {
                let _ = std::fs::remove_file(p);
            }
        }
        std::fs::rename(self.temp.path().join(MANIFEST_NAME), &manifest).map_err(io)?;
        Ok(())
    }
}

fn list_files(root: &Path, rel: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for e in std::fs::read_dir(root.join(rel))? {
        let e = e?;
        let r = rel.join(e.file_name());
        if e.file_type()?.is_dir() {
            list_files(root, &r, out)?;
        } else {
            out.push(r);
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Stdout.

/// A writer whose reader going away (EPIPE) is [`OutputError::Closed`], a normal quiet end.
pub struct QuietPipe<W: Write>(pub W);

impl<W: Write> QuietPipe<W> {
    /// Writes all of `bytes` and flushes.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        let r = self.0.write_all(bytes).and_then(|()| self.0.flush());
        r.map_err(|e| {
            if is_broken_pipe(&e) {
                OutputError::Closed
            } else {
                OutputError::Stdout(e)
            }
        })
    }

    /// Writes `line` and a newline.
    pub fn line(&mut self, line: &str) -> Result<(), OutputError> {
        let mut s = String::with_capacity(line.len() + 1);
        s.push_str(line);
        s.push('\n');
        self.write_all(s.as_bytes())
    }
}

/// Writes `bytes` to stdout; EPIPE is [`OutputError::Closed`] (exit 0 quietly), any other error
/// (`> /dev/full`: no space) is [`OutputError::Stdout`].
pub fn stdout_write(bytes: &[u8]) -> Result<(), OutputError> {
    QuietPipe(std::io::stdout().lock()).write_all(bytes)
}

/// Writes `line` and a newline to stdout, as [`stdout_write`].
pub fn stdout_line(line: &str) -> Result<(), OutputError> {
    QuietPipe(std::io::stdout().lock()).line(line)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    fn mode(p: &Path) -> u32 {
        std::fs::metadata(p).unwrap().permissions().mode() & 0o7777
    }

    #[test]
    fn outputs_never_overwrite_inputs_or_each_other() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("victim.png");
        std::fs::write(&input, b"input").unwrap();
        let hard = dir.path().join("hard.png");
        std::fs::hard_link(&input, &hard).unwrap();
        let soft = dir.path().join("soft.json");
        std::os::unix::fs::symlink("victim.png", &soft).unwrap();
        let mut set = OutputSet::new(std::slice::from_ref(&input));
        for p in [
            input.clone(),
            hard,
            soft,
            dir.path().join("./sub/../victim.png"),
        ] {
            let e = set.claim(&p, "--json").unwrap_err();
            assert!(matches!(e, OutputError::SameAsInput { .. }), "{p:?}: {e}");
            assert!(
                e.is_refusal() && e.to_string().contains("victim.png"),
                "{e}"
            );
        }
        let out = dir.path().join("x.rrd");
        set.claim(&out, "--json").unwrap();
        let e = set.claim(&out, "--rrd").unwrap_err();
        assert!(
            e.to_string().contains("--rrd") && e.to_string().contains("--json"),
            "{e}"
        );
        set.claim(Path::new("-"), "--csv").unwrap();
        assert!(set.claim(Path::new("-"), "--json").is_err());
        assert_eq!(std::fs::read(&input).unwrap(), b"input");
    }

    #[test]
    fn regular_files_are_replaced_atomically_with_their_mode() {
        let dir = tempfile::tempdir().unwrap();
        let mut set = OutputSet::new(&[]);
        let new = dir.path().join("deep/er/new.json");
        let t = set.claim(&new, "--json").unwrap();
        assert!(!t.is_direct() && !t.is_stdout());
        t.write(b"{}").unwrap();
        assert_eq!(std::fs::read(&new).unwrap(), b"{}");
        assert_eq!(mode(&new) & 0o600, 0o600);
        assert_eq!(mode(&new) & 0o111, 0);
        let old = dir.path().join("old.json");
        std::fs::write(&old, b"old").unwrap();
        std::fs::set_permissions(&old, std::fs::Permissions::from_mode(0o640)).unwrap();
        set.claim(&old, "--csv").unwrap().write(b"new").unwrap();
        assert_eq!(std::fs::read(&old).unwrap(), b"new");
        assert_eq!(mode(&old), 0o640);
        // Through a symbolic link: the target is replaced, the link stays a link.
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink("old.json", &link).unwrap();
        set = OutputSet::new(&[]);
        set.claim(&link, "--json").unwrap().write(b"via").unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().is_symlink());
        assert_eq!(std::fs::read(&old).unwrap(), b"via");
        // No temporary is left.
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 3, "{names:?}");
        assert!(
            live_temporaries()
                .iter()
                .all(|p| !p.starts_with(dir.path()))
        );
    }

    #[test]
    fn read_only_files_and_odd_kinds_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let ro = dir.path().join("ro.json");
        std::fs::write(&ro, b"keep").unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o444)).unwrap();
        let mut set = OutputSet::new(&[]);
        let e = set.claim(&ro, "--json").unwrap_err();
        assert!(e.to_string().contains("read-only (mode 0444)"), "{e}");
        assert_eq!(std::fs::read(&ro).unwrap(), b"keep");
        assert_eq!(mode(&ro), 0o444);
        let e = set.claim(dir.path(), "--json").unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
    }

    #[test]
    fn devices_are_written_directly() {
        let mut set = OutputSet::new(&[]);
        let t = set.claim(Path::new("/dev/null"), "--json").unwrap();
        assert!(t.is_direct());
        t.write(b"gone").unwrap();
        let meta = std::fs::metadata("/dev/null").unwrap();
        assert!(meta.file_type().is_char_device());
        let full = Path::new("/dev/full");
        if full.exists() {
            let e = set.claim(full, "--csv").unwrap().write(b"x").unwrap_err();
            assert!(matches!(e, OutputError::Io { .. }), "{e}");
            assert!(
                std::fs::metadata(full)
                    .unwrap()
                    .file_type()
                    .is_char_device()
            );
        }
    }

    #[test]
    fn a_stream_is_invisible_until_committed_and_gone_if_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r.rrd");
        let mut set = OutputSet::new(&[]);
        let t = set.claim(&out, "--rrd").unwrap();
        let mut s = t.stream().unwrap();
        let temp = s.path().unwrap().to_path_buf();
        assert!(live_temporaries().contains(&temp));
        s.write_all(b"part").unwrap();
        assert!(!out.exists());
        drop(s);
        assert!(!temp.exists() && !out.exists());
        assert!(!live_temporaries().contains(&temp));
        let mut s = t.stream().unwrap();
        // A library may write the path itself.
        std::fs::write(s.path().unwrap(), b"whole").unwrap();
        s.flush().unwrap();
        s.commit().unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"whole");
    }

    #[test]
    fn a_closed_pipe_is_a_quiet_end() {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let mut out = QuietPipe(writer);
        let e = out.line("hello").unwrap_err();
        assert!(e.is_closed(), "{e}");
        let mut buf = QuietPipe(Vec::new());
        buf.line("a").unwrap();
        assert_eq!(buf.0, b"a\n");
    }

    #[test]
    fn a_folder_appears_whole_and_a_rerun_replaces_its_files() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.toml");
        std::fs::write(&input, b"map").unwrap();
        let out = dir.path().join("bench");
        let mut set = OutputSet::new(std::slice::from_ref(&input));
        let d = set.claim_dir(&out, "--out").unwrap();
        d.write("results.json", b"1").unwrap();
        d.write("figures/a.png", b"a").unwrap();
        d.write("old.csv", b"o").unwrap();
        assert!(!out.exists());
        d.commit().unwrap();
        let manifest = std::fs::read_to_string(out.join(MANIFEST_NAME)).unwrap();
        assert!(
            manifest.ends_with("figures/a.png\nold.csv\nresults.json\n"),
            "{manifest}"
        );
        std::fs::write(out.join("notes.txt"), b"mine").unwrap();
        // A second run without old.csv: replaced, stale file removed, hand-written file kept.
        let d = OutputSet::new(&[]).claim_dir(&out, "--out").unwrap();
        d.write("results.json", b"2").unwrap();
        d.write("figures/a.png", b"b").unwrap();
        d.commit().unwrap();
        assert_eq!(std::fs::read(out.join("results.json")).unwrap(), b"2");
        assert!(!out.join("old.csv").exists());
        assert!(out.join("notes.txt").exists());
        // A dropped run leaves nothing.
        let d = OutputSet::new(&[]).claim_dir(&out, "--out").unwrap();
        let temp = d.path().to_path_buf();
        d.write("results.json", b"3").unwrap();
        drop(d);
        assert!(!temp.exists());
        assert_eq!(std::fs::read(out.join("results.json")).unwrap(), b"2");
        // An input inside the folder is never replaced.
        let d = set.claim_dir(dir.path(), "--out").unwrap();
        d.write("in.toml", b"x").unwrap();
        assert!(matches!(d.commit(), Err(OutputError::SameAsInput { .. })));
        assert_eq!(std::fs::read(&input).unwrap(), b"map");
    }
}
