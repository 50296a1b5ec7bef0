//! Helpers shared by the integration tests: the project's own maps/, copied to temp folders.

use std::path::{Path, PathBuf};

/// The project's maps/ folder.
pub fn maps() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("maps")
}

/// A temp folder with copies of `files` (paths under maps/, copied flat).
pub fn copies(files: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for f in files {
        let to = dir.path().join(Path::new(f).file_name().unwrap());
        std::fs::copy(maps().join(f), to).unwrap();
    }
    dir
}
