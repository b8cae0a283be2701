//! Atomic, locked output folders.
//!
//! Every command that writes a folder (`run`, `sweep`, `study`) writes it whole into a hidden
//! staging folder beside the target (`.NAME.staging.PID`) and renames it into place only when
//! every file is complete: a failure or a kill never leaves a partial or mixed folder, only the
//! earlier run or nothing. An existing non-empty target is refused unless `--force`, which
//! replaces it whole (no stale file of the earlier run survives). A lock file beside the target
//! (`.NAME.lock`, an exclusive `flock` held for the whole write, the writer's PID inside for
//! messages) keeps two writers off one folder. Leftovers of writers that died (staging folders,
//! lock files, a target moved aside mid-replacement) are cleaned up by the next writer of the
//! same folder. A long run's time series streams into the staging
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

/// `--out` at a symbolic link means the folder it points to (the files go there, and the link
/// stays); a link that points nowhere, or to something other than a folder, is refused.
fn resolve_link(target: &Path) -> Result<PathBuf, Failure> {
    let is_link = fs::symlink_metadata(target).is_ok_and(|m| m.file_type().is_symlink());
    if !is_link {
        return Ok(target.to_path_buf());
    }
    match fs::canonicalize(target) {
        Ok(real) if real.is_dir() => Ok(real),
        Ok(real) => Err(Failure::Scenario(format!(
            "--out {}: a link to {}, which is not a folder",
            target.display(),
            real.display()
        ))),
        Err(e) => Err(Failure::Scenario(format!(
            "--out {}: a link that points nowhere ({e}); remove it or name a folder",
            target.display()
        ))),
    }
}

/// Refuses an output folder that is, or holds, one of the command's `inputs` (its scenario,
/// sweep file or `--scenarios` folder): `--force` would replace it whole and delete them.
fn refuse_output_holding_inputs(out: &Path, inputs: &[&Path]) -> Result<(), Failure> {
    let Ok(out_real) = fs::canonicalize(out) else {
        return Ok(()); // a folder that does not exist yet holds nothing
    };
    for input in inputs {
        if let Ok(real) = fs::canonicalize(input) {
            if real.starts_with(&out_real) {
                return Err(Failure::Scenario(format!(
                    "--out {}: holds the input {}, which writing the folder would delete; \
                     write the results to another folder",
                    out.display(),
                    input.display()
                )));
            }
        }
    }
    Ok(())
}

/// Whether process `pid` is alive (Linux: `/proc/PID`; elsewhere assumed alive).
fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new(&format!("/proc/{pid}")).exists()
    } else {
        true
    }
}

/// Whether the open `file` is still the file at `path` (not unlinked or replaced since).
fn same_file(file: &fs::File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = file;
        path.exists()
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
    /// The locked lock file (see `take_lock`); `None` until taken.
    held: Option<fs::File>,
    created_parents: Vec<PathBuf>,
    files: usize,
    committed: bool,
}

impl Staging {
    /// Takes the lock of `target`, cleans up dead writers' leftovers, refuses an existing
    /// non-empty `target` unless `force` and one that is or holds one of the command's
    /// `inputs`, and creates the staging folder.
    pub fn new(target: &Path, force: bool, inputs: &[&Path]) -> Result<Staging, Failure> {
        let target = resolve_link(&lexical(target))?;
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
        refuse_output_holding_inputs(&target, inputs)?;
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
            held: None,
            created_parents,
            files: 0,
            committed: false,
        };
        staging.held = Some(staging.take_lock(&lock)?);
        staging.lock = lock;
        staging.clean_leftovers(&parent, &name);
        let occupied = fs::read_dir(&target).is_ok_and(|mut d| d.next().is_some());
        if target.exists() && !target.is_dir() {
            return Err(Failure::Io(format!(
                "--out {}: exists and is not a folder",
                target.display()
            )));
        }
        if occupied && !force {
            return Err(Failure::Io(format!(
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

    /// Takes the lock: an exclusive `flock` (`File::try_lock`) on `.NAME.lock`, held for the
    /// whole write and released by the kernel when this process ends, however it ends. So a
    /// lock is never stale and never broken by hand: a second writer either gets it after the
    /// first let go, or is refused. The file itself is only a carrier (its PID text is for the
    /// message): the holder removes it before letting go, and a writer that locked a file
    /// already unlinked that way (its inode no longer at the path) tries again.
    fn take_lock(&self, lock: &Path) -> Result<fs::File, Failure> {
        let cannot = |e: std::io::Error| {
            Failure::Io(format!("cannot take the lock {}: {e}", lock.display()))
        };
        for _ in 0..1000 {
            let mut file = fs::OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(lock)
                .map_err(cannot)?;
            match file.try_lock() {
                Ok(()) => {}
                Err(fs::TryLockError::WouldBlock) => {
                    let holder = fs::read_to_string(lock).unwrap_or_default();
                    let holder = match holder.trim().parse::<u32>() {
                        Ok(pid) => format!(" (PID {pid})"),
                        Err(_) => String::new(),
                    };
                    return Err(Failure::Io(format!(
                        "--out {}: another slidemode{holder} is writing this folder; wait for                          it to finish (its lock: {})",
                        self.target.display(),
                        lock.display()
                    )));
                }
                Err(fs::TryLockError::Error(e)) => return Err(cannot(e)),
            }
            if !same_file(&file, lock) {
                continue; // the earlier holder removed this file as it let go
            }
            file.set_len(0).map_err(cannot)?;
            write!(file, "{}", std::process::id()).map_err(cannot)?;
            return Ok(file);
        }
        Err(Failure::Io(format!(
            "--out {}: cannot take the lock {}: it is replaced faster than it can be taken",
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

    /// Writes a file through `write` (a large one, streamed), then syncs it.
    pub fn write_with(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<(), String> {
        let path = self.path(name)?;
        let fail = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
        let file = fs::File::create(&path).map_err(fail)?;
        let mut w = BufWriter::new(file);
        write(&mut w).map_err(fail)?;
        let file = w.into_inner().map_err(|e| fail(e.into_error()))?;
        file.sync_all().map_err(fail)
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
    pub fn commit(self) -> Result<(), String> {
        self.commit_with(|p| fs::remove_dir_all(p))
    }

    /// [`Staging::commit`] with the removal of the earlier folder given (a test makes it fail).
    /// The earlier folder is moved aside, the new one renamed in, then the earlier one removed;
    /// when that removal fails the replacement is rolled back (the earlier folder whole in
    /// place again, the new one discarded) and the error returned, so `--force` never ends
    /// with both or with a leftover beside the target.
    fn commit_with(mut self, remove: impl Fn(&Path) -> std::io::Result<()>) -> Result<(), String> {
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
            if let Err(e) = remove(&aside) {
                // Back to the state before: the new folder to staging (removed on drop), the
                // earlier one in place. A partial removal left part of it: say so.
                let back = fs::rename(&self.target, &self.dir)
                    .and_then(|()| fs::rename(&aside, &self.target));
                return Err(match back {
                    Ok(()) => format!(
                        "--force: cannot remove the earlier {} ({e}); it is left in place \
                         (possibly in part) and nothing new was written",
                        self.target.display()
                    ),
                    Err(b) => format!(
                        "--force: cannot remove the earlier {} ({e}) nor put it back ({b}); \
                         it is at {}",
                        self.target.display(),
                        aside.display()
                    ),
                });
            }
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
        // Removed while still locked, then unlocked by closing it (see `take_lock`).
        if let Some(held) = self.held.take() {
            let _ = fs::remove_file(&self.lock);
            drop(held);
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

/// `slidemode linearize`'s tables: the point, `f` there, A, B, E, C, D with their row and
/// column names, and the eigenvalues of A.
pub fn linearization_text(lin: &slidemode_sim::linearize::Linearization) -> String {
    use slidemode_sim::linearize::Channel;
    let named = |cs: &[Channel], v: &[f64]| -> String {
        cs.iter()
            .zip(v)
            .map(|(c, v)| format!("{} = {} {}", c.name, v, c.unit))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = format!(
        "plant `{}` linearized at t = {} s ({})\n  x = [{}]\n  u = [{}]\n",
        lin.plant,
        lin.t,
        lin.method,
        named(&lin.states, &lin.x),
        named(&lin.inputs, &lin.u)
    );
    if !lin.disturbances.is_empty() {
        out.push_str(&format!("  w = [{}]\n", named(&lin.disturbances, &lin.w)));
    }
    // The unit of a state's rate: m → m/s, rad/s → rad/s^2, - → 1/s.
    let rate = |u: &str| match u {
        "-" => "1/s".to_string(),
        u if u.ends_with("/s") => format!("{u}^2"),
        u if u.ends_with("/s^2") => format!("{}3", &u[..u.len() - 1]),
        u => format!("{u}/s"),
    };
    let units: Vec<String> = lin.states.iter().map(|c| rate(&c.unit)).collect();
    out.push_str(&format!(
        "  f(t, x, u, w) = [{}]{}\n",
        lin.f
            .iter()
            .zip(&units)
            .map(|(v, u)| format!("{v} {u}"))
            .collect::<Vec<_>>()
            .join(", "),
        if lin.f.iter().all(|v| *v == 0.0) {
            " (an equilibrium)"
        } else {
            " (not an equilibrium)"
        }
    ));
    let table = |title: &str, rows: &[Channel], cols: &[Channel], m: &[Vec<f64>]| -> String {
        if cols.is_empty() || rows.is_empty() {
            return format!("\n{title}: empty\n");
        }
        let cells: Vec<Vec<String>> = m
            .iter()
            .map(|r| r.iter().map(|v| format!("{v:.6e}")).collect())
            .collect();
        let w0 = rows.iter().map(|c| c.name.len()).max().unwrap_or(0);
        let width = |j: usize| {
            cols[j]
                .name
                .len()
                .max(cells.iter().map(|r| r[j].len()).max().unwrap_or(0))
        };
        let mut t = format!("\n{title}\n  {:w0$}", "");
        for (j, c) in cols.iter().enumerate() {
            t.push_str(&format!("  {:>w$}", c.name, w = width(j)));
        }
        t.push('\n');
        for (r, row) in rows.iter().zip(&cells) {
            t.push_str(&format!("  {:w0$}", r.name));
            for (j, v) in row.iter().enumerate() {
                t.push_str(&format!("  {:>w$}", v, w = width(j)));
            }
            t.push('\n');
        }
        t
    };
    out.push_str(&table("A = df/dx", &lin.states, &lin.states, &lin.a));
    out.push_str(&table("B = df/du", &lin.states, &lin.inputs, &lin.b));
    out.push_str(&table("E = df/dw", &lin.states, &lin.disturbances, &lin.e));
    out.push_str(&table("C = dh/dx", &lin.outputs, &lin.states, &lin.c));
    out.push_str(&table("D = dh/du", &lin.outputs, &lin.inputs, &lin.d));
    out.push_str("\neigenvalues of A [1/s]:");
    if lin.eigenvalues.is_empty() {
        out.push_str(" not computed (more than 20 states)");
    }
    for z in &lin.eigenvalues {
        if z.im == 0.0 {
            out.push_str(&format!("\n  {:.6e}", z.re));
        } else {
            out.push_str(&format!(
                "\n  {:.6e} {} {:.6e}i",
                z.re,
                if z.im < 0.0 { "-" } else { "+" },
                z.im.abs()
            ));
        }
    }
    out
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

    fn fresh(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("slidemode-out-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_force_that_cannot_remove_the_earlier_folder_fails_and_rolls_back() {
        let dir = fresh("rollback");
        let target = dir.join("t");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("old.txt"), b"earlier").unwrap();
        let mut staging = Staging::new(&target, true, &[]).unwrap();
        staging.write("new.txt", b"new").unwrap();
        let denied = |_: &Path| Err(std::io::Error::other("denied"));
        let e = staging.commit_with(denied).unwrap_err();
        assert!(
            e.contains("cannot remove the earlier") && e.contains("denied"),
            "{e}"
        );
        // The earlier folder is back whole; no staging, lock or set-aside folder is left.
        assert_eq!(names(&target), ["old.txt"]);
        assert_eq!(names(&dir), ["t"]);
        let _ = fs::remove_dir_all(&dir);
    }

    #[cfg(unix)]
    #[test]
    fn out_at_a_link_writes_into_the_folder_it_points_to() {
        let dir = fresh("link");
        let real = dir.join("real");
        fs::create_dir(&real).unwrap();
        std::os::unix::fs::symlink(&real, dir.join("link")).unwrap();
        let mut staging = Staging::new(&dir.join("link"), false, &[]).unwrap();
        staging.write("a.txt", b"a").unwrap();
        staging.commit().unwrap();
        assert!(fs::symlink_metadata(dir.join("link"))
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(names(&real), ["a.txt"]);
        std::os::unix::fs::symlink(dir.join("nowhere"), dir.join("dangling")).unwrap();
        assert!(Staging::new(&dir.join("dangling"), false, &[]).is_err());
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_held_lock_refuses_a_second_writer_until_released() {
        let dir = fresh("lock");
        let target = dir.join("t");
        let first = Staging::new(&target, false, &[]).unwrap();
        let second = Staging::new(&target, false, &[]);
        assert!(
            matches!(&second, Err(Failure::Io(m)) if m.contains("another slidemode")),
            "a second writer got in"
        );
        drop(first);
        drop(second);
        assert!(Staging::new(&target, false, &[]).is_ok());
        let _ = fs::remove_dir_all(&dir);
    }
}
