//! Builds the checkout's example FMUs (`examples/fmu/NAME/`: one C file and its
//! modelDescription.xml) with the system C compiler, for the tests, benches and the shipped
//! `scenarios/fmu_*.toml`: no FMU is downloaded or committed.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The example FMUs.
pub const NAMES: &[&str] = &["pendulum", "pendulum3"];

/// `target/fmu/` of this checkout, where `scenarios/fmu_*.toml` name them.
pub fn default_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu")
}

/// [`build`] into [`default_dir`], once per process; returns the path.
pub fn built(name: &str) -> Result<PathBuf, String> {
    static DONE: std::sync::Mutex<Vec<(String, PathBuf)>> = std::sync::Mutex::new(Vec::new());
    let mut done = DONE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, p)) = done.iter().find(|(n, _)| n == name) {
        return Ok(p.clone());
    }
    let dir = default_dir();
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let p = build(name, &dir)?;
    done.push((name.to_string(), p.clone()));
    Ok(p)
}

/// `examples/fmu/` of this checkout.
pub fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/fmu")
}

/// Compiles `examples/fmu/NAME/NAME.c` (with `$CC`, default `cc`, `-O2`) and packs it with its
/// modelDescription as `out_dir/NAME.fmu` (binaries in `linux64` for FMI 2.0, `x86_64-linux`
/// for 3.0); returns the path.
pub fn build(name: &str, out_dir: &Path) -> Result<PathBuf, String> {
    let source = examples_dir().join(name);
    let description = std::fs::read(source.join("modelDescription.xml"))
        .map_err(|e| format!("{}: {e}", source.display()))?;
    let platform = if String::from_utf8_lossy(&description).contains("fmiVersion=\"3.0\"") {
        "x86_64-linux"
    } else {
        "linux64"
    };
    let work = out_dir.join(format!("{name}.build.{}", std::process::id()));
    let binaries = work.join("binaries").join(platform);
    std::fs::create_dir_all(&binaries).map_err(|e| format!("{}: {e}", binaries.display()))?;
    let library = binaries.join(format!("{name}.so"));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let status = Command::new(&cc)
        .args(["-O2", "-fPIC", "-shared", "-Wall", "-o"])
        .arg(&library)
        .arg(source.join(format!("{name}.c")))
        .arg("-lm")
        .status();
    let compiled = match status {
        Ok(s) if s.success() => Ok(()),
        Ok(_) => Err(format!("`{cc}` failed on {}", source.display())),
        Err(e) => Err(format!("cannot run the C compiler `{cc}`: {e}")),
    };
    if let Err(e) = compiled {
        let _ = std::fs::remove_dir_all(&work);
        return Err(e);
    }
    let binary = std::fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))?;
    let out = out_dir.join(format!("{name}.fmu"));
    pack(
        &out,
        &[
            ("modelDescription.xml", &description),
            (&format!("binaries/{platform}/{name}.so"), &binary),
        ],
    )?;
    let _ = std::fs::remove_dir_all(&work);
    Ok(out)
}

/// Writes a zip of `entries` (path inside the FMU, bytes), deflated, to `out`.
pub fn pack(out: &Path, entries: &[(&str, &[u8])]) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", out.display());
    // Written beside and renamed, so that concurrent test processes never read half a file.
    let partial = out.with_extension(format!("fmu.{}.partial", std::process::id()));
    let file = std::fs::File::create(&partial).map_err(|e| fail(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, bytes) in entries {
        zip.start_file(*name, options).map_err(|e| fail(&e))?;
        zip.write_all(bytes).map_err(|e| fail(&e))?;
    }
    zip.finish().map_err(|e| fail(&e))?;
    std::fs::rename(&partial, out).map_err(|e| fail(&e))
}

/// The entries (path, bytes) of the FMU at `path`, for tests that make broken variants.
pub fn unpack_entries(path: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut entries = Vec::new();
    for i in 0..zip.len() {
        let mut f = zip
            .by_index(i)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut f, &mut bytes).map_err(|e| e.to_string())?;
        entries.push((f.name().to_string(), bytes));
    }
    Ok(entries)
}

/// A copy of the FMU `from` with its entries edited by `edit`, written to `out`.
pub fn variant(
    from: &Path,
    out: &Path,
    edit: impl FnOnce(&mut Vec<(String, Vec<u8>)>),
) -> Result<(), String> {
    let mut entries = unpack_entries(from)?;
    edit(&mut entries);
    let refs: Vec<(&str, &[u8])> = entries
        .iter()
        .map(|(n, b)| (n.as_str(), b.as_slice()))
        .collect();
    pack(out, &refs)
}
