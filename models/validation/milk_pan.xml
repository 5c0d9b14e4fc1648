<mujoco model="milk_pan">
  <!-- A 12 cm stainless-steel milk pan with its lid on (the pot as one 120 x 70 mm cylinder,
       too wide for the 85 mm stroke: only the handle, 22 mm thick and 130 mm long, fits the
       gripper). Mass 0.5 kg: the usual listed weight of 12 cm stainless milk pans is
       0.45-0.6 kg (not measured here); the handle 80 g of it. Friction 0.4: steel on wood is
       0.2-0.6 (Engineering ToolBox, "Friction and friction coefficients"). -->
  <worldbody>
    <body name="milk_pan">
      <freejoint name="milk_pan_free"/>
      <geom type="cylinder" size="0.06 0.035" pos="-0.0705 0 -0.003" mass="0.42" friction="0.4 0.005 0.0001" condim="4" rgba="0.75 0.75 0.78 1"/>
      <geom type="capsule" size="0.011" fromto="-0.0105 0 0.017 0.1195 0 0.027" mass="0.08" friction="0.4 0.005 0.0001" condim="4" rgba="0.1 0.1 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
