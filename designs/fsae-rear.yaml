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
