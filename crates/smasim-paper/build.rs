//! Records the git commit the crate is built from as `SMASIM_GIT_COMMIT`, for the report's
//! provenance line (`reproduce::Provenance`). Outside a git checkout (a crate tarball) or without
//! git, nothing is set and the report says "unknown".

#[path = "build_watch.rs"]
mod watch;

use std::path::Path;

fn main() {
    println!("cargo:rerun-if-env-changed=SMASIM_GIT_COMMIT");
    let dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
    let dir = Path::new(&dir);
    if let Some(commit) = watch::git(dir, &["rev-parse", "--short=12", "HEAD"]) {
        println!("cargo:rustc-env=SMASIM_GIT_COMMIT={commit}");
        // rebuild when HEAD moves; only existing paths, or cargo would re-run this on every build
        for path in watch::watch_list(dir) {
            println!("cargo:rerun-if-changed={}", path.display());
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=build_watch.rs");
}
