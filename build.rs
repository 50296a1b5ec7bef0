//! Sets `GULLPATH_GIT_DESCRIBE` (the commit a recording names, src/record/info.rs) to
//! `git describe --always --tags` of the source tree, or to the crate version when that fails
//! (no git, no repository: a crate tarball). Reruns only when the checked-out commit changes:
//! `.git/HEAD` and the branch file it points to (a worktree's `.git` is a file naming its git
//! dir; both are followed), never on a source edit.

use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into()));
    for file in git_files(&root) {
        println!("cargo:rerun-if-changed={}", file.display());
    }
    let describe = Command::new("git")
        .args(["describe", "--always", "--tags"])
        .current_dir(&root)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| std::env::var("CARGO_PKG_VERSION").unwrap_or_default());
    println!("cargo:rustc-env=GULLPATH_GIT_DESCRIBE={describe}");
}

/// `HEAD` and, when it names a branch stored as a loose file, that file: the files whose change
/// means another commit. Only existing files are listed (cargo reruns a build script on every
/// build when a listed file is missing).
fn git_files(root: &Path) -> Vec<PathBuf> {
    let dot_git = root.join(".git");
    let git_dir = if dot_git.is_dir() {
        dot_git
    } else if let Ok(text) = std::fs::read_to_string(&dot_git) {
        match text.trim().strip_prefix("gitdir:") {
            Some(d) => root.join(d.trim()),
            None => return Vec::new(),
        }
    } else {
        return Vec::new();
    };
    let head = git_dir.join("HEAD");
    let mut files = Vec::new();
    if !head.is_file() {
        return files;
    }
    files.push(head.clone());
    // A worktree's branches live in the main repository's git dir (`commondir`).
    let common = std::fs::read_to_string(git_dir.join("commondir"))
        .map(|c| git_dir.join(c.trim()))
        .unwrap_or_else(|_| git_dir.clone());
    if let Some(r) = std::fs::read_to_string(&head)
        .ok()
        .and_then(|t| t.trim().strip_prefix("ref:").map(|r| r.trim().to_string()))
    {
        for dir in [&git_dir, &common] {
            let f = dir.join(&r);
            if f.is_file() {
                files.push(f);
                break;
            }
        }
    }
    files
}
