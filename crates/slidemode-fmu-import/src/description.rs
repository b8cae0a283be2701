//! The parts of an FMU's `modelDescription.xml` an importer needs, for FMI 2.0 and 3.0.
//!
//! FMI 2.0 (§2.2): `<ScalarVariable name valueReference causality variability>` holding one
//! `<Real start unit declaredType derivative>` (or Integer, Boolean, String, Enumeration);
//! `<ModelStructure><Derivatives><Unknown index>` lists the state derivatives, 1-based indices
//! into `ModelVariables`, in the order of the continuous-state vector; a derivative's
//! `derivative` attribute is the 1-based index of its state. FMI 3.0 (§2.4): one element per
//! type (`<Float64 name valueReference ... derivative>`), `<ContinuousStateDerivative
//! valueReference>` and `<EventIndicator valueReference>` in `ModelStructure`; `derivative`
//! is the state's value reference. Units: the variable's `unit`, else its `declaredType`'s.

use std::collections::{BTreeMap, HashMap};

use crate::FmuError;

/// FMI 2.0 or 3.0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// Model exchange (the importer integrates the states) or co-simulation (the FMU steps itself).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interface {
    /// The importer's integrator advances the continuous states.
    ModelExchange,
    /// The FMU advances itself over each communication step.
    CoSimulation,
}

impl Interface {
    /// The modelDescription element's name.
    pub fn element(self) -> &'static str {
        match self {
            Interface::ModelExchange => "ModelExchange",
            Interface::CoSimulation => "CoSimulation",
        }
    }
}

/// What an `<ModelExchange>` or `<CoSimulation>` element declares.
#[derive(Debug, Clone, PartialEq)]
pub struct Offer {
    /// The binary's file name without extension, and the function prefix.
    pub model_identifier: String,
    /// Only one instance at a time in a process.
    pub only_once_per_process: bool,
    /// The FMU needs its tool installed here (pythonfmu's FMUs need Python; its binary starts
    /// it): named in the message when instantiation fails.
    pub needs_execution_tool: bool,
}

/// One variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name, e.g. `theta` or `der(theta)`.
    pub name: String,
    /// Its value reference.
    pub value_reference: u32,
    /// `parameter`, `input`, `output`, `local`, `independent`, `calculatedParameter`,
    /// `structuralParameter` (3.0).
    pub causality: String,
    /// `constant`, `fixed`, `tunable`, `discrete`, `continuous`.
    pub variability: String,
    /// `Real` (2.0) or `Float64` (3.0): the importer reads and writes it as a double. (FMI
    /// 3.0's `Float32` is not: its getters differ.)
    pub real: bool,
    /// The type's element name as written (`Real`, `Integer`, `Float64`, ...).
    pub type_name: String,
    /// Its unit (`-` when none is given).
    pub unit: String,
    /// Its start value, where given and real.
    pub start: Option<f64>,
    /// Its description, where given.
    pub description: String,
}

/// The parsed modelDescription.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// The standard's version.
    pub version: Version,
    /// `modelName`.
    pub model_name: String,
    /// `guid` (2.0) or `instantiationToken` (3.0).
    pub token: String,
    /// The model-exchange interface, where offered.
    pub model_exchange: Option<Offer>,
    /// The co-simulation interface, where offered.
    pub co_simulation: Option<Offer>,
    /// Every variable, in document order.
    pub variables: Vec<Variable>,
    /// The continuous states, indices into `variables`, in state-vector order.
    pub states: Vec<usize>,
    /// Their derivatives, indices into `variables`, in the same order.
    pub derivatives: Vec<usize>,
    /// The number of event indicators.
    pub event_indicators: usize,
    /// `DefaultExperiment/@stepSize`, where given.
    pub default_step: Option<f64>,
}

/// A bound on FMI 2.0's `numberOfEventIndicators` (the importer allocates that many values).
const MAX_EVENT_INDICATORS: usize = 1_000_000;

fn malformed(what: impl Into<String>) -> FmuError {
    FmuError::Description(what.into())
}

fn attribute<'a>(node: roxmltree::Node<'a, '_>, name: &str) -> Option<&'a str> {
    node.attribute(name)
}

fn required<'a>(
    node: roxmltree::Node<'a, '_>,
    name: &str,
    what: &str,
) -> Result<&'a str, FmuError> {
    attribute(node, name).ok_or_else(|| {
        malformed(format!(
            "{what} has no `{name}` attribute (line {})",
            line_of(node)
        ))
    })
}

fn line_of(node: roxmltree::Node) -> u32 {
    node.document().text_pos_at(node.range().start).row
}

fn boolean(node: roxmltree::Node, name: &str) -> Result<bool, FmuError> {
    match attribute(node, name) {
        None | Some("false") => Ok(false),
        Some("true") => Ok(true),
        Some(other) => Err(malformed(format!(
            "`{name}` must be true or false, got `{other}` (line {})",
            line_of(node)
        ))),
    }
}

fn number<T: std::str::FromStr>(
    node: roxmltree::Node,
    name: &str,
    text: &str,
) -> Result<T, FmuError> {
    text.trim().parse().map_err(|_| {
        malformed(format!(
            "`{name}` must be a number, got `{text}` (line {})",
            line_of(node)
        ))
    })
}

impl ModelDescription {
    /// Parses and checks the text of a `modelDescription.xml`.
    pub fn parse(text: &str) -> Result<ModelDescription, FmuError> {
        let doc = roxmltree::Document::parse(text)
            .map_err(|e| malformed(format!("not well-formed XML: {e}")))?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(malformed(format!(
                "the root element is <{}>, expected <fmiModelDescription>",
                root.tag_name().name()
            )));
        }
        let version_text = required(root, "fmiVersion", "<fmiModelDescription>")?;
        let version = if version_text == "2.0" {
            Version::Fmi2
        } else if version_text.starts_with("3.") {
            Version::Fmi3
        } else {
            return Err(FmuError::Unsupported(format!(
                "fmiVersion `{version_text}`: this importer reads FMI 2.0 and 3.0"
            )));
        };
        let token_key = match version {
            Version::Fmi2 => "guid",
            Version::Fmi3 => "instantiationToken",
        };
        let token = required(root, token_key, "<fmiModelDescription>")?.to_string();
        let model_name = attribute(root, "modelName").unwrap_or("").to_string();
        let offer = |element: &str| -> Result<Option<Offer>, FmuError> {
            match root.children().find(|n| n.has_tag_name(element)) {
                None => Ok(None),
                Some(n) => Ok(Some(Offer {
                    model_identifier: identifier(required(
                        n,
                        "modelIdentifier",
                        &format!("<{element}>"),
                    )?)?,
                    only_once_per_process: boolean(n, "canBeInstantiatedOnlyOncePerProcess")?,
                    needs_execution_tool: boolean(n, "needsExecutionTool")?,
                })),
            }
        };
        let model_exchange = offer("ModelExchange")?;
        let co_simulation = offer("CoSimulation")?;
        if model_exchange.is_none() && co_simulation.is_none() {
            return Err(malformed(
                "neither <ModelExchange> nor <CoSimulation> is declared",
            ));
        }
        let units = declared_type_units(root);
        let variables = variables(root, version, &units)?;
        let by_reference: HashMap<u32, usize> = variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.real)
            .map(|(i, v)| (v.value_reference, i))
            .collect();
        let structure = root.children().find(|n| n.has_tag_name("ModelStructure"));
        let (states, derivatives, event_indicators) = match version {
            Version::Fmi2 => fmi2_structure(root, structure, &variables)?,
            Version::Fmi3 => fmi3_structure(root, structure, &variables, &by_reference)?,
        };
        let default_step = match root
            .children()
            .find(|n| n.has_tag_name("DefaultExperiment"))
            .and_then(|n| n.attribute("stepSize").map(|s| (n, s)))
        {
            None => None,
            Some((n, s)) => Some(number::<f64>(n, "stepSize", s)?),
        };
        let mut seen = BTreeMap::new();
        for v in &variables {
            if seen.insert(v.name.as_str(), ()).is_some() {
                return Err(malformed(format!(
                    "the variable `{}` is declared twice",
                    v.name
                )));
            }
        }
        Ok(ModelDescription {
            version,
            model_name,
            token,
            model_exchange,
            co_simulation,
            variables,
            states,
            derivatives,
            event_indicators,
            default_step,
        })
    }

    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The interface `which`, where offered.
    pub fn offer(&self, which: Interface) -> Option<&Offer> {
        match which {
            Interface::ModelExchange => self.model_exchange.as_ref(),
            Interface::CoSimulation => self.co_simulation.as_ref(),
        }
    }
}

/// A `modelIdentifier`: a C identifier (it names the binary's file and prefixes functions).
fn identifier(text: &str) -> Result<String, FmuError> {
    let mut chars = text.chars();
    let valid = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if valid {
        Ok(text.to_string())
    } else {
        Err(malformed(format!(
            "modelIdentifier `{text}` is not a C identifier (letters, digits, `_`)"
        )))
    }
}

/// `TypeDefinitions/SimpleType name → unit` (2.0) and `Float64Type name → unit` (3.0).
fn declared_type_units(root: roxmltree::Node) -> HashMap<String, String> {
    let mut units = HashMap::new();
    let Some(types) = root.children().find(|n| n.has_tag_name("TypeDefinitions")) else {
        return units;
    };
    for t in types.children().filter(|n| n.is_element()) {
        let Some(name) = t.attribute("name") else {
            continue;
        };
        // 2.0: <SimpleType name><Real unit/></SimpleType>; 3.0: <Float64Type name unit/>.
        let unit = t.attribute("unit").or_else(|| {
            t.children()
                .find(|c| c.is_element())
                .and_then(|c| c.attribute("unit"))
        });
        if let Some(unit) = unit {
            units.insert(name.to_string(), unit.to_string());
        }
    }
    units
}

fn variables(
    root: roxmltree::Node,
    version: Version,
    units: &HashMap<String, String>,
) -> Result<Vec<Variable>, FmuError> {
    let list = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .ok_or_else(|| malformed("<ModelVariables> is missing"))?;
    let mut out = Vec::new();
    for v in list.children().filter(|n| n.is_element()) {
        // 2.0: the type is the ScalarVariable's child; 3.0: the element itself.
        let typed = match version {
            Version::Fmi2 => {
                if !v.has_tag_name("ScalarVariable") {
                    continue;
                }
                v.children().find(|c| c.is_element()).ok_or_else(|| {
                    malformed(format!(
                        "the ScalarVariable on line {} has no type element",
                        line_of(v)
                    ))
                })?
            }
            Version::Fmi3 => v,
        };
        let name = required(v, "name", "a variable")?.to_string();
        // FMI 3.0 arrays (`<Dimension>` children) are not scalars: not connectable.
        let array = typed.children().any(|c| c.has_tag_name("Dimension"));
        let type_name = if array {
            format!("{} array", typed.tag_name().name())
        } else {
            typed.tag_name().name().to_string()
        };
        let real = !array && matches!(type_name.as_str(), "Real" | "Float64");
        let value_reference = number(v, "valueReference", required(v, "valueReference", &name)?)?;
        let unit = typed
            .attribute("unit")
            .map(str::to_string)
            .or_else(|| {
                typed
                    .attribute("declaredType")
                    .and_then(|t| units.get(t).cloned())
            })
            .unwrap_or_else(|| "-".to_string());
        let start = match (real, typed.attribute("start")) {
            (true, Some(s)) => Some(number(typed, "start", s)?),
            _ => None,
        };
        out.push(Variable {
            name,
            value_reference,
            causality: v.attribute("causality").unwrap_or("local").to_string(),
            variability: v
                .attribute("variability")
                .unwrap_or(if real { "continuous" } else { "discrete" })
                .to_string(),
            real,
            type_name,
            unit,
            start,
            description: v.attribute("description").unwrap_or("").to_string(),
        });
    }
    Ok(out)
}

/// FMI 2.0: `Derivatives/Unknown/@index` (1-based into ModelVariables), each derivative's
/// `Real/@derivative` the 1-based index of its state; `numberOfEventIndicators` on the root.
fn fmi2_structure(
    root: roxmltree::Node,
    structure: Option<roxmltree::Node>,
    variables: &[Variable],
) -> Result<(Vec<usize>, Vec<usize>, usize), FmuError> {
    let scalars: Vec<roxmltree::Node> = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .map(|l| {
            l.children()
                .filter(|n| n.has_tag_name("ScalarVariable"))
                .collect()
        })
        .unwrap_or_default();
    let mut states = Vec::new();
    let mut derivatives = Vec::new();
    let unknowns = structure
        .and_then(|s| s.children().find(|n| n.has_tag_name("Derivatives")))
        .map(|d| {
            d.children()
                .filter(|n| n.has_tag_name("Unknown"))
                .collect::<Vec<_>>()
        })
        .unwrap_or_default();
    let index = |n: roxmltree::Node, text: &str, what: &str| -> Result<usize, FmuError> {
        let i: usize = number(n, what, text)?;
        if i == 0 || i > variables.len() {
            return Err(malformed(format!(
                "{what} {i} is not a variable index (1..{}; line {})",
                variables.len(),
                line_of(n)
            )));
        }
        Ok(i - 1)
    };
    for u in unknowns {
        let d = index(
            u,
            required(u, "index", "a Derivatives/Unknown")?,
            "Derivatives index",
        )?;
        let typed = scalars[d]
            .children()
            .find(|c| c.is_element())
            .expect("checked in variables");
        let s = index(
            typed,
            required(
                typed,
                "derivative",
                &format!("the derivative `{}`", variables[d].name),
            )?,
            "derivative",
        )?;
        if !variables[d].real || !variables[s].real {
            return Err(malformed(format!(
                "the state `{}` and its derivative must be Real",
                variables[s].name
            )));
        }
        states.push(s);
        derivatives.push(d);
    }
    let indicators = match root.attribute("numberOfEventIndicators") {
        None => 0,
        Some(t) => number(root, "numberOfEventIndicators", t)?,
    };
    if indicators > MAX_EVENT_INDICATORS {
        return Err(malformed(format!(
            "numberOfEventIndicators = {indicators} is more than {MAX_EVENT_INDICATORS}"
        )));
    }
    Ok((states, derivatives, indicators))
}

/// FMI 3.0: `ContinuousStateDerivative/@valueReference`, each derivative's `derivative` the
/// value reference of its state; one `EventIndicator` element per indicator.
fn fmi3_structure(
    root: roxmltree::Node,
    structure: Option<roxmltree::Node>,
    variables: &[Variable],
    by_reference: &HashMap<u32, usize>,
) -> Result<(Vec<usize>, Vec<usize>, usize), FmuError> {
    let elements: Vec<roxmltree::Node> = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .map(|l| l.children().filter(|n| n.is_element()).collect())
        .unwrap_or_default();
    let mut states = Vec::new();
    let mut derivatives = Vec::new();
    let mut indicators = 0;
    let lookup = |n: roxmltree::Node, text: &str, what: &str| -> Result<usize, FmuError> {
        let vr: u32 = number(n, what, text)?;
        by_reference.get(&vr).copied().ok_or_else(|| {
            FmuError::Unsupported(format!(
                "{what} {vr} (line {}) is not the value reference of a scalar Float64 variable \
                 (array states and event indicators are not supported)",
                line_of(n)
            ))
        })
    };
    for n in structure.into_iter().flat_map(|s| s.children()) {
        if n.has_tag_name("ContinuousStateDerivative") {
            let d = lookup(
                n,
                required(n, "valueReference", "a ContinuousStateDerivative")?,
                "valueReference",
            )?;
            let node = elements
                .iter()
                .find(|e| e.attribute("name") == Some(variables[d].name.as_str()))
                .expect("every variable has its element");
            let s = lookup(
                *node,
                required(
                    *node,
                    "derivative",
                    &format!("the derivative `{}`", variables[d].name),
                )?,
                "derivative",
            )?;
            states.push(s);
            derivatives.push(d);
        } else if n.has_tag_name("EventIndicator") {
            lookup(
                n,
                required(n, "valueReference", "an EventIndicator")?,
                "valueReference",
            )?;
            indicators += 1;
        }
    }
    Ok((states, derivatives, indicators))
}

#[cfg(test)]
mod tests {
    use super::*;

    const FMI2: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="p" guid="{g}" numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="p"/>
  <TypeDefinitions><SimpleType name="Angle"><Real unit="rad"/></SimpleType></TypeDefinitions>
  <DefaultExperiment stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="theta" valueReference="0" causality="output"><Real declaredType="Angle" start="0.5"/></ScalarVariable>
    <ScalarVariable name="der(theta)" valueReference="1"><Real derivative="1"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="parameter" variability="fixed"><Integer start="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Derivatives><Unknown index="2"/></Derivatives></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn fmi2_states_units_and_offers() {
        let d = ModelDescription::parse(FMI2).unwrap();
        assert_eq!(d.version, Version::Fmi2);
        assert_eq!(
            (d.states.clone(), d.derivatives.clone()),
            (vec![0], vec![1])
        );
        assert_eq!(d.variables[0].unit, "rad");
        assert_eq!(d.variables[0].start, Some(0.5));
        assert!(!d.variables[2].real);
        assert_eq!(d.event_indicators, 1);
        assert_eq!(d.default_step, Some(0.001));
        assert!(d.co_simulation.is_none() && d.model_exchange.is_some());
    }

    #[test]
    fn fmi3_states_by_value_reference() {
        let text = r#"<fmiModelDescription fmiVersion="3.0" modelName="b" instantiationToken="{t}">
  <ModelExchange modelIdentifier="b"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="h" valueReference="1" causality="output" start="1" unit="m"/>
    <Float64 name="der(h)" valueReference="2" derivative="1"/>
  </ModelVariables>
  <ModelStructure><Output valueReference="1"/><ContinuousStateDerivative valueReference="2"/><EventIndicator valueReference="1"/></ModelStructure>
</fmiModelDescription>"#;
        let d = ModelDescription::parse(text).unwrap();
        assert_eq!(
            (d.states.clone(), d.derivatives.clone()),
            (vec![1], vec![2])
        );
        assert_eq!((d.event_indicators, d.variables[1].unit.as_str()), (1, "m"));
    }

    #[test]
    fn malformed_descriptions_say_what_is_wrong() {
        let bad = |text: &str| ModelDescription::parse(text).unwrap_err().to_string();
        assert!(bad("<a").contains("not well-formed"));
        assert!(bad("<x/>").contains("<fmiModelDescription>"));
        assert!(bad(r#"<fmiModelDescription fmiVersion="1.0" guid="g"/>"#).contains("1.0"));
        assert!(bad(&FMI2.replace("derivative=\"1\"", "derivative=\"9\""))
            .contains("not a variable index"));
        assert!(bad(&FMI2.replace("name=\"n\"", "name=\"theta\"")).contains("declared twice"));
        assert!(
            bad(&FMI2.replace("<ModelExchange modelIdentifier=\"p\"/>", "")).contains("neither")
        );
    }
}
