# The simulated target's true pose and cells, for evaluation only: estimators never read it.
Header header           # frame_id: table
string object
int32 anchor_x
int32 anchor_y
uint8 orientation       # as in Particle.msg
geometry_msgs/Pose pose # the object's frame in the table frame (origin: anchor corner)
int32[] voxel_x         # the occupied voxels
int32[] voxel_y
int32[] voxel_z
