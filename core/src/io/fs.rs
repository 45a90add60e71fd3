//! The file system, carefully: regular files read with a size bound (never a FIFO or a device),
//! and atomic writes that follow a symbolic link, refuse what is not a regular file and leave no
//! temporary file behind. Every reader and writer of Poise goes through these.

use std::io::Write;
use std::path::Path;

use crate::error::{CoreError, Result};

/// Opens a regular file of at most `max` bytes; anything else (a directory, a FIFO that would
/// block, a device that never ends, a file too large) is refused before it is opened.
pub fn open_regular_file(path: &Path, max: u64, what: &str) -> Result<(std::fs::File, u64)> {
    let meta = std::fs::metadata(path).map_err(|e| io_err(path, e))?;
    if !meta.is_file() {
        let kind = if meta.is_dir() { "a directory" } else { "not a regular file (a pipe, socket or device)" };
        return Err(CoreError::Io { path: path.display().to_string(), message: format!("is {kind}, not {what}") });
    }
    if meta.len() > max {
        return Err(CoreError::Io {
            path: path.display().to_string(),
            message: format!("is {} MiB, larger than {what} may be ({} MiB)", meta.len() >> 20, max >> 20),
        });
    }
    Ok((std::fs::File::open(path).map_err(|e| io_err(path, e))?, meta.len()))
}

/// Reads a whole regular file of at most `max` bytes (see [`open_regular_file`]).
pub fn read_regular_file(path: &Path, max: u64, what: &str) -> Result<Vec<u8>> {
    use std::io::Read;
    let (f, len) = open_regular_file(path, max, what)?;
    let mut bytes = Vec::with_capacity(len as usize);
    f.take(max + 1).read_to_end(&mut bytes).map_err(|e| io_err(path, e))?;
    if bytes.len() as u64 > max {
        return Err(CoreError::Io {
            path: path.display().to_string(),
            message: format!("grew beyond {} MiB while read", max >> 20),
        });
    }
    Ok(bytes)
}

fn io_err(path: &Path, e: std::io::Error) -> CoreError {
    CoreError::Io { path: path.display().to_string(), message: e.to_string() }
}

/// Where a write to `path` lands: a symbolic link's target (followed to its end, a dangling
/// link's too), so that a write replaces the file it points to and keeps the link. A directory,
/// FIFO, socket or device is refused: a write would block, vanish or replace it.
pub fn write_target(path: &Path) -> Result<std::path::PathBuf> {
    let mut target = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&target) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&target).map_err(|e| io_err(path, e))?;
                target = match target.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            Ok(m) if m.is_file() => return Ok(target),
            Ok(m) => {
                let kind = if m.is_dir() { "a directory" } else { "not a regular file (a pipe, socket or device)" };
                return Err(CoreError::Io {
                    path: path.display().to_string(),
                    message: format!("is {kind}: refusing to write over it"),
                });
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(target),
            Err(e) => return Err(io_err(path, e)),
        }
    }
    Err(CoreError::Io { path: path.display().to_string(), message: "too many levels of symbolic links".into() })
}

/// Removes temporary files that a killed write to `file_name` in `dir` left behind: those of a
/// process that is gone (`/proc` tells; where it does not, none are removed). This process's own
/// are never touched: another thread may be writing one.
fn remove_stale_temps(dir: &Path, file_name: &str) {
    let prefix = format!(".{file_name}.tmp-");
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name();
        // `.NAME.tmp-PID-N` (and the older `.NAME.tmp-PID`).
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.strip_prefix(&prefix))
            .and_then(|rest| rest.split('-').next())
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        let gone = pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists();
        if gone && e.file_type().is_ok_and(|t| t.is_file()) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// A number for each write of this process, so that two threads writing the same target never
/// share a temporary file.
static WRITES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Writes `bytes` to `path` atomically (temporary file + fsync + rename). A symbolic link is
/// followed (its target is replaced, the link kept); a directory, FIFO or device is refused;
/// temporary files of earlier writes that were killed are removed.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<()> {
    let target = write_target(path)?;
    let path = target.as_path();
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let file_name = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_else(|| "project".into());
    remove_stale_temps(&dir, &file_name);
    let n = WRITES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = dir.join(format!(".{file_name}.tmp-{}-{n}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_err(path, e));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Threads of one process writing the same target at once never share or remove each
    /// other's temporary file: every write succeeds, and the file is one of them, whole.
    #[test]
    fn concurrent_writes_to_one_target_all_succeed() {
        let dir = std::env::temp_dir().join(format!("poise-concurrent-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("same.txt");
        std::thread::scope(|s| {
            for i in 0..8 {
                let t = target.clone();
                s.spawn(move || {
                    for _ in 0..20 {
                        atomic_write(&t, format!("writer {i}").as_bytes()).unwrap();
                    }
                });
            }
        });
        assert!(std::fs::read_to_string(&target).unwrap().starts_with("writer "));
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().filter(|e| e.file_name() != "same.txt").collect();
        assert!(left.is_empty(), "temporary files left: {left:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Issue 21 §4: writers follow a symbolic link (the target replaced, the link kept), refuse
    /// a directory or a FIFO, and clear the temporary file a killed write left.
    #[cfg(unix)]
    #[test]
    fn writes_follow_links_refuse_devices_and_clear_stale_temps() {
        let dir = std::env::temp_dir().join(format!("poise-write-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("real")).unwrap();
        let target = dir.join("real/out.txt");
        std::fs::write(&target, "old").unwrap();
        let link = dir.join("link.txt");
        std::os::unix::fs::symlink("real/out.txt", &link).unwrap();
        atomic_write(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link is kept");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        // A dangling link: its target is created.
        let dangling = dir.join("dangling.txt");
        std::os::unix::fs::symlink("real/new.txt", &dangling).unwrap();
        atomic_write(&dangling, b"x").unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("real/new.txt")).unwrap(), "x");
        // A directory and a FIFO are refused, and left as they are.
        let e = atomic_write(&dir.join("real"), b"x").unwrap_err().to_string();
        assert!(e.contains("directory"), "{e}");
        let fifo = dir.join("fifo");
        if std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
            let e = atomic_write(&fifo, b"x").unwrap_err().to_string();
            assert!(e.contains("not a regular file"), "{e}");
            assert!(!std::fs::metadata(&fifo).unwrap().is_file());
        }
        // A temporary file of a killed write (a process that is gone) is removed by the next.
        let stale = dir.join("real/.out.txt.tmp-4000000");
        std::fs::write(&stale, "half").unwrap();
        atomic_write(&target, b"again").unwrap();
        assert!(!stale.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
