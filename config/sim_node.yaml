# Parameters of sim_node (private, ~name), loaded by launch/sim.launch. Every key is optional;
# a wrong type or value stops the node with one message naming it.
# The camera is the `camera` section of ~config (default config/ape.yaml: 64 x 64 px, 5 cells
# wide at 0.20 m, straight down), the estimators' own; these replace its values when set:
# image_width_px: 64        # RGB and depth images, pixels
# image_height_px: 64
# fov_x_deg: 28.0725        # horizontal field of view, degrees
# camera_tilt_deg: 20.0     # pitch towards the image's top, degrees (0..45)
# camera_yaw_deg: 30.0      # turn about the vertical, degrees
sensor: ideal               # config/sensors/<name>.yaml (ideal, d405, d435) or a profile's path
arm_error: false            # the profile's arm errors: TF reports the camera off its true pose
# depth_noise_sigma_m: 0.001  # replaces the profile's constant depth noise, metres (not
                              # for a stereo profile, whose noise grows with the range)
# colour_noise_sigma: 0.02    # replaces the profile's colour pixel noise on [0, 1] channels
publish_rate_hz: 2.0        # re-publish the latest view for late subscribers; 0: only on moves
world_frame: world          # world -> table is the identity
table_frame: table          # origin at the outer corner of cell (0, 0), z up
base_frame: panda_link0     # the Panda base, at (0.20, -0.35, 0) in the table frame, facing +y
camera_frame: camera_optical_frame
