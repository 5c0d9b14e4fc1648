<mujoco model="deodorant">
  <worldbody>
    <body name="deodorant">
      <freejoint name="deodorant_free"/>
      <geom type="box" size="0.025 0.0175 0.0525" pos="0 0 -0.0175" mass="0.09" friction="0.4 0.005 0.0001" condim="4" rgba="0.2 0.35 0.7 1"/>
      <geom type="box" size="0.024 0.0165 0.0175" pos="0 0 0.0525" mass="0.01" friction="0.4 0.005 0.0001" condim="4" rgba="0.93 0.93 0.93 1"/>
    </body>
  </worldbody>
</mujoco>
