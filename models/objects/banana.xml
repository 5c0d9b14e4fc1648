<mujoco model="banana">
  <worldbody>
    <body name="banana">
      <freejoint name="banana_free"/>
      <geom type="capsule" size="0.01" fromto="-0.086086 0.013454 -0.008 -0.043557 -0.000673 0" mass="0.02" friction="0.75 0.005 0.0001" condim="4" rgba="0.93 0.82 0.25 1"/>
      <geom type="capsule" size="0.018" fromto="-0.043557 -0.000673 0 0.001 -0.005454 0" mass="0.04" friction="0.75 0.005 0.0001" condim="4" rgba="0.93 0.82 0.25 1"/>
      <geom type="capsule" size="0.018" fromto="0.001 -0.005454 0 0.045557 -0.000673 0" mass="0.04" friction="0.75 0.005 0.0001" condim="4" rgba="0.93 0.82 0.25 1"/>
      <geom type="capsule" size="0.008" fromto="0.045557 -0.000673 0 0.088086 0.013454 -0.01" mass="0.02" friction="0.75 0.005 0.0001" condim="4" rgba="0.93 0.82 0.25 1"/>
    </body>
  </worldbody>
</mujoco>
