# EPEE "Darpa Tunnel" (the SCOPE paper's Table I), a point cloud already in the world frame
# (darpa_tunnel.yaml has no T_m_w). Its points are 0.07-0.10 m apart, so the 0.1 m truth is
# inflated by one voxel to close pinholes, as EPEE renders it. Start: the yaml's (0, 0) at z = 1.0.
name: darpa_tunnel
scene:
  file: darpa_tunnel.pcd
  epee_config: darpa_tunnel.yaml
  inflate: 1
map_bounds: {min: [-25, -4, -1], max: [20, 20, 3]}
task_box:   {min: [-23, -3, 0], max: [19, 17, 2]}
start: {position: [0.0, 0.0, 1.0], yaw: 0.0}
resolution: 0.1
time_limit: 900
