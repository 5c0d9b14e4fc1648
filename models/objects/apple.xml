<mujoco model="apple">
  <worldbody>
    <body name="apple">
      <freejoint name="apple_free"/>
      <geom type="ellipsoid" size="0.038 0.038 0.034" pos="0 0 -0.00365" mass="0.19" friction="0.75 0.005 0.0001" condim="4" rgba="0.75 0.1 0.1 1"/>
      <geom type="box" size="0.01 0.01 0.002" pos="0 0 -0.03615" mass="0.007" friction="0.75 0.005 0.0001" condim="4" rgba="0.75 0.1 0.1 1"/>
      <geom type="capsule" size="0.0018" fromto="0 0 0.02635 0.002 0 0.03635" mass="0.003" friction="0.75 0.005 0.0001" condim="4" rgba="0.35 0.25 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
