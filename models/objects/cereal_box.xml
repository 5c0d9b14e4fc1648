<mujoco model="cereal_box">
  <worldbody>
    <body name="cereal_box">
      <freejoint name="cereal_box_free"/>
      <geom type="box" size="0.025 0.065 0.095" mass="0.3" friction="0.5 0.005 0.0001" condim="4" rgba="0.92 0.75 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
