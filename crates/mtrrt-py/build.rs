//! Records which commit the extension was built from (`_core.BUILD_COMMIT`), so that a
//! result can say which build made it: `MTRRT_COMMIT` if set (a build without git, such
//! as from the sdist), else `git rev-parse`, with `-dirty` for uncommitted changes to
//! tracked files, else "unknown".

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    println!("cargo:rerun-if-env-changed=MTRRT_COMMIT");
    let commit = std::env::var("MTRRT_COMMIT").ok().or_else(|| {
        let head = git(&["rev-parse", "--short=12", "HEAD"])?;
        // Rebuild when HEAD moves or the index changes (a commit, a checkout, an add).
        for path in ["HEAD", "index"] {
            if let Some(p) = git(&["rev-parse", "--git-path", path]) {
                println!("cargo:rerun-if-changed={p}");
            }
        }
        let dirty =
            git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
        Some(if dirty { format!("{head}-dirty") } else { head })
    });
    let commit = commit.unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=MTRRT_COMMIT={commit}");
}
