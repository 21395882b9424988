<!-- The 2-link direct-drive arm of Section 5 of Bonilla et al. as a MuJoCo model: the same arm as
     configs/arms/paper_2r.urdf and the physical description of configs/paper/test1_physical_arm.yaml
     (Reyes and Kelly's values: l1 = l2 = 0.45 m, lc1 = 0.091 m, lc2 = 0.048 m, m1 = 23.902 kg,
     m2 = 3.880 kg, I1 = 1.266 kg m2, I2 = 0.093 kg m2 about the centres of mass). Joint axes along
     z, q = 0 hanging down along -y: the tip is x = [l1 sin q1 + l2 sin(q1+q2),
     -l1 cos q1 - l2 cos(q1+q2)], in the plane z = 0. Only the moments of inertia about z act on
     this chain (every angular velocity is along z); the other two are set equal to them so that
     MuJoCo's check of a physical inertia holds. No joint damping, friction loss or armature: the
     plant's friction is the scenario's arm.friction (docs/mujoco.md). The scenario sets gravity
     (0, -9.81, 0). The geoms are for contact and drawing only (the inertial elements give the
     masses); the tip's sphere is the one that touches the environment. -->
<mujoco model="paper_2r">
  <compiler angle="radian"/>
  <worldbody>
    <body name="link1">
      <joint name="shoulder" type="hinge" axis="0 0 1"/>
      <inertial pos="0 -0.091 0" mass="23.902" diaginertia="1.266 1.266 1.266"/>
      <geom name="link1" type="capsule" fromto="0 0 0 0 -0.45 0" size="0.02" mass="0"/>
      <body name="link2" pos="0 -0.45 0">
        <joint name="elbow" type="hinge" axis="0 0 1"/>
        <inertial pos="0 -0.048 0" mass="3.880" diaginertia="0.093 0.093 0.093"/>
        <geom name="link2" type="capsule" fromto="0 0 0 0 -0.45 0" size="0.015" mass="0"/>
        <geom name="tip" type="sphere" pos="0 -0.45 0" size="0.005" mass="0"/>
        <site name="tip" pos="0 -0.45 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
