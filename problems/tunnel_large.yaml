# Procedural tunnel network at scale: four arms of six segments (2.5-4 m wide, 2.5 m high, 4-8 m
# long) with side branches, from a hub at the origin, inside an 80 x 80 m footprint.
name: tunnel_large
scene:
  generator: tunnel
  seed: 1
  params: {size_x: 80, size_y: 80, arms: 4, segments: 6}
map_bounds: {min: [-41, -41, -1], max: [41, 41, 3.5]}
task_box:   {min: [-40, -40, 0], max: [40, 40, 2.5]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 2400
