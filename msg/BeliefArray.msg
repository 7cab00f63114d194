# The search's particle belief, handed to the pose estimation (doc/design.md section 7): enough to rebuild
# the exact belief and the map it was built on.
Header header          # frame_id: table
string object          # the target's name in the object library
uint32 grid_width      # cells along table x
uint32 grid_height     # cells along table y
uint32 grid_levels     # voxel levels of the pose map
float64 cell_size_m
uint8[] map            # CellValue per cell, index x + grid_width * y:
                       # 0 empty, 1 candidate, 2 object, 3 other_object, 4 blocked
int32 agent_x          # the camera's cell when the search ended
int32 agent_y
Particle[] particles
