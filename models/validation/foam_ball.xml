<mujoco model="foam_ball">
  <!-- A 70 mm soft foam ball (a child's PU-foam ball). Mass from its volume (180 cm3) at
       0.1 g/cm3, the density of moulded PU foam balls (about 0.05-0.2 g/cm3): 18 g. Friction
       0.9: foam grips (assumed, not measured). -->
  <worldbody>
    <body name="foam_ball">
      <freejoint name="foam_ball_free"/>
      <geom type="sphere" size="0.035" mass="0.018" friction="0.9 0.005 0.0001" condim="4" rgba="0.2 0.5 0.95 1"/>
    </body>
  </worldbody>
</mujoco>
