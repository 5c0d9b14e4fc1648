<mujoco model="watering_can">
  <!-- A child's 0.5 l plastic watering can, empty: an 80 mm body 110 mm high, a spout forward
       (+x) and a bow handle over the back. Mass from blow-moulded HDPE (0.95 g/cm3) with 1.5 mm
       walls: the body's 377 cm2 of wall 54 g, the spout and handle 24 g: 80 g. Friction 0.4:
       plastic on wood (assumed, as the catalogue's plastics). -->
  <worldbody>
    <body name="watering_can">
      <freejoint name="watering_can_free"/>
      <geom type="cylinder" size="0.04 0.055" pos="-0.022 0 -0.007" mass="0.056" friction="0.4 0.005 0.0001" condim="4" rgba="0.2 0.7 0.3 1"/>
      <geom type="capsule" size="0.006" fromto="0.013 0 -0.042 0.078 0 0.038" mass="0.008" friction="0.4 0.005 0.0001" condim="4" rgba="0.2 0.7 0.3 1"/>
      <geom type="capsule" size="0.007" fromto="-0.077 0 -0.032 -0.077 0 0.055" mass="0.007" friction="0.4 0.005 0.0001" condim="4" rgba="0.2 0.7 0.3 1"/>
      <geom type="capsule" size="0.007" fromto="-0.077 0 0.055 -0.012 0 0.055" mass="0.006" friction="0.4 0.005 0.0001" condim="4" rgba="0.2 0.7 0.3 1"/>
      <geom type="capsule" size="0.007" fromto="-0.077 0 -0.032 -0.057 0 -0.032" mass="0.003" friction="0.4 0.005 0.0001" condim="4" rgba="0.2 0.7 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
