# Procedural branching tunnel: three arms of three segments (2.5-4 m wide, 2.5 m high) leave a hub
# at the origin, with side branches; the start is the hub.
name: tunnel
scene:
  generator: tunnel
  seed: 1
  params: {size_x: 30, size_y: 30, arms: 3, segments: 3}
map_bounds: {min: [-16, -16, -1], max: [16, 16, 3.5]}
task_box:   {min: [-15, -15, 0], max: [15, 15, 2.5]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 600
