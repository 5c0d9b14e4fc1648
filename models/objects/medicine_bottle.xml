<mujoco model="medicine_bottle">
  <worldbody>
    <body name="medicine_bottle">
      <freejoint name="medicine_bottle_free"/>
      <geom type="cylinder" size="0.021 0.031" pos="0 0 -0.009" mass="0.05" friction="0.4 0.005 0.0001" condim="4" rgba="0.8 0.45 0.1 1"/>
      <geom type="cylinder" size="0.022 0.009" pos="0 0 0.031" mass="0.01" friction="0.4 0.005 0.0001" condim="4" rgba="0.93 0.93 0.93 1"/>
    </body>
  </worldbody>
</mujoco>
