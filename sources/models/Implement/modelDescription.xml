<?xml version="1.0" encoding="UTF-8"?>
<!-- The Implement FMU: a drawn tillage implement for system-level co-simulation with Tractor4WS.
     Draft: ASAE D497.4 (Feb 2003), Agricultural Machinery Management Data, eq. 8,
     D = F_i [A + B S + C S^2] w d, with the coefficients of its Table 1.
     Names: docs/variables.md, section "The implement FMU". The naming convention is "flat" because
     the interface has both a scalar "draft" and parameters "draft.A", ... (under "structured"
     naming a name cannot be both a leaf and a record). -->
<fmiModelDescription fmiVersion="2.0" modelName="Implement" guid="{0c620275-6c29-4a16-b5ec-248389da303d}"
  description="Drawn implement at the tractor hitch: ASABE/ASAE D497 draft D = F_i [A + B S + C S^2] w d (S km/h, w m, d in cm: the FMU takes draft.depth in m and converts) against the hitch velocity. Defaults: single-gang disk harrow, secondary tillage, fine soil (ASAE D497.4 Table 1: A 86, B 4.5, C 0, F_1 1.0), 1.5 m wide, 5 cm deep: 766.5 N at 1 m/s"
  author="The Tractor4WS authors" version="0.1.0"
  copyright="Copyright (c) 2026, the Tractor4WS authors" license="BSD-2-Clause (SPDX: BSD-2-Clause); the full text is documentation/LICENSE.txt in this FMU"
  generationTool="Tractor4WS (hand-written XML; C table generated from it by scripts/gen_vars.py)" generationDateAndTime="2026-12-20T00:00:00Z"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Implement" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="false" needsExecutionTool="false" canInterpolateInputs="false" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="fmi2_layer.c"/>
      <File name="fmu_core.c"/>
      <File name="Implement_model.c"/>
      <File name="implement.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/><DisplayUnit name="km/h" factor="3.6"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="1"><BaseUnit/></Unit>
    <!-- D497's coefficients per metre of width and centimetre of depth, S in km/h -->
    <Unit name="N/(m.cm)"><BaseUnit kg="1" m="-1" s="-2" factor="100"/></Unit>
    <Unit name="N/(m.cm.km/h)"><BaseUnit kg="1" m="-2" s="-1" factor="360"/></Unit>
    <Unit name="N/(m.cm.(km/h)2)"><BaseUnit kg="1" m="-3" factor="1296"/></Unit>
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
    <ScalarVariable name="hitch.velocityX" valueReference="0" causality="input" variability="continuous" description="Hitch point velocity, tractor vehicle x (connect Tractor4WS hitch.velocityX)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="hitch.velocityY" valueReference="1" causality="input" variability="continuous" description="Hitch point velocity, tractor vehicle y (connect Tractor4WS hitch.velocityY)">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="hitch.forceX" valueReference="2" causality="output" variability="continuous" description="Implement force on the tractor at the hitch, vehicle x: -D vx/|v| (a drawbar pull is negative; connect to Tractor4WS hitch.forceX)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="hitch.forceY" valueReference="3" causality="output" variability="continuous" description="Implement force on the tractor at the hitch, vehicle y: -D vy/|v| (connect to Tractor4WS hitch.forceY)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="draft" valueReference="4" causality="output" variability="continuous" description="Draft D = |hitch force|: the D497 value F_i [A + B S + C S^2] w d at S = 3.6 |v| km/h, faded smoothly to 0 below draft.smoothingSpeed">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="power" valueReference="5" causality="output" variability="continuous" description="Power the implement absorbs from the tractor, D |v| (drawbar power)">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="draft.A" valueReference="6" causality="parameter" variability="tunable" description="D497 coefficient A (speed-independent draft per m width per cm depth). Default 86: disk gang, single, secondary tillage (ASAE D497.4 Table 1)">
      <Real unit="N/(m.cm)" min="0" start="86"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="draft.B" valueReference="7" causality="parameter" variability="tunable" description="D497 coefficient B (per km/h). Default 4.5: disk gang, single, secondary tillage (ASAE D497.4 Table 1)">
      <Real unit="N/(m.cm.km/h)" start="4.5"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="draft.C" valueReference="8" causality="parameter" variability="tunable" description="D497 coefficient C (per (km/h)^2). Default 0: disk gang, single, secondary tillage (ASAE D497.4 Table 1)">
      <Real unit="N/(m.cm.(km/h)2)" min="0" start="0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="draft.soilFactor" valueReference="9" causality="parameter" variability="tunable" description="D497 soil texture factor F_i. Default 1.0: F_1, fine-textured soil (the clayey paddy); disk implements use F_2 0.88, F_3 0.78 (ASAE D497.4 Table 1)">
      <Real unit="1" min="0" start="1.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="draft.width" valueReference="10" causality="parameter" variability="tunable" description="Working width w (for implements D497 rates per tool or per row: the number of tools or rows)">
      <Real unit="m" min="0" start="1.5"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="draft.depth" valueReference="11" causality="parameter" variability="tunable" description="Working depth d in m (the FMU converts it to the cm of the D497 coefficients); 0.01 (1 cm) for implements without a depth term in D497: harrows, seeders">
      <Real unit="m" min="0" start="0.05"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="draft.smoothingSpeed" valueReference="12" causality="parameter" variability="tunable" description="Below this hitch speed the force fades smoothly to 0 (factor (r/vs)(2 - r/vs)): no division by zero, no chatter at standstill; from it up the force is exactly D497">
      <Real unit="m/s" start="0.1" min="0.001"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="draft.engaged" valueReference="13" causality="parameter" variability="tunable" description="Implement lowered into the soil; false: raised, no force">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="lowered" valueReference="14" causality="input" variability="continuous" description="Raise/lower command (connect Driver implement.lowered): 1 lowered to draft.depth, 0 raised out of the soil (no force); between, the working depth is this fraction of draft.depth (D497's draft is proportional to the depth), so a ramped command lifts the implement gradually">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="1 2 15"/>
      <Unknown index="4" dependencies="1 2 15"/>
      <Unknown index="5" dependencies="1 2 15"/>
      <Unknown index="6" dependencies="1 2 15"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="1 2 7 8 9 10 11 12 13 14 15"/>
      <Unknown index="4" dependencies="1 2 7 8 9 10 11 12 13 14 15"/>
      <Unknown index="5" dependencies="1 2 7 8 9 10 11 12 13 14 15"/>
      <Unknown index="6" dependencies="1 2 7 8 9 10 11 12 13 14 15"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
