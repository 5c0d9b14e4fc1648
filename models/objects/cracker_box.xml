<mujoco model="cracker_box">
  <worldbody>
    <body name="cracker_box">
      <freejoint name="cracker_box_free"/>
      <geom type="box" size="0.03 0.08 0.105" mass="0.41" friction="0.5 0.005 0.0001" condim="4" rgba="0.8 0.15 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
