<mujoco model="puzzle_cube">
  <worldbody>
    <body name="puzzle_cube">
      <freejoint name="puzzle_cube_free"/>
      <geom type="box" size="0.028 0.028 0.028" mass="0.086" friction="0.4 0.005 0.0001" condim="4" rgba="0.08 0.08 0.08 1"/>
      <geom type="box" size="0.025 0.025 0.00025" pos="0 0 0.02825" mass="0.0007" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.95 0.95 1"/>
      <geom type="box" size="0.025 0.025 0.00025" pos="0 0 -0.02825" mass="0.0007" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.85 0.1 1"/>
      <geom type="box" size="0.00025 0.025 0.025" pos="0.02825 0 0" mass="0.0007" friction="0.4 0.005 0.0001" condim="4" rgba="0.8 0.1 0.1 1"/>
      <geom type="box" size="0.00025 0.025 0.025" pos="-0.02825 0 0" mass="0.0007" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.5 0.1 1"/>
      <geom type="box" size="0.025 0.00025 0.025" pos="0 0.02825 0" mass="0.0007" friction="0.4 0.005 0.0001" condim="4" rgba="0.1 0.3 0.8 1"/>
      <geom type="box" size="0.025 0.00025 0.025" pos="0 -0.02825 0" mass="0.0007" friction="0.4 0.005 0.0001" condim="4" rgba="0.1 0.6 0.25 1"/>
    </body>
  </worldbody>
</mujoco>
