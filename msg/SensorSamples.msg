# Raw samples of the (real or emulated) wireless force sensor, as written to its SD card (SPEC 7).
Header header                 # stamp: time of the first sample; frame_id: sensor
float64 sample_rate           # Hz (20 kHz)
float64 newton_per_count      # N per ADC count (25 N range / 1023 for 10 bits)
uint16[] counts               # ADC counts, 0 .. 2^bits - 1
