//! Atomic output: every file is written to a temporary name in its target folder and renamed
//! into place only when all of them are complete, so a failure leaves no half-written file and
//! an invalid scenario leaves no folder at all. A long run's time series streams to its
//! temporary file while the run computes it (memory does not grow with the duration).

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use slidemode_sim::recorder::{write_csv_header, write_csv_row, Column, RowSink};

/// Files staged under temporary names, renamed into place by [`Staging::commit`]; dropped
/// without a commit, they are removed.
pub struct Staging {
    dir: PathBuf,
    staged: Vec<(PathBuf, PathBuf)>,
    committed: bool,
}

impl Staging {
    pub fn new(dir: &Path) -> Staging {
        Staging {
            dir: dir.to_path_buf(),
            staged: Vec::new(),
            committed: false,
        }
    }

    /// The temporary path for `name` (which may hold sub-folders), creating its folder.
    fn temporary(&mut self, name: &str) -> Result<PathBuf, String> {
        let target = self.dir.join(name);
        let parent = target.parent().unwrap_or(&self.dir).to_path_buf();
        fs::create_dir_all(&parent)
            .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
        let file_name = target
            .file_name()
            .map_or_else(|| name.to_string(), |f| f.to_string_lossy().into_owned());
        let tmp = parent.join(format!(".{file_name}.{}.tmp", std::process::id()));
        self.staged.push((tmp.clone(), target));
        Ok(tmp)
    }

    /// Stages a finished file.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), String> {
        let tmp = self.temporary(name)?;
        fs::File::create(&tmp)
            .and_then(|mut f| {
                f.write_all(bytes)?;
                f.sync_all()
            })
            .map_err(|e| format!("cannot write {}: {e}", tmp.display()))
    }

    /// Stages a CSV time series written row by row as a run records it.
    pub fn csv(&mut self, name: &str, columns: &[Column]) -> Result<CsvSink, String> {
        let tmp = self.temporary(name)?;
        let file =
            fs::File::create(&tmp).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
        let mut sink = CsvSink {
            out: BufWriter::with_capacity(1 << 16, file),
            line: String::new(),
            path: tmp,
            error: None,
        };
        write_csv_header(&mut sink.line, columns);
        sink.flush_line();
        Ok(sink)
    }

    /// Files staged so far.
    pub fn len(&self) -> usize {
        self.staged.len()
    }

    /// Renames every staged file into place.
    pub fn commit(mut self) -> Result<(), String> {
        self.committed = true;
        for (tmp, target) in &self.staged {
            fs::rename(tmp, target)
                .map_err(|e| format!("cannot rename into {}: {e}", target.display()))?;
        }
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            for (tmp, _) in &self.staged {
                let _ = fs::remove_file(tmp);
            }
        }
    }
}

/// Writes `(name, bytes)` files atomically into `dir`.
pub fn write_all(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut staging = Staging::new(dir);
    for (name, bytes) in files {
        staging.write(name, bytes)?;
    }
    staging.commit()
}

/// A CSV file fed one row at a time; the first write error is kept for [`CsvSink::finish`].
pub struct CsvSink {
    out: BufWriter<fs::File>,
    line: String,
    path: PathBuf,
    error: Option<std::io::Error>,
}

impl CsvSink {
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
