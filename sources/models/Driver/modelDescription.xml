<?xml version="1.0" encoding="UTF-8"?>
<!-- The Driver FMU: a path-following driver for Tractor4WS. Pure pursuit (R. C. Coulter,
     Implementation of the Pure Pursuit Path Tracking Algorithm, CMU-RI-TR-92-01, 1992) on the
     tractor's kinematic steering geometry, a speed profile with a shuttle for a reverse leg, and
     the built-in headland manoeuvres (docs/headland.md). Physics: sources/physics/driver.c.
     Names: docs/variables.md, section "Driver". -->
<fmiModelDescription fmiVersion="2.0" modelName="Driver" guid="{461fc733-8cb7-436a-9f43-a5f4fc091c9e}"
  description="Path-following driver of a tractor in a headland turn: pure pursuit (Coulter 1992, CMU-RI-TR-92-01) on the kinematic 2WS/4WS steering of Tractor4WS, steering lock and rate limits, speed ramps and a shuttle; U-turn (omega loop when the working width is below twice the turning radius), three-point turn, semicircle"
  author="The Tractor4WS authors" version="0.1.0"
  copyright="Copyright (c) 2026, the Tractor4WS authors" license="BSD-2-Clause (SPDX: BSD-2-Clause); the full text is documentation/LICENSE.txt in this FMU"
  generationTool="Tractor4WS (hand-written XML; C table generated from it by scripts/gen_vars.py)" generationDateAndTime="2026-12-20T00:00:00Z"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Driver" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="false" needsExecutionTool="false" canInterpolateInputs="false" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="fmi2_layer.c"/>
      <File name="fmu_core.c"/>
      <File name="Driver_model.c"/>
      <File name="driver.c"/>
      <File name="steering.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="1"><BaseUnit/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="SteeringMode" description="twoWheel = 1 (2WS: front tires steer), fourWheel = 2 (4WS: rear tires steer too)"><Integer min="1" max="2"/></SimpleType>
    <SimpleType name="Manoeuvre" description="uTurn = 1 (U-turn, with its loop when the width is below twice the radius), threePoint = 2 (three-point turn with a reverse leg), semicircle = 3"><Integer min="1" max="3"/></SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events and notes"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Calls that return fmi2Error"/>
    <Category name="logAll" description="Everything"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="position.x" valueReference="0" causality="input" variability="continuous" description="CG position X, ground axes (connect Tractor4WS position.x); the field&#x27;s pass runs along +X from X = 0">
      <Real unit="m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="position.y" valueReference="1" causality="input" variability="continuous" description="CG position Y, ground axes (connect Tractor4WS position.y)">
      <Real unit="m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="heading" valueReference="2" causality="input" variability="continuous" description="Heading psi, counter-clockwise (connect Tractor4WS heading)">
      <Real unit="rad" displayUnit="deg" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="speed" valueReference="3" causality="input" variability="continuous" description="Speed V of the CG, &lt; 0 reversing (connect Tractor4WS speed)">
      <Real unit="m/s" min="-20.0" max="20.0" start="1.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="steeringWheelAngle" valueReference="4" causality="output" variability="continuous" description="Steering wheel angle command theta (&lt; 0 turns left; connect to Tractor4WS steeringWheelAngle): pure pursuit through the inverse kinematic steering, limited to steering.lock and steering.rate">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="nominalSpeed" valueReference="5" causality="output" variability="continuous" description="Nominal speed command (&lt; 0: reverse; connect to Tractor4WS nominalSpeed): speed.work or speed.turn, ramped at speed.acceleration, 0 during a shuttle">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="implement.lowered" valueReference="6" causality="output" variability="continuous" description="Implement command: 1 lowered (working), 0 raised (connect to Implement lowered); ramped over implement.liftTime">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="lateralError" valueReference="7" causality="output" variability="continuous" description="Distance of the CG from the path, left of the direction of travel &gt; 0">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="headingError" valueReference="8" causality="output" variability="continuous" description="Direction of travel (heading, + pi when reversing) minus the path&#x27;s direction, in (-pi, pi]">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="distanceToGo" valueReference="9" causality="output" variability="continuous" description="Distance along the current leg to its end">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="leg" valueReference="10" causality="output" variability="discrete" description="Current leg of the path, from 0 (a new leg at each change of direction)">
      <Integer/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="done" valueReference="11" causality="output" variability="discrete" description="True once the end of the path is reached (the speed command then ramps to 0)">
      <Boolean/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="turnRadius" valueReference="12" causality="output" variability="continuous" description="Turning radius of the CG path of the manoeuvre: path.turnRadius, or (0) the kinematic radius at path.lockFraction of steering.lock; the semicircle&#x27;s is path.width / 2">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="pathLength" valueReference="13" causality="output" variability="continuous" description="Length of the whole path, all legs">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="pursuit.lookahead" valueReference="14" causality="parameter" variability="tunable" description="Pure pursuit (Coulter 1992): least look-ahead distance L_d; L_d = max(pursuit.lookahead, pursuit.lookaheadGain |V|), twice that when reversing">
      <Real unit="m" min="0.1" max="50.0" start="1.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="pursuit.lookaheadGain" valueReference="15" causality="parameter" variability="tunable" description="Pure pursuit: look-ahead distance per speed">
      <Real unit="s" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="steeringMode" valueReference="16" causality="parameter" variability="fixed" description="Steering system of the tractor driven (as its steeringMode): twoWheel = 1 (2WS), fourWheel = 2 (4WS)">
      <Integer declaredType="SteeringMode" start="2"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="vehicle.wheelbase" valueReference="17" causality="parameter" variability="fixed" description="Wheelbase L of the tractor driven (as Tractor4WS vehicle.wheelbase)">
      <Real unit="m" min="0.5" max="20.0" start="1.7"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="vehicle.cgRatio" valueReference="18" causality="parameter" variability="fixed" description="CG location l_f/L of the tractor driven (as Tractor4WS vehicle.cgRatio)">
      <Real unit="1" min="0.05" max="0.95" start="0.45"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="steering.ratio" valueReference="19" causality="parameter" variability="fixed" description="Overall steering ratio N_s of the tractor driven (as Tractor4WS steering.ratio)">
      <Real unit="1" min="0.1" max="1000.0" start="9.0"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="steering.rearGain" valueReference="20" causality="parameter" variability="fixed" description="Rear/front gain k_r (4WS) of the tractor driven (as Tractor4WS steering.rearGain)">
      <Real unit="1" min="-5.0" max="5.0" start="0.25"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="steering.phaseChangeAngle" valueReference="21" causality="parameter" variability="fixed" description="Phase change angle theta_c (4WS) of the tractor driven (as Tractor4WS steering.phaseChangeAngle): rear wheels in phase below, opposite phase beyond">
      <Real unit="rad" displayUnit="deg" min="0.01" max="100.0" start="3.490658503988659"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="steering.lock" valueReference="22" causality="parameter" variability="fixed" description="Largest |steering wheel angle| the driver commands (default: Tractor4WS steering.lock)">
      <Real unit="rad" displayUnit="deg" min="0.1" max="100.0" start="7.853981633974483"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="steering.rate" valueReference="23" causality="parameter" variability="tunable" description="Largest steering wheel rate |d theta/dt| of the driver">
      <Real unit="rad/s" displayUnit="deg/s" min="0.01" max="100.0" start="6.283185307179586"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="speed.work" valueReference="24" causality="parameter" variability="tunable" description="Speed on the passes (implement lowered)">
      <Real unit="m/s" min="0.05" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="speed.turn" valueReference="25" causality="parameter" variability="tunable" description="Speed in the headland (implement raised)">
      <Real unit="m/s" min="0.05" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="speed.acceleration" valueReference="26" causality="parameter" variability="tunable" description="Ramp of the speed command (and the braking that stops at the end of a leg before a shuttle, v = sqrt(2 a d))">
      <Real unit="m/s2" min="0.01" max="10.0" start="0.5"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="shuttle.speedThreshold" valueReference="27" causality="parameter" variability="tunable" description="Shuttle: |speed| below this counts as at rest">
      <Real unit="m/s" min="0.001" max="1.0" start="0.05"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="shuttle.dwell" valueReference="28" causality="parameter" variability="tunable" description="Shuttle: time |speed| must stay below shuttle.speedThreshold (with the speed command at 0) before the direction changes; a rise above starts it again">
      <Real unit="s" min="0.0" max="60.0" start="0.5"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="shuttle.maxWait" valueReference="29" causality="parameter" variability="tunable" description="Shuttle: after this long with the speed command at 0 the direction changes even if the tractor did not come to rest (a warning is logged)">
      <Real unit="s" min="0.0" max="600.0" start="10.0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="implement.liftTime" valueReference="30" causality="parameter" variability="tunable" description="Time the implement command takes to ramp between lowered (1) and raised (0); 0: a step">
      <Real unit="s" min="0.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="path.manoeuvre" valueReference="31" causality="parameter" variability="fixed" description="Headland manoeuvre: uTurn = 1 (U-turn; with a loop, the omega turn, when path.width &lt; 2 x turnRadius), threePoint = 2 (fishtail turn with a reverse leg), semicircle = 3 (radius path.width / 2)">
      <Integer declaredType="Manoeuvre" start="1"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="path.side" valueReference="32" causality="parameter" variability="fixed" description="Side of the next pass: 1 left, -1 right (0 is refused)">
      <Integer min="-1" max="1" start="1"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="path.width" valueReference="33" causality="parameter" variability="fixed" description="Working width: distance from pass to pass (default: the Implement&#x27;s draft.width)">
      <Real unit="m" min="0.1" max="50.0" start="1.5"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="path.turnRadius" valueReference="34" causality="parameter" variability="fixed" description="Turning radius of the CG path in the turn; 0: the kinematic (Ackermann) radius at path.lockFraction of steering.lock">
      <Real unit="m" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="path.lockFraction" valueReference="35" causality="parameter" variability="fixed" description="With path.turnRadius 0: the fraction of steering.lock whose kinematic radius the turn uses (the rest is the controller&#x27;s margin)">
      <Real unit="1" min="0.1" max="1.0" start="0.8"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="path.edge" valueReference="36" causality="parameter" variability="fixed" description="X of the field edge (the headland begins there); the tractor starts at X = 0">
      <Real unit="m" min="0.0" max="1000.0" start="3.0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="path.implementOffset" valueReference="37" causality="parameter" variability="fixed" description="Distance of the implement&#x27;s working line behind the CG: the turn begins when it leaves the field (CG at path.edge + this), the implement is lowered when it re-enters">
      <Real unit="m" min="0.0" max="20.0" start="2.0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="path.exitLength" valueReference="38" causality="parameter" variability="fixed" description="Length of the next pass driven after the implement is lowered again">
      <Real unit="m" min="0.5" max="1000.0" start="5.0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="path.reverseLength" valueReference="39" causality="parameter" variability="fixed" description="Three-point turn: least length of the reverse leg">
      <Real unit="m" min="0.1" max="50.0" start="1.0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="path.spacing" valueReference="40" causality="parameter" variability="fixed" description="Distance between the points of the built-in path">
      <Real unit="m" min="0.01" max="1.0" start="0.05"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="path.file" valueReference="41" causality="parameter" variability="fixed" description="CSV file of the path (x, y [, speed] per line in m and m/s; docs/headland.md), relative to the working directory; empty: the built-in path.manoeuvre">
      <String start=""/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies="1 2 3 4"/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="2 25 26"/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="1 2 17 18 19 20 21 22 23 32 34 35 36 37 38 41"/>
      <Unknown index="9" dependencies="1 2 3 17 18 19 20 21 22 23 32 34 35 36 37 38 41"/>
      <Unknown index="10" dependencies="1 2 17 18 19 20 21 22 23 32 34 35 36 37 38 39 40 41"/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies="1 2 3 4 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42"/>
      <Unknown index="13" dependencies="17 18 19 20 21 22 23 32 35 36"/>
      <Unknown index="14" dependencies="17 18 19 20 21 22 23 32 34 35 36 37 38 39 40 41"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
