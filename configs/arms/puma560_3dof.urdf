<?xml version="1.0"?>
<!-- The first three joints of the Unimation PUMA 560, the wrist locked and its mass lumped at the
     wrist centre (docs/arms.md). Kinematic and dynamic parameters: P. Corke and
     B. Armstrong-Helouvry, "A search for consensus among model parameters reported for the PUMA
     560 robot", ICRA 1994, as Corke's Robotics Toolbox gives them (mdl_puma560, standard DH):
       row  a (m)    alpha    d (m)    m (kg)  r (m, DH frame i)           I (kg m2, diag, frame i)
       1    0        pi/2     0        0       0 0 0                       0 0.35 0
       2    0.4318   0        0        17.4    -0.3638 0.006 0.2275        0.13 0.524 0.539
       3    0.0203   -pi/2    0.15005  4.8     -0.0203 -0.0141 0.070       0.066 0.086 0.0125
       4    0        pi/2     0.4318   0.82 (links 4-6: 0.82 + 0.34 + 0.09 = 1.25 kg at the wrist)
     The base frame is DH frame 0 (z up along the waist axis, the origin on the shoulder axis; the
     toolbox's 26.45 in pedestal is left out); gravity (0, 0, -9.81) is the scenario's. Each link
     frame below is the joint frame J_i = F_(i-1) Trans(z, d_i) Rot(z, q_i) of dh.hpp, so this file
     and the DH table give the same chain; the inertial origins are the centres of mass in J_i and
     their rpy the twist alpha_i, so that the inertia values are the table's.
     Friction: the toolbox's motor-side values times the gear ratio G (-62.6111, 107.815,
     -53.7063): damping = B G^2, friction = the mean of the two directions' |Tc| |G| (24.731 and
     27.236, 13.585 and 7.655, 7.089 and 5.639 N m). Continuous joints: the toolbox gives no torque
     limits, and aic uses no joint range. The motor inertias Jm G^2 (0.784, 2.325, 0.577 kg m2) are
     not in this file: URDF and aic's chain have no field for them (docs/arms.md). -->
<robot name="puma560_3dof">
  <link name="base"/>
  <joint name="waist" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="5.801822" friction="25.983607"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="9.496869" friction="10.619777"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0.15005" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="3.980426" friction="6.364197"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.070 0.0141" rpy="-1.5707963267948966 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.086" iyz="0" izz="0.0125"/>
    </inertial>
  </link>
  <joint name="wrist" type="fixed">
    <parent link="link3"/>
    <child link="wrist_center"/>
    <origin xyz="0.0203 0.4318 0" rpy="0 0 0"/>
  </joint>
  <link name="wrist_center">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.25"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
