<mujoco model="tv_remote">
  <worldbody>
    <body name="tv_remote">
      <freejoint name="tv_remote_free"/>
      <geom type="box" size="0.09 0.025 0.011" mass="0.15" friction="0.4 0.005 0.0001" condim="4" rgba="0.15 0.15 0.15 1"/>
    </body>
  </worldbody>
</mujoco>
