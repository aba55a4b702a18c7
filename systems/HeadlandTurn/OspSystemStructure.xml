<?xml version="1.0" encoding="UTF-8"?>
<!-- A headland turn: Tractor4WS with its Implement, driven by the Driver FMU (pure pursuit,
     docs/headland.md), for the Open Simulation Platform (libcosim / libcosimpy; cosim run,
     CosimExecution.from_osp_config_file).

     FMU paths are relative to this file: run `make` first so that build/ holds the three FMUs.
     Algorithm: libcosim's fixed-step (Jacobi) master, a communication step of 0.05 s (the tractor
     integrates with its solver.stepSize 0.01 s inside it), as t4ws.headland's fmpy master runs it;
     t4ws.headland.run_libcosim runs this file and fmu_test/test_headland.py compares the two.
     The case here is the default: a 4WS U-turn to the left on the default soil at 1 m/s. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>0.05</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="tractor" source="../../build/Tractor4WS.fmu" stepSize="0.05"/>
    <Simulator name="implement" source="../../build/Implement.fmu" stepSize="0.05"/>
    <Simulator name="driver" source="../../build/Driver.fmu" stepSize="0.05"/>
  </Simulators>
  <Connections>
    <!-- first Variable: the output (source), second: the input (target) -->
    <VariableConnection>
      <Variable simulator="tractor" name="position.x"/>
      <Variable simulator="driver" name="position.x"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="tractor" name="position.y"/>
      <Variable simulator="driver" name="position.y"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="tractor" name="heading"/>
      <Variable simulator="driver" name="heading"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="tractor" name="speed"/>
      <Variable simulator="driver" name="speed"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="driver" name="steeringWheelAngle"/>
      <Variable simulator="tractor" name="steeringWheelAngle"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="driver" name="nominalSpeed"/>
      <Variable simulator="tractor" name="nominalSpeed"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="driver" name="implement.lowered"/>
      <Variable simulator="implement" name="lowered"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="tractor" name="hitch.velocityX"/>
      <Variable simulator="implement" name="hitch.velocityX"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="tractor" name="hitch.velocityY"/>
      <Variable simulator="implement" name="hitch.velocityY"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="implement" name="hitch.forceX"/>
      <Variable simulator="tractor" name="hitch.forceX"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="implement" name="hitch.forceY"/>
      <Variable simulator="tractor" name="hitch.forceY"/>
    </VariableConnection>
  </Connections>
</OspSystemStructure>
