objects:
  - name: soda_can
    file: soda_can.xml
    size_m: [0.066, 0.066, 0.122]
    mass_kg: 0.385
    top_down_only: false
  - name: apple
    file: apple.xml
    size_m: [0.076, 0.076, 0.0764]
    mass_kg: 0.2
    top_down_only: false
