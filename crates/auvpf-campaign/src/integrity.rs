//! Output directories as one unit: a manifest written first and last, temporary files
//! that are cleaned up, and a check that readers call before trusting a directory.
//!
//! # The protocol
//! Every writer of an output directory (`auvpf run`, `compare`, `sweep`, `merge`) goes
//! through a [`DirWriter`]:
//! 1. [`DirWriter::begin`] removes temporary files left by dead processes, then atomically
//!    replaces `manifest.json` by one whose `state` is `"writing"` (with the writer's run id
//!    and PID). From this moment the directory is *visibly incomplete*.
//! 2. Each file is written under a temporary name `.NAME.PID.tmp`, synced and renamed into
//!    place; its length and SHA-256 are recorded.
//! 3. [`DirWriter::commit`] atomically replaces `manifest.json` by the complete one, naming
//!    every file with its length and hash (`state = "complete"`).
//!
//! Each step is one `rename(2)`, so after a kill at any moment the directory holds the
//! complete old set (old complete manifest), the complete new set (new complete manifest)
//! or a `"writing"` manifest: never a mix that looks complete. [`verify_dir`] tells these
//! apart and also catches files changed after the fact (a length or hash that differs).
//! A directory without `manifest.json` was not written by this protocol (a hand-made
//! directory, or auvpf before it); [`verify_dir`] reports it as [`DirState::Unmanaged`] and
//! the readers take it as it is.
//!
//! A manifest entry `SUB/manifest.json` (a comparison's run directories) makes
//! [`verify_dir`] check that directory too.
//!
//! # Temporary files
//! Temporary files are registered while they exist; [`interrupt`] (called by the CLI on
//! SIGINT/SIGTERM) removes them all. Files of a process killed with SIGKILL are removed by
//! the next [`DirWriter::begin`] in that directory: `.NAME.PID.tmp` whose PID is no longer
//! running.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeSet;
use std::fs;
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";
/// The manifest format tag.
pub const FORMAT: &str = "auvpf-manifest/1";
/// Environment variable of the test-only kill points: the process kills itself with
/// SIGKILL when it reaches the named point (see [`kill_point`]).
pub const KILL_AT_ENV: &str = "AUVPF_TEST_KILL_AT";

/// I/O failure naming the file.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {source}", path = path.display())]
pub struct OutputError {
    /// The file or directory.
    pub path: PathBuf,
    /// The OS error.
    #[source]
    pub source: io::Error,
}

pub(crate) fn io_err(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError {
        path: path.to_path_buf(),
        source,
    }
}

/// Whether a manifest describes a finished write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum State {
    /// A writer has started and not finished (or was killed).
    Writing,
    /// Every file is in place and listed.
    Complete,
}

/// One file of a directory.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileEntry {
    /// Path relative to the directory, `/`-separated.
    pub path: String,
    /// Length in bytes.
    pub bytes: u64,
    /// SHA-256 of the contents, lowercase hex.
    pub sha256: String,
}

/// `manifest.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// Writing or complete.
    pub state: State,
    /// `run`, `compare` or `sweep`.
    pub kind: String,
    /// Unique id of the write that produced (or is producing) the directory.
    pub run_id: String,
    /// PID of the writing process (while writing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pid: Option<u32>,
    /// Every file of the complete set (empty while writing).
    #[serde(default)]
    pub files: Vec<FileEntry>,
}

/// What [`verify_dir`] found.
#[derive(Debug, Clone, PartialEq)]
pub enum DirState {
    /// A complete manifest, and every file it lists matches it.
    Complete(Manifest),
    /// No `manifest.json`: not written by this protocol; contents not verifiable.
    Unmanaged,
}

/// Why a directory cannot be trusted.
#[derive(Debug, thiserror::Error)]
pub enum IntegrityError {
    /// A write started and did not finish.
    #[error("{dir}: incomplete: the {kind} write {run_id}{pid} did not finish (interrupted, killed or out of disk space); run it again", dir = dir.display(), pid = pid.map_or(String::new(), |p| format!(" by process {p}")))]
    Incomplete {
        /// The directory.
        dir: PathBuf,
        /// Kind of the interrupted write.
        kind: String,
        /// Its run id.
        run_id: String,
        /// Its process.
        pid: Option<u32>,
    },
    /// A listed file is missing or differs from the manifest (a mixed directory).
    #[error("{dir}: mixed or altered: {file} {reason} (manifest.json of write {run_id}); run it again", dir = dir.display())]
    Mismatch {
        /// The directory.
        dir: PathBuf,
        /// The file, relative to the directory.
        file: String,
        /// What differs.
        reason: String,
        /// The manifest's run id.
        run_id: String,
    },
    /// `manifest.json` cannot be read or parsed.
    #[error("{path}: unreadable manifest: {reason}", path = path.display())]
    BadManifest {
        /// The manifest.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

/// Lowercase hex of a digest.
fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Length and SHA-256 of a file's contents.
pub fn hash_file(path: &Path) -> io::Result<(u64, String)> {
    let mut f = fs::File::open(path)?;
    let mut h = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut n = 0u64;
    loop {
        let k = f.read(&mut buf)?;
        if k == 0 {
            break;
        }
        h.update(&buf[..k]);
        n += k as u64;
    }
    Ok((n, hex(&h.finalize())))
}

// ---------------------------------------------------------------------------------------
// Test-only kill points

/// Test-only hook: if [`KILL_AT_ENV`] names `point` (exactly, or `point#N` for its N-th
/// occurrence, 1-based), the process kills itself with SIGKILL here, as `kill -9` would at
/// that moment. Without the variable this is one relaxed load.
pub fn kill_point(point: &str) {
    static TARGET: OnceLock<Option<(String, u64)>> = OnceLock::new();
    static SEEN: AtomicU64 = AtomicU64::new(0);
    let target = TARGET.get_or_init(|| {
        let v = std::env::var(KILL_AT_ENV).ok()?;
        Some(match v.rsplit_once('#') {
            Some((p, n)) => (p.to_string(), n.parse().unwrap_or(1)),
            None => (v, 1),
        })
    });
    if let Some((p, n)) = target {
        if p == point && SEEN.fetch_add(1, Ordering::SeqCst) + 1 == *n {
            let _ = signal_hook::low_level::raise(signal_hook::consts::SIGKILL);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Temporary files

fn live() -> &'static Mutex<BTreeSet<PathBuf>> {
    static LIVE: OnceLock<Mutex<BTreeSet<PathBuf>>> = OnceLock::new();
    LIVE.get_or_init(|| Mutex::new(BTreeSet::new()))
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Registers a temporary file that [`interrupt`] must remove (files not made by
/// [`DirWriter`]); pair with [`unregister_temporary`].
pub fn register_temporary(path: &Path) -> io::Result<()> {
    register(path)
}

/// Forgets a file of [`register_temporary`] (it was renamed into place or removed).
pub fn unregister_temporary(path: &Path) {
    unregister(path)
}

fn register(path: &Path) -> io::Result<()> {
    let mut set = live().lock().unwrap_or_else(|e| e.into_inner());
    if INTERRUPTED.load(Ordering::SeqCst) {
        return Err(io::Error::new(io::ErrorKind::Interrupted, "interrupted"));
    }
    set.insert(path.to_path_buf());
    Ok(())
}

fn unregister(path: &Path) {
    live()
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .remove(path);
}

/// Removes every temporary file this process has open and refuses new ones; returns how
/// many were removed. For SIGINT/SIGTERM handlers: afterwards, exit. Directories being
/// written keep their `"writing"` manifest, so they stay visibly incomplete.
pub fn interrupt() -> usize {
    let mut set = live().lock().unwrap_or_else(|e| e.into_inner());
    INTERRUPTED.store(true, Ordering::SeqCst);
    let n = set.iter().filter(|p| fs::remove_file(p).is_ok()).count();
    set.clear();
    n
}

/// The temporary name of `path`: `.NAME.PID.tmp` beside it.
pub fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// The PID in a temporary file name `.NAME.PID.tmp`.
fn temp_pid(name: &str) -> Option<u32> {
    let stem = name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (_, pid) = stem.rsplit_once('.')?;
    pid.parse().ok()
}

/// Whether process `pid` is running (Linux: `/proc/PID` exists). Elsewhere every process
/// counts as running, so nothing is removed.
fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// Removes the temporary files `.NAME.PID.tmp` in `dir` whose process is gone; returns
/// their names.
pub fn remove_stale_temporaries(dir: &Path) -> Vec<String> {
    let Ok(entries) = fs::read_dir(dir) else {
        return Vec::new();
    };
    let me = std::process::id();
    let mut removed = Vec::new();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let stale = temp_pid(&name).is_some_and(|pid| pid != me && !alive(pid));
        if stale && fs::remove_file(e.path()).is_ok() {
            removed.push(name);
        }
    }
    removed
}

/// A file being written under its temporary name: hashes what passes through, and is
/// removed if dropped before [`DirWriter::persist`].
pub struct TempFile {
    tmp: PathBuf,
    name: String,
    out: Option<BufWriter<fs::File>>,
    hasher: Sha256,
    bytes: u64,
}

impl TempFile {
    fn create(dir: &Path, name: &str) -> Result<Self, OutputError> {
        let tmp = temp_name(&dir.join(name));
        register(&tmp).map_err(io_err(&tmp))?;
        let file = match fs::File::create(&tmp) {
            Ok(f) => f,
            Err(e) => {
                unregister(&tmp);
                return Err(io_err(&tmp)(e));
            }
        };
        Ok(Self {
            tmp,
            name: name.to_string(),
            out: Some(BufWriter::with_capacity(1 << 20, file)),
            hasher: Sha256::new(),
            bytes: 0,
        })
    }

    /// The temporary path (for error messages).
    pub fn path(&self) -> &Path {
        &self.tmp
    }
}

impl Write for TempFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let out = self
            .out
            .as_mut()
            .ok_or_else(|| io::Error::other("file already persisted"))?;
        let n = out.write(buf)?;
        self.hasher.update(&buf[..n]);
        self.bytes += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        match self.out.as_mut() {
            Some(o) => o.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if self.out.is_some() {
            self.out = None;
            let _ = fs::remove_file(&self.tmp);
            unregister(&self.tmp);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Writing a directory

fn new_run_id() -> String {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    format!(
        "{nanos:x}-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )
}

fn sync_dir(dir: &Path) {
    // Makes the renames durable across a machine crash; a process kill does not need it.
    if let Ok(d) = fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Writes `bytes` to `path` atomically (temporary file in the same directory, synced, then
/// renamed). Outside a [`DirWriter`], for files that stand alone.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp = temp_name(path);
    register(&tmp).map_err(io_err(&tmp))?;
    let result = fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| fs::rename(&tmp, path));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    unregister(&tmp);
    result.map_err(io_err(path))
}

/// Writes one output directory as a unit (see the module documentation).
#[derive(Debug)]
pub struct DirWriter {
    dir: PathBuf,
    kind: String,
    run_id: String,
    files: Vec<FileEntry>,
}

impl DirWriter {
    /// Creates `dir` if needed, removes stale temporary files and marks the directory as
    /// being written (from here until [`DirWriter::commit`] readers refuse it).
    pub fn begin(dir: &Path, kind: &str) -> Result<Self, OutputError> {
        fs::create_dir_all(dir).map_err(io_err(dir))?;
        remove_stale_temporaries(dir);
        let w = Self {
            dir: dir.to_path_buf(),
            kind: kind.to_string(),
            run_id: new_run_id(),
            files: Vec::new(),
        };
        w.write_manifest(State::Writing)?;
        sync_dir(dir);
        kill_point("begin");
        Ok(w)
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// This write's run id.
    pub fn run_id(&self) -> &str {
        &self.run_id
    }

    fn write_manifest(&self, state: State) -> Result<(), OutputError> {
        let m = Manifest {
            format: FORMAT.into(),
            state,
            kind: self.kind.clone(),
            run_id: self.run_id.clone(),
            pid: (state == State::Writing).then(std::process::id),
            files: if state == State::Complete {
                self.files.clone()
            } else {
                Vec::new()
            },
        };
        let mut json = serde_json::to_string_pretty(&m).unwrap_or_default();
        json.push('\n');
        write_atomic(&self.dir.join(MANIFEST), json.as_bytes())
    }

    fn record(&mut self, entry: FileEntry) {
        self.files.retain(|f| f.path != entry.path);
        self.files.push(entry);
    }

    /// Writes `name` (relative, may contain `/` into an existing subdirectory) atomically
    /// and records it.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        write_atomic(&self.dir.join(name), bytes)?;
        self.record(FileEntry {
            path: name.to_string(),
            bytes: bytes.len() as u64,
            sha256: hex(&Sha256::digest(bytes)),
        });
        kill_point(&format!("renamed:{name}"));
        Ok(())
    }

    /// Starts a streamed file; finish it with [`DirWriter::persist`].
    pub fn create(&self, name: &str) -> Result<TempFile, OutputError> {
        TempFile::create(&self.dir, name)
    }

    /// Flushes, syncs and renames a streamed file into place and records it.
    pub fn persist(&mut self, mut f: TempFile) -> Result<(), OutputError> {
        let out = f
            .out
            .take()
            .ok_or_else(|| io_err(&f.tmp)(io::Error::other("file already persisted")))?;
        let tmp = f.tmp.clone();
        let result = out
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|file| file.sync_all())
            .and_then(|_| fs::rename(&tmp, self.dir.join(&f.name)));
        if result.is_err() {
            let _ = fs::remove_file(&tmp);
        }
        unregister(&tmp);
        result.map_err(io_err(&tmp))?;
        let entry = FileEntry {
            path: f.name.clone(),
            bytes: f.bytes,
            sha256: hex(&std::mem::take(&mut f.hasher).finalize()),
        };
        kill_point(&format!("renamed:{}", entry.path));
        self.record(entry);
        Ok(())
    }

    /// Records a file already in place under its final name (hashing its contents).
    pub fn record_existing(&mut self, name: &str) -> Result<(), OutputError> {
        let path = self.dir.join(name);
        let (bytes, sha256) = hash_file(&path).map_err(io_err(&path))?;
        self.record(FileEntry {
            path: name.to_string(),
            bytes,
            sha256,
        });
        Ok(())
    }

    /// Renames `from` (inside the directory) to `name` and records it.
    pub fn rename_into_place(&mut self, from: &Path, name: &str) -> Result<(), OutputError> {
        let to = self.dir.join(name);
        fs::rename(from, &to).map_err(io_err(&to))?;
        kill_point(&format!("renamed:{name}"));
        self.record_existing(name)
    }

    /// Writes the complete manifest: the directory is now the new complete set. Fails if
    /// another process started writing into the directory meanwhile.
    pub fn commit(self) -> Result<(), OutputError> {
        let path = self.dir.join(MANIFEST);
        if let Ok(m) = read_manifest(&path) {
            if m.run_id != self.run_id {
                return Err(io_err(&path)(io::Error::other(format!(
                    "another write ({}) started in this directory meanwhile; its files and ours may be mixed",
                    m.run_id
                ))));
            }
        }
        kill_point("before-commit");
        self.write_manifest(State::Complete)?;
        sync_dir(&self.dir);
        kill_point("committed");
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// Reading a directory

fn read_manifest(path: &Path) -> Result<Manifest, String> {
    let text = fs::read_to_string(path).map_err(|e| e.to_string())?;
    let m: Manifest = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    if m.format != FORMAT {
        return Err(format!("format `{}`, expected `{FORMAT}`", m.format));
    }
    Ok(m)
}

/// Checks that `dir` holds one complete, unaltered set of files (see the module
/// documentation). Hashes every listed file, recursing into listed sub-manifests.
pub fn verify_dir(dir: &Path) -> Result<DirState, IntegrityError> {
    let path = dir.join(MANIFEST);
    if !path.exists() {
        return Ok(DirState::Unmanaged);
    }
    let m = read_manifest(&path).map_err(|reason| IntegrityError::BadManifest {
        path: path.clone(),
        reason,
    })?;
    if m.state == State::Writing {
        return Err(IntegrityError::Incomplete {
            dir: dir.to_path_buf(),
            kind: m.kind,
            run_id: m.run_id,
            pid: m.pid,
        });
    }
    for f in &m.files {
        let mismatch = |reason: String| IntegrityError::Mismatch {
            dir: dir.to_path_buf(),
            file: f.path.clone(),
            reason,
            run_id: m.run_id.clone(),
        };
        if f.path.split('/').any(|c| c == ".." || c.is_empty()) {
            return Err(mismatch("is not a path inside the directory".into()));
        }
        let file = dir.join(&f.path);
        let (bytes, sha) =
            hash_file(&file).map_err(|e| mismatch(format!("cannot be read ({e})")))?;
        if bytes != f.bytes {
            return Err(mismatch(format!(
                "has {bytes} bytes, the manifest says {}",
                f.bytes
            )));
        }
        if sha != f.sha256 {
            return Err(mismatch(
                "has other contents than the manifest lists (SHA-256 differs)".into(),
            ));
        }
        if let Some(sub) = f.path.strip_suffix(&format!("/{MANIFEST}")) {
            verify_dir(&dir.join(sub))?;
        }
    }
    Ok(DirState::Complete(m))
}

/// [`verify_dir`] and, for a complete directory, that `name` is one of its files.
pub fn verify_file(dir: &Path, name: &str) -> Result<DirState, IntegrityError> {
    let state = verify_dir(dir)?;
    if let DirState::Complete(m) = &state {
        if !m.files.iter().any(|f| f.path == name) {
            return Err(IntegrityError::Mismatch {
                dir: dir.to_path_buf(),
                file: name.to_string(),
                reason: "is not one of the files of manifest.json".into(),
                run_id: m.run_id.clone(),
            });
        }
    }
    Ok(state)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_names_carry_the_pid() {
        let t = temp_name(Path::new("/x/runs.csv"));
        let name = t.file_name().unwrap().to_str().unwrap();
        assert_eq!(temp_pid(name), Some(std::process::id()));
        assert_eq!(temp_pid(".a.b.12.tmp"), Some(12));
        assert_eq!(temp_pid("a.12.tmp"), None);
        assert_eq!(temp_pid(".a.tmp"), None);
    }

    #[test]
    fn sha256_of_abc() {
        // FIPS 180-2 appendix B.1.
        assert_eq!(
            hex(&Sha256::digest(b"abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
