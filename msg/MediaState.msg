# The pose of every media body at one instant, in one message (REP 103: m, rad; REP 105 frames).
Header header                 # stamp: simulated time; frame_id: world (the bowl, z up, origin on the disc axis at the disc's centre)
string[] type_names           # media type names (e.g. "RS 11 G"); type[i] indexes this list
float64[] type_sizes          # m, per type: diameter of the volume-equivalent sphere (for display)
uint8[] type                  # per body: index into type_names
geometry_msgs/Pose[] poses    # per body, in the order the bodies were added (their ids; the engine's memory order may differ): centre of mass (m, world) and orientation (principal frame -> world; a sphere keeps the one it was added with unless dem.sphere_orientation)
uint32[] lost                 # indices into poses of the bodies that left the machine (thrown over the bowl wall, frozen once all of it is dem.loss_depth below the machine walls' lowest point; see dem.yaml), in the order they were lost: their poses are where they were frozen, and markers leave them out
