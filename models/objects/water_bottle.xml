<mujoco model="water_bottle">
  <worldbody>
    <body name="water_bottle">
      <freejoint name="water_bottle_free"/>
      <geom type="cylinder" size="0.033 0.085" pos="0 0 -0.02" mass="0.52" friction="0.4 0.005 0.0001" condim="4" rgba="0.72 0.84 0.95 1"/>
      <geom type="cylinder" size="0.022 0.01" pos="0 0 0.075" mass="0.02" friction="0.4 0.005 0.0001" condim="4" rgba="0.72 0.84 0.95 1"/>
      <geom type="cylinder" size="0.015 0.01" pos="0 0 0.095" mass="0.01" friction="0.4 0.005 0.0001" condim="4" rgba="0.1 0.3 0.8 1"/>
    </body>
  </worldbody>
</mujoco>
