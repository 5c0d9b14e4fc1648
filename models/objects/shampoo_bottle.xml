<mujoco model="shampoo_bottle">
  <worldbody>
    <body name="shampoo_bottle">
      <freejoint name="shampoo_bottle_free"/>
      <geom type="box" size="0.0225 0.0425 0.0875" pos="0 0 -0.0125" mass="0.43" friction="0.4 0.005 0.0001" condim="4" rgba="0.3 0.55 0.8 1"/>
      <geom type="box" size="0.018 0.03 0.0125" pos="0 0 0.0875" mass="0.02" friction="0.4 0.005 0.0001" condim="4" rgba="0.93 0.93 0.93 1"/>
    </body>
  </worldbody>
</mujoco>
