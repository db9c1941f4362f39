# One contact detected in the sensor signal: a run of samples at or above the threshold (0.3 N).
float64 start_time            # s, time of the first sample above threshold
float64 duration              # s, number of samples above threshold / sample rate
float64 peak_force            # N, largest sample
float64 impulse               # N s, sum of force * sample period over the contact
