# Contacts detected by the sensor, batched.
Header header                 # stamp: time up to which the signal was analysed; frame_id: sensor
SensorContact[] contacts
