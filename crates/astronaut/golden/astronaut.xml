<!-- STS-49 astronaut (eva-sandbox `sandbox export mjcf`): tree rooted at the left ankle,
     world = left boot frame (x toward the satellite, y up, z right); ball joints as
     three hinges roll-yaw-pitch (R = Rx Ry Rz), anatomical angles (distal rel. proximal). -->
<mujoco model="sts49_astronaut">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option gravity="0 0 0" timestep="0.001"/>
  <default><geom type="capsule" size="0.03" contype="0" conaffinity="0" rgba="0.8 0.8 0.9 1"/></default>
  <worldbody>
    <site name="left_boot" pos="0 0 0" size="0.02"/>
    <body name="l_lower_leg" pos="0 0 0">
      <joint name="l_ankle.pitch" type="hinge" pos="0 0 0" axis="0 0 -1.0"/>
      <joint name="l_ankle.yaw" type="hinge" pos="0 0 0" axis="0 -1.0 0"/>
      <joint name="l_ankle.roll" type="hinge" pos="0 0 0" axis="-1.0 0 0"/>
      <inertial pos="0.0 0.255 0.0" mass="4.04" diaginertia="0.062 0.007 0.063"/>
      <geom fromto="0 0 0 0 0.45 0"/>
      <body name="l_upper_leg" pos="0 0.45 0">
        <joint name="l_knee.pitch" type="hinge" pos="0 0 0" axis="0 0 -1.0"/>
        <inertial pos="0.0 0.244 0.0" mass="10.34" diaginertia="0.17 0.046 0.178"/>
        <geom fromto="0 0 0 0 0.43 0"/>
        <body name="pelvis" pos="0 0.43 0">
          <joint name="l_hip.pitch" type="hinge" pos="0 0 0" axis="0 0 -1.0"/>
          <joint name="l_hip.yaw" type="hinge" pos="0 0 0" axis="0 -1.0 0"/>
          <joint name="l_hip.roll" type="hinge" pos="0 0 0" axis="-1.0 0 0"/>
          <inertial pos="0.0 0.06 0.09" mass="12.3" diaginertia="0.112 0.13 0.104"/>
          <geom fromto="0 0 0 0.0 0.0 0.18"/>
          <geom fromto="0 0 0 0.0 0.1 0.09"/>
          <body name="r_upper_leg" pos="0.0 0.0 0.18">
            <joint name="r_hip.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0"/>
            <joint name="r_hip.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0"/>
            <joint name="r_hip.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
            <inertial pos="0.0 -0.186 0.0" mass="10.34" diaginertia="0.17 0.046 0.178"/>
            <geom fromto="0 0 0 0.0 -0.43 0.0"/>
            <body name="r_lower_leg" pos="0.0 -0.43 0.0">
              <joint name="r_knee.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
              <inertial pos="0.0 -0.195 0.0" mass="4.04" diaginertia="0.062 0.007 0.063"/>
              <geom fromto="0 0 0 0.0 -0.45 0.0"/>
              <body name="r_foot" pos="0.0 -0.45 0.0">
                <joint name="r_ankle.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0"/>
                <joint name="r_ankle.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0"/>
                <joint name="r_ankle.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
                <inertial pos="0.054 -0.035 0.0" mass="1.17" diaginertia="0.0012 0.0047 0.0051"/>
                <site name="right_boot" pos="0.0 0.0 0.0" size="0.02"/>
              </body>
            </body>
          </body>
          <body name="torso" pos="0.0 0.1 0.09">
            <joint name="sacroiliac.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0"/>
            <joint name="sacroiliac.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0"/>
            <joint name="sacroiliac.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
            <inertial pos="-0.14538331510390773 0.2947419707666302 0.0" mass="100.57" fullinertia="6.792523554141394 3.4809854732027445 6.063509027344139 0.07687869702694633 0.0 0.0"/>
            <geom fromto="0 0 0 0.0 0.45 -0.19"/>
            <geom fromto="0 0 0 0.0 0.45 0.19"/>
            <site name="left_shoulder" pos="0.0 0.45 -0.19" size="0.02"/>
            <site name="right_shoulder" pos="0.0 0.45 0.19" size="0.02"/>
            <body name="l_upper_arm" pos="0.0 0.45 -0.19">
              <joint name="l_shoulder.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0"/>
              <joint name="l_shoulder.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0"/>
              <joint name="l_shoulder.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
              <inertial pos="0.0 -0.131 0.0" mass="2.05" diaginertia="0.014 0.003 0.015"/>
              <geom fromto="0 0 0 0.0 -0.3 0.0"/>
              <body name="l_forearm" pos="0.0 -0.3 0.0">
                <joint name="l_elbow.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
                <inertial pos="0.0 -0.116 0.0" mass="1.45" diaginertia="0.009 0.001 0.009999999999999998"/>
                <geom fromto="0 0 0 0.0 -0.27 0.0"/>
                <body name="l_hand" pos="0.0 -0.27 0.0">
                  <joint name="l_wrist.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0"/>
                  <joint name="l_wrist.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0"/>
                  <joint name="l_wrist.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
                  <inertial pos="0.0 -0.08 0.0" mass="0.53" diaginertia="0.001 0.001 0.001"/>
                  <site name="left_palm" pos="0.0 -0.1 0.0" size="0.02"/>
                  <geom fromto="0 0 0 0.0 -0.1 0.0"/>
                </body>
              </body>
            </body>
            <body name="r_upper_arm" pos="0.0 0.45 0.19">
              <joint name="r_shoulder.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0"/>
              <joint name="r_shoulder.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0"/>
              <joint name="r_shoulder.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
              <inertial pos="0.0 -0.131 0.0" mass="2.05" diaginertia="0.014 0.003 0.015"/>
              <geom fromto="0 0 0 0.0 -0.3 0.0"/>
              <body name="r_forearm" pos="0.0 -0.3 0.0">
                <joint name="r_elbow.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
                <inertial pos="0.0 -0.116 0.0" mass="1.45" diaginertia="0.009 0.001 0.009999999999999998"/>
                <geom fromto="0 0 0 0.0 -0.27 0.0"/>
                <body name="r_hand" pos="0.0 -0.27 0.0">
                  <joint name="r_wrist.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0"/>
                  <joint name="r_wrist.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0"/>
                  <joint name="r_wrist.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0"/>
                  <inertial pos="0.0 -0.08 0.0" mass="0.53" diaginertia="0.001 0.001 0.001"/>
                  <site name="right_palm" pos="0.0 -0.1 0.0" size="0.02"/>
                  <geom fromto="0 0 0 0.0 -0.1 0.0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <keyframe>
    <key name="initial" qpos="0.0 0.0 0.0 -0.7853981633974483 0.7853981633974483 0.0 0.0 0.0 0.0 0.7853981633974483 -0.7853981633974483 0.0 0.0 0.0 0.0 0.0 0.0 1.5707963267948966 0.0 0.9599310885968813 1.5707963267948966 0.0 0.0 -0.9599310885968813 -1.5707963267948966 0.0 0.9599310885968813 1.5707963267948966 0.0 0.0 -0.9599310885968813"/>
  </keyframe>
</mujoco>
