<mujoco model="shelf_bracket">
  <!-- A steel L shelf bracket standing on one leg: two 100 x 25 x 5 mm legs at a right angle.
       Mass from steel's 7.85 g/cm3 and 24.4 cm3 of metal: 191 g. Friction 0.4: steel on wood
       is 0.2-0.6 (Engineering ToolBox, "Friction and friction coefficients"). -->
  <worldbody>
    <body name="shelf_bracket">
      <freejoint name="shelf_bracket_free"/>
      <geom type="box" size="0.05 0.0125 0.0025" pos="0 0 -0.0475" mass="0.098" friction="0.4 0.005 0.0001" condim="4" rgba="0.35 0.35 0.38 1"/>
      <geom type="box" size="0.0025 0.0125 0.05" pos="-0.0475 0 0" mass="0.093" friction="0.4 0.005 0.0001" condim="4" rgba="0.35 0.35 0.38 1"/>
    </body>
  </worldbody>
</mujoco>
