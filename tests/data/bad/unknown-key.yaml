name: Sample FSAE front left
axle: front
hardpoints:
  upper_frnt:   [130, 250, 300]
  upper_rear:    [-130, 250, 310]
  upper_ball:    [-10, 545, 340]
  lower_front:   [150, 200, 110]
  lower_rear:    [-150, 200, 120]
  lower_ball:    [0, 565, 120]
  tie_rod_inner: [-60, 210, 140]
  tie_rod_outer: [-70, 555, 150]
wheel:
  center: [0, 600, 228]
  radius: 228
  width: 180
  camber_deg: -1.5
  toe_deg: 0.0
travel: { bump: 30, droop: 30 }
rack:   { travel: [-30, 30] }
vehicle:
  wheelbase: 1550
  cg_height: 280
  brake_front_fraction: 0.65
targets:
  camber_gain_deg_per_mm: [-0.04, -0.01]
  scrub_radius_mm: [0, 40]
  toe_deg: { over: travel, range: [-0.1, 0.1] }
