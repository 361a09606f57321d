//! Writing outputs without losing anything: whole or not at all, through links, never over an input.
//!
//! A file goes where a shell's `>` or `cp` would put it: through a symbolic link to the file it
//! names (the link stays a link), and straight into a device, pipe or socket (`-o /dev/stdout`,
//! `/dev/full`, a FIFO) — only a regular file (or a new one) is written to a temporary file beside
//! it and renamed over it, so a reader never sees half of it. A folder (the report) is assembled
//! beside its destination and swapped in with one atomic exchange (Linux `renameat2`
//! `RENAME_EXCHANGE`), so at every moment the destination holds a complete report, old or new.
//!
//! Every temporary file or folder is named `.wishbone-R-C.tmp` / `.NAME.wishbone-R-C`, R a random
//! number and C a check of it (wishbone's mark: a person's `.wishbone-notes.tmp` does not carry
//! it), and holds an advisory lock (`flock`) for as long as its writer lives. A later run removes
//! what a killed run left behind: a marked file nobody holds; a marked folder nobody holds that is
//! empty, holds the marker file a temporary folder is made with, or is a report (its manifest
//! lists every file in it). Nothing else is removed.
//!
//! A report folder lists its files in [`MANIFEST`]; an existing folder is replaced only when it is
//! empty or its manifest lists every file in it. A folder holding anything else (a user's notes, a
//! report of an older wishbone, someone's site) is refused, naming what wishbone did not write.
//!
//! An output that is one of the command's inputs (the same file, through any path), or a report
//! folder that holds one of them, is refused before anything is written.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The output would replace or delete one of the command's inputs.
    #[error("{output}: refusing to write over the input {input}")]
    IsInput { output: PathBuf, input: PathBuf },
    /// The report folder holds one of the inputs, which replacing it would delete.
    #[error("{output}: refusing to replace this folder: it holds the input {input}")]
    HoldsInput { output: PathBuf, input: PathBuf },
    /// The destination is not something this output can be (a folder for a file, a file for a folder…).
    #[error("{output}: {message}")]
    Unusable { output: PathBuf, message: String },
    /// The system refused (disk full, read-only, no permission, …).
    #[error("cannot write {}: {error}", output.display())]
    Io { output: PathBuf, error: io::Error },
}

impl OutputError {
    /// docs/commands.md's exit status: 2 for a request that cannot make sense (an input as the output, a
    /// folder as a file, a missing parent folder), 3 for the environment (disk full, read-only
    /// file system, no permission).
    pub fn exit_code(&self) -> u8 {
        match self {
            OutputError::IsInput { .. } | OutputError::HoldsInput { .. } | OutputError::Unusable { .. } => 2,
            OutputError::Io { error: source, .. } => match source.kind() {
                io::ErrorKind::NotFound
                | io::ErrorKind::InvalidInput
                | io::ErrorKind::IsADirectory
                | io::ErrorKind::NotADirectory
                | io::ErrorKind::AlreadyExists => 2,
                _ => 3,
            },
        }
    }
}

/// The inputs a command read, which no output may replace.
#[derive(Debug, Clone, Default)]
pub struct Inputs(Vec<PathBuf>);

impl Inputs {
    /// The paths of the inputs (they need not exist: one that does not is nothing to protect).
    pub fn new<P: AsRef<Path>>(paths: impl IntoIterator<Item = P>) -> Inputs {
        Inputs(paths.into_iter().map(|p| p.as_ref().to_path_buf()).collect())
    }

    /// An input that is the same file as `meta` (device and inode).
    fn same_file(&self, meta: &fs::Metadata) -> Option<&Path> {
        self.0.iter().find(|p| fs::metadata(p).is_ok_and(|m| m.dev() == meta.dev() && m.ino() == meta.ino())).map(|p| p.as_path())
    }

    /// An input that lies inside the folder `dir` (canonical paths, so links count).
    fn inside(&self, dir: &Path) -> Option<&Path> {
        let dir = fs::canonicalize(dir).ok()?;
        self.0.iter().find(|p| fs::canonicalize(p).is_ok_and(|c| c.starts_with(&dir))).map(|p| p.as_path())
    }
}

/// Where a file output really goes.
enum Destination {
    /// A regular file (existing or new) at this path, with the links resolved.
    Regular { path: PathBuf, existing: Option<fs::Metadata> },
    /// A device, pipe or socket: written in place.
    Special,
}

/// Follows symbolic links from `path` to what they name, even where that does not exist yet
/// (as a shell's `>` does through a dangling link). At most 40 links, like the kernel.
fn follow_links(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

fn destination(path: &Path) -> Result<Destination, OutputError> {
    let io_err = |source| OutputError::Io { output: path.to_path_buf(), error: source };
    // `x/.`, `x/..` or `x/` name a folder whether or not it exists (`-o rsd/.` was "No such file").
    let text = path.as_os_str().as_encoded_bytes();
    if text.ends_with(b"/") || text.ends_with(b"/.") || text.ends_with(b"/..") || text == b"." || text == b".." {
        return Err(OutputError::Unusable { output: path.to_path_buf(), message: "names a folder; the output must name a file".into() });
    }
    // The kernel follows the links (including /proc's magic ones, as /dev/stdout is).
    match fs::metadata(path) {
        Ok(m) if m.is_dir() => {
            Err(OutputError::Unusable { output: path.to_path_buf(), message: "is a folder; the output must name a file".into() })
        }
        Ok(m) if m.is_file() => Ok(Destination::Regular { path: fs::canonicalize(path).map_err(io_err)?, existing: Some(m) }),
        Ok(_) => Ok(Destination::Special),
        // Nothing there yet, or a dangling link: the file it names is created.
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            Ok(Destination::Regular { path: follow_links(path).map_err(io_err)?, existing: None })
        }
        Err(e) => Err(io_err(e)),
    }
}

/// tempfile's errors carry the temporary name ("… at path /x/.wishbone-a8F2.tmp"), which means
/// nothing to the user: keep only the system's reason.
fn plain(e: io::Error) -> io::Error {
    if e.raw_os_error().is_some() {
        return e;
    }
    let inner = e.get_ref().and_then(|i| i.source()).and_then(|s| s.downcast_ref::<io::Error>()).and_then(io::Error::raw_os_error);
    inner.map_or_else(|| io::Error::from(e.kind()), io::Error::from_raw_os_error)
}

fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Takes an exclusive lock on `file`, then makes sure `path` still names it: a cleaner in another
/// process may have taken it for a leftover in the moment between its creation and the lock.
fn lock_and_verify(file: &File, path: &Path) -> io::Result<bool> {
    rustix::fs::flock(file, rustix::fs::FlockOperation::LockExclusive)?;
    let (a, b) = (file.metadata()?, fs::symlink_metadata(path));
    Ok(b.is_ok_and(|b| a.dev() == b.dev() && a.ino() == b.ino()))
}

/// The file a report folder lists its own files in, one relative path a line after a header line.
pub const MANIFEST: &str = ".wishbone-manifest";

/// The manifest's first line.
const MANIFEST_HEADER: &str =
    "wishbone report folder: the files below are wishbone's; anything else here stops `wishbone report -o` from replacing this folder";

/// The file a temporary folder is made with, until its manifest is written.
const MARKER: &str = ".wishbone-temporary";

/// The check C of a temporary's random part R (module docs): a fixed function of R, so that a
/// name carries it and a cleaner can tell wishbone's temporaries from look-alikes.
fn check_of(random: u64) -> u32 {
    let mut x = random ^ 0x5749_5348_424f_4e45;
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (x ^ (x >> 31)) as u32
}

/// A fresh `R-C`: a random part and its check.
fn marked() -> String {
    use std::hash::BuildHasher;
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNT: AtomicU64 = AtomicU64::new(0);
    // std's randomly keyed hasher, fed the process, a counter and the time: a new R each call.
    let r = std::collections::hash_map::RandomState::new().hash_one((
        std::process::id(),
        COUNT.fetch_add(1, Ordering::Relaxed),
        std::time::SystemTime::now(),
    ));
    format!("{r:016x}-{:08x}", check_of(r))
}

/// Whether `s` is an `R-C` whose check is right.
fn is_marked(s: &str) -> bool {
    let Some((r, c)) = s.split_once('-') else { return false };
    let hex = |t: &str, n: usize| t.len() == n && t.bytes().all(|b| b.is_ascii_hexdigit() && !b.is_ascii_uppercase());
    if !hex(r, 16) || !hex(c, 8) {
        return false;
    }
    match (u64::from_str_radix(r, 16), u32::from_str_radix(c, 16)) {
        (Ok(r), Ok(c)) => check_of(r) == c,
        _ => false,
    }
}

/// What the cleaner looks for next to an output.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Stale {
    /// `.wishbone-R-C.tmp`, a regular file.
    File,
    /// `.NAME.wishbone-R-C`, a folder (NAME: the output's, as [`folder_prefix`] writes it).
    Folder,
}

/// The start of a report folder's temporaries' names: `.NAME.wishbone-`, NAME cut to 100 bytes so
/// that the temporary's name stays well within the file system's 255 (a long output name).
fn folder_prefix(name: &str) -> String {
    let mut end = name.len().min(100);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    format!(".{}.wishbone-", &name[..end])
}

/// Removes what a killed run left in `dir` (module docs): the entries named `prefix` + a marked
/// `R-C` (+ `.tmp` for files) of the kind asked for, that no live writer holds locked, and (a
/// folder) that are empty, hold the marker, or are reports by their manifest.
fn remove_stale(dir: &Path, kind: Stale, prefix: &str) {
    let Ok(entries) = fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(name) = name.to_str() else { continue };
        let rest = name.strip_prefix(prefix);
        let mark = match kind {
            Stale::File => rest.and_then(|r| r.strip_suffix(".tmp")),
            Stale::Folder => rest,
        };
        if !mark.is_some_and(is_marked) {
            continue;
        }
        let path = e.path();
        let Ok(meta) = fs::symlink_metadata(&path) else { continue };
        if meta.file_type().is_symlink() || meta.is_dir() != (kind == Stale::Folder) || (kind == Stale::File && !meta.is_file()) {
            continue;
        }
        let Ok(f) = File::open(&path) else { continue };
        if rustix::fs::flock(&f, rustix::fs::FlockOperation::NonBlockingLockExclusive).is_err() {
            continue; // a live writer holds it
        }
        // Still the entry we locked?
        if !fs::symlink_metadata(&path).is_ok_and(|m| m.ino() == meta.ino() && m.dev() == meta.dev()) {
            continue;
        }
        let _ = match kind {
            Stale::File => fs::remove_file(&path),
            Stale::Folder => {
                let ours = path.join(MARKER).is_file() || foreign_files(&path).is_ok_and(|f| f.is_empty());
                if ours {
                    remove_marked_folder(&path)
                } else {
                    // An empty one is removed (nothing in it to lose); anything else is kept.
                    fs::remove_dir(&path)
                }
            }
        };
    }
}

/// Removes a folder of ours so that a run killed midway leaves it still recognisable as ours: every
/// entry but the marks first (the marker, the manifest), then the marks, then the folder (issue 27:
/// a cleaner killed inside `remove_dir_all` could take the marker first and leave half a folder
/// that no later run would touch).
fn remove_marked_folder(path: &Path) -> io::Result<()> {
    for e in fs::read_dir(path)? {
        let e = e?;
        let name = e.file_name();
        if name == MARKER || name == MANIFEST {
            continue;
        }
        if e.file_type()?.is_dir() {
            fs::remove_dir_all(e.path())?;
        } else {
            fs::remove_file(e.path())?;
        }
    }
    for mark in [MANIFEST, MARKER] {
        match fs::remove_file(path.join(mark)) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
    }
    fs::remove_dir(path)
}

/// A temporary file's name: `.wishbone-R-C.tmp`.
fn temp_file_name() -> String {
    format!(".wishbone-{}.tmp", marked())
}

/// Reads `dir`'s manifest (at most 4 MiB), as a set of relative paths; `None` without one.
fn manifest_of(dir: &Path) -> io::Result<Option<std::collections::BTreeSet<String>>> {
    let path = dir.join(MANIFEST);
    match fs::symlink_metadata(&path) {
        Ok(m) if m.is_file() => {}
        Ok(_) => return Ok(None),
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e),
    }
    let text = read_bounded(&path, 4 << 20)?;
    let mut lines = text.lines();
    if lines.next() != Some(MANIFEST_HEADER) {
        return Ok(None);
    }
    Ok(Some(lines.map(str::to_string).collect()))
}

/// The entries of the folder `dir` that its manifest does not list (all of them without a
/// manifest), relative, a folder with a trailing `/`: what replacing `dir` would delete that
/// wishbone did not write. Links and special files are never listed as wishbone's. At most 10 000
/// entries are looked at (a report has a few dozen): past them the rest count as foreign.
fn foreign_files(dir: &Path) -> io::Result<Vec<String>> {
    let listed = manifest_of(dir)?.unwrap_or_default();
    let folders: std::collections::BTreeSet<String> =
        listed.iter().flat_map(|f| f.match_indices('/').map(move |(i, _)| f[..i].to_string())).collect();
    let mut foreign = Vec::new();
    let mut stack = vec![(dir.to_path_buf(), String::new())];
    let mut seen = 0usize;
    while let Some((d, rel)) = stack.pop() {
        let mut entries: Vec<_> = fs::read_dir(&d)?.collect::<Result<_, _>>()?;
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            seen += 1;
            let name = e.file_name().to_string_lossy().into_owned();
            let path = if rel.is_empty() { name.clone() } else { format!("{rel}/{name}") };
            if seen > 10_000 {
                foreign.push(format!("{path} (and more)"));
                return Ok(foreign);
            }
            let t = e.file_type()?;
            if rel.is_empty() && name == MANIFEST && t.is_file() {
                continue;
            }
            if t.is_dir() && folders.contains(&path) {
                stack.push((e.path(), path));
            } else if t.is_file() && listed.contains(&path) {
                continue;
            } else {
                foreign.push(if t.is_dir() { format!("{path}/") } else { path });
            }
        }
    }
    foreign.sort();
    Ok(foreign)
}

/// Writes `path` through `write`: whole or not at all, through links, never over one of `inputs`.
pub fn write_file(path: &Path, inputs: &Inputs, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), OutputError> {
    let io_err = |source| OutputError::Io { output: path.to_path_buf(), error: source };
    match destination(path)? {
        Destination::Special => {
            if let Ok(m) = fs::metadata(path) {
                if let Some(input) = inputs.same_file(&m) {
                    return Err(OutputError::IsInput { output: path.to_path_buf(), input: input.to_path_buf() });
                }
            }
            // A device or pipe takes the bytes as they come; there is nothing to rename. A pipe
            // whose reader went away (`-o /dev/stdout | head`) ends the output quietly, as stdout does.
            let f = OpenOptions::new().write(true).open(path).map_err(io_err)?;
            let mut w = BufWriter::new(f);
            match write(&mut w).and_then(|_| w.flush()) {
                Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
                r => r.map_err(io_err),
            }
        }
        Destination::Regular { path: real, existing } => {
            if let Some(input) = existing.as_ref().and_then(|m| inputs.same_file(m)) {
                return Err(OutputError::IsInput { output: path.to_path_buf(), input: input.to_path_buf() });
            }
            let dir = parent_of(&real);
            if !dir.is_dir() {
                return Err(OutputError::Unusable {
                    output: path.to_path_buf(),
                    message: format!("the folder {} does not exist", dir.display()),
                });
            }
            remove_stale(&dir, Stale::File, ".wishbone-");
            let tmp = loop {
                let tmp = match tempfile::Builder::new().prefix(&temp_file_name()).rand_bytes(0).tempfile_in(&dir) {
                    Ok(t) => t,
                    Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                    Err(e) => return Err(io_err(plain(e))),
                };
                if lock_and_verify(tmp.as_file(), tmp.path()).map_err(io_err)? {
                    break tmp;
                }
            };
            let mut w = BufWriter::new(SyncAhead::new(tmp));
            write(&mut w).map_err(io_err)?;
            let tmp = w.into_inner().map_err(|e| io_err(e.into_error()))?.finish();
            // Keep an existing file's permissions; a new one is 0644 (tempfile creates 0600).
            let mode = existing.map_or(0o644, |m| m.permissions().mode() & 0o7777);
            tmp.as_file().set_permissions(fs::Permissions::from_mode(mode)).map_err(io_err)?;
            tmp.as_file().sync_all().map_err(io_err)?;
            tmp.persist(&real).map_err(|e| io_err(plain(e.error)))?;
            Ok(())
        }
    }
}

/// Bytes written between two requests to flush the file to disk ahead of the final sync.
const SYNC_AHEAD_BYTES: u64 = 16 << 20;

/// A temporary file that a helper thread flushes to disk (`fdatasync`) every
/// [`SYNC_AHEAD_BYTES`] while it is still being written, so that the final `sync_all` before the
/// rename waits for the last stretch only, not for all of a large output: the disk works while the
/// rows are being computed. Durability is unchanged (the final sync still comes before the
/// rename); the helper's own errors are left to that sync to report.
struct SyncAhead {
    file: tempfile::NamedTempFile,
    unsynced: u64,
    helper: Option<SyncHelper>,
}

/// The helper thread and its queue of one request; dropping it lets the thread finish and waits.
struct SyncHelper {
    requests: Option<std::sync::mpsc::SyncSender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Drop for SyncHelper {
    fn drop(&mut self) {
        drop(self.requests.take());
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl SyncAhead {
    fn new(file: tempfile::NamedTempFile) -> SyncAhead {
        SyncAhead { file, unsynced: 0, helper: None }
    }

    /// Asks the helper (started with the first request: a small file never needs one) to sync.
    /// Without a second handle or a thread the file is simply synced at the end.
    fn request_sync(&mut self) {
        if self.helper.is_none() {
            self.helper = self.file.as_file().try_clone().ok().and_then(|clone| {
                let (tx, rx) = std::sync::mpsc::sync_channel::<()>(1);
                let thread = std::thread::Builder::new()
                    .name("wishbone-sync".into())
                    .spawn(move || {
                        for () in rx {
                            let _ = clone.sync_data();
                        }
                    })
                    .ok()?;
                Some(SyncHelper { requests: Some(tx), thread: Some(thread) })
            });
        }
        // A sync already pending covers these bytes too.
        if let Some(tx) = self.helper.as_ref().and_then(|h| h.requests.as_ref()) {
            let _ = tx.try_send(());
        }
    }

    /// The file, once the helper has finished.
    fn finish(self) -> tempfile::NamedTempFile {
        drop(self.helper);
        self.file
    }
}

impl Write for SyncAhead {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.file.write(buf)?;
        self.unsynced += n as u64;
        if self.unsynced >= SYNC_AHEAD_BYTES {
            self.request_sync();
            self.unsynced = 0;
        }
        Ok(n)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

/// Writes bytes to `path` (see [`write_file`]).
pub fn write_bytes(path: &Path, inputs: &Inputs, bytes: &[u8]) -> Result<(), OutputError> {
    write_file(path, inputs, |w| w.write_all(bytes))
}

/// Writes `path` atomically with no inputs to protect (see [`write_file`]).
pub fn write_atomic(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), OutputError> {
    write_file(path, &Inputs::default(), write)
}

/// Writes bytes to `path` atomically with no inputs to protect.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_bytes(path, &Inputs::default(), bytes)
}

/// What an existing folder holds that replacing it would lose: nothing when it is empty or a
/// report whose manifest lists every file in it; else the entries wishbone did not write, and
/// whether it has a manifest at all.
fn not_replaceable(dir: &Path) -> io::Result<Option<(Vec<String>, bool)>> {
    let foreign = foreign_files(dir)?;
    if foreign.is_empty() {
        return Ok(None);
    }
    Ok(Some((foreign, manifest_of(dir)?.is_some())))
}

/// The temporary folder a report is assembled in, locked for as long as it lives.
struct TempFolder {
    dir: Option<tempfile::TempDir>,
    _lock: File,
}

impl TempFolder {
    fn new(parent: &Path, name: &str) -> io::Result<TempFolder> {
        loop {
            let dir =
                match tempfile::Builder::new().prefix(&format!("{}{}", folder_prefix(name), marked())).rand_bytes(0).tempdir_in(parent) {
                    Ok(d) => d,
                    Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                    Err(e) => return Err(plain(e)),
                };
            // Between the folder's creation and its lock, another run's cleaner may take it for a
            // leftover and remove it (it is empty): then it is gone before it can be opened, and a
            // new one is made.
            let lock = match File::open(dir.path()) {
                Ok(f) => f,
                Err(e) if e.kind() == io::ErrorKind::NotFound => continue,
                Err(e) => return Err(e),
            };
            if !lock_and_verify(&lock, dir.path())? {
                continue;
            }
            // The marker: what tells a cleaner that this folder is a temporary of ours, until the
            // manifest takes its place.
            match File::create(dir.path().join(MARKER)) {
                Ok(_) => return Ok(TempFolder { dir: Some(dir), _lock: lock }),
                Err(e) if e.kind() == io::ErrorKind::NotFound => continue,
                Err(e) => return Err(e),
            }
        }
    }

    fn path(&self) -> &Path {
        self.dir.as_ref().expect("live temporary folder").path()
    }

    /// The folder has been renamed into place: nothing to remove.
    fn keep(&mut self) {
        if let Some(d) = self.dir.take() {
            let _ = d.keep();
        }
    }
}

impl Drop for TempFolder {
    /// Removed marks last ([`remove_marked_folder`]), not by `TempDir`'s own `remove_dir_all`.
    fn drop(&mut self) {
        if let Some(d) = self.dir.take() {
            let _ = remove_marked_folder(&d.keep());
        }
    }
}

/// Swaps two paths atomically: Linux `renameat2(RENAME_EXCHANGE)`. `Ok(false)` where the file
/// system or kernel cannot (the caller falls back to two renames).
fn exchange(a: &Path, b: &Path) -> io::Result<bool> {
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    match renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE) {
        Ok(()) => Ok(true),
        Err(e) if e == rustix::io::Errno::INVAL || e == rustix::io::Errno::NOSYS || e == rustix::io::Errno::NOTSUP => Ok(false),
        Err(e) => Err(e.into()),
    }
}

/// Files a folder write flushes together (and holds open at most).
const SYNC_BATCH: usize = 64;

/// Flushes every file of `files` to disk, on a few threads at once: a file system that journals
/// (ext4, XFS) commits the flushes that wait together in one go, where one after another each
/// waited for a commit of its own (a report's 45 files: 31 ms one by one on this machine).
fn sync_all_of(files: &[File]) -> io::Result<()> {
    sync_each(files, File::sync_all)
}

/// `sync` for every file of `files`, once each, on up to 8 threads; a chunk whose thread cannot be
/// started is synced on this one. The first error is returned.
fn sync_each<F: Sync>(files: &[F], sync: impl Fn(&F) -> io::Result<()> + Sync) -> io::Result<()> {
    const THREADS: usize = 8;
    if files.is_empty() {
        return Ok(());
    }
    let per = files.len().div_ceil(THREADS);
    let sync = &sync;
    std::thread::scope(|s| {
        let mut here = Ok(());
        let mut handles = Vec::new();
        for chunk in files.chunks(per) {
            let run = move || chunk.iter().try_for_each(sync);
            match std::thread::Builder::new().name("wishbone-sync".into()).spawn_scoped(s, run) {
                Ok(h) => handles.push(h),
                Err(_) => here = here.and_then(|()| chunk.iter().try_for_each(sync)),
            }
        }
        let joined = handles
            .into_iter()
            .try_for_each(|h| h.join().unwrap_or_else(|_| Err(io::Error::other("a thread flushing the files panicked"))));
        here.and(joined)
    })
}

/// Writes the folder `dir` from `entries` (relative path, bytes) whole or not at all.
///
/// The files go into a locked temporary folder beside `dir` (same file system), each synced; then
/// the new folder and an existing `dir` are exchanged in one atomic step and the old one removed,
/// so `dir` always holds a complete report. Until then nothing at `dir` changes, so an error in any
/// entry (the iterator may yield one) leaves an old report untouched. Runs writing the same `dir`
/// at once all succeed, the last exchange winning. An existing `dir` that is neither empty nor a
/// report, or one that holds an input, is refused; a link to a folder is followed. Leftovers of
/// killed runs (`.NAME.wishbone-*` that no live run holds) are removed.
pub fn write_folder<'a>(
    dir: &Path,
    inputs: &Inputs,
    entries: impl IntoIterator<Item = io::Result<(&'a str, &'a [u8])>>,
) -> Result<(), OutputError> {
    let io_err = |source| OutputError::Io { output: dir.to_path_buf(), error: source };
    let unusable = |message: &str| OutputError::Unusable { output: dir.to_path_buf(), message: message.into() };
    // `rep/.` and `rep/` are the folder `rep` (components drop the `.`; `..` stays and is refused below).
    let real: PathBuf = follow_links(dir).map_err(io_err)?.components().collect();
    let name = real
        .file_name()
        .and_then(|n| n.to_str())
        .filter(|n| !n.is_empty() && *n != "." && *n != "..")
        .ok_or_else(|| unusable("the output must name a folder (not `.`, `..` or `/`)"))?
        .to_string();
    let parent = parent_of(&real);
    let check_existing = || -> Result<bool, OutputError> {
        match fs::metadata(&real) {
            Ok(m) if !m.is_dir() => Err(unusable("exists and is not a folder")),
            Ok(_) => {
                if let Some(input) = inputs.inside(&real) {
                    return Err(OutputError::HoldsInput { output: dir.to_path_buf(), input: input.to_path_buf() });
                }
                if let Some((foreign, manifest)) = not_replaceable(&real).map_err(io_err)? {
                    let shown: Vec<&str> = foreign.iter().take(6).map(String::as_str).collect();
                    let more = if foreign.len() > 6 { format!(" and {} more", foreign.len() - 6) } else { String::new() };
                    let what = if manifest {
                        "holds files this report did not write"
                    } else {
                        "exists and is not a folder wishbone wrote (it has no .wishbone-manifest: someone's folder, or a report of an older wishbone)"
                    };
                    return Err(unusable(&format!(
                        "{what}: {}{more}; refusing to replace it (move them, or choose another folder)",
                        shown.join(", ")
                    )));
                }
                Ok(true)
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(false),
            Err(e) => Err(io_err(e)),
        }
    };
    check_existing()?;
    fs::create_dir_all(&parent).map_err(io_err)?;
    remove_stale(&parent, Stale::Folder, &folder_prefix(&name));

    let mut tmp = TempFolder::new(&parent, &name).map_err(io_err)?;
    let mut written = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for entry in entries {
        let (rel, bytes) = entry.map_err(io_err)?;
        let rel_text = rel;
        let rel = Path::new(rel);
        if rel.is_absolute()
            || rel.components().any(|c| !matches!(c, std::path::Component::Normal(_)))
            || rel_text == MANIFEST
            || rel_text == MARKER
        {
            return Err(unusable(&format!("{} is not a plain relative path", rel.display())));
        }
        names.push(rel_text.to_string());
        let path = tmp.path().join(rel);
        if let Some(p) = path.parent() {
            fs::create_dir_all(p).map_err(io_err)?;
        }
        let mut f = File::create(&path).map_err(io_err)?;
        f.write_all(bytes).map_err(io_err)?;
        written.push(f);
        // Flushed in batches, so that a folder of many files holds few open at once.
        if written.len() == SYNC_BATCH {
            sync_all_of(&written).map_err(io_err)?;
            written.clear();
        }
    }
    // The manifest (every file, sorted: the same bytes for the same report), then the marker
    // goes: from here on the manifest is what says the folder is wishbone's.
    names.sort();
    let mut manifest = File::create(tmp.path().join(MANIFEST)).map_err(io_err)?;
    let mut text = format!("{MANIFEST_HEADER}\n");
    for n in &names {
        text.push_str(n);
        text.push('\n');
    }
    manifest.write_all(text.as_bytes()).map_err(io_err)?;
    written.push(manifest);
    sync_all_of(&written).map_err(io_err)?;
    fs::remove_file(tmp.path().join(MARKER)).map_err(io_err)?;
    set_folder_permissions(tmp.path()).map_err(io_err)?;

    // Other runs may create or replace `dir` meanwhile: try until one step succeeds.
    for _ in 0..64 {
        if check_existing()? {
            if exchange(tmp.path(), &real).map_err(io_err)? {
                // `tmp`'s path now holds the old report; dropping the TempDir removes it.
                return Ok(());
            }
            // No exchange here: move the old one aside, the new one in (a short gap without `dir`).
            let old = TempFolder::new(&parent, &name).map_err(io_err)?;
            // A folder is renamed only over an empty one; emptied, it is still a marked temporary
            // that a cleaner may remove (an empty one), and after the rename it holds a report.
            fs::remove_file(old.path().join(MARKER)).map_err(io_err)?;
            match fs::rename(&real, old.path()) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::NotFound => continue,
                Err(e) => return Err(io_err(e)),
            }
            if let Err(e) = fs::rename(tmp.path(), &real) {
                let _ = fs::rename(old.path(), &real);
                return Err(io_err(e));
            }
            tmp.keep();
            return Ok(());
        }
        match fs::rename(tmp.path(), &real) {
            Ok(()) => {
                tmp.keep();
                return Ok(());
            }
            // Another run put a report there first: exchange with it instead.
            Err(e) if matches!(e.kind(), io::ErrorKind::DirectoryNotEmpty | io::ErrorKind::AlreadyExists) => continue,
            Err(e) => return Err(io_err(e)),
        }
    }
    Err(io_err(io::Error::other("the folder kept changing under concurrent runs; try again")))
}

/// Folders 0755 and files 0644 (a temporary folder is created 0700).
fn set_folder_permissions(root: &Path) -> io::Result<()> {
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        fs::set_permissions(&d, fs::Permissions::from_mode(0o755))?;
        for e in fs::read_dir(&d)? {
            let e = e?;
            if e.file_type()?.is_dir() {
                stack.push(e.path());
            } else {
                fs::set_permissions(e.path(), fs::Permissions::from_mode(0o644))?;
            }
        }
    }
    Ok(())
}

/// Reads at most `limit` bytes of `path` as UTF-8 text; more is an error that says so, so that a
/// device like `/dev/zero` or a huge file never fills the memory.
pub fn read_bounded(path: &Path, limit: u64) -> io::Result<String> {
    use std::io::Read;
    let f = File::open(path)?;
    if f.metadata()?.is_dir() {
        return Err(io::Error::new(io::ErrorKind::IsADirectory, "is a folder"));
    }
    let mut bytes = Vec::new();
    f.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(io::Error::new(io::ErrorKind::FileTooLarge, format!("larger than {} MiB", limit >> 20)));
    }
    String::from_utf8(bytes).map_err(|e| {
        io::Error::new(io::ErrorKind::InvalidData, format!("not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU32, Ordering};

    /// However the files split over the threads, each is synced exactly once, and an error of one
    /// is the call's error. Fails when a chunk is skipped or synced twice.
    #[test]
    fn every_file_is_synced_once() {
        for n in [0usize, 1, 2, 7, 8, 9, 15, 16, 17, 63, 64, 65, 130] {
            let counts: Vec<AtomicU32> = (0..n).map(|_| AtomicU32::new(0)).collect();
            sync_each(&counts, |c| {
                c.fetch_add(1, Ordering::Relaxed);
                Ok(())
            })
            .unwrap();
            assert!(counts.iter().all(|c| c.load(Ordering::Relaxed) == 1), "{n} files");
        }
        let items: Vec<u32> = (0..20).collect();
        let e = sync_each(&items, |&i| if i == 13 { Err(io::Error::other("disk full")) } else { Ok(()) }).unwrap_err();
        assert_eq!(e.to_string(), "disk full");
    }

    /// The cleaner removes only what carries wishbone's mark (issue 27: it removed any unlocked
    /// `.wishbone-*.tmp` and `.NAME.wishbone-*`, recursively): a marked file; a marked folder that
    /// is empty, holds the marker or is a report by its manifest. Look-alikes, folders with
    /// someone's files, a wrong check, a marked name of the wrong kind and live ones stay.
    #[test]
    fn the_cleaner_removes_only_what_wishbone_left() {
        let t = tempfile::tempdir().unwrap();
        let d = t.path();
        let file = |name: &str, text: &str| fs::write(d.join(name), text).unwrap();
        let folder = |name: &str, files: &[(&str, &str)]| {
            fs::create_dir(d.join(name)).unwrap();
            for (f, text) in files {
                fs::write(d.join(name).join(f), text).unwrap();
            }
        };
        let m = marked();
        let (r, c) = m.split_once('-').unwrap();
        let wrong = format!("{r}-{:08x}", u32::from_str_radix(c, 16).unwrap() ^ 1);
        let gone_file = temp_file_name();
        file(&gone_file, "half a file");
        file(&format!(".wishbone-{wrong}.tmp"), "not ours: the check is wrong");
        file(".wishbone-notes.tmp", "someone's");
        folder(&format!(".wishbone-{}.tmp", marked()), &[("x", "a folder where a file temporary would be")]);
        let p = folder_prefix("rep");
        let gone_marker = format!("{p}{}", marked());
        folder(&gone_marker, &[(MARKER, ""), ("index.html", "half a report")]);
        let gone_empty = format!("{p}{}", marked());
        folder(&gone_empty, &[]);
        let gone_report = format!("{p}{}", marked());
        folder(&gone_report, &[(MANIFEST, &format!("{MANIFEST_HEADER}\nindex.html\n")), ("index.html", "an old report")]);
        let kept_foreign = format!("{p}{}", marked());
        folder(&kept_foreign, &[("notes.txt", "someone's, in a marked folder")]);
        folder(".rep.wishbone-old", &[("index.html", "someone's")]);
        folder(&format!("{p}{wrong}"), &[(MARKER, "")]);
        let live = format!("{p}{}", marked());
        folder(&live, &[(MARKER, "")]);
        let held = File::open(d.join(&live)).unwrap();
        rustix::fs::flock(&held, rustix::fs::FlockOperation::NonBlockingLockExclusive).unwrap();
        remove_stale(d, Stale::File, ".wishbone-");
        remove_stale(d, Stale::Folder, &p);
        let mut left: Vec<String> = fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        left.sort();
        for gone in [&gone_file, &gone_marker, &gone_empty, &gone_report] {
            assert!(!left.contains(gone), "{gone} is a leftover of ours: {left:?}");
        }
        assert_eq!(left.len(), 7, "everything else stays: {left:?}");
        assert!(left.contains(&kept_foreign) && left.contains(&live) && left.contains(&".rep.wishbone-old".to_string()));
        assert!(d.join(&kept_foreign).join("notes.txt").is_file());
        drop(held);
    }

    /// A marked name is `R-C` with C the check of R; anything else is not.
    #[test]
    fn marks_are_checked() {
        for _ in 0..100 {
            assert!(is_marked(&marked()));
        }
        for s in ["", "-", "0123456789abcdef-00000000", "0123456789abcdef", "0123456789ABCDEF-12345678", "xyz-12345678"] {
            assert!(!is_marked(s), "{s}");
        }
        // A long output name keeps the temporary's name within 255 bytes.
        assert!(folder_prefix(&"n".repeat(250)).len() + 25 < 255);
        assert!(temp_file_name().len() < 64);
    }
}
