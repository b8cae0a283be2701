//! `slidemode fmu SCENARIO --out law.fmu`: the scenario's derivative source and controller law
//! as an FMI 2.0 co-simulation FMU (crates/slidemode-fmu: its binary and its variables).
//!
//! The law is sampled at `controller.sample_time`; a continuous law at the derivative source's
//! `sample_time` or `--sample-time` (a law with a `discretization` key then steps explicit
//! Euler, a continuous derivative source is sampled at the same period; the command says so).
//! The input gain becomes a number: `constant` as given, `plant` when the plant's input matrix
//! does not depend on its output (checked at several outputs), else the export is refused.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use slidemode_fmu::model::{Description, Model};
use slidemode_fmu::model_description::{guid, model_description, MODEL_IDENTIFIER};
use slidemode_sim::ScenarioFile;

use crate::{read_input, scenario_failure, scenario_with_set, Failure};

fn refused(file: &Path, m: impl std::fmt::Display) -> Failure {
    Failure::Scenario(format!("{}: cannot export an FMU: {m}", file.display()))
}

/// The FMU's shared library: `binary`, else `libslidemode_fmu.so` beside this executable.
fn binary_path(binary: Option<&Path>) -> Result<PathBuf, Failure> {
    if let Some(b) = binary {
        return Ok(b.to_path_buf());
    }
    let exe = std::env::current_exe()
        .map_err(|e| Failure::Io(format!("cannot find this executable: {e}")))?;
    let candidate = exe.with_file_name("libslidemode_fmu.so");
    if candidate.exists() {
        Ok(candidate)
    } else {
        Err(Failure::Io(format!(
            "the FMU's binary {} is missing: build it with `cargo build -p slidemode-fmu` (the same \
             profile as this executable), or give it with --binary",
            candidate.display()
        )))
    }
}

/// The number that multiplies `ν`.
fn gain(
    file: &Path,
    controller: &toml::Table,
    scenario: &slidemode_sim::Scenario,
) -> Result<f64, Failure> {
    let Some(g) = controller.get("input_gain").and_then(|v| v.as_table()) else {
        return Ok(1.0);
    };
    match g.get("kind").and_then(|k| k.as_str()) {
        Some("constant") => {
            let values: Vec<f64> = match g.get("value").or_else(|| g.get("values")) {
                Some(toml::Value::Array(a)) => a.iter().filter_map(|v| v.as_float()).collect(),
                Some(toml::Value::Float(v)) => vec![*v],
                _ => Vec::new(),
            };
            values.first().copied().ok_or_else(|| {
                refused(
                    file,
                    "controller.input_gain: a constant gain needs its value",
                )
            })
        }
        Some("plant") => {
            let (plant, x0) = scenario
                .plant
                .build(None)
                .map_err(|e| scenario_failure(file, e))?;
            let mut y = vec![0.0; plant.outputs().len()];
            plant.output(0.0, &x0, &vec![0.0; plant.inputs().len()], &mut y);
            let at = |y: f64| {
                let mut b = [0.0];
                plant.input_matrix(&[y], &mut b).then_some(b[0])
            };
            let b0 = at(y[0]).ok_or_else(|| {
                refused(file, "controller.input_gain: the plant has no input matrix")
            })?;
            for probe in [0.0, 1.0, -2.5, 10.0, y[0] + 0.5] {
                if at(probe) != Some(b0) {
                    return Err(refused(
                        file,
                        "controller.input_gain = plant: the plant's input matrix depends on its \
                         output, which the FMU does not see; use a constant gain",
                    ));
                }
            }
            Ok(b0)
        }
        _ => Ok(1.0),
    }
}

/// Writes the FMU of `file` (with `set` overrides) to `out`.
pub fn export(
    file: &Path,
    out: &Path,
    set: &[String],
    sample_time: Option<f64>,
    binary: Option<&Path>,
) -> Result<(), Failure> {
    let text = read_input(file)?;
    let (table, _) = scenario_with_set(file, &text, set)?;
    let scenario =
        match ScenarioFile::from_table(table.clone()).map_err(|e| scenario_failure(file, e))? {
            ScenarioFile::ClosedLoop(s) => *s,
            ScenarioFile::Differentiation(_) => {
                return Err(refused(file, "a differentiation scenario has no law"));
            }
        };
    slidemode_sim::build(&scenario).map_err(|e| scenario_failure(file, e))?;
    let (plant, _) = scenario
        .plant
        .build(None)
        .map_err(|e| scenario_failure(file, e))?;
    if plant.outputs().len() != 1 || plant.inputs().len() != 1 {
        return Err(refused(
            file,
            format!(
                "the FMU holds one channel; this plant has {} outputs and {} inputs",
                plant.outputs().len(),
                plant.inputs().len()
            ),
        ));
    }
    let controller = table
        .get("controller")
        .and_then(|v| v.as_table())
        .cloned()
        .unwrap_or_default();
    let mut law = controller
        .get("law")
        .and_then(|v| v.as_table())
        .cloned()
        .unwrap_or_default();
    let mut derivative = table.get("derivative").and_then(|v| v.as_table()).cloned();
    let derivative_period = derivative
        .as_ref()
        .and_then(|d| d.get("sample_time"))
        .and_then(|v| v.as_float());
    let controller_period = controller.get("sample_time").and_then(|v| v.as_float());
    let mut notes = Vec::new();
    let period = match (controller_period, derivative_period, sample_time) {
        (Some(ts), ..) => ts,
        (None, _, Some(ts)) | (None, Some(ts), None) => {
            notes.push(format!(
                "the scenario's law is continuous: the FMU samples it every {ts} s"
            ));
            let entry = slidemode_sim::laws::LAWS
                .iter()
                .find(|l| Some(l.name) == law.get("kind").and_then(|k| k.as_str()));
            if entry.is_some_and(|e| e.keys.iter().any(|k| k.name == "discretization"))
                && !law.contains_key("discretization")
            {
                law.insert("discretization".into(), "explicit_euler".into());
                notes.push("its discretization: explicit_euler".into());
            }
            ts
        }
        (None, None, None) => {
            return Err(refused(
                file,
                "the law is continuous and no block gives a period: give --sample-time SECONDS",
            ))
        }
    };
    if let Some(d) = derivative.as_mut() {
        match d.get("kind").and_then(|k| k.as_str()) {
            Some("measured") => derivative = None,
            _ if !d.contains_key("sample_time") => {
                d.insert("sample_time".into(), toml::Value::Float(period));
                notes.push(format!(
                    "the continuous derivative source is sampled every {period} s"
                ));
            }
            _ => {}
        }
    }
    let description = Description {
        scenario: scenario.name.clone(),
        sample_time: period,
        gain: gain(file, &controller, &scenario)?,
        output_unit: plant.outputs()[0].unit.to_string(),
        input_unit: plant.inputs()[0].unit.to_string(),
        law,
        derivative,
    };
    let resource =
        toml::to_string(&description).map_err(|e| Failure::Io(format!("cannot encode: {e}")))?;
    let model = Model::new(description).map_err(|m| refused(file, m))?;
    let id = guid(&resource);
    let xml = model_description(&model, &id, scenario.simulation.duration);
    let binary = binary_path(binary)?;
    let so = std::fs::read(&binary)
        .map_err(|e| Failure::Io(format!("cannot read {}: {e}", binary.display())))?;
    write_zip(
        out,
        &[
            ("modelDescription.xml", xml.as_bytes()),
            (&format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), &so),
            ("resources/law.toml", resource.as_bytes()),
        ],
    )?;
    for n in &notes {
        eprintln!("note: {n}");
    }
    say!(
        "wrote {} (FMI 2.0 co-simulation, {} variables, sampled every {period} s)",
        out.display(),
        model.variables.len()
    );
    Ok(())
}

/// The archive, written to a temporary file and renamed into place.
fn write_zip(out: &Path, entries: &[(&str, &[u8])]) -> Result<(), Failure> {
    let io = |e: std::io::Error| Failure::Io(format!("cannot write {}: {e}", out.display()));
    let partial = out.with_extension("fmu.partial");
    {
        let f = std::fs::File::create(&partial).map_err(io)?;
        let mut zip = zip::ZipWriter::new(f);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored)
            .unix_permissions(0o644);
        for (name, bytes) in entries {
            zip.start_file(*name, options)
                .map_err(|e| Failure::Io(format!("cannot write {}: {e}", out.display())))?;
            zip.write_all(bytes).map_err(io)?;
        }
        zip.finish()
            .map_err(|e| Failure::Io(format!("cannot write {}: {e}", out.display())))?;
    }
    std::fs::rename(&partial, out).map_err(io)
}
