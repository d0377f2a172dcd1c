//! What the build script watches to notice that HEAD names another commit (shared with the test
//! `tests/build_watch.rs`, which builds real repositories).
//!
//! Cargo re-runs a build script on every build while a path it watches does not exist, so only
//! paths that exist are listed: `HEAD` (a branch switch, a detached HEAD moving), the loose ref of
//! the branch HEAD points to (a commit), `packed-refs` (`git gc`, `git pack-refs`) and a reftable
//! directory. A branch whose ref is only packed gets a loose file on its next commit, which no
//! listed file would show, so the nearest existing directory of that file is watched instead.

use std::path::{Path, PathBuf};
use std::process::Command;

/// `git ARGS` run in `dir`: its trimmed output, None when git is missing, fails or prints nothing.
pub fn git(dir: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(dir)
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!text.is_empty()).then_some(text)
}

/// The existing paths whose change may move HEAD of the checkout holding `dir`; empty outside git.
pub fn watch_list(dir: &Path) -> Vec<PathBuf> {
    // `--git-path` answers relative to `dir`, or absolute (a worktree)
    let path = |name: &str| git(dir, &["rev-parse", "--git-path", name]).map(|p| dir.join(p));
    let mut watch = Vec::new();
    watch.extend(path("HEAD").filter(|p| p.is_file()));
    watch.extend(path("packed-refs").filter(|p| p.is_file()));
    watch.extend(path("reftable").filter(|p| p.is_dir()));
    if let Some(loose) = git(dir, &["symbolic-ref", "-q", "HEAD"]).and_then(|r| path(&r)) {
        if loose.is_file() {
            watch.push(loose);
        } else if let Some(parent) = loose.ancestors().skip(1).find(|p| p.is_dir()) {
            watch.push(parent.to_path_buf());
        }
    }
    watch
}
