<mujoco model="soup_can">
  <worldbody>
    <body name="soup_can">
      <freejoint name="soup_can_free"/>
      <geom type="cylinder" size="0.034 0.05" mass="0.35" friction="0.35 0.005 0.0001" condim="4" rgba="0.75 0.12 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
