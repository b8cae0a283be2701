//! Unpacking an FMU (a zip file) into a temporary folder that is removed when the last user of
//! the FMU drops it.

use std::fs;
use std::io;
use std::path::Path;

use crate::FmuError;

/// At most this many bytes unpacked in all (a guard against zip bombs; real FMUs are a few MB).
const MAX_UNPACKED: u64 = 1 << 30;

/// Unpacks `path` into a fresh temporary folder.
pub fn unpack(path: &Path) -> Result<tempfile::TempDir, FmuError> {
    let file = fs::File::open(path)
        .map_err(|e| FmuError::Io(format!("cannot open {}: {e}", path.display())))?;
    let mut zip = zip::ZipArchive::new(io::BufReader::new(file)).map_err(|e| {
        FmuError::Archive(format!(
            "{} is not a readable FMU (an FMU is a zip file): {e}",
            path.display()
        ))
    })?;
    let dir = tempfile::Builder::new()
        .prefix("slidemode-fmu-")
        .tempdir()
        .map_err(|e| FmuError::Io(format!("cannot create a temporary folder: {e}")))?;
    let mut total = 0u64;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| {
            FmuError::Archive(format!("{}: entry {i} is unreadable: {e}", path.display()))
        })?;
        let Some(relative) = entry.enclosed_name() else {
            return Err(FmuError::Archive(format!(
                "{}: the entry `{}` points outside the FMU",
                path.display(),
                entry.name()
            )));
        };
        let target = dir.path().join(&relative);
        if entry.is_dir() {
            fs::create_dir_all(&target).map_err(io_error)?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent).map_err(io_error)?;
        }
        let mut out = fs::File::create(&target).map_err(io_error)?;
        let budget = MAX_UNPACKED - total;
        let written =
            io::copy(&mut io::Read::take(&mut entry, budget + 1), &mut out).map_err(|e| {
                FmuError::Archive(format!(
                    "{}: the entry `{}` is truncated or corrupt: {e}",
                    path.display(),
                    relative.display()
                ))
            })?;
        total += written;
        if total > MAX_UNPACKED {
            return Err(FmuError::Archive(format!(
                "{} unpacks to more than {} MiB",
                path.display(),
                MAX_UNPACKED >> 20
            )));
        }
    }
    Ok(dir)
}

fn io_error(e: io::Error) -> FmuError {
    FmuError::Io(format!("cannot unpack the FMU: {e}"))
}
