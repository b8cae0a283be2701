//! `modelDescription.xml` (FMI 2.0, co-simulation) of a law's [`Model`], and the GUID that ties
//! it to the `resources/law.toml` the binary reads.

use std::collections::BTreeSet;
use std::fmt::Write;

use crate::model::{Causality, Model};

/// The model identifier: the binary is `binaries/<platform>/slidemode_law.so`.
pub const MODEL_IDENTIFIER: &str = "slidemode_law";

/// A GUID from the description's text (FNV-1a, 128 bits): the same law, the same GUID.
pub fn guid(description_text: &str) -> String {
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for b in description_text.bytes() {
        h ^= b as u128;
        h = h.wrapping_mul(0x0000000001000000000000000000013b);
    }
    let x = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..]
    )
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A number as XML writes it (shortest round trip).
fn number(v: f64) -> String {
    format!("{v:?}")
}

/// The modelDescription of `model`; `duration` \[s\] the default experiment's stop time.
pub fn model_description(model: &Model, guid: &str, duration: f64) -> String {
    let d = model.description();
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{guid}" description="{}" generationTool="slidemode {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        escape(&d.scenario),
        escape(&format!(
            "the derivative source and controller law of the slidemode scenario `{}`, sampled every {} s",
            d.scenario, d.sample_time
        )),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>"#
    );
    let units: BTreeSet<&str> = model
        .variables
        .iter()
        .map(|v| v.unit.as_str())
        .filter(|u| !u.is_empty() && *u != "-")
        .collect();
    if !units.is_empty() {
        let _ = writeln!(x, "  <UnitDefinitions>");
        for u in &units {
            let _ = writeln!(x, r#"    <Unit name="{}"/>"#, escape(u));
        }
        let _ = writeln!(x, "  </UnitDefinitions>");
    }
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0.0" stopTime="{}" stepSize="{}"/>"#,
        number(duration),
        number(d.sample_time)
    );
    let _ = writeln!(x, "  <ModelVariables>");
    let mut outputs = Vec::new();
    for (vr, v) in model.variables.iter().enumerate() {
        let unit = if v.unit.is_empty() || v.unit == "-" {
            String::new()
        } else {
            format!(r#" unit="{}""#, escape(&v.unit))
        };
        let (causality, variability, initial, real) = match v.causality {
            Causality::Input => (
                "input",
                "continuous",
                "",
                format!(r#"<Real start="{}"{unit}/>"#, number(v.start)),
            ),
            Causality::Output => {
                outputs.push(vr + 1);
                (
                    "output",
                    "discrete",
                    r#" initial="calculated""#,
                    format!("<Real{unit}/>"),
                )
            }
            Causality::Parameter => (
                "parameter",
                "fixed",
                r#" initial="exact""#,
                format!(r#"<Real start="{}"{unit}/>"#, number(v.start)),
            ),
        };
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{vr}" description="{}" causality="{causality}" variability="{variability}"{initial}>"#,
            escape(&v.name),
            escape(&v.description)
        );
        let _ = writeln!(x, "      {real}");
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let _ = writeln!(x, "    <Outputs>");
    for i in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}"/>"#);
    }
    let _ = writeln!(x, "    </Outputs>");
    let _ = writeln!(x, "    <InitialUnknowns>");
    for i in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}"/>"#);
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}
