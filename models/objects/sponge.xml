<mujoco model="sponge">
  <worldbody>
    <body name="sponge">
      <freejoint name="sponge_free"/>
      <geom type="box" size="0.035 0.0225 0.011" pos="0 0 -0.004" mass="0.012" friction="0.8 0.005 0.0001" condim="4" rgba="0.95 0.85 0.3 1"/>
      <geom type="box" size="0.035 0.0225 0.004" pos="0 0 0.011" mass="0.004" friction="0.9 0.005 0.0001" condim="4" rgba="0.15 0.5 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
