<mujoco model="mustard_bottle">
  <worldbody>
    <body name="mustard_bottle">
      <freejoint name="mustard_bottle_free"/>
      <geom type="box" size="0.029 0.0475 0.07" pos="0 0 -0.025" mass="0.565" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.8 0.1 1"/>
      <geom type="box" size="0.022 0.035 0.01" pos="0 0 0.055" mass="0.02" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.8 0.1 1"/>
      <geom type="cylinder" size="0.014 0.0075" pos="0 0 0.0725" mass="0.012" friction="0.4 0.005 0.0001" condim="4" rgba="0.85 0.15 0.1 1"/>
      <geom type="cylinder" size="0.006 0.0075" pos="0 0 0.0875" mass="0.003" friction="0.4 0.005 0.0001" condim="4" rgba="0.85 0.15 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
