//! Writing the report directory as one atomic step. A [`ReportTransaction`]:
//!
//! 1. locks the report: the lock file `.<name>.lock` beside the report directory `<name>` is
//!    held (`flock`, released by the kernel when the process ends, even by SIGKILL) from
//!    [`begin`](ReportTransaction::begin) to commit or drop; a second run into the same
//!    directory is refused with an error naming the holder's PID (a second transaction of the
//!    same process too; only a lock a child being spawned inherited for an instant is waited for);
//! 2. removes what runs killed earlier left: staging folders `.<name>.staging-<pid>-<n>` whose
//!    process is no longer alive;
//! 3. stages every file of the new report in a sibling folder `.<name>.staging-<pid>-<n>` (same
//!    file system as the report, so renames are atomic);
//! 4. at [`commit`](ReportTransaction::commit), links the files of the old report it does not
//!    manage (`.gitkeep`, a user's notes) into the staging folder, then swaps the staging
//!    folder and the report with ONE rename (`renameat2(RENAME_EXCHANGE)` on Linux), and
//!    removes the old generation, now under the staging name.
//!
//! A reader, or a run killed at any point, sees either the whole old report or the whole new
//! one. Where the exchange is not supported (another OS, a file system without it) the swap is
//! two renames, the old report kept under `.<name>.old-<pid>-<n>` until the new one is in place;
//! a run killed between them leaves no `<name>`, and the next run puts the old one back first.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// Failures of the transaction: locking, writing the staged files, swapping.
#[derive(Debug, thiserror::Error)]
pub enum TransactionError {
    /// Another run holds the lock of this report directory.
    #[error("report directory {out} is being written by another run (process {holder}; lock file {lock}): wait for it to finish or choose another --out")]
    Locked {
        out: PathBuf,
        lock: PathBuf,
        holder: String,
    },
    /// The lock file could not be created or locked.
    #[error("cannot lock report directory with {path}: {source}")]
    Lock { path: PathBuf, source: std::io::Error },
    /// The report path exists and is not a directory.
    #[error("report directory {path} exists and is not a directory")]
    NotADirectory { path: PathBuf },
    /// A staged file or directory could not be written.
    #[error("cannot write {path}: {source}")]
    Write { path: PathBuf, source: std::io::Error },
    /// The staged report could not be moved into place (the previous report is unchanged).
    #[error("cannot move the new report {staging} into place at {out}: {source}")]
    Swap {
        staging: PathBuf,
        out: PathBuf,
        source: std::io::Error,
    },
}

/// Files of the report directory managed by the report; anything else found in the previous
/// report is carried into the new one.
fn is_managed(relative: &Path) -> bool {
    let s = relative.to_string_lossy();
    matches!(
        s.as_ref(),
        "index.html" | "paper.tex" | "paper.pdf" | "results.json"
    ) || ((s.starts_with("figures/") || s.starts_with("tables/")) && !s.ends_with(".gitkeep"))
}

/// A report being written: files go to a staging folder until [`commit`](Self::commit).
#[derive(Debug)]
pub struct ReportTransaction {
    /// The report directory as given.
    final_dir: PathBuf,
    /// The directory swapped: `final_dir` with symbolic links resolved.
    target: PathBuf,
    staging_dir: PathBuf,
    staged: BTreeSet<PathBuf>,
    committed: bool,
    /// Holds the lock until the transaction ends (dropped after [`Drop::drop`] cleaned up).
    _lock: File,
    /// The lock file's canonical path (its entry in [`HELD_HERE`]).
    lock_key: PathBuf,
}

/// Lock files held by transactions of this process. A lock the kernel reports busy while no
/// transaction here holds it, with this process's PID in it, is a descriptor a child being
/// spawned by another thread inherited for the instant before its `exec` closes it: then
/// [`ReportTransaction::begin`] waits for it instead of refusing.
static HELD_HERE: std::sync::Mutex<BTreeSet<PathBuf>> = std::sync::Mutex::new(BTreeSet::new());

/// The sibling paths of a report directory: its parent and `.<name>` prefix.
fn sibling_prefix(target: &Path) -> (PathBuf, String) {
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "report".into());
    (parent, format!(".{name}"))
}

/// The PID of a leftover folder name `<prefix>-<pid>-<n>`, if it is one.
fn leftover_pid(file_name: &str, prefix: &str) -> Option<u32> {
    let rest = file_name.strip_prefix(prefix)?.strip_prefix('-')?;
    let (pid, number) = rest.split_once('-')?;
    number.parse::<u64>().ok()?;
    pid.parse().ok().filter(|&p| p > 0)
}

/// Whether process `pid` exists (signal 0: no signal sent, only the check).
#[cfg(unix)]
pub fn process_is_alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return false;
    };
    if pid <= 0 {
        return false;
    }
    // SAFETY: kill with signal 0 sends nothing; it only reports whether the process exists.
    let result = unsafe { libc::kill(pid, 0) };
    result == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// Without a way to ask, every process counts as alive (nothing is removed).
#[cfg(not(unix))]
pub fn process_is_alive(_pid: u32) -> bool {
    true
}

/// Exchanges two directories atomically. `Ok(false)` when the system or file system cannot.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<bool> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| std::ffi::CString::new(p.as_os_str().as_bytes()).map_err(std::io::Error::other);
    let (a, b) = (c(a)?, c(b)?);
    // SAFETY: both arguments are NUL-terminated paths that outlive the call.
    let result = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if result == 0 {
        return Ok(true);
    }
    let error = std::io::Error::last_os_error();
    match error.raw_os_error() {
        Some(libc::EINVAL) | Some(libc::ENOSYS) | Some(libc::EOPNOTSUPP) => Ok(false),
        _ => Err(error),
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> std::io::Result<bool> {
    Ok(false)
}

/// Copies the tree `from` into `to` (hard links where possible), skipping what `skip` says.
fn carry_over(from: &Path, to: &Path, relative: &Path, skip: &dyn Fn(&Path) -> bool) -> std::io::Result<()> {
    let Ok(entries) = std::fs::read_dir(from.join(relative)) else {
        return Ok(());
    };
    for entry in entries {
        let entry = entry?;
        let rel = relative.join(entry.file_name());
        if skip(&rel) {
            continue;
        }
        let (source, dest) = (from.join(&rel), to.join(&rel));
        let kind = entry.file_type()?;
        if kind.is_dir() {
            std::fs::create_dir_all(&dest)?;
            carry_over(from, to, &rel, skip)?;
        } else if dest.symlink_metadata().is_ok() {
            continue;
        } else if kind.is_symlink() {
            #[cfg(unix)]
            std::os::unix::fs::symlink(std::fs::read_link(&source)?, &dest)?;
        } else if std::fs::hard_link(&source, &dest).is_err() {
            std::fs::copy(&source, &dest)?;
        }
    }
    Ok(())
}

impl ReportTransaction {
    /// Starts a report in `out_dir`: takes its lock (refusing when another run holds it),
    /// removes leftovers of dead runs, and creates the staging folder beside it.
    pub fn begin(out_dir: &Path) -> Result<Self, TransactionError> {
        let write_error = |path: &Path| {
            let path = path.to_path_buf();
            move |source| TransactionError::Write { path, source }
        };
        let target = match std::fs::canonicalize(out_dir) {
            Ok(real) if real.is_dir() => real,
            Ok(_) => {
                return Err(TransactionError::NotADirectory {
                    path: out_dir.to_path_buf(),
                })
            }
            Err(_) => out_dir.to_path_buf(),
        };
        let (parent, prefix) = sibling_prefix(&target);
        std::fs::create_dir_all(&parent).map_err(write_error(&parent))?;
        let lock_path = parent.join(format!("{prefix}.lock"));
        let (lock, lock_key) = Self::lock(out_dir, &lock_path)?;
        Self::remove_leftovers(&target, &parent, &prefix);

        static TRANSACTIONS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let number = TRANSACTIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let staging_dir = parent.join(format!("{prefix}.staging-{}-{number}", std::process::id()));
        let _ = std::fs::remove_dir_all(&staging_dir);
        std::fs::create_dir_all(&staging_dir).map_err(write_error(&staging_dir))?;
        Ok(ReportTransaction {
            final_dir: out_dir.to_path_buf(),
            target,
            staging_dir,
            staged: BTreeSet::new(),
            committed: false,
            _lock: lock,
            lock_key,
        })
    }

    /// Opens and locks `lock_path`, writing this process's PID into it; returns the file and
    /// its canonical path, recorded in [`HELD_HERE`] until the transaction ends.
    fn lock(out_dir: &Path, lock_path: &Path) -> Result<(File, PathBuf), TransactionError> {
        let lock_error = |source| TransactionError::Lock {
            path: lock_path.to_path_buf(),
            source,
        };
        let locked = |holder: String| TransactionError::Locked {
            out: out_dir.to_path_buf(),
            lock: lock_path.to_path_buf(),
            holder,
        };
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(lock_path)
            .map_err(lock_error)?;
        let key = std::fs::canonicalize(lock_path).unwrap_or_else(|_| lock_path.to_path_buf());
        let mut held_here = HELD_HERE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let own_pid = std::process::id().to_string();
        if held_here.contains(&key) {
            return Err(locked(own_pid));
        }
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                // A holder that has just taken a new lock file writes its PID an instant later.
                let mut holder = None;
                for _ in 0..50 {
                    let mut text = String::new();
                    let _ = file.rewind().and_then(|()| file.read_to_string(&mut text));
                    holder = text.trim().parse::<u32>().ok();
                    if holder.is_some() {
                        break;
                    }
                    std::thread::sleep(std::time::Duration::from_millis(10));
                }
                let holder = holder
                    .map(|pid| pid.to_string())
                    .unwrap_or_else(|| "unknown".into());
                if holder != own_pid {
                    return Err(locked(holder));
                }
                file.lock().map_err(lock_error)?;
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(lock_error(e)),
        }
        // One fixed-width write over the previous holder's PID: a reader never sees it empty.
        let line = format!("{own_pid:>10}\n");
        file.rewind()
            .and_then(|()| file.write_all(line.as_bytes()))
            .and_then(|()| file.set_len(line.len() as u64))
            .map_err(lock_error)?;
        held_here.insert(key.clone());
        Ok((file, key))
    }

    /// Removes the staging folders of dead runs and, when the report is missing after an
    /// interrupted two-rename swap, puts the old generation back. Best effort: what cannot be
    /// removed is left for the next run.
    fn remove_leftovers(target: &Path, parent: &Path, prefix: &str) {
        let staging = format!("{prefix}.staging");
        let old = format!("{prefix}.old");
        let Ok(entries) = std::fs::read_dir(parent) else {
            return;
        };
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let path = entry.path();
            if leftover_pid(&name, &old).is_some_and(|pid| !process_is_alive(pid)) {
                if !target.exists() && std::fs::rename(&path, target).is_ok() {
                    continue;
                }
                let _ = std::fs::remove_dir_all(&path);
            } else if leftover_pid(&name, &staging).is_some_and(|pid| !process_is_alive(pid)) {
                let _ = std::fs::remove_dir_all(&path);
            }
        }
    }

    /// The report directory.
    pub fn final_dir(&self) -> &Path {
        &self.final_dir
    }

    /// The staging folder (a sibling of the report directory until commit).
    pub fn staging_dir(&self) -> &Path {
        &self.staging_dir
    }

    /// The staging path of `relative` (parent directories created), for writers that need a
    /// path (the PNG encoder). The file becomes part of the report at commit.
    pub fn staged_path(&mut self, relative: impl AsRef<Path>) -> Result<PathBuf, TransactionError> {
        let relative = relative.as_ref().to_path_buf();
        let path = self.staging_dir.join(&relative);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|source| TransactionError::Write {
                path: parent.to_path_buf(),
                source,
            })?;
        }
        self.staged.insert(relative);
        Ok(path)
    }

    /// Stages `bytes` as the file `relative` of the report.
    pub fn write(
        &mut self,
        relative: impl AsRef<Path>,
        bytes: impl AsRef<[u8]>,
    ) -> Result<(), TransactionError> {
        let path = self.staged_path(relative)?;
        std::fs::write(&path, bytes).map_err(|source| TransactionError::Write { path, source })
    }

    /// Makes the staged report the report: carries the previous report's unmanaged files over,
    /// swaps the staging folder in with one rename, removes the previous generation, and
    /// returns the relative paths written, sorted. On error the previous report is unchanged.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, TransactionError> {
        let staged = &self.staged;
        let skip = |rel: &Path| {
            let top_level_staging = rel.parent() == Some(Path::new(""))
                && leftover_pid(&rel.to_string_lossy(), ".staging").is_some();
            top_level_staging || is_managed(rel) || staged.contains(rel)
        };
        carry_over(&self.target, &self.staging_dir, Path::new(""), &skip).map_err(|source| {
            TransactionError::Write {
                path: self.staging_dir.clone(),
                source,
            }
        })?;
        let swap_error = |source| TransactionError::Swap {
            staging: self.staging_dir.clone(),
            out: self.target.clone(),
            source,
        };
        if !self.target.exists() {
            std::fs::rename(&self.staging_dir, &self.target).map_err(swap_error)?;
        } else if exchange(&self.staging_dir, &self.target).map_err(swap_error)? {
            // The staging name now holds the previous generation.
            let _ = std::fs::remove_dir_all(&self.staging_dir);
        } else {
            let (parent, prefix) = sibling_prefix(&self.target);
            let name = self
                .staging_dir
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let old = parent.join(name.replacen(&format!("{prefix}.staging"), &format!("{prefix}.old"), 1));
            std::fs::rename(&self.target, &old).map_err(swap_error)?;
            if let Err(e) = std::fs::rename(&self.staging_dir, &self.target) {
                let _ = std::fs::rename(&old, &self.target);
                return Err(swap_error(e));
            }
            let _ = std::fs::remove_dir_all(&old);
        }
        self.committed = true;
        Ok(self.staged.iter().cloned().collect())
    }
}

impl Drop for ReportTransaction {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging_dir);
        }
        HELD_HERE
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .remove(&self.lock_key);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leftover_names_parse_only_with_pid_and_number() {
        assert_eq!(
            leftover_pid(".report.staging-123-4", ".report.staging"),
            Some(123)
        );
        assert_eq!(leftover_pid(".report.staging-123", ".report.staging"), None);
        assert_eq!(leftover_pid(".report.staging-0-1", ".report.staging"), None);
        assert_eq!(leftover_pid(".other.staging-5-1", ".report.staging"), None);
        assert!(process_is_alive(std::process::id()));
    }

    #[test]
    fn failed_transaction_leaves_the_previous_report_and_commit_replaces_it() {
        let temp = tempfile::tempdir().unwrap();
        let dir = temp.path().join("report");
        let mut first = ReportTransaction::begin(&dir).unwrap();
        first.write("results.json", "old").unwrap();
        first.write("tables/tab_a.csv", "a").unwrap();
        first.commit().unwrap();
        {
            let mut failing = ReportTransaction::begin(&dir).unwrap();
            failing.write("results.json", "half-written").unwrap();
            // dropped without commit: a failing run
        }
        assert_eq!(std::fs::read_to_string(dir.join("results.json")).unwrap(), "old");
        let mut second = ReportTransaction::begin(&dir).unwrap();
        second.write("results.json", "new").unwrap();
        second.write("tables/tab_b.csv", "b").unwrap();
        std::fs::write(dir.join("notes.txt"), "user file").unwrap();
        std::fs::write(dir.join("tables/.gitkeep"), "").unwrap();
        second.commit().unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("results.json")).unwrap(), "new");
        assert!(!dir.join("tables/tab_a.csv").exists(), "stale table kept");
        assert!(
            dir.join("tables/tab_b.csv").exists()
                && dir.join("notes.txt").exists()
                && dir.join("tables/.gitkeep").exists()
        );
        let mut siblings: Vec<String> = std::fs::read_dir(temp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        siblings.sort();
        assert_eq!(
            siblings,
            [".report.lock", "report"],
            "staging or old generation left behind"
        );
    }
}
