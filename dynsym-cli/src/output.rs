//! Everything the command writes goes through here.
//!
//! - [`print`]: standard output. A write error is an error (`cannot write to standard output:
//!   No space left on device`), never a panic; a reader that went away (EPIPE, `dynsym … | head`)
//!   is [`BrokenPipe`], which `main` turns into a quiet exit with status 141 (128 + SIGPIPE, what
//!   the shell reports for `cat` in the same place).
//! - [`write_file`]: `-o FILE`. Output goes to what `FILE` names: a regular file (or a path that
//!   does not exist yet) is written into a temporary sibling, synced and renamed into place, so an
//!   error never leaves a partial file; a symlink is followed and its target written that way (the
//!   symlink stays a symlink); a FIFO, a device or another non-regular file is opened and written
//!   directly (`-o /dev/null`); `/dev/stdout` and `/dev/stderr` are the process's own (so
//!   `>> log` appends as the shell set it up).
//! - [`write_dir`]: `crate -o DIR`, built in a temporary sibling folder and renamed into place;
//!   `--force` replaces only a folder that `dynsym crate` wrote (or an empty one), never a file.
//!
//! On every failure path the temporary file or folder is removed: nothing is left beside the
//! output.

use anyhow::{Context, bail};
use std::fmt;
use std::fs;
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};

/// Standard output's reader has gone (EPIPE): not worth a message; `main` exits with status 141.
#[derive(Debug)]
pub(crate) struct BrokenPipe;

impl fmt::Display for BrokenPipe {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("standard output was closed by its reader")
    }
}

impl std::error::Error for BrokenPipe {}

/// The exit status of a [`BrokenPipe`]: 128 + SIGPIPE.
pub(crate) const BROKEN_PIPE_STATUS: u8 = 141;

/// Writes `bytes` to standard output and flushes it; a write error is returned, EPIPE as
/// [`BrokenPipe`].
pub(crate) fn print(bytes: &[u8]) -> anyhow::Result<()> {
    let mut out = io::stdout().lock();
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .map_err(|e| {
            if e.kind() == io::ErrorKind::BrokenPipe {
                anyhow::Error::new(BrokenPipe)
            } else {
                anyhow::Error::new(e).context("cannot write to standard output")
            }
        })
}

/// Writes a line to standard error. Errors are ignored: it is where errors would be reported.
/// A spinner on screen is taken off meanwhile ([`crate::progress::suspend`]).
pub(crate) fn note(text: &str) {
    crate::progress::suspend(|| {
        let mut err = io::stderr().lock();
        let _ = writeln!(err, "{text}");
        let _ = err.flush();
    });
}

/// The most bytes of one file or folder name (`NAME_MAX` on Linux, and on macOS's APFS).
const NAME_MAX: usize = 255;

/// The most bytes of a whole path (`PATH_MAX` on Linux, with its terminating zero).
const PATH_MAX: usize = 4096;

/// An error unless every name of `path` fits in [`NAME_MAX`] bytes and the path in
/// [`PATH_MAX`]: said before anything is written, rather than as the system's "File name too
/// long" about a temporary name.
fn check_length(path: &Path) -> anyhow::Result<()> {
    use std::os::unix::ffi::OsStrExt as _;
    for part in path.components() {
        let bytes = part.as_os_str().as_bytes().len();
        if bytes > NAME_MAX {
            let name = part.as_os_str().to_string_lossy();
            let start: String = name.chars().take(24).collect();
            bail!(
                "{}: the name `{start}…` is {bytes} bytes long, and a file or folder name may have at most {NAME_MAX} bytes (NAME_MAX on Linux)\n  help: choose a shorter name for -o",
                path.display()
            );
        }
    }
    let bytes = path.as_os_str().as_bytes().len();
    if bytes >= PATH_MAX {
        bail!(
            "the path given to -o is {bytes} bytes long, and a path may have at most {} bytes (PATH_MAX on Linux)\n  help: choose a shorter path, or write from a folder nearer the output",
            PATH_MAX - 1
        );
    }
    Ok(())
}

/// A temporary sibling of `path` (same folder, so the rename is atomic), created by `create`;
/// a name already taken (left by another process) is skipped, never reused. Its name is
/// `.NAME.TAG-PID`, with `NAME` shortened where the whole would pass [`NAME_MAX`] bytes.
fn create_sibling(
    path: &Path,
    tag: &str,
    create: impl Fn(&Path) -> io::Result<()>,
) -> anyhow::Result<PathBuf> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let pid = std::process::id();
    for k in 0..100 {
        let suffix = if k == 0 {
            format!("{pid}")
        } else {
            format!("{pid}-{k}")
        };
        let mut short = name.as_str();
        let room = NAME_MAX.saturating_sub(tag.len() + suffix.len() + 3);
        if short.len() > room {
            let mut end = room;
            while !short.is_char_boundary(end) {
                end -= 1;
            }
            short = &short[..end];
        }
        let tmp = path.with_file_name(format!(".{short}.{tag}-{suffix}"));
        match create(&tmp) {
            Ok(()) => return Ok(tmp),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => {
                return Err(anyhow::Error::new(e).context(format!(
                    "cannot create the temporary {} beside {}",
                    tmp.display(),
                    path.display()
                )));
            }
        }
    }
    bail!(
        "cannot create a temporary name beside {}: 100 names are taken; remove the stale `.{name}.{tag}-*` entries",
        path.display()
    )
}

/// Where `-o` output goes.
#[derive(Debug, PartialEq)]
enum Target {
    /// Standard output (`/dev/stdout`).
    Stdout,
    /// Standard error (`/dev/stderr`).
    Stderr,
    /// A FIFO, device or other non-regular file: opened and written as it is.
    Direct(PathBuf),
    /// A regular file, existing or not: replaced atomically.
    Replace(PathBuf),
}

/// The end of a chain of symlinks, by reading each link (a dangling link's target, too).
fn follow_links(path: &Path) -> anyhow::Result<PathBuf> {
    let mut p = path.to_owned();
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = fs::read_link(&p)
                    .with_context(|| format!("cannot read the symlink {}", p.display()))?;
                p = match p.parent() {
                    Some(parent) if target.is_relative() => parent.join(target),
                    _ => target,
                };
            }
            _ => return Ok(p),
        }
    }
    bail!(
        "{}: too many levels of symbolic links; point -o at a file",
        path.display()
    )
}

/// What `path` names, for writing a file to it.
fn file_target(path: &Path) -> anyhow::Result<Target> {
    if ["/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"]
        .iter()
        .any(|s| path == Path::new(s))
    {
        return Ok(Target::Stdout);
    }
    if ["/dev/stderr", "/dev/fd/2", "/proc/self/fd/2"]
        .iter()
        .any(|s| path == Path::new(s))
    {
        return Ok(Target::Stderr);
    }
    match fs::metadata(path) {
        Ok(m) if m.is_dir() => bail!("{} is a folder; -o names the file to write", path.display()),
        Ok(m) if m.is_file() => {
            let link = fs::symlink_metadata(path).is_ok_and(|l| l.file_type().is_symlink());
            Ok(Target::Replace(if link {
                fs::canonicalize(path)
                    .with_context(|| format!("cannot resolve the symlink {}", path.display()))?
            } else {
                path.to_owned()
            }))
        }
        Ok(_) => Ok(Target::Direct(path.to_owned())),
        // Nothing there, or a dangling symlink: create the file (at the link's target).
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            let target = follow_links(path)?;
            match target.parent() {
                Some(parent) if !parent.as_os_str().is_empty() && !parent.is_dir() => bail!(
                    "cannot create {}: the folder {} does not exist",
                    path.display(),
                    parent.display()
                ),
                _ => Ok(Target::Replace(target)),
            }
        }
        Err(e) => Err(anyhow::Error::new(e).context(format!("cannot write {}", path.display()))),
    }
}

/// Writes `bytes` to what `path` names (see the module's documentation).
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    if path.file_name().is_none() {
        bail!("{} is not a file name", path.display());
    }
    check_length(path)?;
    match file_target(path)? {
        Target::Stdout => print(bytes),
        Target::Stderr => {
            let mut err = io::stderr().lock();
            err.write_all(bytes)
                .and_then(|()| err.flush())
                .context("cannot write to standard error")
        }
        Target::Direct(p) => {
            let mut f = fs::OpenOptions::new()
                .write(true)
                .open(&p)
                .with_context(|| format!("cannot open {}", p.display()))?;
            f.write_all(bytes)
                .and_then(|()| f.flush())
                .with_context(|| format!("cannot write {}", p.display()))
        }
        Target::Replace(p) => replace_file(&p, bytes),
    }
}

/// Writes `bytes` to the regular file `path` atomically: a temporary sibling (with the old
/// file's permissions), synced, then renamed into place; on any failure the temporary file is
/// removed and `path` is left as it was.
fn replace_file(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let old_permissions = fs::metadata(path).ok().map(|m| m.permissions());
    let tmp = create_sibling(path, "tmp", |p| {
        fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(p)
            .map(drop)
    })?;
    let result = (|| -> anyhow::Result<()> {
        let mut f = fs::OpenOptions::new()
            .write(true)
            .open(&tmp)
            .with_context(|| format!("cannot open {}", tmp.display()))?;
        f.write_all(bytes)
            .and_then(|()| f.sync_all())
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        if let Some(permissions) = old_permissions {
            fs::set_permissions(&tmp, permissions)
                .with_context(|| format!("cannot set the permissions of {}", tmp.display()))?;
        }
        fs::rename(&tmp, path)
            .with_context(|| format!("cannot move {} to {}", tmp.display(), path.display()))
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Whether `dir` holds a crate that `dynsym crate` wrote: its `Cargo.toml` and `src/lib.rs`
/// both say "generated by dynsym".
fn is_generated_crate(dir: &Path) -> bool {
    let marked = |rel: &str| {
        fs::read_to_string(dir.join(rel)).is_ok_and(|text| text.contains("generated by dynsym"))
    };
    marked("Cargo.toml") && marked("src/lib.rs")
}

/// What kind of thing `m` describes, for messages.
fn kind(m: &fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt as _;
    let t = m.file_type();
    if t.is_file() {
        "a regular file"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a folder"
    }
}

/// Writes a folder of `(relative path, contents)` at `dir` atomically. An existing `dir` is
/// replaced only with `force`, and only if `dynsym crate` wrote it (or it is empty) and it holds
/// nothing but what the generator writes (and what building it adds: `Cargo.lock`, Cargo's
/// `target/`); a symlink to a folder is followed (it stays a symlink). Writers of folders in
/// one parent folder take turns ([`ParentLock`]), so concurrent runs onto the same `dir` each
/// leave a complete crate and nothing beside it.
pub(crate) fn write_dir(
    dir: &Path,
    files: &[(PathBuf, String)],
    force: bool,
) -> anyhow::Result<()> {
    write_dir_with(dir, files, force, &|from, to| fs::rename(from, to))
}

/// An exclusive `flock` on a folder, held until dropped (the system releases it if the process
/// dies): a lock with no file of its own, so nothing is left behind.
struct ParentLock {
    _file: Option<fs::File>,
}

impl ParentLock {
    /// Waits for the lock on `parent`. Where it is not a folder (the write then fails with
    /// that) or the file system cannot lock (some network file systems), no lock.
    fn take(parent: &Path) -> ParentLock {
        let parent = if parent.as_os_str().is_empty() {
            Path::new(".")
        } else {
            parent
        };
        ParentLock {
            _file: fs::File::open(parent).ok().filter(|f| f.lock().is_ok()),
        }
    }
}

/// How many entries an error lists before "and N more".
const LISTED: usize = 10;

/// What in `dir` (an existing crate folder) is not one of `files` nor a folder holding them, nor
/// what building the crate adds (`Cargo.lock`, a `target/` with Cargo's `CACHEDIR.TAG`): the
/// entries `--force` would delete, relative to `dir`, folders with a trailing `/`, sorted.
fn unexpected_entries(dir: &Path, files: &[(PathBuf, String)]) -> io::Result<Vec<String>> {
    let expected: Vec<&Path> = files.iter().map(|(p, _)| p.as_path()).collect();
    let holds = |rel: &Path| expected.iter().any(|p| p.starts_with(rel) && *p != rel);
    let mut out = Vec::new();
    let mut pending = vec![PathBuf::new()];
    while let Some(rel) = pending.pop() {
        let mut entries: Vec<(PathBuf, bool)> = fs::read_dir(dir.join(&rel))?
            .map(|e| {
                let e = e?;
                Ok((rel.join(e.file_name()), e.file_type()?.is_dir()))
            })
            .collect::<io::Result<_>>()?;
        entries.sort();
        for (path, is_dir) in entries {
            let top = rel.as_os_str().is_empty();
            let built = top
                && ((path == Path::new("Cargo.lock") && !is_dir)
                    || (path == Path::new("target")
                        && is_dir
                        && dir.join("target/CACHEDIR.TAG").is_file()));
            if built || (!is_dir && expected.contains(&path.as_path())) {
                continue;
            }
            if is_dir && holds(&path) {
                pending.push(path);
                continue;
            }
            let mut shown = path.to_string_lossy().into_owned();
            if is_dir {
                shown.push('/');
            }
            out.push(shown);
        }
    }
    out.sort();
    Ok(out)
}

/// [`write_dir`] with the rename to use (the tests make it fail).
fn write_dir_with(
    dir: &Path,
    files: &[(PathBuf, String)],
    force: bool,
    rename: &dyn Fn(&Path, &Path) -> io::Result<()>,
) -> anyhow::Result<()> {
    if dir.file_name().is_none() {
        bail!("{} is not a folder name", dir.display());
    }
    check_length(dir)?;
    let shown = dir.display();
    let target = follow_links(dir)?;
    // From the look at what is there to the last rename, no other writer in this folder.
    let _lock = ParentLock::take(target.parent().unwrap_or(Path::new("")));
    let replace = match fs::symlink_metadata(&target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => false,
        Err(e) => return Err(anyhow::Error::new(e).context(format!("cannot write {shown}"))),
        Ok(m) if !m.is_dir() => bail!(
            "{shown} exists and is {}, not a folder; choose another folder (--force replaces only a crate folder that dynsym wrote)",
            kind(&m)
        ),
        Ok(_) if !force => {
            bail!("{shown} already exists; remove it, choose another folder, or pass --force")
        }
        Ok(_) => {
            let empty = fs::read_dir(&target)
                .with_context(|| format!("cannot read {shown}"))?
                .next()
                .is_none();
            if !empty && !is_generated_crate(&target) {
                bail!(
                    "{shown} is a folder that `dynsym crate` did not write (its Cargo.toml and src/lib.rs do not say \"generated by dynsym\"); --force replaces only such a folder: remove it yourself or choose another folder"
                );
            }
            let extra = unexpected_entries(&target, files)
                .with_context(|| format!("cannot read {shown}"))?;
            if !extra.is_empty() {
                let mut list = extra
                    .iter()
                    .take(LISTED)
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ");
                if extra.len() > LISTED {
                    list.push_str(&format!(" and {} more", extra.len() - LISTED));
                }
                bail!(
                    "{shown} holds {} that `dynsym crate` did not write, which --force would delete: {list}\n  help: move {} out of the folder (or delete {} yourself) and run again, or write the crate to another folder",
                    if extra.len() == 1 {
                        "an entry"
                    } else {
                        "entries"
                    },
                    if extra.len() == 1 { "it" } else { "them" },
                    if extra.len() == 1 { "it" } else { "them" },
                );
            }
            true
        }
    };
    match target.parent() {
        Some(parent) if !parent.as_os_str().is_empty() && !parent.is_dir() => bail!(
            "cannot create {shown}: the folder {} does not exist",
            parent.display()
        ),
        _ => {}
    }
    let tmp = create_sibling(&target, "tmp", |p| fs::create_dir(p))?;
    let result = (|| -> anyhow::Result<()> {
        for (rel, text) in files {
            let path = tmp.join(rel);
            if let Some(parent) = path.parent() {
                fs::create_dir_all(parent)
                    .with_context(|| format!("cannot create {}", parent.display()))?;
            }
            fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        }
        if !replace {
            return rename(&tmp, &target)
                .with_context(|| format!("cannot move {} to {shown}", tmp.display()));
        }
        let old = create_sibling(&target, "old", |p| fs::create_dir(p))?;
        // `old` is an empty folder: renaming a folder onto it replaces it.
        if let Err(e) = rename(&target, &old) {
            let _ = fs::remove_dir(&old);
            return Err(anyhow::Error::new(e).context(format!("cannot replace {shown}")));
        }
        if let Err(e) = rename(&tmp, &target) {
            // Put the old crate back.
            if let Err(again) = rename(&old, &target) {
                bail!(
                    "cannot move {} to {shown} ({e}), nor put the old crate back from {} ({again}); move it back by hand",
                    tmp.display(),
                    old.display(),
                );
            }
            return Err(
                anyhow::Error::new(e).context(format!("cannot move {} to {shown}", tmp.display()))
            );
        }
        fs::remove_dir_all(&old).with_context(|| {
            format!(
                "wrote {shown}, but cannot remove the old crate, moved to {}; remove it by hand",
                old.display()
            )
        })
    })();
    if result.is_err() && tmp.exists() {
        let _ = fs::remove_dir_all(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// A temporary folder, removed when dropped (also on a panic); a path by `Deref`.
    struct Scratch(tempfile::TempDir);

    impl std::ops::Deref for Scratch {
        type Target = Path;
        fn deref(&self) -> &Path {
            self.0.path()
        }
    }

    impl AsRef<Path> for Scratch {
        fn as_ref(&self) -> &Path {
            self.0.path()
        }
    }

    fn scratch(name: &str) -> Scratch {
        let prefix = format!("dynsym-output-{name}-");
        Scratch(tempfile::Builder::new().prefix(&prefix).tempdir().unwrap())
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn crate_files(tag: &str) -> Vec<(PathBuf, String)> {
        vec![
            (
                "Cargo.toml".into(),
                format!("# generated by dynsym {tag}\n"),
            ),
            (
                "src/lib.rs".into(),
                format!("//! generated by dynsym {tag}\n"),
            ),
        ]
    }

    /// A rename that fails on its `n`th call (1-based) and works otherwise.
    fn failing_on(n: usize, calls: &Cell<usize>) -> impl Fn(&Path, &Path) -> io::Result<()> + '_ {
        failing_on_all(vec![n], calls)
    }

    /// A rename that fails on the calls listed (1-based) and works otherwise.
    fn failing_on_all(
        ns: Vec<usize>,
        calls: &Cell<usize>,
    ) -> impl Fn(&Path, &Path) -> io::Result<()> + '_ {
        move |from, to| {
            calls.set(calls.get() + 1);
            if ns.contains(&calls.get()) {
                Err(io::Error::other("injected rename failure"))
            } else {
                fs::rename(from, to)
            }
        }
    }

    #[test]
    fn every_failing_rename_leaves_the_old_crate_and_no_strays() {
        let dir = scratch("rename");
        let out = dir.join("krate");
        write_dir(&out, &crate_files("old"), false).unwrap();
        // 1: the old crate aside; 2: the new one into place.
        for n in [1, 2] {
            let calls = Cell::new(0);
            let e = write_dir_with(&out, &crate_files("new"), true, &failing_on(n, &calls))
                .unwrap_err();
            assert!(
                format!("{e:#}").contains("injected rename failure"),
                "{e:#}"
            );
            assert_eq!(names(&dir), ["krate"], "rename {n}");
            let toml = fs::read_to_string(out.join("Cargo.toml")).unwrap();
            assert!(toml.contains("old"), "rename {n}: the old crate is kept");
        }
        // A new folder whose one rename fails.
        let calls = Cell::new(0);
        let fresh = dir.join("fresh");
        write_dir_with(&fresh, &crate_files("new"), false, &failing_on(1, &calls)).unwrap_err();
        assert_eq!(names(&dir), ["krate"]);
        // The new crate cannot be moved in, nor the old one back: the error says where it is.
        let calls = Cell::new(0);
        let e = write_dir_with(
            &out,
            &crate_files("new"),
            true,
            &failing_on_all(vec![2, 3], &calls),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("nor put the old crate back from"), "{e}");
        let old = names(&dir)
            .into_iter()
            .find(|n| n.starts_with(".krate.old-"))
            .unwrap();
        assert!(e.contains(&old), "{e}");
        assert_eq!(
            names(&dir).len(),
            1,
            "only the old crate, where the error says"
        );
        fs::rename(dir.join(&old), &out).unwrap();
        // And with no failure the crate is replaced.
        write_dir(&out, &crate_files("new"), true).unwrap();
        assert!(
            fs::read_to_string(out.join("Cargo.toml"))
                .unwrap()
                .contains("new")
        );
        assert_eq!(names(&dir), ["krate"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn force_replaces_only_a_generated_or_empty_folder() {
        let dir = scratch("force");
        let mine = dir.join("mine");
        fs::create_dir(&mine).unwrap();
        fs::write(mine.join("notes.txt"), "keep").unwrap();
        let e = write_dir(&mine, &crate_files("new"), true).unwrap_err();
        assert!(e.to_string().contains("did not write"), "{e}");
        assert_eq!(fs::read_to_string(mine.join("notes.txt")).unwrap(), "keep");
        let empty = dir.join("empty");
        fs::create_dir(&empty).unwrap();
        write_dir(&empty, &crate_files("new"), true).unwrap();
        assert!(is_generated_crate(&empty));
        assert_eq!(names(&dir), ["empty", "mine"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_targets_of_o() {
        let dir = scratch("target");
        assert_eq!(
            file_target(Path::new("/dev/stdout")).unwrap(),
            Target::Stdout
        );
        assert_eq!(
            file_target(Path::new("/dev/stderr")).unwrap(),
            Target::Stderr
        );
        assert_eq!(
            file_target(Path::new("/dev/null")).unwrap(),
            Target::Direct("/dev/null".into())
        );
        let file = dir.join("f.rs");
        assert_eq!(file_target(&file).unwrap(), Target::Replace(file.clone()));
        // A dangling relative symlink: its target is created.
        let link = dir.join("link.rs");
        std::os::unix::fs::symlink("f.rs", &link).unwrap();
        assert_eq!(file_target(&link).unwrap(), Target::Replace(file.clone()));
        let e = file_target(&dir).unwrap_err();
        assert!(e.to_string().contains("is a folder"), "{e}");
        let e = file_target(&dir.join("no/such.rs")).unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{e}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
