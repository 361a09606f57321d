# The sample front-left corner of SPEC §2: a Formula Student front corner on 13" wheels.
name: Sample FSAE front left          # free text, shown in reports
axle: front                           # front | rear
hardpoints:                           # [x, y, z] mm, design (static) position
  upper_front:   [130, 250, 300]      # UF  upper arm chassis pivot, front
  upper_rear:    [-130, 250, 310]     # UR  upper arm chassis pivot, rear
  upper_ball:    [-10, 545, 340]      # KU  upper ball joint
  lower_front:   [150, 200, 110]      # DF  lower arm chassis pivot, front
  lower_rear:    [-150, 200, 120]     # DR  lower arm chassis pivot, rear
  lower_ball:    [0, 565, 120]        # KD  lower ball joint
  tie_rod_inner: [-60, 210, 140]      # RAT rack end (front) or chassis point (rear), at rack 0
  tie_rod_outer: [-70, 555, 150]      # WCT tie-rod joint on the knuckle
wheel:
  center: [0, 600, 228]               # W
  radius: 228                         # loaded radius
  width: 180                          # for drawing only
  camber_deg: -1.5                    # static, at design
  toe_deg: 0.0                        # static, toe-in positive
travel: { bump: 30, droop: 30 }       # mm, default sweep range
rack:   { travel: [-30, 30] }         # mm, front only
vehicle:                              # optional; enables anti-dive/anti-squat and Ackermann
  wheelbase: 1550
  cg_height: 280
  brake_front_fraction: 0.65
targets:                              # optional; checked by `report` and `check`
  camber_gain_deg_per_mm: [-0.04, -0.01]   # at design
  scrub_radius_mm: [0, 40]                 # at design
  toe_deg: { over: travel, range: [-0.1, 0.1] }   # every pose of the travel sweep
  max_member_force_n: 6000                 # every leg, the tie rod, the rod and the damper, over every load case
  wheel_clearance_mm: { over: surface, range: [5, 1000] }   # docs/packaging.md: over the whole travel × rack domain
  link_clearance_mm: { over: surface, range: [3, 1000] }
actuation:
  kind: rocker                       # rocker: a pushrod or pullrod drives a rocker (bell crank) that drives the damper
                                     # direct: the damper acts straight on the suspension
  driven_by: lower_arm               # the part that drives it: lower_arm | upper_arm | knuckle
  rod_outer: [-5, 520, 135]          # rocker: the rod's joint on that part
  rocker_axis: [[40, 230, 420], [-40, 230, 425]]   # rocker: two points on its chassis pivot axis
  rocker_rod: [0, 270, 480]          # rocker: the rod's joint on the rocker
  rocker_damper: [0, 185, 490]       # rocker: the damper's joint on the rocker
  damper_chassis: [0, 0, 400]        # the damper's chassis end
  spring_rate_n_per_mm: 35           # optional: a coil spring on the damper axis
  damper_length: [170, 240]          # optional: eye-to-eye limits, checked over the travel sweep
  sprung_mass_kg: 65                 # optional, with a spring rate: ride frequency
  tyre_rate_n_per_mm: 110            # optional: ride rate = wheel rate in series with the tyre
  anti_roll_bar:                     # docs/car.md: a U-bar ahead of the rockers, a drop link from each rocker to its lever
    driven_by: rocker                # the FSAE norm: the rocker drives the drop link, so the bar sees the damper's motion
    link_outer: [0, 195, 422]        # an ear 35 mm inboard of the rocker's pivot, level with it: at design the joint moves
                                     # along the drop link, so the lever's rate stays within 0.32..0.39 deg/mm over the travel
    lever_axis: [[63, 195, 347], [63, 0, 347]]   # the bar runs across the car 63 mm ahead of the axle; centre lines
                                     # at design 82 mm from the damper, 99 mm from the upper arm's front leg
    lever_end: [0, 195, 347]         # a 63 mm lever square to a 75 mm vertical drop link at design; the lever turns
                                     # -10 / +11 deg at droop 30 / bump 30, so the two stay within about 13 deg of square
    shaft: { outer_diameter: 16, inner_diameter: 12, length: 390, shear_modulus_gpa: 79.3 }   # a 16 × 2 mm steel tube
                                     # between the levers (15.6 N·m/deg); the lever's length was chosen for the car's
                                     # balance (fsae-car.yaml: 0.56 deg/g, 54 % LLTD); a shorter lever stiffens the front
packaging:                           # docs/packaging.md: 13" rims, a 470 mm FSAE slick, 16 mm tubes
  rim_inner_diameter: 330            # the inside of the rim's barrel
  tyre: { diameter: 470, width: 200 }   # the unloaded tyre, centred on W
  tubes: 16                          # the legs, the tie rod, the rod and the damper
  ball_joints: 28                    # every joint
loads:                               # SPEC §9: N on the wheel at the contact point, body axes; the cases of SPEC's worked example
  bump:    { force: [0, 0, 3000] }                             # about 4.5 g on the 670 N static corner load
  braking: { force: [-2000, 0, 2000], travel: -10 }            # braking at about 1.4 g
  corner:  { force: [0, -2200, 2000], travel: 15, rack: 5 }    # the outer wheel of a right-hand turn
