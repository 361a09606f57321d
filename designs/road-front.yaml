# A road-car front-left double wishbone on 225/45 R17 tyres (loaded radius 305 mm).
name: Road car front left (17 in)
axle: front
hardpoints:
  upper_front:   [120, 450, 470]
  upper_rear:    [-110, 450, 480]
  upper_ball:    [-25, 685, 480]
  lower_front:   [200, 380, 140]
  lower_rear:    [-160, 390, 150]
  lower_ball:    [0, 720, 135]
  tie_rod_inner: [-150, 384, 214]
  tie_rod_outer: [-140, 705, 205]
wheel:
  center: [0, 770, 305]
  radius: 305
  width: 225
  camber_deg: -0.8
  toe_deg: 0.1
travel: { bump: 80, droop: 70 }
rack:   { travel: [-70, 70] }
vehicle:
  wheelbase: 2700
  cg_height: 520
  brake_front_fraction: 0.7
  drive_front_fraction: 1.0          # front-wheel drive: anti-lift
targets:
  camber_gain_deg_per_mm: [-0.03, -0.005]
  scrub_radius_mm: [-10, 60]
  kpi_deg: [5, 15]
  toe_deg: { over: travel, range: [-0.5, 0.5] }
  motion_ratio: { over: travel, range: [0.7, 0.85] }
  max_pickup_force_n: 18000                # the body's mounts, over every load case
actuation:                           # a direct-acting coil-over from the lower arm to the body's strut tower
  kind: direct
  driven_by: lower_arm
  damper_outer: [0, 640, 170]        # lower eye, on the lower arm between its pivots and the ball joint
  damper_chassis: [0, 590, 560]      # upper mount, through the upper arm's fork
  spring_rate_n_per_mm: 40
  damper_length: [300, 480]
  sprung_mass_kg: 400
  tyre_rate_n_per_mm: 250
loads:                               # SPEC §9: N on the wheel at the contact point, body axes (a 1500 kg car, 4000 N static front corner)
  bump:      { force: [0, 0, 12000] }                          # a 3 g pothole
  braking:   { force: [-6500, 0, 6500], travel: 15 }           # 1 g stop, the front diving
  cornering: { force: [0, -6000, 7000], travel: 20 }           # the outer wheel of a right-hand turn at 1 g
