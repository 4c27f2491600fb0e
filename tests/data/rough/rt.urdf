<?xml version="1.0"?>
<!-- An R-T arm: a revolute joint about z, then a prismatic joint along x (tests/it/cli_first_use.rs:
     equal errors on a chain that mixes rad and m). -->
<robot name="rt">
  <link name="base"/>
  <link name="arm"/>
  <link name="slider"/>
  <joint name="turn" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="reach" type="prismatic">
    <parent link="arm"/>
    <child link="slider"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/>
  </joint>
</robot>
