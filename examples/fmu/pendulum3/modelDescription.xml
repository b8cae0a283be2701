<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="pendulum3"
  instantiationToken="{5b1f3c2e-8d4a-4f0b-9c7e-slidemode-pendulum3}"
  description="The example pendulum (examples/fmu/pendulum) as an FMI 3.0 FMU, for slidemode's importer tests"
  generationTool="slidemode examples/fmu/pendulum3" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="pendulum3" canGetAndSetFMUState="false" canSerializeFMUState="false"/>
  <CoSimulation modelIdentifier="pendulum3" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="false" canSerializeFMUState="false"/>
  <UnitDefinitions>
    <Unit name="rad"/>
    <Unit name="rad/s"/>
    <Unit name="rad/s2"/>
    <Unit name="N.m"/>
    <Unit name="kg"/>
    <Unit name="m"/>
    <Unit name="m/s2"/>
    <Unit name="kg.m2"/>
    <Unit name="N.m.s/rad"/>
    <Unit name="s"/>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="1e-3"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="theta" valueReference="0" causality="output" variability="continuous" initial="exact" unit="rad" start="-1.0"/>
    <Float64 name="omega" valueReference="1" causality="output" variability="continuous" initial="exact" unit="rad/s" start="3.0"/>
    <Float64 name="der(theta)" valueReference="2" causality="local" variability="continuous" unit="rad/s" derivative="0"/>
    <Float64 name="der(omega)" valueReference="3" causality="local" variability="continuous" unit="rad/s2" derivative="1"/>
    <Float64 name="torque" valueReference="4" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="eta" valueReference="5" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="m" valueReference="6" causality="parameter" variability="fixed" unit="kg" start="1.1"/>
    <Float64 name="l" valueReference="7" causality="parameter" variability="fixed" unit="m" start="1.0"/>
    <Float64 name="g" valueReference="8" causality="parameter" variability="fixed" unit="m/s2" start="9.81"/>
    <Float64 name="b" valueReference="9" causality="parameter" variability="fixed" unit="N.m.s/rad" start="0.18"/>
    <Float64 name="J" valueReference="10" causality="parameter" variability="fixed" unit="kg.m2" start="1.1"/>
    <Float64 name="stop_angle" valueReference="11" causality="parameter" variability="fixed" unit="rad" start="1e300"/>
    <Float64 name="restitution" valueReference="12" causality="parameter" variability="fixed" start="0.5"/>
    <Float64 name="kick_time" valueReference="13" causality="parameter" variability="fixed" unit="s" start="-1"/>
    <Float64 name="kick" valueReference="14" causality="parameter" variability="fixed" unit="rad/s" start="0"/>
    <Float64 name="fail_after" valueReference="15" causality="parameter" variability="fixed" unit="s" start="1e300"/>
    <Float64 name="nan_after" valueReference="16" causality="parameter" variability="fixed" unit="s" start="1e300"/>
    <Float64 name="substeps" valueReference="17" causality="parameter" variability="fixed" start="1"/>
    <Float64 name="gap" valueReference="18" causality="local" variability="continuous" unit="rad" description="the end stop's event indicator, stop_angle - theta"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0"/>
    <Output valueReference="1"/>
    <ContinuousStateDerivative valueReference="2"/>
    <ContinuousStateDerivative valueReference="3"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <EventIndicator valueReference="18"/>
  </ModelStructure>
</fmiModelDescription>
