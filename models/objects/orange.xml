<mujoco model="orange">
  <worldbody>
    <body name="orange">
      <freejoint name="orange_free"/>
      <geom type="ellipsoid" size="0.036 0.036 0.034" pos="0 0 0.00025" mass="0.145" friction="0.75 0.005 0.0001" condim="4" rgba="0.95 0.55 0.1 1"/>
      <geom type="box" size="0.01 0.01 0.002" pos="0 0 -0.03225" mass="0.005" friction="0.75 0.005 0.0001" condim="4" rgba="0.95 0.55 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
