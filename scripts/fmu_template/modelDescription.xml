<?xml version="1.0" encoding="UTF-8"?>
<!-- The @NAME@ FMU, made from scripts/fmu_template/ by scripts/new_fmu.py: a first-order lag
     dy/dt = (k u - y) / T with y held in [yMin, yMax]. Replace the variables with the model's
     own (value references contiguous from 0) and keep <SourceFiles> listing every .c file. -->
<fmiModelDescription fmiVersion="2.0" modelName="@NAME@" guid="{@GUID@}"
  description="@NAME@: a first-order lag dy/dt = (k u - y) / T, y held in [yMin, yMax] (the template of a new FMU)"
  author="The Tractor4WS authors" version="0.1.0"
  copyright="Copyright (c) 2026, the Tractor4WS authors" license="BSD-2-Clause (SPDX: BSD-2-Clause); the full text is documentation/LICENSE.txt in this FMU"
  generationTool="Tractor4WS (hand-written XML; C table generated from it by scripts/gen_vars.py)" generationDateAndTime="2026-12-15T00:00:00Z"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="@NAME@" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="false" needsExecutionTool="false" canInterpolateInputs="false" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="fmi2_layer.c"/>
      <File name="fmu_core.c"/>
      <File name="@NAME@_model.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events and notes"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Calls that return fmi2Error"/>
    <Category name="logAll" description="Everything"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous" description="Input u">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" description="Output y: the lag of k u, held in [yMin, yMax]">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="gain" valueReference="2" causality="parameter" variability="fixed" description="Steady-state gain k (fixed: set before the run only)">
      <Real unit="1" start="2.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="timeConstant" valueReference="3" causality="parameter" variability="tunable" description="Time constant T">
      <Real unit="s" min="0.001" max="1000" start="0.5"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="yMin" valueReference="4" causality="parameter" variability="tunable" description="Lower limit of y (below yMax; a declared range is one the FMU accepts alone, the other values at their defaults)">
      <Real unit="1" min="-1e6" max="99" start="-100"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="yMax" valueReference="5" causality="parameter" variability="tunable" description="Upper limit of y (above yMin; accepted alone down to -99, yMin at its default)">
      <Real unit="1" min="-99" max="1e6" start="100"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1 3 5 6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
