//! FMI 2.0 `modelDescription.xml`: serde mirror of the schema and conversion to and from
//! [`ModelDescription`].

use crate::number::{format_f64, parse_bool, parse_f64};
use crate::xmlcommon::*;
use crate::*;
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize, Default)]
#[serde(rename = "fmiModelDescription")]
struct Root {
    #[serde(rename = "@fmiVersion")]
    fmi_version: String,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    description: Option<String>,
    #[serde(rename = "@author", default, skip_serializing_if = "Option::is_none")]
    author: Option<String>,
    #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
    version: Option<String>,
    #[serde(
        rename = "@copyright",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    copyright: Option<String>,
    #[serde(rename = "@license", default, skip_serializing_if = "Option::is_none")]
    license: Option<String>,
    #[serde(
        rename = "@generationTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    generation_tool: Option<String>,
    #[serde(
        rename = "@variableNamingConvention",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    variable_naming_convention: Option<String>,
    #[serde(
        rename = "@numberOfEventIndicators",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    number_of_event_indicators: Option<String>,
    #[serde(
        rename = "ModelExchange",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    model_exchange: Option<ModelExchange>,
    #[serde(
        rename = "CoSimulation",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    co_simulation: Option<CoSim>,
    #[serde(
        rename = "UnitDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    unit_definitions: Option<UnitDefinitions>,
    #[serde(
        rename = "TypeDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    type_definitions: Option<TypeDefinitions>,
    #[serde(
        rename = "LogCategories",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    log_categories: Option<LogCategories>,
    #[serde(
        rename = "DefaultExperiment",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    default_experiment: Option<XDefaultExperiment>,
    #[serde(rename = "ModelVariables", default)]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure", default)]
    model_structure: XModelStructure,
}

#[derive(Serialize, Deserialize, Default)]
struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: String,
}

#[derive(Serialize, Deserialize, Default)]
struct CoSim {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: String,
    #[serde(
        rename = "@needsExecutionTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    needs_execution_tool: Option<String>,
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_handle_variable_communication_step_size: Option<String>,
    #[serde(
        rename = "@canInterpolateInputs",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_interpolate_inputs: Option<String>,
    #[serde(
        rename = "@maxOutputDerivativeOrder",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    max_output_derivative_order: Option<String>,
    #[serde(
        rename = "@canRunAsynchronuously",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_run_asynchronuously: Option<String>,
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_be_instantiated_only_once_per_process: Option<String>,
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_not_use_memory_management_functions: Option<String>,
    #[serde(
        rename = "@canGetAndSetFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_get_and_set_fmu_state: Option<String>,
    #[serde(
        rename = "@canSerializeFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_serialize_fmu_state: Option<String>,
    #[serde(
        rename = "@providesDirectionalDerivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    provides_directional_derivative: Option<String>,
}

#[derive(Serialize, Deserialize, Default)]
struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    simple_types: Vec<SimpleType>,
}

#[derive(Serialize, Deserialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "$value")]
    kind: SimpleTypeKind,
}

#[derive(Serialize, Deserialize)]
enum SimpleTypeKind {
    Real(TypeAttrs),
    Integer(TypeAttrs),
    Boolean(TypeAttrs),
    String(TypeAttrs),
    Enumeration(TypeAttrs),
}

#[derive(Serialize, Deserialize, Default)]
struct TypeAttrs {
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    quantity: Option<String>,
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    max: Option<String>,
}

#[derive(Serialize, Deserialize, Default)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    vars: Vec<XScalarVariable>,
}

#[derive(Serialize, Deserialize)]
struct XScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: String,
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    description: Option<String>,
    #[serde(
        rename = "@causality",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    causality: Option<String>,
    #[serde(
        rename = "@variability",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    variability: Option<String>,
    #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
    initial: Option<String>,
    #[serde(rename = "$value")]
    kind: Vec<XTypeElem>,
}

#[derive(Serialize, Deserialize)]
enum XTypeElem {
    Real(XValue),
    Integer(XValue),
    Boolean(XValue),
    String(XValue),
    Enumeration(XValue),
    #[serde(other)]
    Other,
}

#[derive(Serialize, Deserialize, Default)]
struct XValue {
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    declared_type: Option<String>,
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
    #[serde(
        rename = "@displayUnit",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    display_unit: Option<String>,
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@nominal", default, skip_serializing_if = "Option::is_none")]
    nominal: Option<String>,
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    start: Option<String>,
}

#[derive(Serialize, Deserialize, Default)]
struct XModelStructure {
    #[serde(rename = "Outputs", default, skip_serializing_if = "Option::is_none")]
    outputs: Option<UnknownList>,
    #[serde(
        rename = "Derivatives",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    derivatives: Option<UnknownList>,
    #[serde(
        rename = "InitialUnknowns",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    initial_unknowns: Option<UnknownList>,
}

#[derive(Serialize, Deserialize, Default)]
struct UnknownList {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<XUnknown>,
}

#[derive(Serialize, Deserialize)]
struct XUnknown {
    #[serde(rename = "@index")]
    index: String,
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    dependencies: Option<String>,
    #[serde(
        rename = "@dependenciesKind",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    dependencies_kind: Option<String>,
}

/// Writes FMI 2.0 XML.
pub fn write(md: &ModelDescription) -> Result<String, Error> {
    let vars = md
        .variables
        .iter()
        .map(variable_out)
        .collect::<Result<Vec<_>, _>>()?;
    let ms = &md.model_structure;
    let model_structure = XModelStructure {
        outputs: unknowns_out(md, &ms.outputs, "Outputs")?,
        derivatives: unknowns_out(md, &ms.continuous_state_derivatives, "Derivatives")?,
        initial_unknowns: unknowns_out(md, &ms.initial_unknowns, "InitialUnknowns")?,
    };
    let root = Root {
        fmi_version: "2.0".into(),
        model_name: md.model_name.clone(),
        guid: md.token.clone(),
        description: md.description.clone(),
        author: md.author.clone(),
        version: md.version.clone(),
        copyright: md.copyright.clone(),
        license: md.license.clone(),
        generation_tool: md.generation_tool.clone(),
        variable_naming_convention: md.variable_naming_convention.clone(),
        number_of_event_indicators: Some("0".into()),
        model_exchange: None,
        co_simulation: md.co_simulation.as_ref().map(co_simulation_out),
        unit_definitions: units_out(&md.unit_definitions),
        type_definitions: type_definitions_out(&md.type_definitions),
        log_categories: log_categories_out(&md.log_categories),
        default_experiment: md.default_experiment.as_ref().map(default_experiment_out),
        model_variables: ModelVariables { vars },
        model_structure,
    };
    serialize_root(&root)
}

/// One `<ScalarVariable>` with its type element; FMI 3.0-only types are errors.
fn variable_out(v: &ScalarVariable) -> Result<XScalarVariable, Error> {
    if v.var_type == VarType::Float64 && v.name == "time" && v.causality != Causality::Independent {
        return Err(Error::new("ModelVariables", "'time' must be independent"));
    }
    let value = XValue {
        declared_type: v.declared_type.clone(),
        unit: v.unit.clone(),
        display_unit: v.display_unit.clone(),
        min: v.min.map(|x| num_for(v.var_type, x)),
        max: v.max.map(|x| num_for(v.var_type, x)),
        nominal: v.nominal.map(format_f64),
        start: v.start.as_ref().map(start_to_str),
    };
    let elem = match v.var_type {
        t if t.is_real() => XTypeElem::Real(value),
        VarType::Boolean => XTypeElem::Boolean(value),
        VarType::String => XTypeElem::String(value),
        VarType::Enumeration => XTypeElem::Enumeration(value),
        VarType::Int32 | VarType::Int16 | VarType::Int8 | VarType::UInt16 | VarType::UInt8 => {
            XTypeElem::Integer(value)
        }
        other => {
            return Err(Error::new(
                format!("ModelVariables/ScalarVariable[name=\"{}\"]", v.name),
                format!("type {other:?} does not exist in FMI 2.0"),
            ))
        }
    };
    Ok(XScalarVariable {
        name: v.name.clone(),
        value_reference: v.value_reference.to_string(),
        description: v.description.clone(),
        causality: Some(causality_to_str(v.causality, FmiVersion::Fmi2)?.to_string()),
        variability: Some(variability_to_str(v.variability).to_string()),
        initial: v.initial.map(|i| initial_to_str(i).to_string()),
        kind: vec![elem],
    })
}

/// The 1-based index in `<ModelVariables>` of the variable with value reference `vr`.
fn index_of(md: &ModelDescription, vr: u32, what: &str) -> Result<usize, Error> {
    md.variables
        .iter()
        .position(|v| v.value_reference == vr)
        .map(|i| i + 1)
        .ok_or_else(|| {
            Error::new(
                format!("ModelStructure/{what}"),
                format!("value reference {vr} names no variable"),
            )
        })
}

/// One list of the model structure (`what`: `Outputs`, ...), by variable index; absent if empty.
fn unknowns_out(
    md: &ModelDescription,
    list: &[Unknown],
    what: &str,
) -> Result<Option<UnknownList>, Error> {
    if list.is_empty() {
        return Ok(None);
    }
    let mut out = Vec::new();
    for u in list {
        let deps = match &u.dependencies {
            None => None,
            Some(d) => Some(
                d.iter()
                    .map(|vr| index_of(md, *vr, what).map(|i| i.to_string()))
                    .collect::<Result<Vec<_>, _>>()?
                    .join(" "),
            ),
        };
        out.push(XUnknown {
            index: index_of(md, u.value_reference, what)?.to_string(),
            dependencies: deps,
            dependencies_kind: u.dependencies_kind.as_ref().map(|k| kinds_to_str(k)),
        });
    }
    Ok(Some(UnknownList { unknowns: out }))
}

/// The `<CoSimulation>` element; every capability flag is written, also when false.
fn co_simulation_out(c: &CoSimulation) -> CoSim {
    CoSim {
        model_identifier: c.model_identifier.clone(),
        needs_execution_tool: Some(b2s(c.needs_execution_tool)),
        can_handle_variable_communication_step_size: Some(b2s(
            c.can_handle_variable_communication_step_size
        )),
        can_interpolate_inputs: Some(b2s(c.can_interpolate_inputs)),
        max_output_derivative_order: Some(c.max_output_derivative_order.to_string()),
        can_run_asynchronuously: Some(b2s(c.can_run_asynchronuously)),
        can_be_instantiated_only_once_per_process: Some(b2s(
            c.can_be_instantiated_only_once_per_process
        )),
        can_not_use_memory_management_functions: Some(b2s(
            c.can_not_use_memory_management_functions
        )),
        can_get_and_set_fmu_state: Some(b2s(c.can_get_and_set_fmu_state)),
        can_serialize_fmu_state: Some(b2s(c.can_serialize_fmu_state)),
        provides_directional_derivative: Some(b2s(c.provides_directional_derivative)),
    }
}

/// `<TypeDefinitions>`, absent when there are none; FMI 2.0 has one integer type.
fn type_definitions_out(types: &[TypeDefinition]) -> Option<TypeDefinitions> {
    if types.is_empty() {
        return None;
    }
    Some(TypeDefinitions {
        simple_types: types
            .iter()
            .map(|t| {
                let a = TypeAttrs {
                    quantity: t.quantity.clone(),
                    unit: t.unit.clone(),
                    min: t.min.map(format_f64),
                    max: t.max.map(format_f64),
                };
                SimpleType {
                    name: t.name.clone(),
                    kind: match t.var_type {
                        x if x.is_real() => SimpleTypeKind::Real(a),
                        VarType::Boolean => SimpleTypeKind::Boolean(a),
                        VarType::String => SimpleTypeKind::String(a),
                        VarType::Enumeration => SimpleTypeKind::Enumeration(a),
                        _ => SimpleTypeKind::Integer(a),
                    },
                }
            })
            .collect(),
    })
}

/// Reads FMI 2.0 XML.
pub fn read(xml: &str) -> Result<ModelDescription, Error> {
    let root: Root = quick_xml::de::from_str(xml).map_err(|e| {
        Error::new(
            "fmiModelDescription",
            format!("invalid FMI 2.0 model description: {e}"),
        )
    })?;
    let variables = root
        .model_variables
        .vars
        .iter()
        .enumerate()
        .map(|(i, x)| variable_in(i, x))
        .collect::<Result<Vec<_>, _>>()?;
    let xs = &root.model_structure;
    let model_structure = ModelStructure {
        outputs: unknowns_in(&variables, xs.outputs.as_ref(), "Outputs")?,
        continuous_state_derivatives: unknowns_in(
            &variables,
            xs.derivatives.as_ref(),
            "Derivatives",
        )?,
        initial_unknowns: unknowns_in(&variables, xs.initial_unknowns.as_ref(), "InitialUnknowns")?,
    };
    Ok(ModelDescription {
        fmi_version: root.fmi_version,
        model_name: root.model_name,
        token: root.guid,
        description: root.description,
        author: root.author,
        version: root.version,
        copyright: root.copyright,
        license: root.license,
        generation_tool: root.generation_tool,
        variable_naming_convention: root.variable_naming_convention,
        co_simulation: root.co_simulation.as_ref().map(co_simulation_in),
        model_exchange_identifier: root.model_exchange.map(|m| m.model_identifier),
        unit_definitions: units_in(root.unit_definitions.as_ref())?,
        type_definitions: type_definitions_in(root.type_definitions.as_ref()),
        log_categories: log_categories_in(root.log_categories.as_ref()),
        default_experiment: root.default_experiment.as_ref().map(default_experiment_in),
        variables,
        model_structure,
    })
}

/// The `i`-th (0-based) `<ScalarVariable>`.
fn variable_in(i: usize, x: &XScalarVariable) -> Result<ScalarVariable, Error> {
    let here = format!(
        "ModelVariables/ScalarVariable[{}][name=\"{}\"]",
        i + 1,
        x.name
    );
    let vr: u32 = x
        .value_reference
        .trim()
        .parse()
        .map_err(|_| Error::new(format!("{here}@valueReference"), "not an unsigned integer"))?;
    let (var_type, val) = match x.kind.iter().find(|k| !matches!(k, XTypeElem::Other)) {
        Some(XTypeElem::Real(v)) => (VarType::Float64, v),
        Some(XTypeElem::Integer(v)) => (VarType::Int32, v),
        Some(XTypeElem::Boolean(v)) => (VarType::Boolean, v),
        Some(XTypeElem::String(v)) => (VarType::String, v),
        Some(XTypeElem::Enumeration(v)) => (VarType::Enumeration, v),
        _ => {
            return Err(Error::new(
                here,
                "no type element (Real, Integer, Boolean, String, Enumeration)",
            ))
        }
    };
    let mut v = ScalarVariable::new(&x.name, vr, var_type);
    v.description = x.description.clone();
    parse_kind_attrs(
        &mut v,
        &here,
        x.causality.as_ref(),
        x.variability.as_ref(),
        x.initial.as_ref(),
    )?;
    v.declared_type = val.declared_type.clone();
    v.unit = val.unit.clone();
    v.display_unit = val.display_unit.clone();
    v.min = opt_num(&val.min, &format!("{here}@min"))?;
    v.max = opt_num(&val.max, &format!("{here}@max"))?;
    v.nominal = opt_num(&val.nominal, &format!("{here}@nominal"))?;
    if let Some(s) = &val.start {
        v.start = Some(parse_start(var_type, s).ok_or_else(|| {
            Error::new(
                format!("{here}@start"),
                format!("'{s}' is not a valid {var_type:?}"),
            )
        })?);
    }
    Ok(v)
}

/// The value reference of the variable at 1-based `index` in `<ModelVariables>`.
fn vr_of(variables: &[ScalarVariable], index: &str, what: &str) -> Result<u32, Error> {
    let i: usize = index.trim().parse().map_err(|_| {
        Error::new(
            format!("ModelStructure/{what}"),
            format!("index '{index}' is not an integer"),
        )
    })?;
    variables
        .get(i.wrapping_sub(1))
        .map(|v| v.value_reference)
        .ok_or_else(|| {
            Error::new(
                format!("ModelStructure/{what}"),
                format!(
                    "index {i} is outside ModelVariables (1..={})",
                    variables.len()
                ),
            )
        })
}

/// One list of the model structure (`what`: `Outputs`, ...), indices turned into value
/// references.
fn unknowns_in(
    variables: &[ScalarVariable],
    list: Option<&UnknownList>,
    what: &str,
) -> Result<Vec<Unknown>, Error> {
    let mut out = Vec::new();
    for u in list.iter().flat_map(|l| l.unknowns.iter()) {
        let dependencies = match &u.dependencies {
            None => None,
            Some(d) => Some(
                d.split_whitespace()
                    .map(|s| vr_of(variables, s, what))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        out.push(Unknown {
            value_reference: vr_of(variables, &u.index, what)?,
            dependencies,
            dependencies_kind: match &u.dependencies_kind {
                None => None,
                Some(k) => Some(parse_kinds(k).ok_or_else(|| {
                    Error::new(
                        format!("ModelStructure/{what}"),
                        format!("bad dependenciesKind '{k}'"),
                    )
                })?),
            },
        });
    }
    Ok(out)
}

/// The `<CoSimulation>` element; absent or unreadable flags are false.
fn co_simulation_in(c: &CoSim) -> CoSimulation {
    CoSimulation {
        model_identifier: c.model_identifier.clone(),
        needs_execution_tool: flag(&c.needs_execution_tool),
        can_handle_variable_communication_step_size: flag(
            &c.can_handle_variable_communication_step_size,
        ),
        can_interpolate_inputs: flag(&c.can_interpolate_inputs),
        max_output_derivative_order: c
            .max_output_derivative_order
            .as_deref()
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or(0),
        can_run_asynchronuously: flag(&c.can_run_asynchronuously),
        can_be_instantiated_only_once_per_process: flag(
            &c.can_be_instantiated_only_once_per_process,
        ),
        can_not_use_memory_management_functions: flag(&c.can_not_use_memory_management_functions),
        can_get_and_set_fmu_state: flag(&c.can_get_and_set_fmu_state),
        can_serialize_fmu_state: flag(&c.can_serialize_fmu_state),
        provides_directional_derivative: flag(&c.provides_directional_derivative),
        ..Default::default()
    }
}

/// `<TypeDefinitions>`; unreadable limits are left out.
fn type_definitions_in(t: Option<&TypeDefinitions>) -> Vec<TypeDefinition> {
    t.iter()
        .flat_map(|t| t.simple_types.iter())
        .map(|s| {
            let (var_type, a) = match &s.kind {
                SimpleTypeKind::Real(a) => (VarType::Float64, a),
                SimpleTypeKind::Integer(a) => (VarType::Int32, a),
                SimpleTypeKind::Boolean(a) => (VarType::Boolean, a),
                SimpleTypeKind::String(a) => (VarType::String, a),
                SimpleTypeKind::Enumeration(a) => (VarType::Enumeration, a),
            };
            TypeDefinition {
                name: s.name.clone(),
                var_type,
                quantity: a.quantity.clone(),
                unit: a.unit.clone(),
                min: a.min.as_deref().and_then(parse_f64),
                max: a.max.as_deref().and_then(parse_f64),
            }
        })
        .collect()
}

fn flag(s: &Option<String>) -> bool {
    s.as_deref().and_then(parse_bool).unwrap_or(false)
}
