<mujoco model="spray_bottle">
  <worldbody>
    <body name="spray_bottle">
      <freejoint name="spray_bottle_free"/>
      <geom type="box" size="0.035 0.0225 0.085" pos="-0.014 0 -0.0375" mass="0.53" friction="0.4 0.005 0.0001" condim="4" rgba="0.35 0.6 0.85 1"/>
      <geom type="box" size="0.025 0.018 0.0075" pos="-0.014 0 0.055" mass="0.01" friction="0.4 0.005 0.0001" condim="4" rgba="0.35 0.6 0.85 1"/>
      <geom type="cylinder" size="0.015 0.01" pos="-0.014 0 0.0725" mass="0.01" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.95 0.95 1"/>
      <geom type="box" size="0.0375 0.015 0.02" pos="0.0035 0 0.1025" mass="0.03" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.95 0.95 1"/>
      <geom type="box" size="0.004 0.007 0.008" pos="0.045 0 0.1075" mass="0.003" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.95 0.95 1"/>
      <geom type="box" size="0.005 0.006 0.0135" pos="0.02 0 0.069" mass="0.007" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.95 0.95 1"/>
    </body>
  </worldbody>
</mujoco>
