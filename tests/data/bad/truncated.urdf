<?xml version="1.0"?>
<!--
  The R-R-R serial robot of N. Ursu-Fischer, "A computing method of the positional accuracy for
  the R-R-R type serial robot", Acta Technica Napocensis 59(III), 2016, eq. 10-14.

  At phi = 0 every frame is parallel to the base frame:
    joint 1 turns about the base z axis through the base origin;
    joint 2 turns about x, its axis at (0, 0, L1) in frame 1, L1 = 1.0 m;
    joint 3 turns about x, its axis at (0, L2, 0) in frame 2, L2 = 1.0 m;
    the tool point P is at (p1, p2, p3) = (0.15, 0.60, 0.40) m in frame 3 (link "tool_point").
  (The paper's eq. 11 prints L1 in the y row; eq. 13-14 put it on z, which matches its numbers.)
  The paper gives no joint limits; +/-180 deg keeps every inverse-kinematics branch admissible.
  Lengths in m, angles in rad.
-->
<robot name="rrr">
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
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="2"/>
  </joint>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="2"/>
  </joint>

  <joint name="joint3" type="revo