<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Tractor4WS" guid="{8c4e3f7a-2b1d-4e5f-9a6b-7c8d9e0f1a2b}"
  description="4WD-4WS (and 2WS) farm tractor turning on soft paddy soil: Itoh, Oida &amp; Yamazaki, J. Terramechanics 36 (1999) 91-115, with Wong-Reece rigid-wheel soil stresses"
  author="The Tractor4WS authors" version="0.1.0"
  copyright="Copyright (c) 2026, the Tractor4WS authors" license="BSD-2-Clause (SPDX: BSD-2-Clause); the full text is documentation/LICENSE.txt in this FMU"
  generationTool="Tractor4WS (hand-written XML; C table generated from it by scripts/gen_vars.py)" generationDateAndTime="2026-12-15T00:00:00Z"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Tractor4WS" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="false" needsExecutionTool="false" canInterpolateInputs="false" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="fmi2_layer.c"/>
      <File name="fmu_core.c"/>
      <File name="Tractor4WS_model.c"/>
      <File name="tractor.c"/>
      <File name="terrain.c"/>
      <File name="soil_map.c"/>
      <File name="steering.c"/>
      <File name="driveline.c"/>
      <File name="wheel_soil.c"/>
      <File name="soil.c"/>
      <File name="tire.c"/>
      <File name="numerics.c"/>
      <File name="gauss_tables.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/></Unit>
    <Unit name="N/m^(n+1)"/>
    <Unit name="N/m^(n+2)"/>
    <Unit name="Pa/m"><BaseUnit kg="1" m="-2" s="-2"/></Unit>
    <Unit name="Pa/m2"><BaseUnit kg="1" m="-3" s="-2"/></Unit>
    <Unit name="Pa/m3"><BaseUnit kg="1" m="-4" s="-2"/></Unit>
    <Unit name="Pa/m4"><BaseUnit kg="1" m="-5" s="-2"/></Unit>
    <Unit name="Pa/m5"><BaseUnit kg="1" m="-6" s="-2"/></Unit>
    <Unit name="Pa/m6"><BaseUnit kg="1" m="-7" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
  </UnitDefinitions>
  <!-- Choices are Integer types with the items in their description, not FMI Enumerations:
         libcosim (Open Simulation Platform) ignores Enumeration variables, so a master there could
         not select 2WS. The values are those docs/variables.md gives the enumeration items. -->
  <TypeDefinitions>
    <SimpleType name="SteeringMode" description="twoWheel = 1 (2WS: front tires steer), fourWheel = 2 (4WS: rear tires steer too)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="Differential" description="equalThrust = 1 (equal left/right thrust, the paper), equalTorque = 2 (equal left/right torque)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="SinkageModel" description="bekker = 1 (p = (kc/b + kphi) Z^n), polynomial = 2 (p = sum poly_k Z^k)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="Scheme" description="paper = 1 (tire forces held through each step), consistent = 2 (forces at every Runge-Kutta stage)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="SlipLaw" description="continuous = 1 (eq. 6's shear displacement for every slip: continuous through i = 0), paper = 2 (eq. 6 for i &gt;= 0, eqs. 7-10 for i &lt; 0: jumps at i = 0)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="StressModel" description="paper = 1 (parabolic normal stress of eq. 5, static sinkage of eqs. 22-23), wongReece = 2 (Wong and Reece 1967 normal stress, sinkage from vertical equilibrium)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="SlipSinkage" description="none = 1 (sinkage independent of slip), lyasko = 2 (Lyasko 2010: Z = Z0 (1 + i)/(1 - 0.5 i) for i &gt; 0)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="InitialState" description="paper = 1 (the steady turn of the initial steering input at the nominal speed, eqs. 31-33), straight = 2 (straight ahead at the nominal speed, no side slip, no yaw), rest = 3 (standing still)"><Integer min="1" max="3"/></SimpleType>
    <SimpleType name="CombinedSlip" description="paper = 1 (eqs. 13-14: tangential and lateral shear mobilised independently), resultant = 2 (one shear stress along the resultant shear displacement, bounded by c + sigma tan phi)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="BrakedStress" description="partI = 1 (Wong and Reece Part I for every slip), partII = 2 (Wong and Reece 1967 Part II, towed and braked wheels, for slip &lt; 0; under wheel.stressModel = wongReece)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="TireModel" description="rigid = 1 (the paper's rigid wheel), pneumatic = 2 (a tyre that flattens where the rigid wheel would exert more than p_i + p_c on the soil, docs/pneumatic_tire.md)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="TerrainMemory" description="off = 1 (every wheel on virgin soil at every step: the paper), on = 2 (the field remembers each wheel's rut and loading: ruts and repetitive loading across wheels and passes, docs/terrain_memory.md)"><Integer min="1" max="2"/></SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events and notes"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Calls that return fmi2Error"/>
    <Category name="logAll" description="Everything"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="steeringWheelAngle" valueReference="0" causality="input" variability="continuous" description="Steering wheel angle theta_sw; &lt; 0 turns left, as in the paper (clamped to steering.lock with a warning)">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="nominalSpeed" valueReference="1" causality="input" variability="continuous" description="Theoretical forward speed v_n set by engine and gear (the paper's forward speed input); &lt; 0 is the reverse gear">
      <Real unit="m/s" min="-10.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="hitch.forceX" valueReference="2" causality="input" variability="continuous" description="Implement force on the tractor at the hitch, vehicle x (a drawbar pull is negative)">
      <Real unit="N" min="-50000.0" max="50000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="hitch.forceY" valueReference="3" causality="input" variability="continuous" description="Implement force on the tractor at the hitch, vehicle y">
      <Real unit="N" min="-50000.0" max="50000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="steeringMode" valueReference="4" causality="parameter" variability="fixed" description="Steering system: twoWheel = 1 (2WS), fourWheel = 2 (4WS)">
      <Integer declaredType="SteeringMode" start="2"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="vehicle.mass" valueReference="5" causality="parameter" variability="fixed" description="Tractor mass m">
      <Real unit="kg" min="100.0" max="100000.0" start="1900.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="vehicle.yawInertia" valueReference="6" causality="parameter" variability="fixed" description="Yaw moment of inertia I about the CG">
      <Real unit="kg.m2" min="10.0" max="1000000.0" start="1500.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="vehicle.wheelbase" valueReference="7" causality="parameter" variability="fixed" description="Wheelbase L">
      <Real unit="m" min="0.5" max="20.0" start="1.7"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="vehicle.cgRatio" valueReference="8" causality="parameter" variability="fixed" description="Location of the CG: l_f/L, in (0, 1) (paper section 5.3)">
      <Real unit="1" min="0.05" max="0.95" start="0.45"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="vehicle.cgHeight" valueReference="9" causality="parameter" variability="fixed" description="CG height h above ground">
      <Real unit="m" min="0.0" max="10.0" start="0.7"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="vehicle.treadFront" valueReference="10" causality="parameter" variability="fixed" description="Front tread t_f">
      <Real unit="m" min="0.3" max="10.0" start="1.1"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="vehicle.treadRear" valueReference="11" causality="parameter" variability="fixed" description="Rear tread t_r">
      <Real unit="m" min="0.3" max="10.0" start="1.1"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="vehicle.rollShareFront" valueReference="12" causality="parameter" variability="fixed" description="Share lambda_f of the lateral load transfer taken by the front axle (0: pivoted front axle)">
      <Real unit="1" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="vehicle.ptoOffset" valueReference="13" causality="parameter" variability="fixed" description="Distance from the CG back to the PTO shaft end">
      <Real unit="m" min="0.0" max="20.0" start="1.35"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="hitch.offset" valueReference="14" causality="parameter" variability="fixed" description="Distance from the CG back to the hitch point">
      <Real unit="m" min="0.0" max="20.0" start="1.2"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="hitch.height" valueReference="15" causality="parameter" variability="fixed" description="Hitch point height above ground">
      <Real unit="m" min="0.0" max="10.0" start="0.4"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="tire.front.radius" valueReference="16" causality="parameter" variability="fixed" description="Front tire radius r_f">
      <Real unit="m" min="0.1" max="5.0" start="0.4"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="tire.front.width" valueReference="17" causality="parameter" variability="fixed" description="Front tire width b_f">
      <Real unit="m" min="0.05" max="5.0" start="0.2"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="tire.rear.radius" valueReference="18" causality="parameter" variability="fixed" description="Rear tire radius r_r">
      <Real unit="m" min="0.1" max="5.0" start="0.55"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="tire.rear.width" valueReference="19" causality="parameter" variability="fixed" description="Rear tire width b_r">
      <Real unit="m" min="0.05" max="5.0" start="0.28"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="driveline.leadRatio" valueReference="20" causality="parameter" variability="fixed" description="Front-wheel lead ratio kappa = (RAT_f r_f)/(RAT_r r_r) (eq. 25)">
      <Real unit="1" min="0.5" max="2.0" start="1.02"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="driveline.differential" valueReference="21" causality="parameter" variability="fixed" description="Open differential rule: equalThrust = 1 (the paper; equal torque where no thrust root), equalTorque = 2">
      <Integer declaredType="Differential" start="1"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="steering.ratio" valueReference="22" causality="parameter" variability="fixed" description="Overall steering ratio N_s: delta_f = theta_sw / N_s">
      <Real unit="1" min="0.1" max="1000.0" start="9.0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="steering.rearGain" valueReference="23" causality="parameter" variability="fixed" description="Rear/front mean angle ratio k_r near straight ahead (4WS)">
      <Real unit="1" min="-5.0" max="5.0" start="0.25"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="steering.phaseChangeAngle" valueReference="24" causality="parameter" variability="fixed" description="Steering wheel angle theta_c where the rear tires change from in phase to opposite phase (4WS)">
      <Real unit="rad" displayUnit="deg" min="0.01" max="100.0" start="3.490658503988659"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="steering.lock" valueReference="25" causality="parameter" variability="fixed" description="Largest steering wheel angle; beyond it the lock is used and a warning logged">
      <Real unit="rad" displayUnit="deg" min="0.1" max="100.0" start="7.853981633974483"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="soil.cohesion" valueReference="26" causality="parameter" variability="tunable" description="Soil cohesion c">
      <Real unit="Pa" min="0.0" max="1000000.0" start="4140.0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="soil.frictionAngle" valueReference="27" causality="parameter" variability="tunable" description="Internal friction angle phi of the soil, in (0, 90 deg)">
      <Real unit="rad" displayUnit="deg" min="0.01" max="1.2" start="0.22689280275926285"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="soil.shearModulus" valueReference="28" causality="parameter" variability="tunable" description="Shear deformation modulus K (eq. (4)), &gt; 0; the paper chose 3.5 cm">
      <Real unit="m" min="0.0001" max="10.0" start="0.035"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="soil.sinkageModel" valueReference="29" causality="parameter" variability="tunable" description="Pressure-sinkage law: bekker = 1, polynomial = 2">
      <Integer declaredType="SinkageModel" start="1"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="soil.kc" valueReference="30" causality="parameter" variability="tunable" description="Bekker cohesive modulus k_c">
      <Real unit="N/m^(n+1)" min="0.0" max="1000000000.0" start="13190.0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="soil.kphi" valueReference="31" causality="parameter" variability="tunable" description="Bekker frictional modulus k_phi">
      <Real unit="N/m^(n+2)" min="0.0" max="10000000000.0" start="692150.0"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="soil.n" valueReference="32" causality="parameter" variability="tunable" description="Bekker sinkage exponent n, &gt; 0">
      <Real unit="1" min="0.01" max="5.0" start="0.5"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="soil.poly0" valueReference="33" causality="parameter" variability="tunable" description="Coefficient of Z^0 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real unit="Pa" start="0.0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="soil.poly1" valueReference="34" causality="parameter" variability="tunable" description="Coefficient of Z^1 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real unit="Pa/m" start="0.0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="soil.poly2" valueReference="35" causality="parameter" variability="tunable" description="Coefficient of Z^2 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real unit="Pa/m2" start="0.0"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="soil.poly3" valueReference="36" causality="parameter" variability="tunable" description="Coefficient of Z^3 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real unit="Pa/m3" start="0.0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="soil.poly4" valueReference="37" causality="parameter" variability="tunable" description="Coefficient of Z^4 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real unit="Pa/m4" start="0.0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="soil.poly5" valueReference="38" causality="parameter" variability="tunable" description="Coefficient of Z^5 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real unit="Pa/m5" start="0.0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="soil.poly6" valueReference="39" causality="parameter" variability="tunable" description="Coefficient of Z^6 in the polynomial pressure-sinkage law p(Z) = sum poly_k Z^k">
      <Real unit="Pa/m6" start="0.0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="soil.rutRecovery" valueReference="40" causality="parameter" variability="tunable" description="Rut recovery ratio a_w = (theta1 - theta2)/(2 theta1), in [0.5, 1] (0.5: exit angle 0)">
      <Real unit="1" min="0.5" max="1.0" start="0.7"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="solver.stepSize" valueReference="41" causality="parameter" variability="fixed" description="Internal Runge-Kutta-Gill step; a doStep is split into steps of at most this">
      <Real unit="s" min="0.0001" max="1.0" start="0.01"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="solver.scheme" valueReference="42" causality="parameter" variability="fixed" description="Time scheme: paper = 1 (tire forces held through each step, as in the paper), consistent = 2 (forces re-evaluated at every Runge-Kutta stage)">
      <Integer declaredType="Scheme" start="1"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="speed" valueReference="43" causality="output" variability="continuous" description="Speed V of the CG">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="sideSlipAngle" valueReference="44" causality="output" variability="continuous" description="Side slip angle beta of the CG (&gt; 0: velocity left of the x axis)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="yawRate" valueReference="45" causality="output" variability="continuous" description="Yaw rate omega (&gt; 0 counter-clockwise)">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="turningRadius" valueReference="46" causality="output" variability="continuous" description="Turning radius of the CG V/|omega| (1e6 m when omega ~ 0)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="turningCentre.x" valueReference="47" causality="output" variability="continuous" description="Turning centre x_c in vehicle axes (eqs. 36-37)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="turningCentre.y" valueReference="48" causality="output" variability="continuous" description="Turning centre y_c in vehicle axes (eqs. 36-37)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="acceleration.x" valueReference="49" causality="output" variability="continuous" description="Acceleration a_x of the CG, vehicle axes">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="acceleration.y" valueReference="50" causality="output" variability="continuous" description="Acceleration a_y of the CG, vehicle axes">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="position.x" valueReference="51" causality="output" variability="continuous" description="CG position X, ground axes">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="position.y" valueReference="52" causality="output" variability="continuous" description="CG position Y, ground axes">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="heading" valueReference="53" causality="output" variability="continuous" description="Heading psi">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="pto.x" valueReference="54" causality="output" variability="continuous" description="PTO shaft end X, ground axes">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="pto.y" valueReference="55" causality="output" variability="continuous" description="PTO shaft end Y, ground axes">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="hitch.velocityX" valueReference="56" causality="output" variability="continuous" description="Hitch point velocity, vehicle x (for an implement model)">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="hitch.velocityY" valueReference="57" causality="output" variability="continuous" description="Hitch point velocity, vehicle y (for an implement model)">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="tire.fl.steerAngle" valueReference="58" causality="output" variability="continuous" description="Front left tire: steer angle delta (&gt; 0 clockwise)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="tire.fl.sideSlipAngle" valueReference="59" causality="output" variability="continuous" description="Front left tire: side slip angle alpha">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="tire.fl.slip" valueReference="60" causality="output" variability="continuous" description="Front left tire: slip i">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="tire.fl.normalLoad" valueReference="61" causality="output" variability="continuous" description="Front left tire: normal load W">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="tire.fl.thrust" valueReference="62" causality="output" variability="continuous" description="Front left tire: thrust H">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="tire.fl.rollingResistance" valueReference="63" causality="output" variability="continuous" description="Front left tire: rolling resistance R, against the wheel's travel (Front left tire: rolling resistance R (&lt;= 0)lt;= 0 travelling forward, Front left tire: rolling resistance R (&lt;= 0)gt;= 0 backward, 0 at rest)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="tire.fl.tractiveForce" valueReference="64" causality="output" variability="continuous" description="Front left tire: tractive force F = H + R">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="tire.fl.lateralForce" valueReference="65" causality="output" variability="continuous" description="Front left tire: lateral force S (&gt; 0 to the left)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="tire.fl.sinkage" valueReference="66" causality="output" variability="continuous" description="Front left tire: sinkage Z">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="tire.fl.entryAngle" valueReference="67" causality="output" variability="continuous" description="Front left tire: entry angle theta1">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="tire.fl.exitAngle" valueReference="68" causality="output" variability="continuous" description="Front left tire: exit angle theta2">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="tire.fl.torque" valueReference="69" causality="output" variability="continuous" description="Front left tire: wheel torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="tire.fr.steerAngle" valueReference="70" causality="output" variability="continuous" description="Front right tire: steer angle delta (&gt; 0 clockwise)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="tire.fr.sideSlipAngle" valueReference="71" causality="output" variability="continuous" description="Front right tire: side slip angle alpha">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="tire.fr.slip" valueReference="72" causality="output" variability="continuous" description="Front right tire: slip i">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="tire.fr.normalLoad" valueReference="73" causality="output" variability="continuous" description="Front right tire: normal load W">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="tire.fr.thrust" valueReference="74" causality="output" variability="continuous" description="Front right tire: thrust H">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="tire.fr.rollingResistance" valueReference="75" causality="output" variability="continuous" description="Front right tire: rolling resistance R, against the wheel's travel (Front right tire: rolling resistance R (&lt;= 0)lt;= 0 travelling forward, Front right tire: rolling resistance R (&lt;= 0)gt;= 0 backward, 0 at rest)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="tire.fr.tractiveForce" valueReference="76" causality="output" variability="continuous" description="Front right tire: tractive force F = H + R">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="tire.fr.lateralForce" valueReference="77" causality="output" variability="continuous" description="Front right tire: lateral force S (&gt; 0 to the left)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="tire.fr.sinkage" valueReference="78" causality="output" variability="continuous" description="Front right tire: sinkage Z">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="tire.fr.entryAngle" valueReference="79" causality="output" variability="continuous" description="Front right tire: entry angle theta1">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="tire.fr.exitAngle" valueReference="80" causality="output" variability="continuous" description="Front right tire: exit angle theta2">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="tire.fr.torque" valueReference="81" causality="output" variability="continuous" description="Front right tire: wheel torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="tire.rl.steerAngle" valueReference="82" causality="output" variability="continuous" description="Rear left tire: steer angle delta (&gt; 0 clockwise)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="tire.rl.sideSlipAngle" valueReference="83" causality="output" variability="continuous" description="Rear left tire: side slip angle alpha">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="tire.rl.slip" valueReference="84" causality="output" variability="continuous" description="Rear left tire: slip i">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="tire.rl.normalLoad" valueReference="85" causality="output" variability="continuous" description="Rear left tire: normal load W">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="tire.rl.thrust" valueReference="86" causality="output" variability="continuous" description="Rear left tire: thrust H">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="tire.rl.rollingResistance" valueReference="87" causality="output" variability="continuous" description="Rear left tire: rolling resistance R, against the wheel's travel (Rear left tire: rolling resistance R (&lt;= 0)lt;= 0 travelling forward, Rear left tire: rolling resistance R (&lt;= 0)gt;= 0 backward, 0 at rest)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="tire.rl.tractiveForce" valueReference="88" causality="output" variability="continuous" description="Rear left tire: tractive force F = H + R">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="tire.rl.lateralForce" valueReference="89" causality="output" variability="continuous" description="Rear left tire: lateral force S (&gt; 0 to the left)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="tire.rl.sinkage" valueReference="90" causality="output" variability="continuous" description="Rear left tire: sinkage Z">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="tire.rl.entryAngle" valueReference="91" causality="output" variability="continuous" description="Rear left tire: entry angle theta1">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="tire.rl.exitAngle" valueReference="92" causality="output" variability="continuous" description="Rear left tire: exit angle theta2">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="tire.rl.torque" valueReference="93" causality="output" variability="continuous" description="Rear left tire: wheel torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="tire.rr.steerAngle" valueReference="94" causality="output" variability="continuous" description="Rear right tire: steer angle delta (&gt; 0 clockwise)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="tire.rr.sideSlipAngle" valueReference="95" causality="output" variability="continuous" description="Rear right tire: side slip angle alpha">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="tire.rr.slip" valueReference="96" causality="output" variability="continuous" description="Rear right tire: slip i">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="tire.rr.normalLoad" valueReference="97" causality="output" variability="continuous" description="Rear right tire: normal load W">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="tire.rr.thrust" valueReference="98" causality="output" variability="continuous" description="Rear right tire: thrust H">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="tire.rr.rollingResistance" valueReference="99" causality="output" variability="continuous" description="Rear right tire: rolling resistance R, against the wheel's travel (Rear right tire: rolling resistance R (&lt;= 0)lt;= 0 travelling forward, Rear right tire: rolling resistance R (&lt;= 0)gt;= 0 backward, 0 at rest)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="tire.rr.tractiveForce" valueReference="100" causality="output" variability="continuous" description="Rear right tire: tractive force F = H + R">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="tire.rr.lateralForce" valueReference="101" causality="output" variability="continuous" description="Rear right tire: lateral force S (&gt; 0 to the left)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="tire.rr.sinkage" valueReference="102" causality="output" variability="continuous" description="Rear right tire: sinkage Z">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="tire.rr.entryAngle" valueReference="103" causality="output" variability="continuous" description="Rear right tire: entry angle theta1">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="tire.rr.exitAngle" valueReference="104" causality="output" variability="continuous" description="Rear right tire: exit angle theta2">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="tire.rr.torque" valueReference="105" causality="output" variability="continuous" description="Rear right tire: wheel torque">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="derivative.speed" valueReference="106" causality="output" variability="continuous" description="DV/dt at the current state (eq. 35); 0 at steady state">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="derivative.sideSlipAngle" valueReference="107" causality="output" variability="continuous" description="Dbeta/dt at the current state (eq. 35); 0 at steady state">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="derivative.yawRate" valueReference="108" causality="output" variability="continuous" description="Domega/dt at the current state (eq. 35); 0 at steady state">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="force.x" valueReference="109" causality="output" variability="continuous" description="Sum of tire and hitch forces, vehicle x (right side of eq. 1)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="force.y" valueReference="110" causality="output" variability="continuous" description="Sum of tire and hitch forces, vehicle y (right side of eq. 2)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 112 -->
    <ScalarVariable name="moment.z" valueReference="111" causality="output" variability="continuous" description="Sum of yaw moments about the CG (right side of eq. 3)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 113 -->
    <ScalarVariable name="status.wheelLiftOff" valueReference="112" causality="output" variability="discrete" description="True while a wheel carries no load (W &lt;= 0; its partner carries the axle load, the four loads still sum to m g)">
      <Boolean/>
    </ScalarVariable>
    <!-- 114 -->
    <ScalarVariable name="status.equalTorqueFallback" valueReference="113" causality="output" variability="discrete" description="True when an axle had no equal-thrust slip root in the last step (a sign change across a jump of the wheel law is no root) and was solved by equal torque">
      <Boolean/>
    </ScalarVariable>
    <!-- 115 -->
    <ScalarVariable name="status.slipSaturated" valueReference="114" causality="output" variability="discrete" description="True when a slip reached the edge of its legal range in the last step">
      <Boolean/>
    </ScalarVariable>
    <!-- 116 -->
    <ScalarVariable name="wheel.slipLaw" valueReference="115" causality="parameter" variability="tunable" description="Wheel-soil shear displacement law: continuous = 1 (default), paper = 2 (docs/wheel_soil_laws.md)">
      <Integer declaredType="SlipLaw" start="1"/>
    </ScalarVariable>
    <!-- 117 -->
    <ScalarVariable name="wheel.stressModel" valueReference="116" causality="parameter" variability="tunable" description="Normal stress and sinkage model: paper = 1 (default), wongReece = 2">
      <Integer declaredType="StressModel" start="1"/>
    </ScalarVariable>
    <!-- 118 -->
    <ScalarVariable name="wheel.maxStressC1" valueReference="117" causality="parameter" variability="tunable" description="Wong-Reece angle of maximum normal stress theta_m = (c1 + c2 i) theta1: c1 (c1 + c2 &lt; 1; the maximum 0.67 with c2 at its default)">
      <Real unit="1" start="0.43" min="0" max="0.67"/>
    </ScalarVariable>
    <!-- 119 -->
    <ScalarVariable name="wheel.maxStressC2" valueReference="118" causality="parameter" variability="tunable" description="Wong-Reece angle of maximum normal stress theta_m = (c1 + c2 i) theta1: c2 (c1 + c2 &lt; 1; the maximum 0.56 with c1 at its default)">
      <Real unit="1" start="0.32" min="0" max="0.56"/>
    </ScalarVariable>
    <!-- 120 -->
    <ScalarVariable name="wheel.slipSinkage" valueReference="119" causality="parameter" variability="tunable" description="Slip sinkage: none = 1 (default), lyasko = 2">
      <Integer declaredType="SlipSinkage" start="1"/>
    </ScalarVariable>
    <!-- 121 -->
    <ScalarVariable name="initialState" valueReference="120" causality="parameter" variability="fixed" description="Start state: paper = 1 (the steady turn of the initial steering input at the nominal speed, the paper's start), straight = 2 (straight ahead at the nominal speed), rest = 3 (standing still)">
      <Integer declaredType="InitialState" start="1"/>
    </ScalarVariable>
    <!-- 122 -->
    <ScalarVariable name="wheel.combinedSlip" valueReference="121" causality="parameter" variability="tunable" description="Combined slip: paper = 1 (default, independent tangential and lateral shear), resultant = 2 (shear along the resultant shear displacement, docs/wheel_soil_laws.md)">
      <Integer declaredType="CombinedSlip" start="1"/>
    </ScalarVariable>
    <!-- 123 -->
    <ScalarVariable name="wheel.brakedStress" valueReference="122" causality="parameter" variability="tunable" description="Wong-Reece stresses at slip &lt; 0 (wheel.stressModel = wongReece): partI = 1 (default, theta_m = (c1 + c2 i) theta1), partII = 2 (Wong and Reece 1967 Part II: theta_m = theta0, shear of eqs. 8-10)">
      <Integer declaredType="BrakedStress" start="1"/>
    </ScalarVariable>
    <!-- 124 -->
    <ScalarVariable name="tire.model" valueReference="123" causality="parameter" variability="tunable" description="Tire model of all four tires: rigid = 1 (the paper's rigid wheel), pneumatic = 2 (flattens where the rigid wheel would exert more than inflation + carcass pressure; pressures per axle, tunable as with a central tyre inflation system; docs/pneumatic_tire.md)">
      <Integer declaredType="TireModel" start="1"/>
    </ScalarVariable>
    <!-- 125 -->
    <ScalarVariable name="tire.front.inflationPressure" valueReference="124" causality="parameter" variability="tunable" description="Front tire inflation pressure p_i (tire.model = pneumatic)">
      <Real unit="Pa" min="1000" max="1e13" start="200000.0"/>
    </ScalarVariable>
    <!-- 126 -->
    <ScalarVariable name="tire.front.carcassPressure" valueReference="125" causality="parameter" variability="tunable" description="Front tire carcass stiffness as a pressure p_c: the tire exerts at most p_i + p_c (tire.model = pneumatic)">
      <Real unit="Pa" min="0" max="1e7" start="30000.0"/>
    </ScalarVariable>
    <!-- 127 -->
    <ScalarVariable name="tire.rear.inflationPressure" valueReference="126" causality="parameter" variability="tunable" description="Rear tire inflation pressure p_i (tire.model = pneumatic)">
      <Real unit="Pa" min="1000" max="1e13" start="120000.0"/>
    </ScalarVariable>
    <!-- 128 -->
    <ScalarVariable name="tire.rear.carcassPressure" valueReference="127" causality="parameter" variability="tunable" description="Rear tire carcass stiffness as a pressure p_c: the tire exerts at most p_i + p_c (tire.model = pneumatic)">
      <Real unit="Pa" min="0" max="1e7" start="30000.0"/>
    </ScalarVariable>
    <!-- 129 -->
    <ScalarVariable name="tire.fl.deflection" valueReference="128" causality="output" variability="continuous" description="Front left tire: deflection of the flattened pneumatic tire (0 for the rigid wheel)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 130 -->
    <ScalarVariable name="tire.fl.contactLength" valueReference="129" causality="output" variability="continuous" description="Front left tire: contact length along the contact arc">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 131 -->
    <ScalarVariable name="tire.fl.meanGroundPressure" valueReference="130" causality="output" variability="continuous" description="Front left tire: mean ground pressure W / (b contact length)">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- 132 -->
    <ScalarVariable name="tire.fr.deflection" valueReference="131" causality="output" variability="continuous" description="Front right tire: deflection of the flattened pneumatic tire (0 for the rigid wheel)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 133 -->
    <ScalarVariable name="tire.fr.contactLength" valueReference="132" causality="output" variability="continuous" description="Front right tire: contact length along the contact arc">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 134 -->
    <ScalarVariable name="tire.fr.meanGroundPressure" valueReference="133" causality="output" variability="continuous" description="Front right tire: mean ground pressure W / (b contact length)">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- 135 -->
    <ScalarVariable name="tire.rl.deflection" valueReference="134" causality="output" variability="continuous" description="Rear left tire: deflection of the flattened pneumatic tire (0 for the rigid wheel)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 136 -->
    <ScalarVariable name="tire.rl.contactLength" valueReference="135" causality="output" variability="continuous" description="Rear left tire: contact length along the contact arc">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 137 -->
    <ScalarVariable name="tire.rl.meanGroundPressure" valueReference="136" causality="output" variability="continuous" description="Rear left tire: mean ground pressure W / (b contact length)">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- 138 -->
    <ScalarVariable name="tire.rr.deflection" valueReference="137" causality="output" variability="continuous" description="Rear right tire: deflection of the flattened pneumatic tire (0 for the rigid wheel)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 139 -->
    <ScalarVariable name="tire.rr.contactLength" valueReference="138" causality="output" variability="continuous" description="Rear right tire: contact length along the contact arc">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 140 -->
    <ScalarVariable name="tire.rr.meanGroundPressure" valueReference="139" causality="output" variability="continuous" description="Rear right tire: mean ground pressure W / (b contact length)">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- 141 -->
    <ScalarVariable name="terrain.memory" valueReference="140" causality="parameter" variability="fixed" description="Terrain memory: off = 1 (default: every wheel on virgin soil, the paper), on = 2 (each wheel leaves a rut and its loading in ground coordinates; a wheel on trafficked soil reloads along Wong's repetitive-loading line, docs/terrain_memory.md)">
      <Integer declaredType="TerrainMemory" start="1"/>
    </ScalarVariable>
    <!-- 142 -->
    <ScalarVariable name="terrain.cellSize" valueReference="141" causality="parameter" variability="fixed" description="Terrain memory: side of a square cell of the field's memory (terrain.memory = on)">
      <Real unit="m" min="0.005" max="0.5" start="0.05"/>
    </ScalarVariable>
    <!-- 143 -->
    <ScalarVariable name="terrain.maxCells" valueReference="142" causality="parameter" variability="fixed" description="Terrain memory: cells kept at most (the cap; at the cap the half farthest from the tractor is forgotten, said once as a warning); 16 bytes per cell in a table of 4/3 maxCells slots, allocated at the end of initialization (terrain.memory = on)">
      <Integer min="16" max="16777216" start="1000000"/>
    </ScalarVariable>
    <!-- 144 -->
    <ScalarVariable name="soil.reloadK0" valueReference="143" causality="parameter" variability="fixed" description="Repetitive loading: k_0 of the unloading and reloading stiffness k_u = k_0 + A_u z_m, read on soil a wheel loaded before (Tractor4WS: terrain.memory = on; RigidWheelSoil: priorPressure &gt; 0); k_0 and A_u not both 0">
      <Real unit="Pa/m" min="0.0" max="1e13" start="0.0"/>
    </ScalarVariable>
    <!-- 145 -->
    <ScalarVariable name="soil.reloadAu" valueReference="144" causality="parameter" variability="fixed" description="Repetitive loading: A_u of the unloading and reloading stiffness k_u = k_0 + A_u z_m, read on soil a wheel loaded before (Tractor4WS: terrain.memory = on; RigidWheelSoil: priorPressure &gt; 0); k_0 and A_u not both 0">
      <Real unit="Pa/m2" min="0.0" max="1e15" start="503000000.0"/>
    </ScalarVariable>
    <!-- 146 -->
    <ScalarVariable name="tire.fl.rutDepth" valueReference="145" causality="output" variability="continuous" description="Front left tire: terrain memory: mean rut surface under the tire's footprint ahead of it (the rebound rut of earlier wheels, (TM3) of docs/terrain_memory.md; 0 with terrain.memory = off)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 147 -->
    <ScalarVariable name="tire.fl.traffickedFraction" valueReference="146" causality="output" variability="continuous" description="Front left tire: terrain memory: share of the tire's footprint on trafficked soil (0 with terrain.memory = off)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 148 -->
    <ScalarVariable name="tire.fr.rutDepth" valueReference="147" causality="output" variability="continuous" description="Front right tire: terrain memory: mean rut surface under the tire's footprint ahead of it (the rebound rut of earlier wheels, (TM3) of docs/terrain_memory.md; 0 with terrain.memory = off)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 149 -->
    <ScalarVariable name="tire.fr.traffickedFraction" valueReference="148" causality="output" variability="continuous" description="Front right tire: terrain memory: share of the tire's footprint on trafficked soil (0 with terrain.memory = off)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 150 -->
    <ScalarVariable name="tire.rl.rutDepth" valueReference="149" causality="output" variability="continuous" description="Rear left tire: terrain memory: mean rut surface under the tire's footprint ahead of it (the rebound rut of earlier wheels, (TM3) of docs/terrain_memory.md; 0 with terrain.memory = off)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 151 -->
    <ScalarVariable name="tire.rl.traffickedFraction" valueReference="150" causality="output" variability="continuous" description="Rear left tire: terrain memory: share of the tire's footprint on trafficked soil (0 with terrain.memory = off)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 152 -->
    <ScalarVariable name="tire.rr.rutDepth" valueReference="151" causality="output" variability="continuous" description="Rear right tire: terrain memory: mean rut surface under the tire's footprint ahead of it (the rebound rut of earlier wheels, (TM3) of docs/terrain_memory.md; 0 with terrain.memory = off)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 153 -->
    <ScalarVariable name="tire.rr.traffickedFraction" valueReference="152" causality="output" variability="continuous" description="Rear right tire: terrain memory: share of the tire's footprint on trafficked soil (0 with terrain.memory = off)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 154 -->
    <ScalarVariable name="terrain.cellCount" valueReference="153" causality="output" variability="discrete" description="Terrain memory: cells the field's memory holds now (at most terrain.maxCells; 0 with terrain.memory = off)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 155 -->
    <ScalarVariable name="soil.map" valueReference="154" causality="parameter" variability="fixed" description="Soil map: a text file of a grid of soil sets over the field (cell size, origin, sets of soil.* values; docs/soil_map.md), relative to the working directory, read at initialization; each wheel stands on the set of the cell under it, elsewhere on the soil.* values; empty: the soil.* values everywhere">
      <String start=""/>
    </ScalarVariable>
    <!-- 156 -->
    <ScalarVariable name="tire.fl.soilIndex" valueReference="155" causality="output" variability="discrete" description="Front left tire: soil map: the set under the tire (1, 2, ...: the sets of soil.map in their order; 0: the soil.* values, always with soil.map empty)">
      <Integer/>
    </ScalarVariable>
    <!-- 157 -->
    <ScalarVariable name="tire.fr.soilIndex" valueReference="156" causality="output" variability="discrete" description="Front right tire: soil map: the set under the tire (1, 2, ...: the sets of soil.map in their order; 0: the soil.* values, always with soil.map empty)">
      <Integer/>
    </ScalarVariable>
    <!-- 158 -->
    <ScalarVariable name="tire.rl.soilIndex" valueReference="157" causality="output" variability="discrete" description="Rear left tire: soil map: the set under the tire (1, 2, ...: the sets of soil.map in their order; 0: the soil.* values, always with soil.map empty)">
      <Integer/>
    </ScalarVariable>
    <!-- 159 -->
    <ScalarVariable name="tire.rr.soilIndex" valueReference="158" causality="output" variability="discrete" description="Rear right tire: soil map: the set under the tire (1, 2, ...: the sets of soil.map in their order; 0: the soil.* values, always with soil.map empty)">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies="1 2 3 4"/>
      <Unknown index="51" dependencies="1 2 3 4"/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies="1"/>
      <Unknown index="60" dependencies="1"/>
      <Unknown index="61" dependencies="1 2 3 4"/>
      <Unknown index="62" dependencies="3 4"/>
      <Unknown index="63" dependencies="1 2 3 4"/>
      <Unknown index="64" dependencies="1 2 3 4"/>
      <Unknown index="65" dependencies="1 2 3 4"/>
      <Unknown index="66" dependencies="1 2 3 4"/>
      <Unknown index="67" dependencies="1 2 3 4"/>
      <Unknown index="68" dependencies="1 2 3 4"/>
      <Unknown index="69" dependencies="1 2 3 4"/>
      <Unknown index="70" dependencies="1 2 3 4"/>
      <Unknown index="71" dependencies="1"/>
      <Unknown index="72" dependencies="1"/>
      <Unknown index="73" dependencies="1 2 3 4"/>
      <Unknown index="74" dependencies="3 4"/>
      <Unknown index="75" dependencies="1 2 3 4"/>
      <Unknown index="76" dependencies="1 2 3 4"/>
      <Unknown index="77" dependencies="1 2 3 4"/>
      <Unknown index="78" dependencies="1 2 3 4"/>
      <Unknown index="79" dependencies="1 2 3 4"/>
      <Unknown index="80" dependencies="1 2 3 4"/>
      <Unknown index="81" dependencies="1 2 3 4"/>
      <Unknown index="82" dependencies="1 2 3 4"/>
      <Unknown index="83" dependencies="1"/>
      <Unknown index="84" dependencies="1"/>
      <Unknown index="85" dependencies="1 2 3 4"/>
      <Unknown index="86" dependencies="3 4"/>
      <Unknown index="87" dependencies="1 2 3 4"/>
      <Unknown index="88" dependencies="1 2 3 4"/>
      <Unknown index="89" dependencies="1 2 3 4"/>
      <Unknown index="90" dependencies="1 2 3 4"/>
      <Unknown index="91" dependencies="1 2 3 4"/>
      <Unknown index="92" dependencies="1 2 3 4"/>
      <Unknown index="93" dependencies="1 2 3 4"/>
      <Unknown index="94" dependencies="1 2 3 4"/>
      <Unknown index="95" dependencies="1"/>
      <Unknown index="96" dependencies="1"/>
      <Unknown index="97" dependencies="1 2 3 4"/>
      <Unknown index="98" dependencies="3 4"/>
      <Unknown index="99" dependencies="1 2 3 4"/>
      <Unknown index="100" dependencies="1 2 3 4"/>
      <Unknown index="101" dependencies="1 2 3 4"/>
      <Unknown index="102" dependencies="1 2 3 4"/>
      <Unknown index="103" dependencies="1 2 3 4"/>
      <Unknown index="104" dependencies="1 2 3 4"/>
      <Unknown index="105" dependencies="1 2 3 4"/>
      <Unknown index="106" dependencies="1 2 3 4"/>
      <Unknown index="107" dependencies="1 2 3 4"/>
      <Unknown index="108" dependencies="1 2 3 4"/>
      <Unknown index="109" dependencies="1 2 3 4"/>
      <Unknown index="110" dependencies="1 2 3 4"/>
      <Unknown index="111" dependencies="1 2 3 4"/>
      <Unknown index="112" dependencies="1 2 3 4"/>
      <Unknown index="113" dependencies="1 2 3 4"/>
      <Unknown index="114" dependencies="1 2 3 4"/>
      <Unknown index="115" dependencies="1 2 3 4"/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies="1 2 3 4"/>
      <Unknown index="131" dependencies="1 2 3 4"/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies="1 2 3 4"/>
      <Unknown index="134" dependencies="1 2 3 4"/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies="1 2 3 4"/>
      <Unknown index="137" dependencies="1 2 3 4"/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies="1 2 3 4"/>
      <Unknown index="140" dependencies="1 2 3 4"/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
      <Unknown index="151" dependencies=""/>
      <Unknown index="152" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="44" dependencies="2"/>
      <Unknown index="45" dependencies="1 5 8 9 11 12 23 24 25 121"/>
      <Unknown index="46" dependencies="1 2 5 8 9 11 12 23 24 25 121"/>
      <Unknown index="47" dependencies="1 5 8 9 11 12 23 24 25 121"/>
      <Unknown index="48" dependencies="1 5 8 9 11 12 23 24 25 121"/>
      <Unknown index="49" dependencies="1 5 8 11 12 23 24 25 121"/>
      <Unknown index="50" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 19 20 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="51" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 19 20 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies="14"/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies="1 2 5 8 9 11 12 23 24 25 121"/>
      <Unknown index="58" dependencies="1 2 5 8 9 11 12 15 23 24 25 121"/>
      <Unknown index="59" dependencies="1 5 8 11 23 24 25"/>
      <Unknown index="60" dependencies="1 5 8 11 12 23 24 25 121"/>
      <Unknown index="61" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 117 120 121"/>
      <Unknown index="62" dependencies="3 4 6 8 9 11 13 16"/>
      <Unknown index="63" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="64" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="65" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="66" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="67" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="68" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="69" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="70" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="71" dependencies="1 5 8 11 23 24 25"/>
      <Unknown index="72" dependencies="1 5 8 11 12 23 24 25 121"/>
      <Unknown index="73" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 117 120 121"/>
      <Unknown index="74" dependencies="3 4 6 8 9 11 13 16"/>
      <Unknown index="75" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="76" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="77" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="79" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="80" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="81" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="82" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="83" dependencies="1 5 8 12 23 24 25"/>
      <Unknown index="84" dependencies="1 2 5 8 9 11 12 23 24 25 121"/>
      <Unknown index="85" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 120 121"/>
      <Unknown index="86" dependencies="3 4 6 8 9 12 13 16"/>
      <Unknown index="87" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122"/>
      <Unknown index="88" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 117 118 119 120 121 122"/>
      <Unknown index="89" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 120 121 122"/>
      <Unknown index="91" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="92" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="93" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="94" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122"/>
      <Unknown index="95" dependencies="1 5 8 12 23 24 25"/>
      <Unknown index="96" dependencies="1 2 5 8 9 11 12 23 24 25 121"/>
      <Unknown index="97" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 120 121"/>
      <Unknown index="98" dependencies="3 4 6 8 9 12 13 16"/>
      <Unknown index="99" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122"/>
      <Unknown index="100" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 117 118 119 120 121 122"/>
      <Unknown index="101" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 120 121 122"/>
      <Unknown index="103" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="104" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="105" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="106" dependencies="1 3 4 5 6 8 9 11 12 13 16 19 20 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122"/>
      <Unknown index="107" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 19 20 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="108" dependencies="1 2 3 4 5 6 8 9 11 12 13 16 17 18 19 20 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="109" dependencies="1 3 4 5 6 7 8 9 11 12 13 15 16 17 18 19 20 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="110" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 19 20 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="111" dependencies="1 3 4 5 6 8 9 11 12 13 16 17 18 19 20 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="112" dependencies="1 3 4 5 6 8 9 11 12 13 15 16 17 18 19 20 21 22 23 24 25 27 28 29 31 32 33 41 116 117 118 119 120 121 122 123"/>
      <Unknown index="113" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 116 117 118 119 120 121 122 123 124 125 126 127 128 141 142 143 144 145 155"/>
      <Unknown index="114" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 116 117 118 119 120 121 122 123 124 125 126 127 128 141 142 143 144 145 155"/>
      <Unknown index="115" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 116 117 118 119 120 121 122 123 124 125 126 127 128 141 142 143 144 145 155"/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="131" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="134" dependencies="1 3 4 6 8 9 11 13 16 17 18 21 23 25 27 28 29 31 32 33 41 116 117 118 119 120 121 123"/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="137" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="140" dependencies="1 3 4 6 8 9 11 12 13 16 19 20 23 25 27 28 29 31 32 33 41 117 118 119 120 121"/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
      <Unknown index="151" dependencies=""/>
      <Unknown index="152" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

