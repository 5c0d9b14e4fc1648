<mujoco model="soda_can">
  <worldbody>
    <body name="soda_can">
      <freejoint name="soda_can_free"/>
      <geom type="cylinder" size="0.033 0.061" mass="0.385" friction="0.35 0.005 0.0001" condim="4" rgba="0.8 0.1 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
