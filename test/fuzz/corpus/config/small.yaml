grid: {width: 10, height: 8, levels: 4, cell_size_m: 0.025}
camera: {width_px: 32, height_px: 24, fov_x_deg: 40, height_m: 0.3}
error: {cell_flip_probability: 0.05, num_classes: 3}
search:
  observation: binary
  placement: any
  planner: {num_simulations: 20, num_particles: 50, seed: 3}
  rewards: {action: -1, terminal: 50}
pose:
  placement: upright
  max_steps: 4
perception:
  colours: {target_hue_deg: 120, min_saturation: 0.3}
  icp: {max_iterations: 5}
