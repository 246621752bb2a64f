//! Atomic file replacement: write to a temporary file in the target's
//! directory, `fsync` it, rename it over the target, then `fsync` the
//! directory (best effort). Readers never observe a half-written file; on
//! error the temporary file is removed and the target is untouched.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{MeshIoError, Result};

static COUNTER: AtomicU64 = AtomicU64::new(0);

fn temp_path(target: &Path) -> PathBuf {
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{name}.tmp.{}.{k}", std::process::id()))
}

/// Atomically (re)writes `path` with the bytes produced by `body`.
///
/// `body` receives a buffered writer; its errors are returned unchanged.
///
/// # Errors
/// [`MeshIoError::Io`] naming `path` if the temporary file cannot be created,
/// written, synced or renamed; any error returned by `body`.
pub fn write_atomic(
    path: impl AsRef<Path>,
    body: impl FnOnce(&mut BufWriter<&File>) -> Result<()>,
) -> Result<()> {
    let path = path.as_ref();
    write_atomic_with(path, |e| MeshIoError::io(path, e), body)
}

/// Atomically (re)writes `path` with `bytes`: the one single-file writer of
/// the workspace for callers with their own error types (pictures, caches,
/// reports), same guarantees as [`write_atomic`].
///
/// # Errors
/// The I/O error of creating, writing, syncing or renaming the temporary
/// file (the target is then untouched and the temporary file removed).
pub fn write_bytes_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_with(path.as_ref(), |e| e, |w| w.write_all(bytes))
}

/// The one implementation: temporary sibling (`create_new`, unique per
/// process and call), `body`, flush, `fsync`, rename, directory `fsync`
/// (best effort); on error the temporary file is removed.
fn write_atomic_with<E>(
    path: &Path,
    io: impl Fn(std::io::Error) -> E,
    body: impl FnOnce(&mut BufWriter<&File>) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let tmp = temp_path(path);
    let f = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(&io)?;
    let result = (|| {
        let mut w = BufWriter::with_capacity(1 << 20, &f);
        body(&mut w)?;
        w.flush().map_err(&io)?;
        drop(w);
        f.sync_all().map_err(&io)?;
        std::fs::rename(&tmp, path).map_err(&io)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
        return result;
    }
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".tmp."))
            .collect()
    }

    #[test]
    fn bytes_replace_the_file_whole_and_failures_leave_nothing() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("r.json");
        write_bytes_atomic(&p, b"first, longer content").unwrap();
        write_bytes_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second");
        assert!(leftovers(d.path()).is_empty());
        // a body error: the old file stays, no temporary file remains
        let e = write_atomic(&p, |_| {
            Err(MeshIoError::io(&p, std::io::Error::other("boom")))
        });
        assert!(e.is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"second");
        assert!(leftovers(d.path()).is_empty());
        // a rename onto a directory fails: nothing left behind
        let sub = d.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        std::fs::write(sub.join("x"), b"x").unwrap();
        assert!(write_bytes_atomic(&sub, b"y").is_err());
        assert!(leftovers(d.path()).is_empty());
        assert!(sub.is_dir());
    }
}
