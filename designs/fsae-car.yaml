# The bundled Formula Student car (docs/car.md): fsae-front.yaml and fsae-rear.yaml, both in one
# frame (the rear wheel centre 1550 mm behind the front one), with a plausible mass.
# Where the numbers come from:
# - mass: a Formula Student car of about 215 kg with a 75 kg driver (typical of combustion cars
#   of the class), centre of mass a little behind mid-wheelbase (engine and driver sit aft) as
#   in docs/car.md's sample, and 280 mm above the ground: the corners' own `vehicle.cg_height`.
# - unsprung masses: wheel, tyre, hub, upright, brake and half of the links of a 13" corner,
#   9–10 kg (the rear's drive shaft and hub make it heavier).
# - the corners' springs (35 and 45 N/mm) and tyre rates (110 N/mm, a 13" FSAE slick at
#   about 12 psi) give ride frequencies near 3 Hz, the range Milliken & Milliken's Race Car
#   Vehicle Dynamics (ch. 16) gives for cars with little downforce.
# - the rear's anti-roll bar (70 N·m/deg, docs/car.md's worked example's rear) brings the roll gradient from
#   about 1.05 deg/g (springs alone) to 0.83 deg/g, with 38 % of the load transfer at the front.
#   The 0.3–0.6 deg/g such cars run needs a front bar too: with the worked example's front bar (120 N·m/deg,
#   tests/data/car-example) the car rolls 0.60 deg/g with an LLTD of 51 %.
name: Sample FSAE car
front: fsae-front.yaml
rear: fsae-rear.yaml
mass:
  total_kg: 290
  cg: [-760, 0, 280]
  unsprung_front_kg: 9
  unsprung_rear_kg: 10
lateral_g: [0.5, 1.0, 1.5]
targets:
  ride_frequency_hz: [2.5, 3.5]
