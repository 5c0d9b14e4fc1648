<mujoco model="hairbrush">
  <!-- A paddle hairbrush lying on its back: a 100 x 70 x 30 mm head (pad and bristles as one
       box) and a 120 x 25 x 20 mm handle. Mass 90 g: paddle brushes are usually listed at
       80-120 g (not measured here). Friction 0.5: bristles and plastic on wood (assumed). -->
  <worldbody>
    <body name="hairbrush">
      <freejoint name="hairbrush_free"/>
      <geom type="box" size="0.05 0.035 0.015" pos="0.06 0 0" mass="0.06" friction="0.5 0.005 0.0001" condim="4" rgba="0.15 0.15 0.2 1"/>
      <geom type="box" size="0.06 0.0125 0.01" pos="-0.05 0 0" mass="0.03" friction="0.5 0.005 0.0001" condim="4" rgba="0.55 0.2 0.45 1"/>
    </body>
  </worldbody>
</mujoco>
