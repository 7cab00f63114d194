# An object's discrete pose and the voxels it occupies (the estimate of pose_estimation_node;
# sim/ground_truth uses GroundTruth, the same fields).
string object
int32 anchor_x          # the minimum corner of the oriented cubes, grid cell
int32 anchor_y
uint8 orientation       # as in Particle.msg
int32[] voxel_x         # the occupied voxels
int32[] voxel_y
int32[] voxel_z
