# The validation catalogue: objects the default catalogue (models/objects/) lacks, in its format.
# No default run loads it and nothing of the stack is fitted on it: `run ... --catalogue
# models/validation/catalogue.yaml` draws from it instead (results/validation/README.md). Each
# MJCF file says where its mass and friction come from. size_m is the axis-aligned bounding box
# (x, y, z) of the object in its own frame as it stands; mass_kg the sum of its geoms' masses.
objects:
  - name: egg
    file: egg.xml
    size_m: [0.057, 0.044, 0.044]
    mass_kg: 0.06
    top_down_only: false
  - name: rugby_toy
    file: rugby_toy.xml
    size_m: [0.14, 0.08, 0.08]
    mass_kg: 0.047
    top_down_only: false
  - name: foam_ball
    file: foam_ball.xml
    size_m: [0.07, 0.07, 0.07]
    mass_kg: 0.018
    top_down_only: false
  - name: rattle
    file: rattle.xml
    size_m: [0.15, 0.05, 0.05]
    mass_kg: 0.058
    top_down_only: false
  - name: watering_can
    file: watering_can.xml
    size_m: [0.168, 0.08, 0.124]
    mass_kg: 0.08
    top_down_only: false
  - name: milk_pan
    file: milk_pan.xml
    size_m: [0.261, 0.12, 0.076]
    mass_kg: 0.5
    top_down_only: true
  - name: hairbrush
    file: hairbrush.xml
    size_m: [0.22, 0.07, 0.03]
    mass_kg: 0.09
    top_down_only: true
  - name: shelf_bracket
    file: shelf_bracket.xml
    size_m: [0.1, 0.025, 0.1]
    mass_kg: 0.191
    top_down_only: false
  - name: l_block
    file: l_block.xml
    size_m: [0.09, 0.03, 0.09]
    mass_kg: 0.097
    top_down_only: false
  - name: honey_jar
    file: honey_jar.xml
    size_m: [0.076, 0.076, 0.127]
    mass_kg: 0.852
    top_down_only: false
  - name: sugar_bag
    file: sugar_bag.xml
    size_m: [0.07, 0.105, 0.16]
    mass_kg: 1.0
    top_down_only: false
