//! FMI 3.0 `modelDescription.xml`: serde mirror of the schema and conversion to and from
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
    #[serde(rename = "@instantiationToken")]
    instantiation_token: String,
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
        rename = "ModelExchange",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    model_exchange: Option<Identified>,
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
struct Identified {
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
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_be_instantiated_only_once_per_process: Option<String>,
    #[serde(
        rename = "@canGetAndSetFMUState",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_get_and_set_fmu_state: Option<String>,
    #[serde(
        rename = "@canSerializeFMUState",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_serialize_fmu_state: Option<String>,
    #[serde(
        rename = "@providesDirectionalDerivatives",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    provides_directional_derivatives: Option<String>,
    #[serde(
        rename = "@providesAdjointDerivatives",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    provides_adjoint_derivatives: Option<String>,
    #[serde(
        rename = "@providesPerElementDependencies",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    provides_per_element_dependencies: Option<String>,
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_handle_variable_communication_step_size: Option<String>,
    #[serde(
        rename = "@fixedInternalStepSize",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    fixed_internal_step_size: Option<String>,
    #[serde(
        rename = "@maxOutputDerivativeOrder",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    max_output_derivative_order: Option<String>,
    #[serde(
        rename = "@providesIntermediateUpdate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    provides_intermediate_update: Option<String>,
    #[serde(
        rename = "@mightReturnEarlyFromDoStep",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    might_return_early_from_do_step: Option<String>,
    #[serde(
        rename = "@canReturnEarlyAfterIntermediateUpdate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    can_return_early_after_intermediate_update: Option<String>,
    #[serde(
        rename = "@hasEventMode",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    has_event_mode: Option<String>,
    #[serde(
        rename = "@providesEvaluateDiscreteStates",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    provides_evaluate_discrete_states: Option<String>,
}

#[derive(Serialize, Deserialize, Default)]
struct TypeDefinitions {
    #[serde(rename = "$value", default)]
    types: Vec<XTypeDef>,
}

// The variants are the schema's element names (`<Float64Type>`, ...), which serde matches.
#[allow(clippy::enum_variant_names)]
#[derive(Serialize, Deserialize)]
enum XTypeDef {
    Float64Type(TypeAttrs),
    Float32Type(TypeAttrs),
    Int64Type(TypeAttrs),
    Int32Type(TypeAttrs),
    Int16Type(TypeAttrs),
    Int8Type(TypeAttrs),
    UInt64Type(TypeAttrs),
    UInt32Type(TypeAttrs),
    UInt16Type(TypeAttrs),
    UInt8Type(TypeAttrs),
    BooleanType(TypeAttrs),
    StringType(TypeAttrs),
    BinaryType(TypeAttrs),
    EnumerationType(TypeAttrs),
    ClockType(TypeAttrs),
}

#[derive(Serialize, Deserialize, Default)]
struct TypeAttrs {
    #[serde(rename = "@name")]
    name: String,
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
    #[serde(rename = "$value", default)]
    vars: Vec<XVar>,
}

#[derive(Serialize, Deserialize)]
enum XVar {
    Float64(XVarAttrs),
    Float32(XVarAttrs),
    Int64(XVarAttrs),
    Int32(XVarAttrs),
    Int16(XVarAttrs),
    Int8(XVarAttrs),
    UInt64(XVarAttrs),
    UInt32(XVarAttrs),
    UInt16(XVarAttrs),
    UInt8(XVarAttrs),
    Boolean(XVarAttrs),
    String(XVarAttrs),
    Binary(XVarAttrs),
    Enumeration(XVarAttrs),
    Clock(XVarAttrs),
}

#[derive(Serialize, Deserialize, Default)]
struct XVarAttrs {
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
    /// String and Binary start values are child elements.
    #[serde(rename = "Start", default, skip_serializing_if = "Vec::is_empty")]
    start_elems: Vec<XStart>,
    #[serde(rename = "Dimension", default, skip_serializing)]
    dimensions: Vec<XDimension>,
}

#[derive(Serialize, Deserialize, Default)]
struct XStart {
    #[serde(rename = "@value")]
    value: String,
}

#[derive(Serialize, Deserialize, Default)]
struct XDimension {
    #[serde(rename = "@start", default)]
    start: Option<String>,
}

#[derive(Serialize, Deserialize, Default)]
struct XModelStructure {
    #[serde(rename = "$value", default)]
    unknowns: Vec<XUnknownElem>,
}

#[derive(Serialize, Deserialize)]
enum XUnknownElem {
    Output(XUnknown),
    ContinuousStateDerivative(XUnknown),
    ClockedState(XUnknown),
    InitialUnknown(XUnknown),
    EventIndicator(XUnknown),
}

#[derive(Serialize, Deserialize, Default)]
struct XUnknown {
    #[serde(rename = "@valueReference")]
    value_reference: String,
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

fn unknown_out(u: &Unknown) -> XUnknown {
    XUnknown {
        value_reference: u.value_reference.to_string(),
        dependencies: u
            .dependencies
            .as_ref()
            .map(|d| d.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")),
        dependencies_kind: u.dependencies_kind.as_ref().map(|k| kinds_to_str(k)),
    }
}

/// Writes FMI 3.0 XML.
pub fn write(md: &ModelDescription) -> Result<String, Error> {
    let vars = md
        .variables
        .iter()
        .map(variable_out)
        .collect::<Result<Vec<_>, _>>()?;
    let root = Root {
        fmi_version: "3.0".into(),
        model_name: md.model_name.clone(),
        instantiation_token: md.token.clone(),
        description: md.description.clone(),
        author: md.author.clone(),
        version: md.version.clone(),
        copyright: md.copyright.clone(),
        license: md.license.clone(),
        generation_tool: md.generation_tool.clone(),
        variable_naming_convention: md.variable_naming_convention.clone(),
        model_exchange: None,
        co_simulation: md.co_simulation.as_ref().map(co_simulation_out),
        unit_definitions: units_out(&md.unit_definitions),
        type_definitions: type_definitions_out(&md.type_definitions),
        log_categories: log_categories_out(&md.log_categories),
        default_experiment: md.default_experiment.as_ref().map(default_experiment_out),
        model_variables: ModelVariables { vars },
        model_structure: model_structure_out(&md.model_structure),
    };
    serialize_root(&root)
}

/// One variable as its typed element (`<Float64>`, `<String>` with a `<Start>` child, ...).
fn variable_out(v: &ScalarVariable) -> Result<XVar, Error> {
    let mut a = XVarAttrs {
        name: v.name.clone(),
        value_reference: v.value_reference.to_string(),
        description: v.description.clone(),
        causality: Some(causality_to_str(v.causality, FmiVersion::Fmi3)?.to_string()),
        variability: Some(variability_to_str(v.variability).to_string()),
        initial: v.initial.map(|i| initial_to_str(i).to_string()),
        declared_type: v.declared_type.clone(),
        unit: v.unit.clone(),
        display_unit: v.display_unit.clone(),
        min: v.min.map(|x| num_for(v.var_type, x)),
        max: v.max.map(|x| num_for(v.var_type, x)),
        nominal: v.nominal.map(format_f64),
        ..Default::default()
    };
    match (&v.start, v.var_type) {
        (Some(s), VarType::String | VarType::Binary) => a.start_elems.push(XStart {
            value: start_to_str(s),
        }),
        (Some(s), _) => a.start = Some(start_to_str(s)),
        (None, _) => {}
    }
    Ok(match v.var_type {
        VarType::Float64 => XVar::Float64(a),
        VarType::Float32 => XVar::Float32(a),
        VarType::Int64 => XVar::Int64(a),
        VarType::Int32 => XVar::Int32(a),
        VarType::Int16 => XVar::Int16(a),
        VarType::Int8 => XVar::Int8(a),
        VarType::UInt64 => XVar::UInt64(a),
        VarType::UInt32 => XVar::UInt32(a),
        VarType::UInt16 => XVar::UInt16(a),
        VarType::UInt8 => XVar::UInt8(a),
        VarType::Boolean => XVar::Boolean(a),
        VarType::String => XVar::String(a),
        VarType::Binary => XVar::Binary(a),
        VarType::Enumeration => XVar::Enumeration(a),
        VarType::Clock => XVar::Clock(a),
    })
}

/// The model structure: outputs, then continuous-state derivatives, then initial unknowns.
fn model_structure_out(ms: &ModelStructure) -> XModelStructure {
    let mut unknowns: Vec<XUnknownElem> = ms
        .outputs
        .iter()
        .map(|u| XUnknownElem::Output(unknown_out(u)))
        .collect();
    unknowns.extend(
        ms.continuous_state_derivatives
            .iter()
            .map(|u| XUnknownElem::ContinuousStateDerivative(unknown_out(u))),
    );
    unknowns.extend(
        ms.initial_unknowns
            .iter()
            .map(|u| XUnknownElem::InitialUnknown(unknown_out(u))),
    );
    XModelStructure { unknowns }
}

/// The `<CoSimulation>` element; every capability flag is written, also when false.
fn co_simulation_out(c: &CoSimulation) -> CoSim {
    CoSim {
        model_identifier: c.model_identifier.clone(),
        needs_execution_tool: Some(b2s(c.needs_execution_tool)),
        can_be_instantiated_only_once_per_process: Some(b2s(
            c.can_be_instantiated_only_once_per_process
        )),
        can_get_and_set_fmu_state: Some(b2s(c.can_get_and_set_fmu_state)),
        can_serialize_fmu_state: Some(b2s(c.can_serialize_fmu_state)),
        provides_directional_derivatives: Some(b2s(c.provides_directional_derivative)),
        provides_adjoint_derivatives: Some(b2s(c.provides_adjoint_derivatives)),
        provides_per_element_dependencies: Some(b2s(false)),
        can_handle_variable_communication_step_size: Some(b2s(
            c.can_handle_variable_communication_step_size
        )),
        fixed_internal_step_size: c.fixed_internal_step_size.map(format_f64),
        max_output_derivative_order: Some(c.max_output_derivative_order.to_string()),
        provides_intermediate_update: Some(b2s(c.provides_intermediate_update)),
        might_return_early_from_do_step: Some(b2s(c.might_return_early_from_do_step)),
        can_return_early_after_intermediate_update: Some(b2s(
            c.can_return_early_after_intermediate_update
        )),
        has_event_mode: Some(b2s(c.has_event_mode)),
        provides_evaluate_discrete_states: Some(b2s(false)),
    }
}

/// `<TypeDefinitions>`, absent when there are none.
fn type_definitions_out(types: &[TypeDefinition]) -> Option<TypeDefinitions> {
    if types.is_empty() {
        return None;
    }
    Some(TypeDefinitions {
        types: types
            .iter()
            .map(|t| {
                let a = TypeAttrs {
                    name: t.name.clone(),
                    quantity: t.quantity.clone(),
                    unit: t.unit.clone(),
                    min: t.min.map(format_f64),
                    max: t.max.map(format_f64),
                };
                match t.var_type {
                    VarType::Float64 => XTypeDef::Float64Type(a),
                    VarType::Float32 => XTypeDef::Float32Type(a),
                    VarType::Boolean => XTypeDef::BooleanType(a),
                    VarType::String => XTypeDef::StringType(a),
                    VarType::Enumeration => XTypeDef::EnumerationType(a),
                    _ => XTypeDef::Int32Type(a),
                }
            })
            .collect(),
    })
}

/// Reads FMI 3.0 XML.
pub fn read(xml: &str) -> Result<ModelDescription, Error> {
    let root: Root = quick_xml::de::from_str(xml).map_err(|e| {
        Error::new(
            "fmiModelDescription",
            format!("invalid FMI 3.0 model description: {e}"),
        )
    })?;
    let variables = root
        .model_variables
        .vars
        .iter()
        .enumerate()
        .map(|(i, x)| variable_in(i, x))
        .collect::<Result<Vec<_>, _>>()?;
    let model_structure = model_structure_in(&root.model_structure)?;
    Ok(ModelDescription {
        fmi_version: root.fmi_version,
        model_name: root.model_name,
        token: root.instantiation_token,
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

/// The `i`-th (0-based) element of `<ModelVariables>`.
fn variable_in(i: usize, x: &XVar) -> Result<ScalarVariable, Error> {
    let (var_type, a) = match x {
        XVar::Float64(a) => (VarType::Float64, a),
        XVar::Float32(a) => (VarType::Float32, a),
        XVar::Int64(a) => (VarType::Int64, a),
        XVar::Int32(a) => (VarType::Int32, a),
        XVar::Int16(a) => (VarType::Int16, a),
        XVar::Int8(a) => (VarType::Int8, a),
        XVar::UInt64(a) => (VarType::UInt64, a),
        XVar::UInt32(a) => (VarType::UInt32, a),
        XVar::UInt16(a) => (VarType::UInt16, a),
        XVar::UInt8(a) => (VarType::UInt8, a),
        XVar::Boolean(a) => (VarType::Boolean, a),
        XVar::String(a) => (VarType::String, a),
        XVar::Binary(a) => (VarType::Binary, a),
        XVar::Enumeration(a) => (VarType::Enumeration, a),
        XVar::Clock(a) => (VarType::Clock, a),
    };
    let here = format!(
        "ModelVariables/{var_type:?}[{}][name=\"{}\"]",
        i + 1,
        a.name
    );
    let vr: u32 = a
        .value_reference
        .trim()
        .parse()
        .map_err(|_| Error::new(format!("{here}@valueReference"), "not an unsigned integer"))?;
    let mut v = ScalarVariable::new(&a.name, vr, var_type);
    v.description = a.description.clone();
    parse_kind_attrs(
        &mut v,
        &here,
        a.causality.as_ref(),
        a.variability.as_ref(),
        a.initial.as_ref(),
    )?;
    v.declared_type = a.declared_type.clone();
    v.unit = a.unit.clone();
    v.display_unit = a.display_unit.clone();
    v.min = opt_num(&a.min, &format!("{here}@min"))?;
    v.max = opt_num(&a.max, &format!("{here}@max"))?;
    v.nominal = opt_num(&a.nominal, &format!("{here}@nominal"))?;
    v.is_array = !a.dimensions.is_empty();
    let start = a
        .start
        .clone()
        .or_else(|| a.start_elems.first().map(|s| s.value.clone()));
    if let Some(s) = start {
        if var_type != VarType::Clock {
            v.start = Some(parse_start(var_type, &s).ok_or_else(|| {
                Error::new(
                    format!("{here}@start"),
                    format!("'{s}' is not a valid {var_type:?}"),
                )
            })?);
        }
    }
    Ok(v)
}

/// The model structure; clocked states and event indicators are not part of
/// [`ModelStructure`] and are skipped.
fn model_structure_in(xs: &XModelStructure) -> Result<ModelStructure, Error> {
    let mut ms = ModelStructure::default();
    for u in &xs.unknowns {
        let (list, x, what) = match u {
            XUnknownElem::Output(x) => (&mut ms.outputs, x, "Output"),
            XUnknownElem::ContinuousStateDerivative(x) => (
                &mut ms.continuous_state_derivatives,
                x,
                "ContinuousStateDerivative",
            ),
            XUnknownElem::InitialUnknown(x) => (&mut ms.initial_unknowns, x, "InitialUnknown"),
            XUnknownElem::ClockedState(_) | XUnknownElem::EventIndicator(_) => continue,
        };
        list.push(unknown_in(x, what)?);
    }
    Ok(ms)
}

/// One unknown of kind `what` (`Output`, ...), value references as written.
fn unknown_in(x: &XUnknown, what: &str) -> Result<Unknown, Error> {
    let here = format!(
        "ModelStructure/{what}[valueReference=\"{}\"]",
        x.value_reference
    );
    let parse_vr = |s: &str| -> Result<u32, Error> {
        s.trim()
            .parse()
            .map_err(|_| Error::new(here.clone(), format!("'{s}' is not a value reference")))
    };
    Ok(Unknown {
        value_reference: parse_vr(&x.value_reference)?,
        dependencies: match &x.dependencies {
            None => None,
            Some(d) => Some(
                d.split_whitespace()
                    .map(parse_vr)
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        },
        dependencies_kind: match &x.dependencies_kind {
            None => None,
            Some(k) => {
                Some(parse_kinds(k).ok_or_else(|| {
                    Error::new(here.clone(), format!("bad dependenciesKind '{k}'"))
                })?)
            }
        },
    })
}

/// The `<CoSimulation>` element; absent or unreadable flags are false.
fn co_simulation_in(c: &CoSim) -> CoSimulation {
    let flag = |s: &Option<String>| s.as_deref().and_then(parse_bool).unwrap_or(false);
    CoSimulation {
        model_identifier: c.model_identifier.clone(),
        needs_execution_tool: flag(&c.needs_execution_tool),
        can_handle_variable_communication_step_size: flag(
            &c.can_handle_variable_communication_step_size,
        ),
        max_output_derivative_order: c
            .max_output_derivative_order
            .as_deref()
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or(0),
        can_be_instantiated_only_once_per_process: flag(
            &c.can_be_instantiated_only_once_per_process,
        ),
        can_get_and_set_fmu_state: flag(&c.can_get_and_set_fmu_state),
        can_serialize_fmu_state: flag(&c.can_serialize_fmu_state),
        provides_directional_derivative: flag(&c.provides_directional_derivatives),
        provides_adjoint_derivatives: flag(&c.provides_adjoint_derivatives),
        has_event_mode: flag(&c.has_event_mode),
        might_return_early_from_do_step: flag(&c.might_return_early_from_do_step),
        can_return_early_after_intermediate_update: flag(
            &c.can_return_early_after_intermediate_update,
        ),
        provides_intermediate_update: flag(&c.provides_intermediate_update),
        fixed_internal_step_size: c.fixed_internal_step_size.as_deref().and_then(parse_f64),
        ..Default::default()
    }
}

/// `<TypeDefinitions>`; unreadable limits are left out.
fn type_definitions_in(t: Option<&TypeDefinitions>) -> Vec<TypeDefinition> {
    t.iter()
        .flat_map(|t| t.types.iter())
        .map(|t| {
            let (var_type, a) = match t {
                XTypeDef::Float64Type(a) => (VarType::Float64, a),
                XTypeDef::Float32Type(a) => (VarType::Float32, a),
                XTypeDef::Int64Type(a) => (VarType::Int64, a),
                XTypeDef::Int32Type(a) => (VarType::Int32, a),
                XTypeDef::Int16Type(a) => (VarType::Int16, a),
                XTypeDef::Int8Type(a) => (VarType::Int8, a),
                XTypeDef::UInt64Type(a) => (VarType::UInt64, a),
                XTypeDef::UInt32Type(a) => (VarType::UInt32, a),
                XTypeDef::UInt16Type(a) => (VarType::UInt16, a),
                XTypeDef::UInt8Type(a) => (VarType::UInt8, a),
                XTypeDef::BooleanType(a) => (VarType::Boolean, a),
                XTypeDef::StringType(a) => (VarType::String, a),
                XTypeDef::BinaryType(a) => (VarType::Binary, a),
                XTypeDef::EnumerationType(a) => (VarType::Enumeration, a),
                XTypeDef::ClockType(a) => (VarType::Clock, a),
            };
            TypeDefinition {
                name: a.name.clone(),
                var_type,
                quantity: a.quantity.clone(),
                unit: a.unit.clone(),
                min: a.min.as_deref().and_then(parse_f64),
                max: a.max.as_deref().and_then(parse_f64),
            }
        })
        .collect()
}
