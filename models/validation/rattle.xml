<mujoco model="rattle">
  <!-- A baby's dumbbell rattle lying down: two hollow 50 mm ABS balls on an 18 mm handle, 150 mm
       long. Mass from ABS (1.05 g/cm3): each ball's 2 mm shell 79 cm2 x 0.2 cm = 16.5 g, plus
       4.5 g of beads, 21 g; the solid handle (60 mm of 18 mm rod) 16 g: 58 g. Friction 0.4:
       smooth plastic on wood (assumed, as the catalogue's plastics). -->
  <worldbody>
    <body name="rattle">
      <freejoint name="rattle_free"/>
      <geom type="sphere" size="0.025" pos="-0.05 0 0" mass="0.021" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.8 0.2 1"/>
      <geom type="sphere" size="0.025" pos="0.05 0 0" mass="0.021" friction="0.4 0.005 0.0001" condim="4" rgba="0.95 0.8 0.2 1"/>
      <geom type="capsule" size="0.009" fromto="-0.03 0 0 0.03 0 0" mass="0.016" friction="0.4 0.005 0.0001" condim="4" rgba="0.3 0.7 0.9 1"/>
    </body>
  </worldbody>
</mujoco>
