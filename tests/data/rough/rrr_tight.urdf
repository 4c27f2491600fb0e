<?xml version="1.0"?>
<!-- The R-R-R of robots/rrr.urdf with joint 1 limited to +/-0.1 rad: the paper's point P0 (joint 1 at
     15.1 or -176.2 deg) has no inverse-kinematics solution inside the limits (tests/it/cli_first_use.rs). -->
<robot name="rrr_tight">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="tool_point"/>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="100" velocity="2"/>
  </joint>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="2"/>
  </joint>

  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 1.0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="2"/>
  </joint>

  <joint name="tool_point_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool_point"/>
    <origin xyz="0.15 0.60 0.40" rpy="0 0 0"/>
  </joint>
</robot>
