//! What FMI 2.0 and FMI 3.0 spell differently, as a table each version fills in (`SCHEMA` in
//! the modules `fmi2` and `fmi3`, one layer up). The reader and the writer are shared and are
//! handed the table; every version-specific name is looked up in it.

use crate::number::{format_f64, parse_bool, parse_f64};
use crate::types::{CoSimulation, VarType};
use crate::values::b2s;

/// One version's spelling of the schema.
pub(crate) struct Schema {
    /// `fmiVersion` written, e.g. "2.0".
    pub fmi_version: &'static str,
    /// "FMI 2.0", for messages.
    pub label: &'static str,
    /// Root attribute of the token: `guid` / `instantiationToken`.
    pub token: &'static str,
    /// Fixed root attributes written after the common ones.
    pub root_extra: &'static [(&'static str, &'static str)],
    /// `<CoSimulation>` attributes in the order written.
    pub co_simulation: &'static [(&'static str, Capability)],
    /// Type element names (`Real`, `Float64`, ...) and the type each is read as; a type is
    /// written as its first entry.
    pub types: &'static [(&'static str, VarType)],
    /// Types written as a wider one (FMI 2.0 has one real and one integer type).
    pub written_as: &'static [(VarType, VarType)],
    /// How variables and type definitions carry their type.
    pub layout: Layout,
    /// Types whose start value is a `<Start value=..>` child rather than an attribute.
    pub start_elements: &'static [VarType],
    /// Whether `structuralParameter` exists.
    pub structural_parameters: bool,
    /// Whether the writer refuses a Float64 `time` that is not the independent variable.
    pub time_must_be_independent: bool,
    pub structure: Structure,
}

/// Where a variable's (or a type definition's) type is written.
pub(crate) enum Layout {
    /// FMI 2.0: a wrapper element holds name, causality ..., and one type child holds unit,
    /// start ...: `<ScalarVariable name=".."><Real unit=".."/></ScalarVariable>`,
    /// `<SimpleType name=".."><Real/></SimpleType>`.
    Nested {
        variable: &'static str,
        type_definition: &'static str,
    },
    /// FMI 3.0: one typed element holds everything: `<Float64 name=".." unit=".."/>`; type
    /// definitions are the type name with this suffix (`<Float64Type name=".."/>`).
    Typed { type_suffix: &'static str },
}

/// How `<ModelStructure>` lists outputs, continuous-state derivatives and initial unknowns
/// (in that order in every array below).
pub(crate) struct Structure {
    /// FMI 2.0 groups each kind in a list element (`<Outputs>`); FMI 3.0 does not.
    pub groups: Option<[&'static str; 3]>,
    /// The element of one unknown: `Unknown` in each group, or `Output`, ...
    pub items: [&'static str; 3],
    pub reference: Reference,
}

/// How an unknown names a variable.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Reference {
    /// FMI 2.0: 1-based position in `<ModelVariables>`, attribute `index`.
    Index,
    /// FMI 3.0: value reference, attribute `valueReference`.
    ValueReference,
}

impl Reference {
    /// The attribute of the unknown itself.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Reference::Index => "index",
            Reference::ValueReference => "valueReference",
        }
    }
}

/// A `<CoSimulation>` attribute and the [`CoSimulation`] field it stands for.
#[derive(Clone, Copy)]
pub(crate) enum Capability {
    NeedsExecutionTool,
    CanHandleVariableCommunicationStepSize,
    CanInterpolateInputs,
    MaxOutputDerivativeOrder,
    CanRunAsynchronuously,
    CanBeInstantiatedOnlyOncePerProcess,
    CanNotUseMemoryManagementFunctions,
    CanGetAndSetFmuState,
    CanSerializeFmuState,
    ProvidesDirectionalDerivative,
    ProvidesAdjointDerivatives,
    FixedInternalStepSize,
    ProvidesIntermediateUpdate,
    MightReturnEarlyFromDoStep,
    CanReturnEarlyAfterIntermediateUpdate,
    HasEventMode,
    /// Written as `false`, not read (the project's FMUs do not provide it).
    False,
}

/// The boolean capabilities and their fields, once for reading and writing.
macro_rules! flags {
    ($($cap:ident => $field:ident),* $(,)?) => {
        impl Capability {
            fn flag(self, c: &CoSimulation) -> Option<bool> {
                Some(match self {
                    $(Capability::$cap => c.$field,)*
                    _ => return None,
                })
            }

            fn flag_mut(self, c: &mut CoSimulation) -> Option<&mut bool> {
                Some(match self {
                    $(Capability::$cap => &mut c.$field,)*
                    _ => return None,
                })
            }
        }
    };
}

flags! {
    NeedsExecutionTool => needs_execution_tool,
    CanHandleVariableCommunicationStepSize => can_handle_variable_communication_step_size,
    CanInterpolateInputs => can_interpolate_inputs,
    CanRunAsynchronuously => can_run_asynchronuously,
    CanBeInstantiatedOnlyOncePerProcess => can_be_instantiated_only_once_per_process,
    CanNotUseMemoryManagementFunctions => can_not_use_memory_management_functions,
    CanGetAndSetFmuState => can_get_and_set_fmu_state,
    CanSerializeFmuState => can_serialize_fmu_state,
    ProvidesDirectionalDerivative => provides_directional_derivative,
    ProvidesAdjointDerivatives => provides_adjoint_derivatives,
    ProvidesIntermediateUpdate => provides_intermediate_update,
    MightReturnEarlyFromDoStep => might_return_early_from_do_step,
    CanReturnEarlyAfterIntermediateUpdate => can_return_early_after_intermediate_update,
    HasEventMode => has_event_mode,
}

impl Capability {
    /// The attribute value; `None` leaves the attribute out.
    #[must_use]
    pub fn get(self, c: &CoSimulation) -> Option<String> {
        match self {
            Capability::MaxOutputDerivativeOrder => Some(c.max_output_derivative_order.to_string()),
            Capability::FixedInternalStepSize => c.fixed_internal_step_size.map(format_f64),
            Capability::False => Some(b2s(false)),
            flag => flag.flag(c).map(b2s),
        }
    }

    /// Sets the field from a present attribute; unreadable values count as absent (false, 0).
    pub fn set(self, c: &mut CoSimulation, s: &str) {
        match self {
            Capability::MaxOutputDerivativeOrder => {
                c.max_output_derivative_order = s.trim().parse().unwrap_or(0);
            }
            Capability::FixedInternalStepSize => c.fixed_internal_step_size = parse_f64(s),
            flag => {
                if let Some(b) = flag.flag_mut(c) {
                    *b = parse_bool(s).unwrap_or(false);
                }
            }
        }
    }
}
