<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Oscillator" instantiationToken="{90cddefe-c542-5a39-fb16-febbf52f7dad}" description="Damped mass-spring oscillator with a force input (test model of the export layer)" author="maglev-stewart project" version="0.1.0" license="MIT OR Apache-2.0" generationTool="fmu-export 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Oscillator" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusError" description="Errors: bad calls, bad values, failed steps"/>
    <Category name="logStatusFatal" description="Fatal errors: internal failures"/>
    <Category name="logEvents" description="Model events (end-stop contacts, controller saturation, mode changes)"/>
    <Category name="logCalls" description="Every FMI call (debugging; slow)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="m" valueReference="1" description="Mass" causality="parameter" variability="fixed" initial="exact" unit="kg" min="1e-9" start="1"/>
    <Float64 name="k" valueReference="2" description="Spring stiffness (default: 1 Hz with m = 1 kg)" causality="parameter" variability="tunable" initial="exact" unit="N/m" min="1e-9" start="39.47841760435743"/>
    <Float64 name="c" valueReference="3" description="Viscous damping" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0" start="0.4"/>
    <Float64 name="x0" valueReference="4" description="Initial position" causality="parameter" variability="fixed" initial="exact" unit="m" start="1"/>
    <Float64 name="v0" valueReference="5" description="Initial velocity" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0"/>
    <Float64 name="F" valueReference="6" description="External force, held over each step" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="x" valueReference="7" description="Position" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="v" valueReference="8" description="Velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="a" valueReference="9" description="Acceleration (direct feedthrough of F)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies="6" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
  </ModelStructure>
</fmiModelDescription>
