//! The example pendulum FMU through the importer alone: open, instantiate, initialize, read
//! the derivatives, step it as co-simulation, and the errors of broken FMUs.

use std::sync::{Arc, OnceLock};

use slidemode_fmu_import::{example, Fmu, FmuError, Instance, Interface};

fn pendulum() -> &'static std::path::Path {
    static BUILT: OnceLock<std::path::PathBuf> = OnceLock::new();
    BUILT.get_or_init(|| {
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("fmu-import");
        std::fs::create_dir_all(&dir).unwrap();
        example::build("pendulum", &dir).unwrap()
    })
}

fn variant(name: &str, edit: impl FnOnce(&mut Vec<(String, Vec<u8>)>)) -> std::path::PathBuf {
    let out =
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fmu-import/{name}.fmu"));
    example::variant(pendulum(), &out, edit).unwrap();
    out
}

#[test]
fn model_exchange_derivatives_are_the_pendulum_equation() {
    let fmu = Arc::new(Fmu::open(pendulum(), None).unwrap());
    assert_eq!(fmu.interface(), Interface::ModelExchange);
    let d = fmu.description();
    let names: Vec<&str> = d
        .states
        .iter()
        .map(|&i| d.variables[i].name.as_str())
        .collect();
    assert_eq!(names, ["theta", "omega"]);
    let mut inst = Instance::new(fmu.clone(), "p").unwrap();
    inst.enter_initialization(0.0).unwrap();
    inst.exit_initialization().unwrap();
    let mut x = [0.0; 2];
    inst.get_states(&mut x).unwrap();
    assert_eq!(x, [-1.0, 3.0]);
    inst.set_reals(&[4, 5], &[2.0, 0.25]).unwrap();
    inst.set_states(&[0.3, -0.7]).unwrap();
    let mut dx = [0.0; 2];
    inst.get_derivatives(&mut dx).unwrap();
    let gc = 1.1 * 9.81 * 1.0 / (2.0 * 1.1);
    let expected = 2.0 / 1.1 - gc * f64::sin(0.3) - 0.18 / 1.1 * -0.7 + 0.25;
    assert_eq!(dx[0], -0.7);
    assert!((dx[1] - expected).abs() < 1e-15, "{} vs {expected}", dx[1]);
}

#[test]
fn co_simulation_steps_and_reports_a_failed_step() {
    let fmu = Arc::new(Fmu::open(pendulum(), Some(Interface::CoSimulation)).unwrap());
    let mut inst = Instance::new(fmu, "p").unwrap();
    inst.set_reals(&[15], &[0.01]).unwrap(); // fail_after
    inst.enter_initialization(0.0).unwrap();
    inst.exit_initialization().unwrap();
    inst.do_step(0.0, 0.005).unwrap();
    let mut x = [0.0; 2];
    inst.get_reals(&[0, 1], &mut x).unwrap();
    assert!((x[0] - (-1.0 + 3.0 * 0.005)).abs() < 1e-3, "{x:?}");
    inst.do_step(0.005, 0.005).unwrap();
    let e = inst.do_step(0.01, 0.005).unwrap_err().to_string();
    assert!(
        e.contains("fmi2DoStep returned Error") && e.contains("failed on request"),
        "{e}"
    );
}

#[test]
fn broken_fmus_are_refused_with_the_reason() {
    let open = |p: &std::path::Path| Fmu::open(p, None).unwrap_err();
    // Truncated.
    let bytes = std::fs::read(pendulum()).unwrap();
    let cut = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("fmu-import/truncated.fmu");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    assert!(matches!(open(&cut), FmuError::Archive(m) if m.contains("zip")));
    // No binary at all, and one for another platform only.
    let none = variant("no-binary", |e| {
        e.retain(|(n, _)| !n.starts_with("binaries"))
    });
    assert!(matches!(open(&none), FmuError::Platform(m) if m.contains("no binaries at all")));
    let win = variant("win64-only", |e| {
        for (n, _) in e.iter_mut() {
            if n.starts_with("binaries") {
                *n = "binaries/win64/pendulum.dll".into();
            }
        }
    });
    let m = open(&win).to_string();
    assert!(
        m.contains("binaries/linux64/pendulum.so") && m.contains("binaries for win64"),
        "{m}"
    );
    // A modelDescription whose derivative names no variable.
    let bad = variant("bad-description", |e| {
        for (n, b) in e.iter_mut() {
            if n == "modelDescription.xml" {
                *b = String::from_utf8(b.clone())
                    .unwrap()
                    .replace(
                        "<Unknown index=\"4\" dependencies=\"1 2 5 6\"/>",
                        "<Unknown index=\"40\"/>",
                    )
                    .into_bytes();
            }
        }
    });
    let m = open(&bad).to_string();
    assert!(
        m.contains("Derivatives index 40 is not a variable index"),
        "{m}"
    );
    // A binary that is not a shared library.
    let junk = variant("junk-binary", |e| {
        for (n, b) in e.iter_mut() {
            if n.starts_with("binaries") {
                *b = b"not an ELF file".to_vec();
            }
        }
    });
    assert!(matches!(open(&junk), FmuError::Binary(m) if m.contains("cannot load")));
    // Not a file.
    assert!(matches!(
        open(std::path::Path::new("/nonexistent.fmu")),
        FmuError::Io(_)
    ));
}

#[test]
fn the_unpacked_folder_is_removed_with_the_last_instance() {
    let fmu = Arc::new(Fmu::open(pendulum(), None).unwrap());
    let folder = fmu.folder().to_path_buf();
    let inst = Instance::new(fmu.clone(), "p").unwrap();
    drop(fmu);
    assert!(folder.is_dir());
    drop(inst);
    assert!(!folder.exists());
}
