//! Writing output files, for every binary of the workspace (tablegen, evaluator): one rule.
//!
//! - `-` is standard output.
//! - A regular file, or a path that does not exist yet, is replaced atomically: the content is
//!   written to a temporary file in the same directory, synced, then renamed over the path, so
//!   the path holds either its old content or the whole new one.
//! - A symlink is followed to its final target, and that target is replaced atomically (in the
//!   target's directory): the link stays a link.
//! - A character device or a FIFO (`/dev/null`, `/dev/stdout` when it is a pipe, a named pipe),
//!   and any existing path under `/dev` or `/proc` (`/dev/stdout` redirected to a file), is
//!   written directly, in place (truncated, as a shell's `>`), never replaced by a file.
//! - A directory, a block device or a socket is refused.
//!
//! Key design decision: the rule lives in its own crate, below the physics and the charts, so
//! that a table, a chart and a CSV are written the same way by the libraries, both binaries and
//! the C ABI, and no library needs a chart crate to save a file.
#![deny(missing_docs)]

use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Where an output goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// Standard output (`-`).
    Stdout,
    /// A character device or FIFO, written in place.
    Direct(PathBuf),
    /// A regular file (or a new one), replaced atomically; symlinks already followed.
    Replace(PathBuf),
}

fn other(path: &Path, what: &str) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, format!("{}: {what}", path.display()))
}

/// Follows symlinks from `path` to the final path (which may not exist yet).
fn follow(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let t = std::fs::read_link(&p)?;
                p = if t.is_absolute() { t } else { p.parent().unwrap_or(Path::new("")).join(t) };
            }
            _ => return Ok(p),
        }
    }
    Err(other(path, "too many levels of symbolic links"))
}

/// What `path` is as an output (see the module documentation).
///
/// # Errors
/// A directory, block device or socket, or a symlink loop.
pub fn target(path: &Path) -> io::Result<Target> {
    if path.as_os_str() == "-" {
        return Ok(Target::Stdout);
    }
    // What the path finally is (through any links, /proc's magic ones included).
    if let Ok(m) = std::fs::metadata(path) {
        let ft = m.file_type();
        if ft.is_dir() {
            return Err(other(path, "is a directory"));
        }
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            // /dev/stdout, /proc/self/fd/N and the like are written in place whatever they lead
            // to (a redirected stdout is a regular file: replacing it would also touch /dev).
            let special = path.starts_with("/dev") || path.starts_with("/proc");
            if ft.is_char_device() || ft.is_fifo() || special {
                return Ok(Target::Direct(path.to_path_buf()));
            }
            if ft.is_block_device() || ft.is_socket() {
                return Err(other(path, "is a block device or socket, not an output file"));
            }
        }
    }
    let p = follow(path)?;
    if p.file_name().is_none() {
        return Err(other(path, "has no file name"));
    }
    Ok(Target::Replace(p))
}

/// Ends the process after standard output failed: quietly with 141 for a closed pipe (`| head`,
/// as a SIGPIPE would), else with the error on stderr and 1 (a full disk). Never a panic.
pub fn stdout_failed(e: io::Error) -> ! {
    if e.kind() == io::ErrorKind::BrokenPipe {
        std::process::exit(141);
    }
    eprintln!("cannot write to standard output: {e}");
    std::process::exit(1)
}

/// Prints `text` to standard output, flushed; failures as [`stdout_failed`]. The binaries'
/// `print!` and `println!` go through this (macros of the same names at the top of their main
/// files shadow std's).
pub fn print(text: &str) {
    let mut o = io::stdout().lock();
    if let Err(e) = o.write_all(text.as_bytes()).and_then(|()| o.flush()) {
        stdout_failed(e)
    }
}

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh temporary name for `final_path` in `dir`.
fn temp_name(dir: &Path, final_path: &Path) -> PathBuf {
    let name = final_path.file_name().map(|n| n.to_string_lossy().into_owned());
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{}.{}-{n}.tmp", name.unwrap_or_default(), std::process::id()))
}

fn parent(p: &Path) -> &Path {
    p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// Writes `bytes` to `path` by the rule of this module.
///
/// # Errors
/// As [`target`], and any I/O error (a temporary file is removed then; a full disk or a closed
/// pipe is an error, never a panic). Standard output's failures end the process as
/// [`stdout_failed`].
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    match target(path)? {
        Target::Stdout => {
            let mut o = io::stdout().lock();
            o.write_all(bytes).and_then(|()| o.flush()).map_err(|e| stdout_failed(e))
        }
        Target::Direct(p) => {
            let mut f = OpenOptions::new().write(true).truncate(true).open(p)?;
            f.write_all(bytes)?;
            f.flush()
        }
        Target::Replace(p) => replace(&p, |tmp| {
            let mut f = File::create(tmp)?;
            f.write_all(bytes)?;
            f.sync_all()
        }),
    }
}

/// Writes an output that a function makes as a complete file at a path it is given (an HDF5
/// table, a PNG from a converter): that path is a temporary file next to the final one, renamed
/// over it on success; for standard output, a device or a FIFO it is a temporary file in the
/// system's temporary directory, copied to the destination and removed.
///
/// # Errors
/// As [`write()`], and the function's own error.
pub fn write_with(path: &Path, make: impl FnOnce(&Path) -> io::Result<()>) -> io::Result<()> {
    match target(path)? {
        Target::Replace(p) => replace(&p, make),
        t => {
            let tmp = temp_name(&std::env::temp_dir(), Path::new("output"));
            let res = make(&tmp).and_then(|()| {
                let mut src = File::open(&tmp)?;
                match t {
                    Target::Stdout => {
                        let mut o = io::stdout().lock();
                        io::copy(&mut src, &mut o)
                            .and_then(|_| o.flush())
                            .map_err(|e| stdout_failed(e))
                    }
                    Target::Direct(p) => {
                        let mut f = OpenOptions::new().write(true).truncate(true).open(p)?;
                        io::copy(&mut src, &mut f)?;
                        f.flush()
                    }
                    Target::Replace(_) => unreachable!("handled above"),
                }
            });
            let _ = std::fs::remove_file(&tmp);
            res
        }
    }
}

/// Makes the file at a temporary path next to `p` and renames it over `p`.
fn replace(p: &Path, make: impl FnOnce(&Path) -> io::Result<()>) -> io::Result<()> {
    let tmp = temp_name(parent(p), p);
    let res = make(&tmp).and_then(|()| std::fs::rename(&tmp, p));
    if res.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("charts-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_symlink_stays_a_link_and_its_target_is_replaced() {
        let d = dir("link");
        std::fs::create_dir_all(d.join("real")).unwrap();
        std::fs::write(d.join("real/out.csv"), "old").unwrap();
        std::os::unix::fs::symlink("real/out.csv", d.join("link.csv")).unwrap();
        write(&d.join("link.csv"), b"new").unwrap();
        assert!(std::fs::symlink_metadata(d.join("link.csv")).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(d.join("real/out.csv")).unwrap(), "new");
        // No temporary file is left in either directory.
        for sub in [&d, &d.join("real")] {
            let left: Vec<_> = std::fs::read_dir(sub)
                .unwrap()
                .filter_map(|e| e.ok())
                .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
                .collect();
            assert!(left.is_empty(), "{left:?}");
        }
        // A dangling link: its target is created.
        std::os::unix::fs::symlink("real/new.csv", d.join("dangling.csv")).unwrap();
        write(&d.join("dangling.csv"), b"made").unwrap();
        assert_eq!(std::fs::read_to_string(d.join("real/new.csv")).unwrap(), "made");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn targets_by_kind() {
        let d = dir("kinds");
        assert_eq!(target(Path::new("-")).unwrap(), Target::Stdout);
        assert_eq!(target(Path::new("/dev/null")).unwrap(), Target::Direct("/dev/null".into()));
        let fd = Path::new("/proc/self/fd/2");
        assert_eq!(target(fd).unwrap(), Target::Direct(fd.into()));
        assert_eq!(target(&d.join("x")).unwrap(), Target::Replace(d.join("x")));
        let e = target(&d).unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
        std::os::unix::fs::symlink("loop", d.join("loop")).unwrap();
        let e = target(&d.join("loop")).unwrap_err().to_string();
        assert!(e.contains("too many levels"), "{e}");
        // A device is written in place (and /dev/full's error is reported, not a panic).
        write(Path::new("/dev/null"), b"x").unwrap();
        let e = write(Path::new("/dev/full"), b"x").unwrap_err();
        assert_eq!(e.raw_os_error(), Some(28), "{e}"); // ENOSPC
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::metadata("/dev/full").unwrap().file_type().is_char_device());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn write_with_makes_the_file_at_a_temporary_path() {
        let d = dir("with");
        let p = d.join("t.bin");
        write_with(&p, |tmp| {
            assert_ne!(tmp, p);
            std::fs::write(tmp, b"abc")
        })
        .unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"abc");
        // A failure leaves the old content and no temporary file.
        let e = write_with(&p, |tmp| {
            std::fs::write(tmp, b"half")?;
            Err(io::Error::other("boom"))
        });
        assert!(e.is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"abc");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
