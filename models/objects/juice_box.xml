<mujoco model="juice_box">
  <worldbody>
    <body name="juice_box">
      <freejoint name="juice_box_free"/>
      <geom type="box" size="0.02 0.0325 0.0525" mass="0.22" friction="0.5 0.005 0.0001" condim="4" rgba="0.95 0.6 0.15 1"/>
    </body>
  </worldbody>
</mujoco>
