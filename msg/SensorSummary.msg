# The study's summary of force measurements (SPEC 7): one measurement is a window of
# measurement_duration; the scatter is over the measurements completed so far.
Header header                 # stamp: end of the measurement just completed; frame_id: sensor
uint32 measurement            # 1-based index of the measurement just completed
uint32 repetitions            # measurements planned per setting (6)
float64 measurement_duration  # s (30)
uint32 contacts               # contacts in this measurement
float64 mean_force            # N, mean peak force of this measurement's contacts (0 if none)
float64 contact_frequency     # Hz, contacts / measurement_duration
float64 mean_force_mean       # N, mean over the completed measurements
float64 mean_force_std        # N, sample standard deviation over them (0 for one)
float64 contact_frequency_mean  # Hz
float64 contact_frequency_std   # Hz
bool complete                 # all repetitions done
