<mujoco model="peanut_butter_jar">
  <worldbody>
    <body name="peanut_butter_jar">
      <freejoint name="peanut_butter_jar_free"/>
      <geom type="cylinder" size="0.041 0.045" pos="0 0 -0.01" mass="0.48" friction="0.4 0.005 0.0001" condim="4" rgba="0.62 0.42 0.2 1"/>
      <geom type="cylinder" size="0.04 0.01" pos="0 0 0.045" mass="0.02" friction="0.4 0.005 0.0001" condim="4" rgba="0.8 0.1 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
