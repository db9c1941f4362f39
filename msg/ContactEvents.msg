# The contacts on watched surfaces that ended in one time slice [slice_start, header.stamp).
Header header                 # stamp: simulated end of the slice; frame_id: world
float64 slice_start           # s, simulated start of the slice
ContactEvent[] events
