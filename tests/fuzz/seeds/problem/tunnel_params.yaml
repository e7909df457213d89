# block style, generator params and an anchor
name: &n tunnel_small
scene:
  generator: tunnel
  params:
    length: 20
map_bounds:
  min: [-30, -30, -2]
  max: [30, 30, 6]
task_box:
  min: [-29, -29, -1]
  max: [29, 29, 5]
start:
  position: [0, 0, 1]
resolution: 1e-1
