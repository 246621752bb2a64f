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
    let tmp = temp_path(path);
    let io = |e| MeshIoError::io(path, e);
    let f = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(io)?;
    let result = (|| {
        let mut w = BufWriter::with_capacity(1 << 20, &f);
        body(&mut w)?;
        w.flush().map_err(io)?;
        drop(w);
        f.sync_all().map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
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
