# What the running experiment is made of (latched; published again when a workpiece joins).
Header header                 # stamp: simulated time of the change; frame_id: world
string experiment             # experiment type (machine, drop_test, ...)
string[] media_types          # media type names, as in MediaState.type_names
string[] piece_frames         # tf frame of each workpiece / sensor (sensor, workpiece_0, ...)
string[] piece_types          # "A", "B" or "sensor"
string[] piece_meshes         # STL of each piece in its own frame (path as configured)
string[] wall_frames          # frame each machine wall moves with (world for walls at rest, disc)
string[] wall_meshes          # STL of each wall in world coordinates at t = 0 ("" for generated plates)
