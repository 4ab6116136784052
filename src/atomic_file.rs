//! Writing a file so that a reader never sees it half written: the bytes go to a temporary
//! file in the same folder, which is then renamed over the target (a rename within one file
//! system replaces the target in one step). Computes nothing of the paper; it sits at the
//! bottom of the layers so that the cache, the exports, the sweep and the binaries share it.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A temporary name beside `path`, hidden and unique to this process and call
/// (`.NAME.tmp-PID-N`), so that concurrent writers of one target never share a temporary file.
fn temporary_beside(path: &Path) -> PathBuf {
    static WRITES: AtomicUsize = AtomicUsize::new(0);
    let number = WRITES.fetch_add(1, Ordering::Relaxed);
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{file_name}.tmp-{}-{number}", std::process::id()))
}

/// Writes what `write` produces to `path` atomically: `write` fills a buffered temporary file
/// beside `path`, which is flushed, synced and renamed over `path`. The parent folder is created
/// when missing. On any error the temporary file is removed and `path` is left as it was.
/// Returns what `write` returned.
pub fn write_atomically_with<T>(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<T>,
) -> std::io::Result<T> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)?;
    }
    let temporary = temporary_beside(path);
    let result = (|| {
        let mut out = std::io::BufWriter::new(std::fs::File::create(&temporary)?);
        let value = write(&mut out)?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&temporary, path)?;
        Ok(value)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}

/// Writes `bytes` to `path` atomically ([`write_atomically_with`]).
pub fn write_atomically(path: &Path, bytes: impl AsRef<[u8]>) -> std::io::Result<()> {
    write_atomically_with(path, |out| out.write_all(bytes.as_ref()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_write_replaces_the_file_and_leaves_no_temporary_behind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub/folder/out.json");
        write_atomically(&path, "first").unwrap();
        write_atomically(&path, b"second").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "second");
        let names: Vec<_> = std::fs::read_dir(path.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["out.json"]);
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_and_removes_the_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        write_atomically(&path, "kept").unwrap();
        let error = write_atomically_with(&path, |out| {
            out.write_all(b"half")?;
            Err::<(), _>(std::io::Error::other("stopped half way"))
        })
        .unwrap_err();
        assert_eq!(error.to_string(), "stopped half way");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "kept");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn the_value_of_the_writer_is_returned() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("lines.txt");
        let lines = write_atomically_with(&path, |out| {
            for k in 0..3 {
                writeln!(out, "{k}")?;
            }
            Ok(3)
        })
        .unwrap();
        assert_eq!(lines, 3);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "0\n1\n2\n");
    }
}
