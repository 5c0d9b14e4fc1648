<!-- Test scene: the robot, the isolation table, and two movable (mocap) bodies: a large wall for
     depth accuracy and a small occluder for the laser-visibility test. -->
<mujoco model="sensor_test">
  <include file="../../models/robot.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba=".55 .55 .5 1"/>
    <light pos="0 1 3" dir="0 0 -1" directional="true"/>
    <body name="table">
      <geom type="box" size="0.55 0.30 0.015" pos="0 1.10 0.445" rgba="0.8 0.6 0.4 1"/>
      <geom type="box" size="0.02 0.02 0.215" pos="0.5 0.85 0.215"/>
      <geom type="box" size="0.02 0.02 0.215" pos="-0.5 0.85 0.215"/>
    </body>
    <site name="surface_table46" type="box" size="0.55 0.30 0.001" pos="0 1.10 0.46" group="5"/>
    <site name="start_point" pos="0 0 0" size="0.05" group="5"/>
    <body name="wall" mocap="true" pos="0 20 1">
      <geom type="box" size="1.5 1.5 0.005" rgba="0.9 0.9 0.9 1"/>
    </body>
    <body name="occluder" mocap="true" pos="0 30 1">
      <geom type="box" size="0.04 0.04 0.04" rgba="0.2 0.2 0.8 1"/>
    </body>
  </worldbody>
</mujoco>
