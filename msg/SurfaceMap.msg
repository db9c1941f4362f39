# A grid over one planar surface region of a workpiece, in the workpiece's frame (like grid_map).
Header header                 # stamp: simulated time; frame_id: the workpiece's frame
string region                 # e.g. measured_face
geometry_msgs/Pose origin     # pose of the grid in the workpiece frame: position = corner of cell (0, 0) (m);
                              # grid x = u (columns, x_w on the measured face), y = v (rows), z = surface normal
float64 cell_size             # m (default 0.001)
uint32 columns                # cells along u
uint32 rows                   # cells along v
float64 interval              # s, dt_c: simulated time over which the work was accumulated
MapLayer[] layers
