<mujoco model="marker">
  <worldbody>
    <body name="marker">
      <freejoint name="marker_free"/>
      <geom type="cylinder" size="0.0085 0.05" pos="0 0 -0.02" mass="0.011" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.95 0.95 1"/>
      <geom type="cylinder" size="0.009 0.02" pos="0 0 0.05" mass="0.004" friction="0.4 0.005 0.0001" condim="4" rgba="0.08 0.08 0.08 1"/>
    </body>
  </worldbody>
</mujoco>
