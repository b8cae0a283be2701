<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="pendulum"
  guid="{5b1f3c2e-8d4a-4f0b-9c7e-slidemode-pendulum}"
  description="The Salgado 2014 pendulum (seed 000, eq. 42) with an end stop, a kick and fault switches, for slidemode's tests"
  generationTool="slidemode examples/fmu/pendulum" variableNamingConvention="structured"
  numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="pendulum" canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>
  <CoSimulation modelIdentifier="pendulum" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>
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
    <!-- 1 --><ScalarVariable name="theta" valueReference="0" causality="output" variability="continuous" initial="exact" description="angle"><Real unit="rad" start="-1.0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="omega" valueReference="1" causality="output" variability="continuous" initial="exact" description="angular rate"><Real unit="rad/s" start="3.0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="der(theta)" valueReference="2" causality="local" variability="continuous"><Real unit="rad/s" derivative="1"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="der(omega)" valueReference="3" causality="local" variability="continuous"><Real unit="rad/s2" derivative="2"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="torque" valueReference="4" causality="input" variability="continuous" description="applied torque"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="eta" valueReference="5" causality="input" variability="continuous" description="matched disturbance, an angular acceleration"><Real unit="rad/s2" start="0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="m" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="mass"><Real unit="kg" start="1.1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="l" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="length"><Real unit="m" start="1.0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="g" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="gravity"><Real unit="m/s2" start="9.81"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="b" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="viscous friction"><Real unit="N.m.s/rad" start="0.18"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="J" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="inertia"><Real unit="kg.m2" start="1.1"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="stop_angle" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="end stop (state event; inf: none)"><Real unit="rad" start="1e300"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="restitution" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="rebound factor at the end stop"><Real start="0.5"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="kick_time" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="time of the kick (time event; negative: none)"><Real unit="s" start="-1"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="kick" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="angular rate added at kick_time"><Real unit="rad/s" start="0"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="fail_after" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="test switch: calls fail from this time"><Real unit="s" start="1e300"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="nan_after" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="test switch: derivatives are NaN from this time"><Real unit="s" start="1e300"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="substeps" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="co-simulation: RK4 steps per communication step"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="4" dependencies="1 2 5 6"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="4" dependencies="1 2 5 6 7 8 9 10 11"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
