<mujoco model="toothpaste_box">
  <worldbody>
    <body name="toothpaste_box">
      <freejoint name="toothpaste_box_free"/>
      <geom type="box" size="0.0175 0.0225 0.095" mass="0.13" friction="0.5 0.005 0.0001" condim="4" rgba="0.85 0.15 0.15 1"/>
    </body>
  </worldbody>
</mujoco>
