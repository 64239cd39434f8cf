<?xml version="1.0"?>
<!-- A single rigid body with two round feet for ncopt's tests (issue 17): mass 2, its
     centre of mass off the link origin, an inertia with products of inertia (about the
     centre of mass, in the link's axes), and two spherical feet whose centres are the
     frames foot_a (radius 0.05) and foot_b (radius 0.03); the frames are turned, which
     a sphere does not notice.  tests/test_rounded.py writes the same body as a CasADi
     scene with ncopt.Contact.at(radius=, rotation=) and derives it by Newton-Euler. -->
<robot name="round_feet">
  <link name="body">
    <inertial>
      <origin xyz="0.01 0.015 -0.02" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.012" ixy="0.001" ixz="-0.0008" iyy="0.009" iyz="0.0005" izz="0.011"/>
    </inertial>
  </link>
  <joint name="foot_a_joint" type="fixed">
    <parent link="body"/>
    <child link="foot_a"/>
    <origin xyz="0.12 -0.04 -0.09" rpy="0.3 -0.2 0.5"/>
  </joint>
  <link name="foot_a">
    <collision>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="foot_b_joint" type="fixed">
    <parent link="body"/>
    <child link="foot_b"/>
    <origin xyz="-0.1 0.08 0.05" rpy="-0.4 0.1 0.0"/>
  </joint>
  <link name="foot_b">
    <collision>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
</robot>
