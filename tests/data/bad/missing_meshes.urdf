<?xml version="1.0"?>
<!-- Not bad for chainacc: every mesh points at a file that does not exist (a package:// URI of a
     package nobody has, a relative path and an absolute one). Meshes are never opened, so it loads. -->
<robot name="meshy">
  <link name="base_link">
    <visual>
      <geometry>
        <mesh filename="package://no_such_package_xyz/meshes/visual/base.dae" scale="0.001 0.001 0.001"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://no_such_package_xyz/meshes/collision/base.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="link1">
    <visual>
      <geometry>
        <mesh filename="meshes/no_such_file.stl"/>
      </geometry>
    </visual>
  </link>
  <link name="link2">
    <collision>
      <geometry>
        <mesh filename="file:///no/such/folder/link2.obj"/>
      </geometry>
    </collision>
    <visual>
      <geometry>
        <mesh filename="/no/such/folder/link2.dae"/>
      </geometry>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>
