camera: {width_px: 48, height_px: 40, fov_x_deg: 34, height_m: 0.25, tilt_deg: 22.5, yaw_deg: -135}
search: {planner: {num_simulations: 20, num_particles: 30}, share_margin: 0.05}
