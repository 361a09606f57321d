# An example car for docs/car.md: the bundled FSAE corners with springs and bars.
name: Example FSAE car
front: front.yaml
rear: rear.yaml
mass:
  total_kg: 280
  cg: [-800, 0, 290]
  unsprung_front_kg: 10
  unsprung_rear_kg: 11
lateral_g: [1.0, 1.5]
