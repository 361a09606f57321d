# Equal, parallel, horizontal arms and a tie rod parallel to them: the knuckle only translates, so
# in the front view both sides' instant-centre lines run along the arms and stay parallel at every
# roll angle. `wishbone roll` must leave the roll centre empty (CSV) / null (JSON).
name: Parallel equal arms (test)
axle: rear
hardpoints:
  upper_front:   [100, 250, 330]
  upper_rear:    [-100, 250, 330]
  upper_ball:    [0, 550, 330]
  lower_front:   [100, 250, 130]
  lower_rear:    [-100, 250, 130]
  lower_ball:    [0, 550, 130]
  tie_rod_inner: [-80, 250, 230]
  tie_rod_outer: [-80, 550, 230]
wheel:
  center: [0, 600, 228]
  radius: 228
  width: 180
  camber_deg: 0.0
  toe_deg: 0.0
travel: { bump: 30, droop: 30 }
