//! Atomic file writes: a temporary file in the target's directory, renamed
//! over the target only once completely written and synced.
//!
//! A failure (or a crash) part-way leaves the target as it was — absent or
//! its previous content — and no temporary file behind (it is deleted on
//! error; after a hard crash a hidden `.NAME.*.tmp` may remain, never a
//! half-written `NAME`). Files are created readable by all (mode 0644 on Unix).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::GridError;

/// Writes `path` atomically: `write` fills a buffered temporary file in the
/// same directory, which is synced and renamed to `path`. On any error the
/// temporary file is removed and `path` is untouched.
///
/// # Errors
///
/// [`GridError::Io`] if the temporary file cannot be created, written, synced
/// or renamed, or the error `write` returns; `path` is then untouched.
///
/// # Examples
///
/// ```
/// use std::io::Write;
/// let dir = std::env::temp_dir().join(format!("cogrid-atomic-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("hello.txt");
/// cogrid_grid::io::atomic::write_atomic(&path, |w| w.write_all(b"hi")).unwrap();
/// assert_eq!(std::fs::read(&path).unwrap(), b"hi");
/// let failed = cogrid_grid::io::atomic::write_atomic(&path, |w| {
///     w.write_all(b"half")?;
///     Err(std::io::Error::other("disk on fire"))
/// });
/// assert!(failed.is_err());
/// assert_eq!(std::fs::read(&path).unwrap(), b"hi"); // unchanged
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic<F>(path: &Path, write: F) -> Result<(), GridError>
where
    F: FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
{
    let err = |e| GridError::io(path, e);
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| err(std::io::Error::other("path has no file name")))?;
    let prefix = format!(".{}.", name.to_string_lossy());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // Temporary files are private (0600) by default; the final file should be
    // readable like any file the user writes.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let tmp = builder.tempfile_in(dir).map_err(err)?;
    // `temp_path` deletes the file when dropped, so every early return cleans up.
    let (file, temp_path) = tmp.into_parts();
    let mut w = BufWriter::with_capacity(1 << 20, file);
    write(&mut w).map_err(err)?;
    w.flush().map_err(err)?;
    let file = w.into_inner().map_err(|e| err(e.into_error()))?;
    file.sync_all().map_err(err)?;
    drop(file);
    temp_path.persist(path).map_err(|e| err(e.error))?;
    Ok(())
}
