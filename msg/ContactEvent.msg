# One contact between a media body and a watched surface (a workpiece or the sensor), reported
# when it ends. Vectors are in the touched body's frame (body_frame) at the end of the contact.
string body_frame                      # tf frame of the touched body (e.g. sensor, workpiece_0)
string region                          # surface region of the touched triangle (measured_face, contact_body, channel, body)
string media_type                      # media type of the touching body (empty if not media)
float64 start_time                     # s, simulated time the contact began
float64 duration                       # s
geometry_msgs/Point point              # m, body frame: middle of the overlap at the last step
geometry_msgs/Vector3 normal           # unit, body frame: out of the surface, towards the media
float64 peak_normal_force              # N, largest F_n during the contact
geometry_msgs/Vector3 tangential_force # N, body frame: F_t on the media at the last step
geometry_msgs/Vector3 slip_velocity    # m/s, body frame: media relative to the surface at the last step
float64 work_loading                   # J, integral of F_n ds_n over ds_n > 0 (SPEC 9: W_c)
float64 work_total                     # J, integral of F_n ds_n over the whole contact (dissipated)
float64 work_sliding                   # J, integral of |F_t| |slip velocity| dt over the contact (friction work)
