//! Atomic, locked output folders.
//!
//! Every command that writes a folder (`run`, `sweep`, `study`) writes it whole into a hidden
//! staging folder beside the target (`.NAME.staging.PID`) and renames it into place only when
//! every file is complete: a failure or a kill never leaves a partial or mixed folder, only the
//! earlier run or nothing. An existing non-empty target is refused unless `--force`, which
//! replaces it whole (no stale file of the earlier run survives). A lock file beside the target
//! (`.NAME.lock`, holding the writer's PID) keeps two writers off one folder. Leftovers of
//! writers that died (staging folders, locks, a target moved aside mid-replacement) are cleaned
//! up by the next writer of the same folder. A long run's time series streams into the staging
//! folder while the run computes it (memory does not grow with the duration).

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Component, Path, PathBuf};

use slidemode_sim::recorder::{write_csv_header, write_csv_row, Column, RowSink};

use crate::Failure;

/// `a/missing/../b` as `a/b`, `./x` as `x`: `..` is resolved on the path's text, so no
/// folder that the path only passes through is created.
fn lexical(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                let last_is_name =
                    matches!(out.components().next_back(), Some(Component::Normal(_)));
                if last_is_name {
                    out.pop();
                } else {
                    out.push("..");
                }
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// Whether process `pid` is alive (Linux: `/proc/PID`; elsewhere assumed alive).
fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new(&format!("/proc/{pid}")).exists()
    } else {
        true
    }
}

/// The PID in a leftover's name `.NAME.KIND.PID`.
fn leftover_pid(file_name: &str, prefix: &str) -> Option<u32> {
    file_name.strip_prefix(prefix)?.parse().ok()
}

/// A folder being written: files go into a staging folder, [`Staging::commit`] renames it into
/// place; dropped without a commit, it is removed (and so are the parents it created).
pub struct Staging {
    target: PathBuf,
    dir: PathBuf,
    lock: PathBuf,
    created_parents: Vec<PathBuf>,
    files: usize,
    committed: bool,
}

impl Staging {
    /// Takes the lock of `target`, cleans up dead writers' leftovers, refuses an existing
    /// non-empty `target` unless `force`, and creates the staging folder.
    pub fn new(target: &Path, force: bool) -> Result<Staging, Failure> {
        let target = lexical(target);
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .filter(|n| n != "..")
            .ok_or_else(|| {
                Failure::Scenario(format!(
                    "--out {}: name a folder to write, e.g. out/run1",
                    target.display()
                ))
            })?;
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut created_parents = Vec::new();
        let mut missing = parent.as_path();
        while !missing.exists() {
            created_parents.push(missing.to_path_buf());
            match missing.parent() {
                Some(p) if !p.as_os_str().is_empty() => missing = p,
                _ => break,
            }
        }
        fs::create_dir_all(&parent)
            .map_err(|e| Failure::Io(format!("cannot create {}: {e}", parent.display())))?;
        let lock = parent.join(format!(".{name}.lock"));
        let mut staging = Staging {
            dir: parent.join(format!(".{name}.staging.{}", std::process::id())),
            target: target.clone(),
            lock: PathBuf::new(),
            created_parents,
            files: 0,
            committed: false,
        };
        staging.take_lock(&lock)?;
        staging.lock = lock;
        staging.clean_leftovers(&parent, &name);
        let occupied = fs::read_dir(&target).is_ok_and(|mut d| d.next().is_some());
        if target.exists() && !target.is_dir() {
            return Err(Failure::Scenario(format!(
                "--out {}: exists and is not a folder",
                target.display()
            )));
        }
        if occupied && !force {
            return Err(Failure::Scenario(format!(
                "--out {}: the folder exists and holds files (an earlier run?); pass --force to \
                 replace it whole, or choose another folder",
                target.display()
            )));
        }
        let _ = fs::remove_dir_all(&staging.dir);
        fs::create_dir(&staging.dir)
            .map_err(|e| Failure::Io(format!("cannot create {}: {e}", staging.dir.display())))?;
        Ok(staging)
    }

    fn take_lock(&self, lock: &Path) -> Result<(), Failure> {
        for _ in 0..2 {
            match fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(lock)
            {
                Ok(mut f) => {
                    let _ = write!(f, "{}", std::process::id());
                    return Ok(());
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder: Option<u32> = fs::read_to_string(lock)
                        .ok()
                        .and_then(|s| s.trim().parse().ok());
                    match holder {
                        Some(pid) if alive(pid) => {
                            return Err(Failure::Io(format!(
                                "--out {}: another slidemode (PID {pid}) is writing this folder; \
                                 wait for it to finish (its lock: {})",
                                self.target.display(),
                                lock.display()
                            )))
                        }
                        // A dead writer's lock (or one being written this instant): retry once.
                        _ => {
                            let _ = fs::remove_file(lock);
                        }
                    }
                }
                Err(e) => {
                    return Err(Failure::Io(format!(
                        "cannot create the lock {}: {e}",
                        lock.display()
                    )))
                }
            }
        }
        Err(Failure::Io(format!(
            "--out {}: cannot take the lock {}; remove it if no slidemode is running",
            self.target.display(),
            lock.display()
        )))
    }

    /// Removes the staging folders of dead writers; restores a target a dead writer had moved
    /// aside to replace it (the earlier run, whole).
    fn clean_leftovers(&self, parent: &Path, name: &str) {
        let Ok(entries) = fs::read_dir(parent) else {
            return;
        };
        let staging = format!(".{name}.staging.");
        let old = format!(".{name}.old.");
        for entry in entries.flatten() {
            let file_name = entry.file_name().to_string_lossy().into_owned();
            if let Some(pid) = leftover_pid(&file_name, &staging) {
                if pid != std::process::id() && !alive(pid) {
                    let _ = fs::remove_dir_all(entry.path());
                }
            } else if let Some(pid) = leftover_pid(&file_name, &old) {
                if pid != std::process::id() && !alive(pid) {
                    if self.target.exists() {
                        let _ = fs::remove_dir_all(entry.path());
                    } else {
                        let _ = fs::rename(entry.path(), &self.target);
                    }
                }
            }
        }
    }

    /// The staging folder (for files written by other means, e.g. per-run sub-folders).
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The staged path of `name` (which may hold sub-folders), creating its folder.
    fn path(&mut self, name: &str) -> Result<PathBuf, String> {
        let path = self.dir.join(name);
        if let Some(parent) = path.parent() {
            fs::create_dir_all(parent)
                .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
        }
        self.files += 1;
        Ok(path)
    }

    /// Writes a finished file.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), String> {
        let path = self.path(name)?;
        write_file(&path, bytes)
    }

    /// Writes a figure as `STEM.png` (its encoding, or the encoder's error) and `STEM.svg`.
    pub fn figure(
        &mut self,
        stem: &str,
        png: Result<Vec<u8>, String>,
        svg: &str,
    ) -> Result<(), Failure> {
        let png = png.map_err(|e| Failure::Io(format!("cannot encode {stem}.png: {e}")))?;
        self.write(&format!("{stem}.png"), &png)
            .map_err(Failure::Io)?;
        self.write(&format!("{stem}.svg"), svg.as_bytes())
            .map_err(Failure::Io)
    }

    /// A CSV time series written row by row as a run records it.
    pub fn csv(&mut self, name: &str, columns: &[Column]) -> Result<CsvSink, String> {
        let path = self.path(name)?;
        CsvSink::create(&path, columns)
    }

    /// Files written so far.
    pub fn len(&self) -> usize {
        self.files
    }

    /// Renames the staging folder into place (replacing an earlier folder whole).
    pub fn commit(mut self) -> Result<(), String> {
        let parent = self.dir.parent().unwrap_or(Path::new(".")).to_path_buf();
        let name = self
            .target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if self.target.exists() {
            let aside = parent.join(format!(".{name}.old.{}", std::process::id()));
            let _ = fs::remove_dir_all(&aside);
            fs::rename(&self.target, &aside)
                .map_err(|e| format!("cannot move {} aside: {e}", self.target.display()))?;
            if let Err(e) = fs::rename(&self.dir, &self.target) {
                let _ = fs::rename(&aside, &self.target);
                return Err(format!("cannot rename into {}: {e}", self.target.display()));
            }
            let _ = fs::remove_dir_all(&aside);
        } else {
            fs::rename(&self.dir, &self.target)
                .map_err(|e| format!("cannot rename into {}: {e}", self.target.display()))?;
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.dir);
        }
        if !self.lock.as_os_str().is_empty() {
            let _ = fs::remove_file(&self.lock);
        }
        if !self.committed {
            // Parents this writer created, deepest first, if nothing else went into them.
            for p in &self.created_parents {
                let _ = fs::remove_dir(p);
            }
        }
    }
}

/// Writes a whole file and syncs it.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    fs::File::create(path)
        .and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        })
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// A CSV file fed one row at a time; the first write error is kept for [`CsvSink::finish`].
pub struct CsvSink {
    out: BufWriter<fs::File>,
    line: String,
    path: PathBuf,
    error: Option<std::io::Error>,
}

impl CsvSink {
    /// Creates the file and writes its header.
    pub fn create(path: &Path, columns: &[Column]) -> Result<CsvSink, String> {
        let file =
            fs::File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let mut sink = CsvSink {
            out: BufWriter::with_capacity(1 << 16, file),
            line: String::new(),
            path: path.to_path_buf(),
            error: None,
        };
        write_csv_header(&mut sink.line, columns);
        sink.flush_line();
        Ok(sink)
    }

    fn flush_line(&mut self) {
        if self.error.is_none() {
            if let Err(e) = self.out.write_all(self.line.as_bytes()) {
                self.error = Some(e);
            }
        }
        self.line.clear();
    }

    /// Flushes and syncs the file.
    pub fn finish(mut self) -> Result<(), String> {
        let result = match self.error.take() {
            Some(e) => Err(e),
            None => self.out.flush().and_then(|_| self.out.get_ref().sync_all()),
        };
        result.map_err(|e| format!("cannot write {}: {e}", self.path.display()))
    }
}

impl RowSink for CsvSink {
    fn row(&mut self, row: &[f64]) {
        write_csv_row(&mut self.line, row);
        self.flush_line();
    }
}

/// Feeds every row to each of the sinks present.
pub struct Tee<'a>(pub Vec<&'a mut dyn RowSink>);

impl RowSink for Tee<'_> {
    fn row(&mut self, row: &[f64]) {
        for s in &mut self.0 {
            s.row(row);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_dot_is_resolved_on_the_text() {
        assert_eq!(lexical(Path::new("a/missing/../b")), PathBuf::from("a/b"));
        assert_eq!(lexical(Path::new("./x/./y")), PathBuf::from("x/y"));
        assert_eq!(lexical(Path::new("../x")), PathBuf::from("../x"));
        assert_eq!(lexical(Path::new("/a/../b")), PathBuf::from("/b"));
    }
}
