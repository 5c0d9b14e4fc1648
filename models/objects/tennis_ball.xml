<mujoco model="tennis_ball">
  <worldbody>
    <body name="tennis_ball">
      <freejoint name="tennis_ball_free"/>
      <geom type="sphere" size="0.033" mass="0.058" friction="0.8 0.005 0.0001" condim="4" rgba="0.8 0.9 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
