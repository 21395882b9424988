<?xml version="1.0"?>
<!-- The 2-link direct-drive arm of Section 5 of Bonilla et al., as aic's planar2r model has it
     (docs/model.md, docs/arms.md): joint axes along z, q = 0 hanging straight down along -y, so
     that the tip is x = [l1 sin q1 + l2 sin(q1+q2), -l1 cos q1 - l2 cos(q1+q2)] with gravity
     (0, -9.81, 0) given by the scenario. Physical values of Reyes and Kelly, Mechatronics 11 (2001)
     267-282 (Kelly, Santibanez and Loria 2005): l1 = l2 = 0.45 m, lc1 = 0.091 m, lc2 = 0.048 m,
     m1 = 23.902 kg, m2 = 3.880 kg, I1 = 1.266 kg m2, I2 = 0.093 kg m2 (about the centre of mass,
     normal to the plane: izz). ixx = izz and iyy = 0 make each link a rod along its length; they
     do not enter the torques of this planar chain (every joint axis along z).
     Torque limits T1 = 150 N m, T2 = 15 N m and viscous friction 2.288, 0.175 N m s/rad are
     Section 5's, as configs/paper/*.yaml give them. URDF holds one Coulomb friction per joint:
     joint 2's is 1.734 N m in both directions; joint 1's measured values differ by direction
     (7.17 N m for positive and 8.049 N m for negative velocity, arm.friction in the scenarios),
     and the file gives their mean, 7.6095 N m. Continuous joints: planar2r has no joint range.
     URDF requires a velocity limit beside the effort; aic does not use it (100 rad/s here). -->
<robot name="paper_2r">
  <link name="base"/>
  <joint name="shoulder" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="150.0" velocity="100.0"/>
    <dynamics damping="2.288" friction="7.6095"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 -0.091 0" rpy="0 0 0"/>
      <mass value="23.902"/>
      <inertia ixx="1.266" ixy="0" ixz="0" iyy="0" iyz="0" izz="1.266"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 -0.45 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="15.0" velocity="100.0"/>
    <dynamics damping="0.175" friction="1.734"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 -0.048 0" rpy="0 0 0"/>
      <mass value="3.880"/>
      <inertia ixx="0.093" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.093"/>
    </inertial>
  </link>
  <joint name="tip" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0 -0.45 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
