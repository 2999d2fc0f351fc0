//! Output directories as one unit: a manifest written first and last, temporary files
//! that are cleaned up, and a check that readers call before trusting a directory.
//!
//! # The protocol
//! Every writer of an output directory (`auvpf run`, `compare`, `sweep`, `merge`) goes
//! through a [`DirWriter`]:
//! 1. [`DirWriter::begin`] removes temporary files left by dead processes, then atomically
//!    replaces `manifest.json` by one whose `state` is `"writing"` (with the writer's run id
//!    and PID). From this moment the directory is *visibly incomplete*.
//! 2. Each file is written under a temporary name `.NAME.PID.tmp`; its length and SHA-256
//!    are recorded.
//! 3. [`DirWriter::commit`] makes the `"writing"` manifest and every new file durable
//!    together (one batch of `fsync`s, then one of the directory), renames the files into
//!    place, and atomically replaces `manifest.json` by the complete one, naming every file
//!    with its length and hash (`state = "complete"`), then syncs the directory again.
//!
//! Each step is one `rename(2)`, so after a kill at any moment the directory holds the
//! complete old set (old complete manifest), the complete new set (new complete manifest)
//! or a `"writing"` manifest: never a mix that looks complete. [`verify_dir`] tells these
//! apart and also catches files changed after the fact (a length or hash that differs).
//!
//! A directory without `manifest.json` was not written by this protocol (a hand-made
//! directory, or auvpf before it); [`verify_dir`] reports it as [`DirState::Unmanaged`] and
//! the readers take it as it is.
//!
//! A manifest entry `SUB/manifest.json` (a comparison's run directories) makes
//! [`verify_dir`] check that directory too.
//!
//! # Power loss
//! A kill needs no `fsync` (the page cache survives the process); a power cut does, and
//! the order of the syncs is what keeps the three states: no file is renamed into place
//! before the `"writing"` manifest and that file's contents are on the disk (else a
//! directory without a manifest before could come back with some new files and no
//! manifest, read as hand-made), and the complete manifest is renamed only after its
//! own contents and every file it lists are (the renames reach the disk in their order
//! on a journaling file system; where one might not, the file that lost its rename
//! fails its hash and the directory is refused as mixed, never taken for complete).
//! Nothing needs to be on the disk before the first rename, so the syncs wait for
//! [`DirWriter::commit`] (or a [`DirWriter::rename_into_place`]) and go as one batch:
//! on Linux each file's write-out is started first (`sync_file_range(2)`), so that the
//! `fsync`s that follow can share the file system's journal commits instead of forcing
//! one each. Each `fsync` still ends in a flush of the disk's write cache. The last
//! directory sync makes the new set itself durable before the writer reports success.
//!
//! # What readers trust (issue 20, items 6 and 7)
//! Only the files a complete manifest lists: [`is_listed`] tells a reader whether a file
//! it found is one of them, and [`verify_dir`] refuses a complete manifest that lists no
//! file or not its kind's main file ([`REQUIRED`]), and any listed path that is not a
//! regular file (a symlink to `/dev/zero`, a FIFO), reading each at most one byte past
//! its listed length. A writer removes, on [`DirWriter::commit`], the files of the kinds
//! it owns ([`OWNED`]) that its new manifest does not list, and the figures and report of
//! the data it replaced (`plots/`, `report.html`), so no reader meets an old file beside
//! a new manifest.
//!
//! # One writer at a time
//! [`DirWriter::begin`] takes the directory's lock ([`crate::lock`]) and holds it until
//! the writer is dropped: a second writer is refused at once.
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
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";
/// The manifest format tag.
pub const FORMAT: &str = "auvpf-manifest/1";
/// Environment variable of the test-only kill points: the process kills itself with
/// SIGKILL when it reaches the named point (see [`kill_point`]; only in builds with the
/// `test-kill-points` feature).
pub const KILL_AT_ENV: &str = "AUVPF_TEST_KILL_AT";

/// The main file of each kind of directory: a complete manifest of that kind must list
/// it (a manifest with `"files": []` or without it was accepted: issue 20, item 6).
pub const REQUIRED: [(&str, &str); 4] = [
    ("run", "summary.json"),
    ("compare", "comparison.json"),
    ("sweep", "runs.csv"),
    ("tune", "tune.csv"),
];

/// The files writers of this crate own at the top of an output directory. On commit, a
/// writer removes those its new manifest does not list (a `merge --out` into an old run
/// directory left its `trajectory.csv`, which `plot` then drew under the sweep's
/// manifest).
pub const OWNED: [&str; 16] = [
    "trajectory.csv",
    "summary.json",
    "scenario.toml",
    "comparison.json",
    "comparison.csv",
    "comparison.md",
    "runs.csv",
    "runs.parquet",
    "stats.json",
    "stats.md",
    "sweep.toml",
    "tune.csv",
    "tune.md",
    "tune.toml",
    "best.toml",
    "report.html",
];

/// The figures' directory (`auvpf plot`'s default output): figures drawn from a
/// directory's data, removed when a writer replaces the data (issue 30, item 2).
pub const FIGURES: &str = "plots";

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
    hash_file_bounded(path, u64::MAX)
}

/// Opens `path` for reading only if it is a regular file itself (not a symlink, FIFO,
/// device or directory: issue 20, item 7, a `trajectory.csv` linked to `/dev/zero` read
/// forever).
pub fn open_regular(path: &Path) -> io::Result<fs::File> {
    let meta = fs::symlink_metadata(path)?;
    if !meta.file_type().is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            "not a regular file (a symlink, FIFO, device or directory)",
        ));
    }
    fs::File::open(path)
}

/// [`hash_file`] of a regular file, reading at most `limit + 1` bytes (so a file longer
/// than its manifest says is told apart without reading it all).
pub fn hash_file_bounded(path: &Path, limit: u64) -> io::Result<(u64, String)> {
    let mut f = open_regular(path)?.take(limit.saturating_add(1));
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
/// that moment. Without the variable this is one relaxed load. Compiled only with the
/// `test-kill-points` feature (the CLI's tests and `scripts/kill-stress.sh` enable it);
/// elsewhere, release builds included, it is empty.
#[cfg(feature = "test-kill-points")]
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

/// Without the `test-kill-points` feature: nothing.
#[cfg(not(feature = "test-kill-points"))]
#[inline(always)]
pub fn kill_point(_point: &str) {}

// ---------------------------------------------------------------------------------------
// Temporary files

fn live() -> &'static Mutex<BTreeSet<PathBuf>> {
    static LIVE: OnceLock<Mutex<BTreeSet<PathBuf>>> = OnceLock::new();
    LIVE.get_or_init(|| Mutex::new(BTreeSet::new()))
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// [`DirWriter`]s between [`DirWriter::begin`] and their end (commit or drop).
static WRITING: AtomicUsize = AtomicUsize::new(0);

/// Whether this process is writing an output directory now (one whose manifest says
/// `"writing"`): what a signal handler may tell the user it left incomplete.
pub fn writing() -> bool {
    WRITING.load(Ordering::SeqCst) > 0
}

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

/// Starts the write-out of `f`'s dirty pages without waiting for it (Linux:
/// `sync_file_range(2)` with `SYNC_FILE_RANGE_WRITE`), so that a batch of `fsync`s that
/// follows finds every file's data already on its way and the file system can commit
/// them in one journal transaction; elsewhere nothing. Durability comes from the `fsync`
/// alone: this only changes how many journal commits it costs.
#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
fn start_writeback(f: &fs::File) {
    use std::os::fd::AsRawFd;
    // SAFETY: `f` is an open file descriptor for the whole call, and `sync_file_range`
    // only reads its four integer arguments. A failure (an old kernel, a file system
    // without it) is ignored: the `fsync` that follows writes the data anyway.
    let _ = unsafe { libc::sync_file_range(f.as_raw_fd(), 0, 0, libc::SYNC_FILE_RANGE_WRITE) };
}

/// Without `sync_file_range(2)`: nothing (each `fsync` writes its own file).
#[cfg(not(target_os = "linux"))]
fn start_writeback(_f: &fs::File) {}

/// `fsync`s `files` as one batch (every file's write-out started first,
/// [`start_writeback`], so that they share the file system's journal commits), then
/// `dir`.
fn sync_batch(dir: &Path, files: &[(&fs::File, &Path)]) -> Result<(), OutputError> {
    for (f, _) in files {
        start_writeback(f);
    }
    for (f, path) in files {
        f.sync_all().map_err(io_err(path))?;
    }
    sync_dir(dir);
    Ok(())
}

/// A file of a [`DirWriter`] written under its temporary name, waiting for
/// [`DirWriter::settle`] to sync it and rename it into place.
#[derive(Debug)]
struct Staged {
    tmp: PathBuf,
    name: String,
    file: fs::File,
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

impl Drop for DirWriter {
    fn drop(&mut self) {
        // A writer dropped before its commit (an error): its staged files go, as a
        // [`TempFile`]'s does.
        for f in self.staged.drain(..) {
            drop(f.file);
            let _ = fs::remove_file(&f.tmp);
            unregister(&f.tmp);
        }
        WRITING.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Writes one output directory as a unit (see the module documentation).
#[derive(Debug)]
pub struct DirWriter {
    dir: PathBuf,
    kind: String,
    run_id: String,
    files: Vec<FileEntry>,
    /// Files written under their temporary names, in order, not yet synced or renamed.
    staged: Vec<Staged>,
    /// The `"writing"` manifest while it is not yet known to be on the disk.
    marker: Option<fs::File>,
    /// The directory's lock, held until the writer is dropped.
    _lock: crate::lock::DirLock,
}

impl DirWriter {
    /// Creates `dir` if needed, removes stale temporary files and marks the directory as
    /// being written (from here until [`DirWriter::commit`] readers refuse it). The mark
    /// is synced with the files, before the first of them is renamed into place (see the
    /// module documentation, "Power loss").
    pub fn begin(dir: &Path, kind: &str) -> Result<Self, OutputError> {
        let lock = crate::lock::lock(dir).map_err(|e| io_err(dir)(e.into_io()))?;
        remove_stale_temporaries(dir);
        WRITING.fetch_add(1, Ordering::SeqCst);
        let mut w = Self {
            dir: dir.to_path_buf(),
            kind: kind.to_string(),
            run_id: new_run_id(),
            files: Vec::new(),
            staged: Vec::new(),
            marker: None,
            _lock: lock,
        };
        let marker = w.stage_bytes(MANIFEST, &w.manifest_json(State::Writing))?;
        w.marker = Some(w.place(marker)?);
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

    fn manifest_json(&self, state: State) -> Vec<u8> {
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
        json.into_bytes()
    }

    /// Writes `bytes` to `name`'s temporary file (registered for [`interrupt`]), not
    /// synced.
    fn stage_bytes(&self, name: &str, bytes: &[u8]) -> Result<Staged, OutputError> {
        let tmp = temp_name(&self.dir.join(name));
        register(&tmp).map_err(io_err(&tmp))?;
        let file = fs::File::create(&tmp).and_then(|mut f| f.write_all(bytes).map(|_| f));
        match file {
            Ok(file) => Ok(Staged {
                tmp,
                name: name.to_string(),
                file,
            }),
            Err(e) => {
                let _ = fs::remove_file(&tmp);
                unregister(&tmp);
                Err(io_err(&tmp)(e))
            }
        }
    }

    /// Renames a staged file into place (its temporary file is removed if that fails);
    /// returns the open file.
    fn place(&self, f: Staged) -> Result<fs::File, OutputError> {
        let to = self.dir.join(&f.name);
        let result = fs::rename(&f.tmp, &to);
        if result.is_err() {
            let _ = fs::remove_file(&f.tmp);
        }
        unregister(&f.tmp);
        result.map_err(io_err(&to))?;
        if f.name != MANIFEST {
            kill_point(&format!("renamed:{}", f.name));
        }
        Ok(f.file)
    }

    /// Settles the staged files if one of them is `name`: a second file of that name
    /// would share its temporary name, and the later one must win, as it did when each
    /// file was renamed at once.
    fn settle_if_staged(&mut self, name: &str) -> Result<(), OutputError> {
        if self.staged.iter().any(|s| s.name == name) {
            self.settle(None)?;
        }
        Ok(())
    }

    /// Makes the `"writing"` manifest, every staged file and `extra` durable in one batch
    /// (then the directory), and renames the staged files into place in order.
    fn settle(&mut self, extra: Option<&Staged>) -> Result<(), OutputError> {
        if self.staged.is_empty() && self.marker.is_none() && extra.is_none() {
            return Ok(());
        }
        let marker_path = self.dir.join(MANIFEST);
        let mut batch: Vec<(&fs::File, &Path)> = Vec::with_capacity(self.staged.len() + 2);
        if let Some(m) = &self.marker {
            batch.push((m, &marker_path));
        }
        batch.extend(self.staged.iter().map(|f| (&f.file, f.tmp.as_path())));
        batch.extend(extra.map(|f| (&f.file, f.tmp.as_path())));
        sync_batch(&self.dir, &batch)?;
        self.marker = None;
        // One at a time from the front: on an error, Drop removes the rest.
        while !self.staged.is_empty() {
            let f = self.staged.remove(0);
            self.place(f)?;
        }
        Ok(())
    }

    fn record(&mut self, entry: FileEntry) {
        self.files.retain(|f| f.path != entry.path);
        self.files.push(entry);
    }

    /// Writes `name` (relative, may contain `/` into an existing subdirectory) under its
    /// temporary name and records it; it is synced and renamed into place, atomically,
    /// by [`DirWriter::commit`] (or an earlier [`DirWriter::rename_into_place`]).
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        self.settle_if_staged(name)?;
        let f = self.stage_bytes(name, bytes)?;
        self.staged.push(f);
        self.record(FileEntry {
            path: name.to_string(),
            bytes: bytes.len() as u64,
            sha256: hex(&Sha256::digest(bytes)),
        });
        Ok(())
    }

    /// Starts a streamed file; finish it with [`DirWriter::persist`].
    pub fn create(&mut self, name: &str) -> Result<TempFile, OutputError> {
        self.settle_if_staged(name)?;
        TempFile::create(&self.dir, name)
    }

    /// Flushes a streamed file and records it; like [`DirWriter::write`], it is synced
    /// and renamed into place by [`DirWriter::commit`].
    pub fn persist(&mut self, mut f: TempFile) -> Result<(), OutputError> {
        let out = f
            .out
            .take()
            .ok_or_else(|| io_err(&f.tmp)(io::Error::other("file already persisted")))?;
        let tmp = f.tmp.clone();
        let file = match out.into_inner().map_err(|e| e.into_error()) {
            Ok(file) => file,
            Err(e) => {
                let _ = fs::remove_file(&tmp);
                unregister(&tmp);
                return Err(io_err(&tmp)(e));
            }
        };
        let entry = FileEntry {
            path: f.name.clone(),
            bytes: f.bytes,
            sha256: hex(&std::mem::take(&mut f.hasher).finalize()),
        };
        self.staged.push(Staged {
            tmp,
            name: f.name.clone(),
            file,
        });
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
    /// The files written before it are settled first (synced and renamed, with the
    /// `"writing"` manifest: nothing is renamed before that is on the disk), and `from`'s
    /// own data is synced before its rename, as a staged file's is: the manifest's hash of
    /// it must not outlive its contents in a machine crash.
    pub fn rename_into_place(&mut self, from: &Path, name: &str) -> Result<(), OutputError> {
        self.settle(None)?;
        fs::File::open(from)
            .and_then(|f| f.sync_all())
            .map_err(io_err(from))?;
        let to = self.dir.join(name);
        fs::rename(from, &to).map_err(io_err(&to))?;
        kill_point(&format!("renamed:{name}"));
        self.record_existing(name)
    }

    /// Writes the complete manifest: the directory is now the new complete set. Fails if
    /// another process started writing into the directory meanwhile.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let path = self.dir.join(MANIFEST);
        if let Ok(m) = read_manifest(&path) {
            if m.run_id != self.run_id {
                return Err(io_err(&path)(io::Error::other(format!(
                    "another write ({}) started in this directory meanwhile; its files and ours may be mixed",
                    m.run_id
                ))));
            }
        }
        let manifest = self.stage_bytes(MANIFEST, &self.manifest_json(State::Complete))?;
        let settled = self.settle(Some(&manifest));
        if let Err(e) = settled {
            drop(manifest.file);
            let _ = fs::remove_file(&manifest.tmp);
            unregister(&manifest.tmp);
            return Err(e);
        }
        kill_point("before-commit");
        self.place(manifest)?;
        sync_dir(&self.dir);
        kill_point("committed");
        self.remove_unlisted();
        Ok(())
    }

    /// After the complete manifest is in place: removes the [`OWNED`] files it does not
    /// list and the figures drawn from the replaced data ([`FIGURES`]), so nothing old
    /// stays beside the new set. Best effort: what cannot be removed is still not
    /// trusted by any reader (they read listed files only).
    fn remove_unlisted(&self) {
        let listed = |name: &str| self.files.iter().any(|f| f.path == name);
        for name in OWNED.iter().filter(|n| !listed(n)) {
            let path = self.dir.join(name);
            if fs::symlink_metadata(&path).is_ok_and(|m| !m.is_dir()) {
                let _ = fs::remove_file(&path);
            }
        }
        let figures = self.dir.join(FIGURES);
        if let Ok(entries) = fs::read_dir(&figures) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                let figure = name.ends_with(".png") || name.ends_with(".svg");
                if figure && !listed(&format!("{FIGURES}/{name}")) {
                    let _ = fs::remove_file(e.path());
                }
            }
            let _ = fs::remove_dir(&figures); // only if now empty
        }
    }
}

// ---------------------------------------------------------------------------------------
// Reading a directory

/// The most bytes a manifest may have (one entry per file: a sweep with kept
/// trajectories of 10⁶ runs stays far below).
const MAX_MANIFEST_BYTES: u64 = 1 << 30;

fn read_manifest(path: &Path) -> Result<Manifest, String> {
    let mut text = String::new();
    open_regular(path)
        .and_then(|f| f.take(MAX_MANIFEST_BYTES).read_to_string(&mut text))
        .map_err(|e| e.to_string())?;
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
    let required = REQUIRED.iter().find(|(k, _)| *k == m.kind).map(|(_, f)| *f);
    let missing = match required {
        Some(f) if !m.files.iter().any(|e| e.path == f) => Some(f),
        _ if m.files.is_empty() => Some("any file"),
        _ => None,
    };
    if let Some(file) = missing {
        return Err(IntegrityError::BadManifest {
            path: path.clone(),
            reason: format!("a complete `{}` manifest that does not list {file}", m.kind),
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
        let (bytes, sha) = hash_file_bounded(&file, f.bytes)
            .map_err(|e| mismatch(format!("cannot be read ({e})")))?;
        if bytes > f.bytes {
            return Err(mismatch(format!(
                "is longer than the {} bytes the manifest says",
                f.bytes
            )));
        }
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

/// Whether a reader may trust the file at `path`: it is listed by the complete manifest
/// of its own directory, or that directory has no manifest (made by hand: read as it
/// is). An incomplete, unreadable or other manifest lists nothing. Call after
/// [`verify_dir`] of the directory (which checks the listed files' contents).
pub fn is_listed(path: &Path) -> bool {
    let (Some(dir), Some(name)) = (path.parent(), path.file_name()) else {
        return false;
    };
    let lists = |manifest: &Path, entry: &str| {
        read_manifest(manifest)
            .is_ok_and(|m| m.state == State::Complete && m.files.iter().any(|f| f.path == entry))
    };
    let name = name.to_string_lossy();
    let own = dir.join(MANIFEST);
    if own.exists() {
        return lists(&own, &name);
    }
    // A sub-directory without its own manifest belongs to its parent's (a sweep's kept
    // `trajectories/`): the parent must list `SUB/NAME`.
    let parent = dir.parent().map(|up| up.join(MANIFEST));
    match (parent, dir.file_name()) {
        (Some(up), Some(sub)) if up.exists() => {
            lists(&up, &format!("{}/{name}", sub.to_string_lossy()))
        }
        _ => true,
    }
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
