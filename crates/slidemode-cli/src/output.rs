//! Atomic output: every file is computed before any is written, and each is written to a
//! temporary name in the target folder and renamed into place, so a failure leaves no
//! half-written file and an invalid scenario leaves no folder at all.

use std::fs;
use std::io::Write;
use std::path::Path;

pub fn write_all(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let pid = std::process::id();
    let mut staged = Vec::with_capacity(files.len());
    for (name, bytes) in files {
        // Names may hold sub-folders (`runs/x/metrics.json`); the temporary sits beside the target.
        let target = dir.join(name);
        let parent = target.parent().unwrap_or(dir);
        fs::create_dir_all(parent)
            .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
        let file_name = target
            .file_name()
            .map_or_else(|| name.clone(), |f| f.to_string_lossy().into_owned());
        let tmp = parent.join(format!(".{file_name}.{pid}.tmp"));
        let written = fs::File::create(&tmp).and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        });
        if let Err(e) = written {
            for (t, _) in &staged {
                let _ = fs::remove_file(t);
            }
            let _ = fs::remove_file(&tmp);
            return Err(format!("cannot write {}: {e}", tmp.display()));
        }
        staged.push((tmp, target));
    }
    for (tmp, target) in &staged {
        fs::rename(tmp, target)
            .map_err(|e| format!("cannot rename into {}: {e}", target.display()))?;
    }
    Ok(())
}
