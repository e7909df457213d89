name: full_keys
scene:
  generator: office
  seed: 7
  inflate: 1
map_bounds: {min: [-20, -20, -1], max: [20, 20, 4]}
task_box:   {min: [-19, -19, 0], max: [19, 19, 3]}
start: {position: [0.5, 0.5, 1.0], yaw: 1.57}
resolution: 0.2
sensor: {hfov_deg: 90, vfov_deg: 60, range: 4.5, rate_hz: 10, width: 64, height: 48,
         noise_sigma: 0.01, noise_sigma_per_m: 0.002, dropout: 0.05, pose_jitter: 0.01}
vehicle: {radius: 0.25, v_max: 1.5, a_max: 2.0, yaw_rate_max: 1.0}
time_limit: 600
