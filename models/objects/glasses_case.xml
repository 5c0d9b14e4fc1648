<mujoco model="glasses_case">
  <worldbody>
    <body name="glasses_case">
      <freejoint name="glasses_case_free"/>
      <geom type="box" size="0.08 0.03 0.02" mass="0.08" friction="0.6 0.005 0.0001" condim="4" rgba="0.15 0.2 0.35 1"/>
    </body>
  </worldbody>
</mujoco>
