<!-- The first three joints of the PUMA 560 as a MuJoCo model: configs/arms/puma560_3dof.urdf (Corke
     and Armstrong-Helouvry's parameters, the wrist lumped into a 1.25 kg point mass at the wrist
     centre) with the same joint frames, masses and centres of mass. Two differences, both because
     MuJoCo refuses inertias that no rigid body has:
     - link 1 has no mass and only its moment of inertia about the waist axis (0.35 kg m2) acts;
       here it has the same moment about every axis and 1 kg at its origin, on the waist axis,
       which never moves: neither changes M(q) or the gravity torque;
     - link 3's principal moments (0.066, 0.086, 0.0125) kg m2 break the triangle inequality
       (0.066 + 0.0125 < 0.086); here Ixx is 0.0735, the least value that holds it (+0.0075), and
       the wrist's point mass has 1e-9 kg m2 about each axis.
     docs/mujoco.md measures what the second one changes. No joint damping or friction loss: the
     plant's friction is the scenario's (the URDF's <dynamics>). Gravity is the scenario's. The
     tip site and sphere are at the wrist centre. -->
<mujoco model="puma560_3dof">
  <compiler angle="radian"/>
  <worldbody>
    <body name="link1">
      <joint name="waist" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.35 0.35 0.35"/>
      <body name="link2" quat="0.70710678118654757 0.70710678118654757 0 0">
        <joint name="shoulder" type="hinge" axis="0 0 1"/>
        <inertial pos="0.068 0.006 0.2275" mass="17.4" diaginertia="0.13 0.524 0.539"/>
        <geom name="link2" type="capsule" fromto="0 0 0.15005 0.4318 0 0.15005" size="0.03" mass="0"/>
        <body name="link3" pos="0.4318 0 0.15005">
          <joint name="elbow" type="hinge" axis="0 0 1"/>
          <inertial pos="0 0.070 0.0141" quat="0.70710678118654757 -0.70710678118654757 0 0"
                    mass="4.8" diaginertia="0.0735 0.086 0.0125"/>
          <geom name="link3" type="capsule" fromto="0 0 0 0.0203 0.4318 0" size="0.02" mass="0"/>
          <body name="wrist_center" pos="0.0203 0.4318 0">
            <inertial pos="0 0 0" mass="1.25" diaginertia="1e-9 1e-9 1e-9"/>
            <geom name="tip" type="sphere" size="0.005" mass="0"/>
            <site name="tip"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
