<mujoco model="ketchup_bottle">
  <worldbody>
    <body name="ketchup_bottle">
      <freejoint name="ketchup_bottle_free"/>
      <geom type="box" size="0.0275 0.04 0.075" pos="0 0 -0.0225" mass="0.41" friction="0.4 0.005 0.0001" condim="4" rgba="0.72 0.07 0.05 1"/>
      <geom type="box" size="0.022 0.03 0.0075" pos="0 0 0.06" mass="0.015" friction="0.4 0.005 0.0001" condim="4" rgba="0.72 0.07 0.05 1"/>
      <geom type="cylinder" size="0.018 0.015" pos="0 0 0.0825" mass="0.015" friction="0.4 0.005 0.0001" condim="4" rgba="0.93 0.93 0.93 1"/>
    </body>
  </worldbody>
</mujoco>
