//! The FMUs open in this process, shared by the runs that use the same file: a run holds its
//! FMU (`Arc`), this map only a `Weak`, so an FMU is unpacked once while any run (or a batch,
//! [`crate::kinds::plants::PlantKind::shared`]) holds it, and its folder is removed with the last.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Weak};
use std::time::SystemTime;

use slidemode_fmu_import::{Fmu, FmuError, Interface};

/// The file (canonical path, size, modification time) and the interface asked for: a file
/// rewritten between runs is opened again.
type Key = (PathBuf, u64, Option<SystemTime>, Option<Interface>);

static OPEN: Mutex<Option<HashMap<Key, Weak<Fmu>>>> = Mutex::new(None);

/// The FMU at `path`, opened for `interface` (`None`: the FMU's preference).
pub(crate) fn open(path: &Path, interface: Option<Interface>) -> Result<Arc<Fmu>, FmuError> {
    let meta = std::fs::metadata(path)
        .map_err(|e| FmuError::Io(format!("cannot read the FMU {}: {e}", path.display())))?;
    if !meta.is_file() {
        return Err(FmuError::Io(format!("{} is not a file", path.display())));
    }
    let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    let key = (canonical, meta.len(), meta.modified().ok(), interface);
    // Held while opening, so that two threads asking at once unpack it once.
    let mut open = OPEN.lock().unwrap_or_else(|e| e.into_inner());
    let map = open.get_or_insert_with(HashMap::new);
    if let Some(fmu) = map.get(&key).and_then(Weak::upgrade) {
        return Ok(fmu);
    }
    map.retain(|_, w| w.strong_count() > 0);
    let fmu = Arc::new(Fmu::open(path, interface)?);
    map.insert(key, Arc::downgrade(&fmu));
    Ok(fmu)
}
