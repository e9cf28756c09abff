<!-- STS-49 capture scene (eva-sandbox `sandbox export mjcf --scene`): world = left boot frame
     (x toward the satellite, y up, z right); ball joints as hinges roll-yaw-pitch with eq. 6
     springs and dampers and the eq. 7 stop angles as ranges; satellite and bar free; welds as
     equalities; keyframe `initial` = the dynamic coupling's assembled initial state. -->
<mujoco model="sts49_capture_scene">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option gravity="0 0 0" timestep="0.001"/>
  <default><geom type="capsule" size="0.03" contype="0" conaffinity="0" rgba="0.8 0.8 0.9 1"/></default>
  <worldbody>
    <site name="left_boot" pos="0 0 0" size="0.02"/>
    <site name="right_boot_anchor" pos="2.0261705724680668e-16 2.7755575615628914e-16 0.18000000000000002" quat="1.0 -1.8983519757345717e-26 -2.0930819435209885e-26 1.5462755858716704e-16" size="0.02"/>
    <body name="l_lower_leg" pos="0 0 0">
      <joint name="l_ankle.pitch" type="hinge" pos="0 0 0" axis="0 0 -1.0" range="-0.6632251157578453 0.6108652381980153" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
      <joint name="l_ankle.yaw" type="hinge" pos="0 0 0" axis="0 -1.0 0" range="-0.5235987755982988 0.5235987755982988" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
      <joint name="l_ankle.roll" type="hinge" pos="0 0 0" axis="-1.0 0 0" range="-0.4188790204786391 0.4014257279586958" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
      <inertial pos="0.0 0.255 0.0" mass="4.04" diaginertia="0.062 0.007 0.063"/>
      <geom fromto="0 0 0 0 0.45 0"/>
      <body name="l_upper_leg" pos="0 0.45 0">
        <joint name="l_knee.pitch" type="hinge" pos="0 0 0" axis="0 0 -1.0" range="-2.181661564992912 0.0" stiffness="199.96227050065733" springref="-0.7853981633974483" damping="20.05352282957881"/>
        <inertial pos="0.0 0.244 0.0" mass="10.34" diaginertia="0.17 0.046 0.178"/>
        <geom fromto="0 0 0 0 0.43 0"/>
        <body name="pelvis" pos="0 0.43 0">
          <joint name="l_hip.pitch" type="hinge" pos="0 0 0" axis="0 0 -1.0" range="-0.5235987755982988 1.9722220547535925" stiffness="199.96227050065733" springref="0.7853981633974483" damping="20.05352282957881"/>
          <joint name="l_hip.yaw" type="hinge" pos="0 0 0" axis="0 -1.0 0" range="-0.6806784082777885 0.5934119456780721" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
          <joint name="l_hip.roll" type="hinge" pos="0 0 0" axis="-1.0 0 0" range="-0.5410520681182421 0.9250245035569946" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
          <inertial pos="0.0 0.06 0.09" mass="12.3" diaginertia="0.112 0.13 0.104"/>
          <geom fromto="0 0 0 0.0 0.0 0.18"/>
          <geom fromto="0 0 0 0.0 0.1 0.09"/>
          <body name="r_upper_leg" pos="0.0 0.0 0.18">
            <joint name="r_hip.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" range="-0.9250245035569946 0.5410520681182421" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
            <joint name="r_hip.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" range="-0.5934119456780721 0.6806784082777885" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
            <joint name="r_hip.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="-0.5235987755982988 1.9722220547535925" stiffness="199.96227050065733" springref="0.7853981633974483" damping="20.05352282957881"/>
            <inertial pos="0.0 -0.186 0.0" mass="10.34" diaginertia="0.17 0.046 0.178"/>
            <geom fromto="0 0 0 0.0 -0.43 0.0"/>
            <body name="r_lower_leg" pos="0.0 -0.43 0.0">
              <joint name="r_knee.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="-2.181661564992912 0.0" stiffness="199.96227050065733" springref="-0.7853981633974483" damping="20.05352282957881"/>
              <inertial pos="0.0 -0.195 0.0" mass="4.04" diaginertia="0.062 0.007 0.063"/>
              <geom fromto="0 0 0 0.0 -0.45 0.0"/>
              <body name="r_foot" pos="0.0 -0.45 0.0">
                <joint name="r_ankle.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" range="-0.4014257279586958 0.4188790204786391" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
                <joint name="r_ankle.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" range="-0.5235987755982988 0.5235987755982988" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
                <joint name="r_ankle.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="-0.6632251157578453 0.6108652381980153" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
                <inertial pos="0.054 -0.035 0.0" mass="1.17" diaginertia="0.0012 0.0047 0.0051"/>
                <site name="right_boot" pos="0.0 0.0 0.0" size="0.02"/>
              </body>
            </body>
          </body>
          <body name="torso" pos="0.0 0.1 0.09">
            <joint name="sacroiliac.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" range="-0.6108652381980153 0.6108652381980153" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
            <joint name="sacroiliac.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" range="-0.7853981633974483 0.7853981633974483" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
            <joint name="sacroiliac.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="-1.3962634015954636 0.4363323129985824" stiffness="199.96227050065733" springref="0.0" damping="20.05352282957881"/>
            <inertial pos="-0.14538331510390773 0.2947419707666302 0.0" mass="100.57" fullinertia="6.792523554141394 3.4809854732027445 6.063509027344139 0.07687869702694633 0.0 0.0"/>
            <geom fromto="0 0 0 0.0 0.45 -0.19"/>
            <geom fromto="0 0 0 0.0 0.45 0.19"/>
            <site name="left_shoulder" pos="0.0 0.45 -0.19" size="0.02"/>
            <site name="right_shoulder" pos="0.0 0.45 0.19" size="0.02"/>
            <body name="l_upper_arm" pos="0.0 0.45 -0.19">
              <joint name="l_shoulder.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" range="-0.8377580409572782 2.3387411976724017" stiffness="40.10704565915762" springref="1.5707963267948966" damping="20.05352282957881"/>
              <joint name="l_shoulder.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" range="-1.6929693744344996 0.5934119456780721" stiffness="40.10704565915762" springref="0.0" damping="20.05352282957881"/>
              <joint name="l_shoulder.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="-1.064650843716541 3.2812189937493397" stiffness="40.10704565915762" springref="0.9599310885968813" damping="20.05352282957881"/>
              <inertial pos="0.0 -0.131 0.0" mass="2.05" diaginertia="0.014 0.003 0.015"/>
              <geom fromto="0 0 0 0.0 -0.3 0.0"/>
              <body name="l_forearm" pos="0.0 -0.3 0.0">
                <joint name="l_elbow.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="0.0 2.478367537831948" stiffness="40.10704565915762" springref="1.5707963267948966" damping="20.05352282957881"/>
                <inertial pos="0.0 -0.116 0.0" mass="1.45" diaginertia="0.009 0.001 0.009999999999999998"/>
                <geom fromto="0 0 0 0.0 -0.27 0.0"/>
                <body name="l_hand" pos="0.0 -0.27 0.0">
                  <joint name="l_wrist.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" range="-0.8203047484373349 0.47123889803846897" stiffness="40.10704565915762" springref="0.0" damping="20.05352282957881"/>
                  <joint name="l_wrist.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" range="-1.3439035240356338 1.9722220547535925" stiffness="40.10704565915762" springref="0.0" damping="20.05352282957881"/>
                  <joint name="l_wrist.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="-1.7278759594743862 1.5707963267948966" stiffness="40.10704565915762" springref="-0.9599310885968813" damping="20.05352282957881"/>
                  <inertial pos="0.0 -0.08 0.0" mass="0.53" diaginertia="0.001 0.001 0.001"/>
                  <site name="left_palm" pos="0.0 -0.1 0.0" size="0.02"/>
                  <geom fromto="0 0 0 0.0 -0.1 0.0"/>
                </body>
              </body>
            </body>
            <body name="r_upper_arm" pos="0.0 0.45 0.19">
              <joint name="r_shoulder.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" range="-2.3387411976724017 0.8377580409572782" stiffness="40.10704565915762" springref="-1.5707963267948966" damping="20.05352282957881"/>
              <joint name="r_shoulder.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" range="-0.5934119456780721 1.6929693744344996" stiffness="40.10704565915762" springref="0.0" damping="20.05352282957881"/>
              <joint name="r_shoulder.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="-1.064650843716541 3.2812189937493397" stiffness="40.10704565915762" springref="0.9599310885968813" damping="20.05352282957881"/>
              <inertial pos="0.0 -0.131 0.0" mass="2.05" diaginertia="0.014 0.003 0.015"/>
              <geom fromto="0 0 0 0.0 -0.3 0.0"/>
              <body name="r_forearm" pos="0.0 -0.3 0.0">
                <joint name="r_elbow.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="0.0 2.478367537831948" stiffness="40.10704565915762" springref="1.5707963267948966" damping="20.05352282957881"/>
                <inertial pos="0.0 -0.116 0.0" mass="1.45" diaginertia="0.009 0.001 0.009999999999999998"/>
                <geom fromto="0 0 0 0.0 -0.27 0.0"/>
                <body name="r_hand" pos="0.0 -0.27 0.0">
                  <joint name="r_wrist.roll" type="hinge" pos="0 0 0" axis="1.0 0.0 0.0" range="-0.47123889803846897 0.8203047484373349" stiffness="40.10704565915762" springref="0.0" damping="20.05352282957881"/>
                  <joint name="r_wrist.yaw" type="hinge" pos="0 0 0" axis="0.0 1.0 0.0" range="-1.9722220547535925 1.3439035240356338" stiffness="40.10704565915762" springref="0.0" damping="20.05352282957881"/>
                  <joint name="r_wrist.pitch" type="hinge" pos="0 0 0" axis="0.0 0.0 1.0" range="-1.7278759594743862 1.5707963267948966" stiffness="40.10704565915762" springref="-0.9599310885968813" damping="20.05352282957881"/>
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
    <body name="satellite" pos="1.6336697238060582 1.3040559159102154 0.09000000000000008">
      <freejoint name="satellite"/>
      <inertial pos="0 0 0" mass="4065.0" diaginertia="6781.0 6114.0 6140.0"/>
      <geom name="satellite_body" type="cylinder" fromto="-1.29 0.0 0.0 0.6599999999999999 0.0 0.0" size="1.8265501260172492" rgba="0.45 0.5 0.62 1"/>
      <geom name="ring_0" fromto="-1.34 0.0 -1.175 -1.34 -0.1533682758585606 -1.1649477121142273" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_1" fromto="-1.34 -0.1533682758585606 -1.1649477121142273 -1.34 -0.30411237799546187 -1.1349628458896552" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_2" fromto="-1.34 -0.30411237799546187 -1.1349628458896552 -1.34 -0.4496530330289805 -1.085558450700762" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_3" fromto="-1.34 -0.4496530330289805 -1.085558450700762 -1.34 -0.5874999999999999 -1.0175798494467154" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_4" fromto="-1.34 -0.5874999999999999 -1.0175798494467154 -1.34 -0.7152946790852468 -0.9321901748422013" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_5" fromto="-1.34 -0.7152946790852468 -0.9321901748422013 -1.34 -0.8308504678941933 -0.8308504678941935" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_6" fromto="-1.34 -0.8308504678941933 -0.8308504678941935 -1.34 -0.9321901748422013 -0.7152946790852468" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_7" fromto="-1.34 -0.9321901748422013 -0.7152946790852468 -1.34 -1.0175798494467154 -0.5875000000000001" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_8" fromto="-1.34 -1.0175798494467154 -0.5875000000000001 -1.34 -1.085558450700762 -0.4496530330289806" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_9" fromto="-1.34 -1.085558450700762 -0.4496530330289806 -1.34 -1.1349628458896552 -0.30411237799546187" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_10" fromto="-1.34 -1.1349628458896552 -0.30411237799546187 -1.34 -1.1649477121142273 -0.15336827585856078" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_11" fromto="-1.34 -1.1649477121142273 -0.15336827585856078 -1.34 -1.175 -7.194799944990701e-17" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_12" fromto="-1.34 -1.175 -7.194799944990701e-17 -1.34 -1.1649477121142273 0.15336827585856064" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_13" fromto="-1.34 -1.1649477121142273 0.15336827585856064 -1.34 -1.1349628458896552 0.30411237799546176" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_14" fromto="-1.34 -1.1349628458896552 0.30411237799546176 -1.34 -1.085558450700762 0.4496530330289802" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_15" fromto="-1.34 -1.085558450700762 0.4496530330289802 -1.34 -1.0175798494467154 0.5874999999999998" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_16" fromto="-1.34 -1.0175798494467154 0.5874999999999998 -1.34 -0.9321901748422013 0.7152946790852468" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_17" fromto="-1.34 -0.9321901748422013 0.7152946790852468 -1.34 -0.8308504678941935 0.8308504678941933" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_18" fromto="-1.34 -0.8308504678941935 0.8308504678941933 -1.34 -0.715294679085247 0.9321901748422012" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_19" fromto="-1.34 -0.715294679085247 0.9321901748422012 -1.34 -0.5874999999999999 1.0175798494467154" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_20" fromto="-1.34 -0.5874999999999999 1.0175798494467154 -1.34 -0.44965303302898063 1.085558450700762" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_21" fromto="-1.34 -0.44965303302898063 1.085558450700762 -1.34 -0.3041123779954622 1.1349628458896552" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_22" fromto="-1.34 -0.3041123779954622 1.1349628458896552 -1.34 -0.15336827585856108 1.1649477121142273" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_23" fromto="-1.34 -0.15336827585856108 1.1649477121142273 -1.34 -1.4389599889981402e-16 1.175" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_24" fromto="-1.34 -1.4389599889981402e-16 1.175 -1.34 0.15336827585856083 1.1649477121142273" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_25" fromto="-1.34 0.15336827585856083 1.1649477121142273 -1.34 0.3041123779954619 1.1349628458896552" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_26" fromto="-1.34 0.3041123779954619 1.1349628458896552 -1.34 0.44965303302898035 1.085558450700762" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_27" fromto="-1.34 0.44965303302898035 1.085558450700762 -1.34 0.5874999999999997 1.0175798494467156" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_28" fromto="-1.34 0.5874999999999997 1.0175798494467156 -1.34 0.7152946790852468 0.9321901748422013" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_29" fromto="-1.34 0.7152946790852468 0.9321901748422013 -1.34 0.8308504678941929 0.8308504678941938" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_30" fromto="-1.34 0.8308504678941929 0.8308504678941938 -1.34 0.9321901748422011 0.715294679085247" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_31" fromto="-1.34 0.9321901748422011 0.715294679085247 -1.34 1.0175798494467152 0.5875000000000006" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_32" fromto="-1.34 1.0175798494467152 0.5875000000000006 -1.34 1.085558450700762 0.4496530330289802" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_33" fromto="-1.34 1.085558450700762 0.4496530330289802 -1.34 1.1349628458896552 0.30411237799546176" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_34" fromto="-1.34 1.1349628458896552 0.30411237799546176 -1.34 1.1649477121142273 0.15336827585856067" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_35" fromto="-1.34 1.1649477121142273 0.15336827585856067 -1.34 1.175 2.15843998349721e-16" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_36" fromto="-1.34 1.175 2.15843998349721e-16 -1.34 1.1649477121142273 -0.15336827585856025" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_37" fromto="-1.34 1.1649477121142273 -0.15336827585856025 -1.34 1.1349628458896555 -0.30411237799546137" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_38" fromto="-1.34 1.1349628458896555 -0.30411237799546137 -1.34 1.0855584507007623 -0.4496530330289798" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_39" fromto="-1.34 1.0855584507007623 -0.4496530330289798 -1.34 1.0175798494467154 -0.5875000000000001" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_40" fromto="-1.34 1.0175798494467154 -0.5875000000000001 -1.34 0.932190174842202 -0.7152946790852459" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_41" fromto="-1.34 0.932190174842202 -0.7152946790852459 -1.34 0.8308504678941936 -0.8308504678941931" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_42" fromto="-1.34 0.8308504678941936 -0.8308504678941931 -1.34 0.715294679085247 -0.9321901748422011" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_43" fromto="-1.34 0.715294679085247 -0.9321901748422011 -1.34 0.5875000000000006 -1.0175798494467152" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_44" fromto="-1.34 0.5875000000000006 -1.0175798494467152 -1.34 0.44965303302898024 -1.085558450700762" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_45" fromto="-1.34 0.44965303302898024 -1.085558450700762 -1.34 0.30411237799546287 -1.134962845889655" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_46" fromto="-1.34 0.30411237799546287 -1.134962845889655 -1.34 0.15336827585856075 -1.1649477121142273" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
      <geom name="ring_47" fromto="-1.34 0.15336827585856075 -1.1649477121142273 -1.34 2.8779199779962803e-16 -1.175" size="0.02" conaffinity="2" rgba="0.9 0.55 0.15 1"/>
    </body>
    <body name="bar" pos="-0.11344466480873541 1.3040559159102154 0.9000000000000001">
      <freejoint name="bar"/>
      <inertial pos="0 0 0" mass="73.21" diaginertia="71.763 87.579 15.869"/>
      <geom name="beam" fromto="0.28 0.0 -1.985 0.28 0.0 0.365" size="0.025" rgba="0.95 0.78 0.2 1"/>
      <geom name="left_guide_0" fromto="0.31 0.0 -1.985 0.37 0.0 -2.045" size="0.012" contype="2" friction="0.25 0.005 0.0001" rgba="0.85 0.25 0.2 1"/>
      <geom name="left_guide_1" fromto="0.31 0.0 -1.985 0.37 0.0 -1.925" size="0.012" contype="2" friction="0.25 0.005 0.0001" rgba="0.85 0.25 0.2 1"/>
      <site name="left_guide_apex" pos="0.31 0.0 -1.985" size="0.015"/>
      <geom name="right_guide_0" fromto="0.31 0.0 0.365 0.37 0.0 0.305" size="0.012" contype="2" friction="0.25 0.005 0.0001" rgba="0.85 0.25 0.2 1"/>
      <geom name="right_guide_1" fromto="0.31 0.0 0.365 0.37 0.0 0.425" size="0.012" contype="2" friction="0.25 0.005 0.0001" rgba="0.85 0.25 0.2 1"/>
      <site name="right_guide_apex" pos="0.31 0.0 0.365" size="0.015"/>
      <geom name="wheel_0" fromto="0.31 0.0 -0.665 0.31 0.055489097692938014 -0.6760374677858635" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_1" fromto="0.31 0.055489097692938014 -0.6760374677858635 0.31 0.10253048327204937 -0.7074695167279507" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_2" fromto="0.31 0.10253048327204937 -0.7074695167279507 0.31 0.13396253221413656 -0.7545109023070621" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_3" fromto="0.31 0.13396253221413656 -0.7545109023070621 0.31 0.145 -0.81" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_4" fromto="0.31 0.145 -0.81 0.31 0.13396253221413656 -0.865489097692938" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_5" fromto="0.31 0.13396253221413656 -0.865489097692938 0.31 0.10253048327204939 -0.9125304832720494" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_6" fromto="0.31 0.10253048327204939 -0.9125304832720494 0.31 0.05548909769293803 -0.9439625322141366" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_7" fromto="0.31 0.05548909769293803 -0.9439625322141366 0.31 1.775737858763662e-17 -0.9550000000000001" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_8" fromto="0.31 1.775737858763662e-17 -0.9550000000000001 0.31 -0.055489097692938 -0.9439625322141366" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_9" fromto="0.31 -0.055489097692938 -0.9439625322141366 0.31 -0.10253048327204937 -0.9125304832720494" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_10" fromto="0.31 -0.10253048327204937 -0.9125304832720494 0.31 -0.13396253221413654 -0.8654890976929381" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_11" fromto="0.31 -0.13396253221413654 -0.8654890976929381 0.31 -0.145 -0.81" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_12" fromto="0.31 -0.145 -0.81 0.31 -0.13396253221413656 -0.754510902307062" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_13" fromto="0.31 -0.13396253221413656 -0.754510902307062 0.31 -0.1025304832720494 -0.7074695167279507" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_14" fromto="0.31 -0.1025304832720494 -0.7074695167279507 0.31 -0.055489097692938104 -0.6760374677858635" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <geom name="wheel_15" fromto="0.31 -0.055489097692938104 -0.6760374677858635 0.31 -3.551475717527324e-17 -0.665" size="0.01" rgba="0.3 0.3 0.32 1"/>
      <site name="bar_left_palm" pos="0.31 0.0 -0.9550000000000001" quat="-0.4999999999999999 -0.5 0.5000000000000002 -0.5" size="0.015"/>
      <site name="bar_right_palm" pos="0.31 0.0 -0.665" quat="0.5000000000000001 -0.5000000000000001 0.5 0.5" size="0.015"/>
    </body>
  </worldbody>
  <equality>
    <weld name="right_boot" site1="right_boot" site2="right_boot_anchor"/>
    <weld name="left_palm" site1="left_palm" site2="bar_left_palm"/>
    <weld name="right_palm" site1="right_palm" site2="bar_right_palm"/>
  </equality>
  <keyframe>
    <key name="initial" qpos="-9.747253950164971e-5 2.9317234533473674e-18 -4.1993712201991427e-17 -0.7854311603116141 0.7853792325249392 5.0174832112470875e-17 9.518609795226124e-17 6.432297279162586e-17 4.176335676776869e-17 0.7853792325249396 -0.7854311603116144 -1.1131023910235437e-17 1.1344801398629599e-17 -9.747253950153527e-5 8.773339865118272e-17 1.1419909627405607e-17 9.20577485891493e-6 1.5707939963012911 -5.985733508683829e-5 0.9491044660343163 1.5723365321142888 -5.928522615049113e-5 7.90064044513799e-5 -0.9506446692663156 -1.570793996301291 5.985733508678278e-5 0.9491044660343161 1.5723365321142886 5.928522615053967e-5 -7.900640445148934e-5 -0.9506446692663156 1.6336697238060582 1.3040559159102154 0.09000000000000008 1.0 0.0 0.0 0.0 -0.11344466480873541 1.3040559159102154 0.9000000000000001 1.0 0.0 0.0 0.0" qvel="0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.10471975511965977 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0"/>
  </keyframe>
</mujoco>
