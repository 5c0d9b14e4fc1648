<mujoco model="salt_shaker">
  <worldbody>
    <body name="salt_shaker">
      <freejoint name="salt_shaker_free"/>
      <geom type="cylinder" size="0.025 0.035" pos="0 0 -0.01" mass="0.14" friction="0.35 0.005 0.0001" condim="4" rgba="0.9 0.9 0.9 1"/>
      <geom type="cylinder" size="0.024 0.0075" pos="0 0 0.0325" mass="0.015" friction="0.35 0.005 0.0001" condim="4" rgba="0.72 0.72 0.74 1"/>
      <geom type="ellipsoid" size="0.024 0.024 0.005" pos="0 0 0.04" mass="0.005" friction="0.35 0.005 0.0001" condim="4" rgba="0.72 0.72 0.74 1"/>
    </body>
  </worldbody>
</mujoco>
