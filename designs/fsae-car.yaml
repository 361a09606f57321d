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
# - the anti-roll bars: the rear's 70 N·m/deg bar (docs/car.md's worked example's rear) and the front's
#   16 × 2 mm tube on 63 mm levers (fsae-front.yaml says how it was laid out) bring the roll gradient from
#   about 1.05 deg/g (springs alone) to 0.56 deg/g, inside the 0.3–0.6 deg/g such cars run,
#   with 54 % of the lateral load transfer at the front: a little front-biased (leaning to
#   understeer), as Formula Student teams usually choose (the rear bar alone gave 0.83 deg/g, 38 %).
#   The front's lever length was the one number chosen for that balance; `wishbone car` computes the rest.
name: Sample FSAE car
front: fsae-front.yaml
rear: fsae-rear.yaml
mass:
  total_kg: 290
  cg: [-760, 0, 280]
  unsprung_front_kg: 9
  unsprung_rear_kg: 10
lateral_g: [0.5, 1.0, 1.5]
# The car's targets (docs/car.md): `wishbone car` exits 1 when one fails.
targets:
  roll_gradient_deg_per_g: [0.3, 0.6]
  lltd_front_pct: [50, 55]      # a little front-biased
  ride_frequency_hz: [2.5, 3.5] # near 3 Hz, each axle
