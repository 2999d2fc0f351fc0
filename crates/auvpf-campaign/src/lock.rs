//! One writer per output directory: an exclusive advisory lock (`flock(2)`) on the
//! directory itself, held for as long as the command writes into it (issue 20, item 5:
//! two sweeps into one directory left one reporting success over the other's rows).
//!
//! [`lock`] is called by every writer: [`crate::integrity::DirWriter::begin`], and the
//! CLI's `run`, `compare`, `sweep`, `merge` and `tune` before they start any work, so a
//! second writer is refused at once, not after its simulations. The lock is the
//! directory's own open file description: no lock file is left behind, and the kernel
//! releases it when the process ends, however it ends (`kill -9` included). Within one
//! process the lock is shared: locking a directory this process already holds returns
//! the same lock.

use std::collections::HashMap;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock, Weak};

/// A held lock on an output directory; released when the last clone is dropped (and,
/// in any case, when the process ends).
#[derive(Debug, Clone)]
pub struct DirLock {
    _file: Arc<fs::File>,
}

/// Why a directory could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds the lock: it is writing into the directory now.
    #[error(
        "{dir}: another auvpf process is writing into this directory (it holds its lock); \
         wait for it to finish, or write elsewhere with --out",
        dir = dir.display()
    )]
    Held {
        /// The directory.
        dir: PathBuf,
    },
    /// The directory cannot be created or opened (an existing file of that name, no
    /// permission, …).
    #[error("{dir}: {source}", dir = dir.display())]
    Io {
        /// The directory.
        dir: PathBuf,
        /// The OS error.
        #[source]
        source: io::Error,
    },
}

impl LockError {
    /// As an I/O error (for writers whose errors are [`io::Error`]s); a held lock is
    /// [`io::ErrorKind::WouldBlock`].
    pub fn into_io(self) -> io::Error {
        match self {
            LockError::Held { .. } => io::Error::new(io::ErrorKind::WouldBlock, self.to_string()),
            LockError::Io { source, .. } => source,
        }
    }
}

fn held() -> &'static Mutex<HashMap<PathBuf, Weak<fs::File>>> {
    static HELD: OnceLock<Mutex<HashMap<PathBuf, Weak<fs::File>>>> = OnceLock::new();
    HELD.get_or_init(|| Mutex::new(HashMap::new()))
}

/// Creates `dir` if needed and takes its exclusive lock, without waiting: a directory
/// another process holds is [`LockError::Held`].
pub fn lock(dir: &Path) -> Result<DirLock, LockError> {
    let io_err = |source| LockError::Io {
        dir: dir.to_path_buf(),
        source,
    };
    if dir.exists() && !dir.is_dir() {
        return Err(io_err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            "exists and is not a directory",
        )));
    }
    fs::create_dir_all(dir).map_err(io_err)?;
    let key = fs::canonicalize(dir).map_err(io_err)?;
    let mut map = held().lock().unwrap_or_else(|e| e.into_inner());
    map.retain(|_, w| w.strong_count() > 0);
    if let Some(file) = map.get(&key).and_then(Weak::upgrade) {
        return Ok(DirLock { _file: file });
    }
    let file = fs::File::open(&key).map_err(io_err)?;
    exclusive(&file).map_err(|e| {
        if e.kind() == io::ErrorKind::WouldBlock {
            LockError::Held {
                dir: dir.to_path_buf(),
            }
        } else {
            io_err(e)
        }
    })?;
    let file = Arc::new(file);
    map.insert(key, Arc::downgrade(&file));
    Ok(DirLock { _file: file })
}

#[cfg(unix)]
fn exclusive(file: &fs::File) -> io::Result<()> {
    use rustix::fs::{flock, FlockOperation};
    flock(file, FlockOperation::NonBlockingLockExclusive).map_err(io::Error::from)
}

/// Elsewhere there is no lock (and [`crate::integrity::DirWriter::commit`]'s check of
/// the manifest's run id remains the only guard).
#[cfg(not(unix))]
fn exclusive(_: &fs::File) -> io::Result<()> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_process_shares_its_lock_and_releases_it_with_the_last_guard() {
        let dir = std::env::temp_dir().join(format!("auvpf-lock-{}", std::process::id()));
        let a = lock(&dir).unwrap();
        let b = lock(&dir).unwrap();
        // A second open file description is refused while the process's lock lives.
        let other = fs::File::open(&dir).unwrap();
        assert_eq!(
            exclusive(&other).unwrap_err().kind(),
            io::ErrorKind::WouldBlock
        );
        drop((a, b));
        exclusive(&other).unwrap();
        drop(other);
        let file = dir.join("f");
        fs::write(&file, "").unwrap();
        assert!(matches!(lock(&file), Err(LockError::Io { .. })));
        fs::remove_dir_all(&dir).unwrap();
    }
}
