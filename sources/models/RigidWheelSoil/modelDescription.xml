<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="RigidWheelSoil"
  guid="{4bd64ae1-1913-4a49-b0bb-2218bf26ef4a}"
  description="One rigid wheel on soil (Wong-Reece stresses, docs/model.md section 6): a stateless soil-bin test rig whose outputs follow its inputs"
  author="The Tractor4WS authors"
  version="0.1.0"
  copyright="Copyright (c) 2026, the Tractor4WS authors"
  license="BSD-2-Clause (SPDX: BSD-2-Clause); the full text is documentation/LICENSE.txt in this FMU"
  generationTool="Tractor4WS (hand-written XML; C table generated from it by scripts/gen_vars.py)"
  generationDateAndTime="2026-12-15T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="RigidWheelSoil"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="false"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="fmi2_layer.c"/>
      <File name="fmu_core.c"/>
      <File name="RigidWheelSoil_model.c"/>
      <File name="wheel_soil.c"/>
      <File name="soil.c"/>
      <File name="tire.c"/>
      <File name="terrain.c"/>
      <File name="numerics.c"/>
      <File name="gauss_tables.c"/>
    </SourceFiles>
  </CoSimulation>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/></Unit>
    <Unit name="Pa/m"><BaseUnit kg="1" m="-2" s="-2"/></Unit>
    <Unit name="Pa/m2"><BaseUnit kg="1" m="-3" s="-2"/></Unit>
    <Unit name="Pa/m3"><BaseUnit kg="1" m="-4" s="-2"/></Unit>
    <Unit name="Pa/m4"><BaseUnit kg="1" m="-5" s="-2"/></Unit>
    <Unit name="Pa/m5"><BaseUnit kg="1" m="-6" s="-2"/></Unit>
    <Unit name="Pa/m6"><BaseUnit kg="1" m="-7" s="-2"/></Unit>
    <Unit name="N/m^(n+1)"/>
    <Unit name="N/m^(n+2)"/>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="Angle"><Real quantity="Angle" unit="rad" displayUnit="deg"/></SimpleType>
    <SimpleType name="Force"><Real quantity="Force" unit="N"/></SimpleType>
    <SimpleType name="Length"><Real quantity="Length" unit="m"/></SimpleType>
    <SimpleType name="Pressure"><Real quantity="Pressure" unit="Pa"/></SimpleType>
    <SimpleType name="Ratio"><Real unit="1"/></SimpleType>
    <SimpleType name="Torque"><Real quantity="Torque" unit="N.m"/></SimpleType>
    <SimpleType name="BekkerKc"><Real quantity="BekkerCohesiveModulus" unit="N/m^(n+1)"/></SimpleType>
    <SimpleType name="BekkerKphi"><Real quantity="BekkerFrictionalModulus" unit="N/m^(n+2)"/></SimpleType>
    <SimpleType name="Poly0"><Real quantity="PressureSinkageCoefficient0" unit="Pa"/></SimpleType>
    <SimpleType name="Poly1"><Real quantity="PressureSinkageCoefficient1" unit="Pa/m"/></SimpleType>
    <SimpleType name="Poly2"><Real quantity="PressureSinkageCoefficient2" unit="Pa/m2"/></SimpleType>
    <SimpleType name="Poly3"><Real quantity="PressureSinkageCoefficient3" unit="Pa/m3"/></SimpleType>
    <SimpleType name="Poly4"><Real quantity="PressureSinkageCoefficient4" unit="Pa/m4"/></SimpleType>
    <SimpleType name="Poly5"><Real quantity="PressureSinkageCoefficient5" unit="Pa/m5"/></SimpleType>
    <SimpleType name="Poly6"><Real quantity="PressureSinkageCoefficient6" unit="Pa/m6"/></SimpleType>
    <!-- A named choice as an Integer type with its items in the description, not an FMI
         Enumeration: libcosim (Open Simulation Platform) ignores Enumeration variables. -->
    <SimpleType name="SinkageModel" description="bekker = 1 (p = (k_c/b + k_phi) Z^n), polynomial = 2 (p = sum poly_k Z^k, the paper's 6th-order fit)">
      <Integer min="1" max="2"/>
    </SimpleType>
    <SimpleType name="SlipLaw" description="continuous = 1 (eq. 6's shear displacement for every slip: continuous through i = 0), paper = 2 (eq. 6 for i &gt;= 0, eqs. 7-10 for i &lt; 0: jumps at i = 0)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="StressModel" description="paper = 1 (parabolic normal stress of eq. 5, static sinkage of eqs. 22-23), wongReece = 2 (Wong and Reece 1967 normal stress, sinkage from vertical equilibrium)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="SlipSinkage" description="none = 1 (sinkage independent of slip), lyasko = 2 (Lyasko 2010: Z = Z0 (1 + i)/(1 - 0.5 i) for i &gt; 0)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="CombinedSlip" description="paper = 1 (eqs. 13-14: tangential and lateral shear mobilised independently), resultant = 2 (one shear stress along the resultant shear displacement, bounded by c + sigma tan phi)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="BrakedStress" description="partI = 1 (Wong and Reece Part I for every slip), partII = 2 (Wong and Reece 1967 Part II, towed and braked wheels, for slip &lt; 0; under wheel.stressModel = wongReece)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="TireModel" description="rigid = 1 (the paper's rigid wheel), pneumatic = 2 (a tyre that flattens where the rigid wheel would exert more than p_i + p_c on the soil, docs/pneumatic_tire.md)"><Integer min="1" max="2"/></SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logEvents" description="lifecycle events (instantiate, state changes)"/>
    <Category name="logStatusWarning" description="warnings: clamped inputs, lifted-off wheel, sinkage limit"/>
    <Category name="logStatusError" description="errors: illegal calls, rejected values"/>
    <Category name="logAll" description="everything"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>

  <ModelVariables>
    <ScalarVariable name="normalLoad" valueReference="0" causality="input" variability="continuous" description="Normal load W on the wheel (W &lt;= 0: lifted off, zero forces)">
      <Real declaredType="Force" start="5000" min="-1e6" max="1e6"/>
    </ScalarVariable>
    <ScalarVariable name="slip" valueReference="1" causality="input" variability="continuous" description="Slip i = (V_c - V_f)/V_c: driving &gt; 0, braked or pushed &lt; 0">
      <Real declaredType="Ratio" start="0.1" min="-50" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="sideSlipAngle" valueReference="2" causality="input" variability="continuous" description="Side slip angle alpha of the wheel (|alpha| &lt;= 90 deg, 90 deg: sliding sideways)">
      <Real declaredType="Angle" start="0" min="-1.5707963267948966" max="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="tire.radius" valueReference="3" causality="parameter" variability="fixed" description="Wheel radius r">
      <Real declaredType="Length" start="0.55" min="0.01" max="5"/>
    </ScalarVariable>
    <ScalarVariable name="tire.width" valueReference="4" causality="parameter" variability="fixed" description="Wheel width b">
      <Real declaredType="Length" start="0.28" min="0.01" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="soil.cohesion" valueReference="5" causality="parameter" variability="tunable" description="Soil cohesion c">
      <Real declaredType="Pressure" start="4140" min="0" max="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="soil.frictionAngle" valueReference="6" causality="parameter" variability="tunable" description="Internal friction angle phi of the soil, in (0, 90 deg)">
      <Real declaredType="Angle" start="0.22689280275926285" min="0.01" max="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="soil.shearModulus" valueReference="7" causality="parameter" variability="tunable" description="Shear deformation modulus K (eq. (4)), &gt; 0; the paper chose 3.5 cm">
      <Real declaredType="Length" start="0.035" min="0.0001" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="soil.sinkageModel" valueReference="8" causality="parameter" variability="tunable" description="Pressure-sinkage law: bekker = 1, polynomial = 2">
      <Integer declaredType="SinkageModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="soil.kc" valueReference="9" causality="parameter" variability="tunable" description="Bekker cohesive modulus k_c">
      <Real declaredType="BekkerKc" start="13190"/>
    </ScalarVariable>
    <ScalarVariable name="soil.kphi" valueReference="10" causality="parameter" variability="tunable" description="Bekker frictional modulus k_phi">
      <Real declaredType="BekkerKphi" start="692150"/>
    </ScalarVariable>
    <ScalarVariable name="soil.n" valueReference="11" causality="parameter" variability="tunable" description="Bekker sinkage exponent n, &gt; 0">
      <Real declaredType="Ratio" start="0.5" min="0.01" max="5"/>
    </ScalarVariable>
    <ScalarVariable name="soil.poly0" valueReference="12" causality="parameter" variability="tunable" description="Coefficient of Z^0 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real declaredType="Poly0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="soil.poly1" valueReference="13" causality="parameter" variability="tunable" description="Coefficient of Z^1 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real declaredType="Poly1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="soil.poly2" valueReference="14" causality="parameter" variability="tunable" description="Coefficient of Z^2 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real declaredType="Poly2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="soil.poly3" valueReference="15" causality="parameter" variability="tunable" description="Coefficient of Z^3 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real declaredType="Poly3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="soil.poly4" valueReference="16" causality="parameter" variability="tunable" description="Coefficient of Z^4 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real declaredType="Poly4" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="soil.poly5" valueReference="17" causality="parameter" variability="tunable" description="Coefficient of Z^5 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real declaredType="Poly5" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="soil.poly6" valueReference="18" causality="parameter" variability="tunable" description="Coefficient of Z^6 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real declaredType="Poly6" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="soil.rutRecovery" valueReference="19" causality="parameter" variability="tunable" description="Rut recovery ratio a_w = (theta1 - theta2)/(2 theta1), in [0.5, 1] (0.5: exit angle 0)">
      <Real declaredType="Ratio" start="0.7" min="0.5" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="sinkage" valueReference="20" causality="output" variability="continuous" initial="calculated" description="Sinkage Z (at this slip under wheel.stressModel = wongReece or wheel.slipSinkage = lyasko), below the rut surface rutDepth the wheel meets (0 on virgin soil)">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <ScalarVariable name="entryAngle" valueReference="21" causality="output" variability="continuous" initial="calculated" description="Entry angle theta1 (from the rut surface rutDepth the wheel meets)">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="exitAngle" valueReference="22" causality="output" variability="continuous" initial="calculated" description="Exit angle theta2 (&lt;= 0)">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="transitionAngle" valueReference="23" causality="output" variability="continuous" initial="calculated" description="Transition angle theta0 (= theta1 when slip &gt;= 0; under wheel.slipLaw = continuous the angle where the shear turns from forward to backward, theta1 if none)">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="thrust" valueReference="24" causality="output" variability="continuous" initial="calculated" description="Thrust H">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <ScalarVariable name="rollingResistance" valueReference="25" causality="output" variability="continuous" initial="calculated" description="Rolling resistance R (&lt;= 0)">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <ScalarVariable name="tractiveForce" valueReference="26" causality="output" variability="continuous" initial="calculated" description="Tractive force F = H + R, forward positive">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <ScalarVariable name="lateralForce" valueReference="27" causality="output" variability="continuous" initial="calculated" description="Lateral force S, positive to the left of the wheel plane (opposes alpha)">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <ScalarVariable name="torque" valueReference="28" causality="output" variability="continuous" initial="calculated" description="Wheel torque T">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <ScalarVariable name="wheel.slipLaw" valueReference="29" causality="parameter" variability="tunable" description="Wheel-soil shear displacement law: continuous = 1 (default), paper = 2 (docs/wheel_soil_laws.md)">
      <Integer declaredType="SlipLaw" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wheel.stressModel" valueReference="30" causality="parameter" variability="tunable" description="Normal stress and sinkage model: paper = 1 (default), wongReece = 2">
      <Integer declaredType="StressModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wheel.maxStressC1" valueReference="31" causality="parameter" variability="tunable" description="Wong-Reece angle of maximum normal stress theta_m = (c1 + c2 i) theta1: c1 (c1 + c2 &lt; 1; the maximum 0.67 with c2 at its default)">
      <Real declaredType="Ratio" start="0.43" min="0" max="0.67"/>
    </ScalarVariable>
    <ScalarVariable name="wheel.maxStressC2" valueReference="32" causality="parameter" variability="tunable" description="Wong-Reece angle of maximum normal stress theta_m = (c1 + c2 i) theta1: c2 (c1 + c2 &lt; 1; the maximum 0.56 with c1 at its default)">
      <Real declaredType="Ratio" start="0.32" min="0" max="0.56"/>
    </ScalarVariable>
    <ScalarVariable name="wheel.slipSinkage" valueReference="33" causality="parameter" variability="tunable" description="Slip sinkage: none = 1 (default), lyasko = 2">
      <Integer declaredType="SlipSinkage" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wheel.combinedSlip" valueReference="34" causality="parameter" variability="tunable" description="Combined slip: paper = 1 (default, independent tangential and lateral shear), resultant = 2 (shear along the resultant shear displacement, docs/wheel_soil_laws.md)">
      <Integer declaredType="CombinedSlip" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wheel.brakedStress" valueReference="35" causality="parameter" variability="tunable" description="Wong-Reece stresses at slip &lt; 0 (wheel.stressModel = wongReece): partI = 1 (default, theta_m = (c1 + c2 i) theta1), partII = 2 (Wong and Reece 1967 Part II: theta_m = theta0, shear of eqs. 8-10)">
      <Integer declaredType="BrakedStress" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="longitudinalShearForce" valueReference="36" causality="output" variability="continuous" initial="calculated" description="Longitudinal shear force r b int tau_t cos(theta) (thrust without its normal-stress part behind bottom dead centre)">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <ScalarVariable name="contactNormalForce" valueReference="37" causality="output" variability="continuous" initial="calculated" description="Normal force on the rim N = r b int sigma">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <ScalarVariable name="shearCapacity" valueReference="38" causality="output" variability="continuous" initial="calculated" description="Mohr-Coulomb capacity of the contact r b int (c + sigma tan phi) = c A + N tan(phi); the resultant shear force stays below it under wheel.combinedSlip = resultant">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="tire.model" valueReference="39" causality="parameter" variability="tunable" description="Tire model: rigid = 1 (the paper's rigid wheel), pneumatic = 2 (flattens where the rigid wheel would exert more than inflation + carcass pressure, docs/pneumatic_tire.md)">
      <Integer declaredType="TireModel" start="1"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="tire.inflationPressure" valueReference="40" causality="parameter" variability="tunable" description="Inflation pressure p_i (tire.model = pneumatic)">
      <Real declaredType="Pressure" min="1000" max="1e13" start="120000.0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="tire.carcassPressure" valueReference="41" causality="parameter" variability="tunable" description="Carcass stiffness as a pressure p_c: the tire exerts at most p_i + p_c (tire.model = pneumatic)">
      <Real declaredType="Pressure" min="0" max="1e7" start="30000.0"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="deflection" valueReference="42" causality="output" variability="continuous" initial="calculated" description="Deflection of the flattened pneumatic tire (0 for the rigid wheel)">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="contactLength" valueReference="43" causality="output" variability="continuous" initial="calculated" description="Contact length along the contact arc">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="meanGroundPressure" valueReference="44" causality="output" variability="continuous" initial="calculated" description="Mean ground pressure W / (b contact length)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="priorSinkage" valueReference="45" causality="input" variability="continuous" description="Soil-bin second pass: the largest sinkage z_m the soil under the wheel carried in the passes before (the maxSinkage of the pass before; 0 with priorPressure = 0: virgin soil; docs/terrain_memory.md)">
      <Real declaredType="Length" start="0" min="0" max="5"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="priorPressure" valueReference="46" causality="input" variability="continuous" description="Soil-bin second pass: the largest pressure p_m the soil under the wheel carried in the passes before (the maxPressure of the pass before; 0: virgin soil); &gt; 0: the wheel reloads the soil along k_u = k_0 + A_u z_m (wheel.stressModel = paper)">
      <Real declaredType="Pressure" start="0" min="0" max="1e13"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="soil.reloadK0" valueReference="47" causality="parameter" variability="tunable" description="Repetitive loading: k_0 of the unloading and reloading stiffness k_u = k_0 + A_u z_m, read on soil a wheel loaded before (Tractor4WS: terrain.memory = on; RigidWheelSoil: priorPressure &gt; 0); k_0 and A_u not both 0">
      <Real unit="Pa/m" min="0.0" max="1e13" start="0.0"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="soil.reloadAu" valueReference="48" causality="parameter" variability="tunable" description="Repetitive loading: A_u of the unloading and reloading stiffness k_u = k_0 + A_u z_m, read on soil a wheel loaded before (Tractor4WS: terrain.memory = on; RigidWheelSoil: priorPressure &gt; 0); k_0 and A_u not both 0">
      <Real unit="Pa/m2" min="0.0" max="1e15" start="503000000.0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="rutDepth" valueReference="49" causality="output" variability="continuous" initial="calculated" description="Soil-bin second pass: the rut surface z_s = max(0, z_m - p_m / k_u) the earlier passes left, below the untouched surface ((TM3) of docs/terrain_memory.md; 0 on virgin soil and under wheel.stressModel = wongReece); sinkage is measured from it">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="maxSinkage" valueReference="50" causality="output" variability="continuous" initial="calculated" description="Soil-bin passes: the largest sinkage the soil carried after this pass, max(priorSinkage, rutDepth + sinkage) ((TM5)): the priorSinkage of the next pass">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="maxPressure" valueReference="51" causality="output" variability="continuous" initial="calculated" description="Soil-bin passes: the largest pressure the soil carried after this pass, max(priorPressure, p(rutDepth + sinkage)) ((TM5)): the priorPressure of the next pass">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="21" dependencies="1 46 47"/>
      <Unknown index="22" dependencies="1 46 47"/>
      <Unknown index="23" dependencies="1 46 47"/>
      <Unknown index="24" dependencies="1 46 47"/>
      <Unknown index="25" dependencies="1 2 46 47"/>
      <Unknown index="26" dependencies="1 2 46 47"/>
      <Unknown index="27" dependencies="1 2 46 47"/>
      <Unknown index="28" dependencies="1 2 3 46 47"/>
      <Unknown index="29" dependencies="1 2 46 47"/>
      <Unknown index="37" dependencies="1 2 46 47"/>
      <Unknown index="38" dependencies="1 2 46 47"/>
      <Unknown index="39" dependencies="1 2 46 47"/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies="1 46 47"/>
      <Unknown index="45" dependencies="1 46 47"/>
      <Unknown index="50" dependencies="46 47"/>
      <Unknown index="51" dependencies="1 46"/>
      <Unknown index="52" dependencies="1 46 47"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="21" dependencies="1 4 5 10 11 12 20 31 34 46 47 48 49"/>
      <Unknown index="22" dependencies="1 4 5 10 11 12 20 31 34 46 47 48 49"/>
      <Unknown index="23" dependencies="1 4 5 10 11 12 20 31 34 46 47 48 49"/>
      <Unknown index="24" dependencies="1 4 5 10 11 12 20 30 31 34 46 47 48 49"/>
      <Unknown index="25" dependencies="1 2 4 5 6 7 8 10 11 12 20 30 31 34 35 46 47 48 49"/>
      <Unknown index="26" dependencies="1 2 4 5 6 7 8 10 11 12 20 30 31 34 35 46 47 48 49"/>
      <Unknown index="27" dependencies="1 2 4 5 6 7 8 10 11 12 20 30 31 34 35 46 47 48 49"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 10 11 12 20 30 31 34 35 46 47 48 49"/>
      <Unknown index="29" dependencies="1 2 4 5 6 7 8 10 11 12 20 30 31 34 35 46 47 48 49"/>
      <Unknown index="37" dependencies="1 2 4 5 6 7 8 10 11 12 20 30 31 34 35 46 47 48 49"/>
      <Unknown index="38" dependencies="1 2 4 5 6 7 8 10 11 12 20 30 31 34 35 46 47 48 49"/>
      <Unknown index="39" dependencies="1 2 4 5 6 7 8 10 11 12 20 30 31 34 35 46 47 48 49"/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies="1 4 5 10 11 12 20 31 34 46 47 48 49"/>
      <Unknown index="45" dependencies="1 4 5 10 11 12 20 31 34 46 47 48 49"/>
      <Unknown index="50" dependencies="31 46 47 48 49"/>
      <Unknown index="51" dependencies="1 4 5 10 11 12 20 31 34 46 48 49"/>
      <Unknown index="52" dependencies="1 4 5 10 11 12 20 31 34 46 47 48 49"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
