# The bundled fsae-rear.yaml with a pushrod, rocker, spring and anti-roll bar (an example for docs/car.md).
# A Formula Student rear-left corner matching fsae-front.yaml: same wheel, 1550 mm behind it.
# The toe link is grounded to the chassis (no rack): one degree of freedom. The pivot axes rise
# towards the front for anti-squat; the toe link's inner point was placed for least bump steer.
name: Sample FSAE rear left
axle: rear
hardpoints:
  upper_front:   [-1430, 265, 305]
  upper_rear:    [-1690, 265, 290]
  upper_ball:    [-1560, 540, 335]
  lower_front:   [-1390, 215, 122]
  lower_rear:    [-1700, 215, 108]
  lower_ball:    [-1550, 562, 118]
  tie_rod_inner: [-1690, 245, 148]    # toe link, chassis end
  tie_rod_outer: [-1640, 552, 160]    # toe link, upright end (behind the axle)
wheel:
  center: [-1550, 600, 228]
  radius: 228
  width: 180
  camber_deg: -1.0
  toe_deg: 0.2
travel: { bump: 30, droop: 30 }
vehicle:
  wheelbase: 1550
  cg_height: 280
  brake_front_fraction: 0.65
targets:
  camber_gain_deg_per_mm: [-0.04, -0.01]
  toe_deg: { over: travel, range: [0.0, 0.4] }
  anti_squat_pct: [0, 40]
actuation:
  kind: rocker
  driven_by: lower_arm
  rod_outer: [-1555, 517, 133]
  rocker_axis: [[-1510, 230, 420], [-1590, 230, 425]]
  rocker_rod: [-1550, 270, 480]
  rocker_damper: [-1550, 185, 490]
  damper_chassis: [-1550, 0, 400]
  spring_rate_n_per_mm: 45
  tyre_rate_n_per_mm: 110
  anti_roll_bar:
    driven_by: rocker
    link_outer: [-1550, 210, 405]
    lever_axis: [[-1670, 210, 330], [-1670, 0, 330]]
    lever_end: [-1550, 210, 330]
    rate_nm_per_deg: 70
