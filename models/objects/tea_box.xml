<mujoco model="tea_box">
  <worldbody>
    <body name="tea_box">
      <freejoint name="tea_box_free"/>
      <geom type="box" size="0.0325 0.0375 0.0625" mass="0.1" friction="0.5 0.005 0.0001" condim="4" rgba="0.3 0.6 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
