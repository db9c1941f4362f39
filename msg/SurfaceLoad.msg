# The force that media press onto one surface region, sampled evenly: the input of a load cell
# (all media touching the region at once sum into one force, as on the real sensor, SPEC 7).
Header header                 # stamp: simulated time of the first sample; frame_id: the body's frame
string region                 # surface region (contact_body)
float64 sample_period         # s, between samples
float64[] normal_force        # N, summed F_n projected on the region's axis (body +z), >= 0 presses in
uint16[] contacts             # number of media touching the region at each sample
