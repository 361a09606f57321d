//! Writing outputs without losing anything: whole or not at all, through links, never over an input.
//!
//! A file goes where a shell's `>` or `cp` would put it: through a symbolic link to the file it
//! names (the link stays a link), and straight into a device, pipe or socket (`-o /dev/stdout`,
//! `/dev/full`, a FIFO) — only a regular file (or a new one) is written to a temporary file beside
//! it and renamed over it, so a reader never sees half of it. A folder (the report) is assembled
//! beside its destination and swapped in with one atomic exchange (Linux `renameat2`
//! `RENAME_EXCHANGE`), so at every moment the destination holds a complete report, old or new.
//!
//! Every temporary file or folder is named `.wishbone-*.tmp` / `.NAME.wishbone-*` and holds an
//! advisory lock (`flock`) for as long as its writer lives. A later run removes any of these that
//! nobody holds: what a killed run left behind.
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
    #[error("cannot write {}: {source}", output.display())]
    Io { output: PathBuf, source: io::Error },
}

impl OutputError {
    /// SPEC §4's exit status: 2 for a request that cannot make sense (an input as the output, a
    /// folder as a file, a missing parent folder), 3 for the environment (disk full, read-only
    /// file system, no permission).
    pub fn exit_code(&self) -> u8 {
        match self {
            OutputError::IsInput { .. } | OutputError::HoldsInput { .. } | OutputError::Unusable { .. } => 2,
            OutputError::Io { source, .. } => match source.kind() {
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
    let io_err = |source| OutputError::Io { output: path.to_path_buf(), source };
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

/// Removes the entries of `dir` whose names `ours` recognises and that no live writer holds locked.
fn remove_stale(dir: &Path, ours: impl Fn(&str) -> bool) {
    let Ok(entries) = fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(name) = name.to_str() else { continue };
        if !ours(name) {
            continue;
        }
        let path = e.path();
        let Ok(meta) = fs::symlink_metadata(&path) else { continue };
        if meta.file_type().is_symlink() {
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
        let _ = if meta.is_dir() { fs::remove_dir_all(&path) } else { fs::remove_file(&path) };
    }
}

fn is_temp_file_name(name: &str) -> bool {
    name.starts_with(".wishbone-") && name.ends_with(".tmp")
}

/// Writes `path` through `write`: whole or not at all, through links, never over one of `inputs`.
pub fn write_file(path: &Path, inputs: &Inputs, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), OutputError> {
    let io_err = |source| OutputError::Io { output: path.to_path_buf(), source };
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
            remove_stale(&dir, is_temp_file_name);
            let tmp = loop {
                let tmp = tempfile::Builder::new().prefix(".wishbone-").suffix(".tmp").tempfile_in(&dir).map_err(|e| io_err(plain(e)))?;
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

/// Whether an existing folder may be replaced: empty, or a report (it has `index.html` and
/// `summary.json`). Anything else is someone's folder, and `-o` pointing at it is a mistake.
fn replaceable(dir: &Path) -> io::Result<bool> {
    let empty = fs::read_dir(dir)?.next().is_none();
    Ok(empty || (dir.join("index.html").is_file() && dir.join("summary.json").is_file()))
}

/// The temporary folder a report is assembled in, locked for as long as it lives.
struct TempFolder {
    dir: Option<tempfile::TempDir>,
    _lock: File,
}

impl TempFolder {
    fn new(parent: &Path, name: &str) -> io::Result<TempFolder> {
        loop {
            let dir = tempfile::Builder::new().prefix(&format!(".{name}.wishbone-")).tempdir_in(parent).map_err(plain)?;
            // Between the folder's creation and its lock, another run's cleaner may take it for a
            // leftover and remove it: then it is gone before it can be opened, and a new one is made.
            let lock = match File::open(dir.path()) {
                Ok(f) => f,
                Err(e) if e.kind() == io::ErrorKind::NotFound => continue,
                Err(e) => return Err(e),
            };
            if lock_and_verify(&lock, dir.path())? {
                return Ok(TempFolder { dir: Some(dir), _lock: lock });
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
    let io_err = |source| OutputError::Io { output: dir.to_path_buf(), source };
    let unusable = |message: &str| OutputError::Unusable { output: dir.to_path_buf(), message: message.into() };
    let real = follow_links(dir).map_err(io_err)?;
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
                if !replaceable(&real).map_err(io_err)? {
                    return Err(unusable("exists and is not a wishbone report (no index.html and summary.json); refusing to replace it"));
                }
                Ok(true)
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(false),
            Err(e) => Err(io_err(e)),
        }
    };
    check_existing()?;
    fs::create_dir_all(&parent).map_err(io_err)?;
    let prefix = format!(".{name}.wishbone-");
    remove_stale(&parent, |n| n.starts_with(&prefix));

    let mut tmp = TempFolder::new(&parent, &name).map_err(io_err)?;
    let mut written = Vec::new();
    for entry in entries {
        let (rel, bytes) = entry.map_err(io_err)?;
        let rel = Path::new(rel);
        if rel.is_absolute() || rel.components().any(|c| !matches!(c, std::path::Component::Normal(_))) {
            return Err(unusable(&format!("{} is not a plain relative path", rel.display())));
        }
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
    sync_all_of(&written).map_err(io_err)?;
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
}
