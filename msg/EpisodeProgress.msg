# One step of an estimator's episode (search_node, pose_estimation_node): published on
# ~progress and as the feedback of their actions and of find_object.
Header header           # stamp: when the step was made; frame_id: table
string phase            # search | pose
uint32 episode          # counts the node's episodes from 1
int32 step              # 0: the first view; then one per move (or used view, passive)
int32 max_steps         # the budget
bool active             # true: the node moves the camera; false: passive (views as they come)
int32 cell_x            # the camera's cell of the view
int32 cell_y
uint32 particles
uint32 distinct         # distinct predictions in the belief (footprints, voxel sets)
float64 top_share       # the belief's share of the top prediction
float64 entropy_bits    # over the distinct predictions
float64 planning_ms     # the plan that chose the move to this view
float64 latency_ms      # view arrival to move call, planning excluded
string stop             # "" while running; terminal | settled | budget | move_failed | cancelled | error
