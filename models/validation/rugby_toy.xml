<mujoco model="rugby_toy">
  <!-- A soft PU-foam rugby-ball toy, 140 x 80 mm, lying on its side. Mass from its volume
       (4/3 pi 70 x 40 x 40 mm = 469 cm3) at 0.1 g/cm3, the density of moulded "stress ball"
       PU foam (such foams span about 0.05-0.2 g/cm3): 47 g. Friction 0.8: foam on wood, as the
       catalogue's tennis ball (assumed, not measured). -->
  <worldbody>
    <body name="rugby_toy">
      <freejoint name="rugby_toy_free"/>
      <geom type="ellipsoid" size="0.07 0.04 0.04" mass="0.047" friction="0.8 0.005 0.0001" condim="4" rgba="0.85 0.3 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
