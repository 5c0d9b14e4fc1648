<mujoco model="toy_block">
  <worldbody>
    <body name="toy_block">
      <freejoint name="toy_block_free"/>
      <geom type="box" size="0.025 0.025 0.025" mass="0.075" friction="0.5 0.005 0.0001" condim="4" rgba="0.85 0.2 0.15 1"/>
    </body>
  </worldbody>
</mujoco>
