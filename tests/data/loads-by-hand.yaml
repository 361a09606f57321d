# A corner whose statics are worked out by hand in tests/it/loads.rs
# (a_statically_obvious_corner_gives_the_forces_worked_by_hand): horizontal arms with their pivot
# axes along x, a vertical kingpin, a horizontal tie rod and a vertical damper on the lower arm.
name: Loads worked by hand
axle: front
hardpoints:
  upper_front:   [100, 250, 400]
  upper_rear:    [-100, 250, 400]
  upper_ball:    [0, 500, 400]
  lower_front:   [100, 200, 100]
  lower_rear:    [-100, 200, 100]
  lower_ball:    [0, 500, 100]
  tie_rod_inner: [-100, 200, 250]
  tie_rod_outer: [-100, 500, 250]
wheel:
  center: [0, 600, 250]
  radius: 250
  width: 180
  camber_deg: 0
  toe_deg: 0
travel: { bump: 30, droop: 30 }
rack:   { travel: [-20, 20] }
actuation:
  kind: direct
  driven_by: lower_arm
  damper_outer: [0, 400, 100]
  damper_chassis: [0, 400, 400]
  spring_rate_n_per_mm: 30
loads:
  bump: { force: [0, 0, 3000] }
  brake: { force: [-1000, 0, 0] }
