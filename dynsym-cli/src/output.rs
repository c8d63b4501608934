//! Writing results: into a temporary sibling first, then renamed into place, so an error never
//! leaves a partial file or folder behind.

use anyhow::{Context, bail};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// A temporary sibling of `path` (same folder, so the rename is atomic).
fn sibling(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{tag}-{}", std::process::id()))
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, synced, then renamed
/// into place; on any failure the temporary file is removed and `path` is left as it was.
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    if path.file_name().is_none() {
        bail!("{} is not a file name", path.display());
    }
    let tmp = sibling(path, "tmp");
    let result = (|| -> anyhow::Result<()> {
        let mut f = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot create {}", tmp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all()
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        std::fs::rename(&tmp, path)
            .with_context(|| format!("cannot move {} to {}", tmp.display(), path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes a folder of `(relative path, contents)` at `dir` atomically. An existing `dir` is
/// replaced only with `force`.
pub(crate) fn write_dir(
    dir: &Path,
    files: &[(PathBuf, String)],
    force: bool,
) -> anyhow::Result<()> {
    if dir.exists() && !force {
        bail!(
            "{} already exists; remove it, choose another folder, or pass --force",
            dir.display()
        );
    }
    let tmp = sibling(dir, "tmp");
    let result = (|| -> anyhow::Result<()> {
        for (rel, text) in files {
            let path = tmp.join(rel);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent)
                    .with_context(|| format!("cannot create {}", parent.display()))?;
            }
            std::fs::write(&path, text)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        if dir.exists() {
            let old = sibling(dir, "old");
            std::fs::rename(dir, &old)
                .with_context(|| format!("cannot replace {}", dir.display()))?;
            std::fs::rename(&tmp, dir)
                .with_context(|| format!("cannot write {}", dir.display()))?;
            std::fs::remove_dir_all(&old)
                .with_context(|| format!("cannot remove {}", old.display()))?;
        } else {
            std::fs::rename(&tmp, dir)
                .with_context(|| format!("cannot write {}", dir.display()))?;
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    result
}
