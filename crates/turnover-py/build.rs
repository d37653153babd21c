//! Records the git commit the extension is built from (`turnover._core.build_commit`), so
//! that outputs of an installed wheel name their source, not only the version; `-dirty`
//! when the code (not the docs or data) differs from that commit.

use std::path::{Path, PathBuf};
use std::process::Command;

/// What is built into the package: a change elsewhere (docs, data) does not make it dirty
/// (the same list as `turnover._provenance.CODE`).
const CODE: [&str; 5] = ["crates", "python", "Cargo.toml", "Cargo.lock", "pyproject.toml"];

fn git(root: &Path, args: &[&str]) -> Option<String> {
    // --no-optional-locks: `git status` must not rewrite the index this script watches
    let out = Command::new("git").args(["--no-optional-locks", "-C"]).arg(root).args(args).output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let root = root.canonicalize().unwrap_or(root);
    // sources without their own checkout (an sdist, even inside another repository): unknown
    let toplevel = git(&root, &["rev-parse", "--show-toplevel"]).map(PathBuf::from);
    if toplevel.and_then(|t| t.canonicalize().ok()).as_deref() != Some(root.as_path()) {
        println!("cargo:rustc-env=TURNOVER_BUILD_COMMIT=unknown");
        return;
    }
    // a commit, a checkout or an edit of the code makes the next build record it again
    let mut ls_files = vec!["ls-files", "--"];
    ls_files.extend(CODE);
    for file in git(&root, &ls_files).unwrap_or_default().lines() {
        println!("cargo:rerun-if-changed={}", root.join(file).display());
    }
    if let Some(git_dir) = git(&root, &["rev-parse", "--absolute-git-dir"]) {
        for file in ["HEAD", "index", "logs/HEAD"] {
            println!("cargo:rerun-if-changed={git_dir}/{file}");
        }
    }
    let commit = match git(&root, &["rev-parse", "HEAD"]) {
        Some(head) if head.len() == 40 => {
            let mut args = vec!["status", "--porcelain", "--untracked-files=no", "--"];
            args.extend(CODE);
            let status = git(&root, &args);
            let dirty = status.is_none_or(|s| !s.is_empty());
            if dirty {
                format!("{head}-dirty")
            } else {
                head
            }
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=TURNOVER_BUILD_COMMIT={commit}");
}
