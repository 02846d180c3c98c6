<!--
  Scene for the biped: the robot (biped.xml), a floor, light and sky. The floor is a plane through
  the world origin; BipedSlope-v0 tilts it (the mocap body "floor_frame") at every reset to the episode's
  slope, so the gravity stays vertical and a render shows the slope itself.
-->
<mujoco model="biped scene">
  <include file="biped.xml"/>

  <statistic center="0 0 0.15" extent="0.6"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
    <global azimuth="150" elevation="-15" offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512"
             height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="8 8"
              reflectance="0.1"/>
  </asset>

  <worldbody>
    <light pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <!-- A mocap body, so the tilt set in MjData.mocap_quat enters the kinematics at every step
         (the poses of geoms fixed to the world body are computed once and never again). -->
    <body name="floor_frame" mocap="true">
      <geom name="floor" type="plane" size="0 0 0.05" material="groundplane" contype="1"
            conaffinity="1" condim="3" friction="0.9 0.005 0.0001" solref="0.004 1"/>
    </body>
  </worldbody>
</mujoco>
