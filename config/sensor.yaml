# The emulated wireless force sensor (SPEC 7): contact body on a 25 N load cell, amplifier,
# 10-bit ADC at 20 kHz, SD-card log, contact detection and the 6 x 30 s measurement protocol.
# Model: include/virtual_finishing/sensor/front_end.hpp. Every key is required (the code has no
# built-in values); the value shown is the default. Values marked (ours) are not in the study.
#
# Why these (ours) values:
# - Contact body dynamics. A steel contact body of 10 mm diameter (a few grams) on a miniature
#   25 N load cell (stiffness of order 1e6..3e6 N/m) resonates at about 3..5 kHz; 4 kHz is 5
#   samples per period at 20 kHz, well below the Nyquist frequency, so the ringing is resolved.
#   Damping 0.3: a step overshoots by exp(-pi 0.3 / sqrt(1 - 0.09)) = 37 % and the ringing decays
#   to 14 % per period. The ringing can lift the reading above the threshold again after a short,
#   hard impact, which the detector then counts as a second contact (a real sensor does the same).
#   With these values a half-sine impact is counted once up to a peak of about 2.2 N at 0.1..0.2 ms
#   duration, 6.5 N at 0.5 ms and 13.7 N at 1 ms; lower damping splits impacts much earlier
#   (damping 0.2: already at about 1 N for 0.2 ms impacts).
# - Oscillation and electrical noise. SPEC 7: a covered contact body reads up to about 0.3 N, so
#   the threshold is 0.3 N. The combined rms is sqrt(0.05^2 + 0.025^2) = 0.056 N: the largest
#   reading of 30 s of noise (600 000 samples) is about 4.8 sigma = 0.27 N, "up to about 0.3 N",
#   while the threshold, effectively 0.3055 N after rounding to counts (12.5 counts), is 5.5 sigma
#   above zero: noise alone gives a false contact in well under one 30 s measurement in ten.
#   The oscillation (the body's own motion, rung by the machine and the media covering it) is the
#   larger part; the electrical noise of a strain-gauge amplifier is typically below 1 % of full
#   scale rms (0.025 N = 0.1 % of 25 N, about one count).
sensor:
  sample_rate_hz: 20000.0          # Hz, > 0: ADC sample rate (SPEC 7: 20 kHz)
  range_n: 25.0                    # N, > 0: full scale of the load cell (SPEC 7: 25 N)
  adc_bits: 10                     # -, whole number in [1, 16]: ADC resolution (SPEC 7: 10 bit),
                                   #   N per count = range_n / (2^adc_bits - 1) = 0.0244 N
  threshold_n: 0.3                 # N, (0, range_n]: a sample at or above it is in contact, a run
                                   #   of such samples is one contact (SPEC 7: F_n,th = 0.3 N)
  oscillation_rms_n: 0.05          # N, [0, range_n]: rms of the contact body's own random
                                   #   oscillation, white noise through the resonance below (ours,
                                   #   see above); 0 switches it off
  oscillation_frequency_hz: 4000.0 # Hz, (0, sample_rate_hz / 2): natural frequency of the contact
                                   #   body on the load cell (ours, see above)
  oscillation_damping_ratio: 0.3   # -, (0, 1): its damping ratio, underdamped so it rings (ours)
  noise_rms_n: 0.025               # N, [0, range_n]: rms of the amplifier's white electrical
                                   #   noise (ours, see above); 0 switches it off
  measurement_duration_s: 30.0     # s, >= 1 / sample_rate_hz: one measurement window (SPEC 7: 30 s)
  repetitions: 6                   # -, whole number in [1, 1000000]: measurements per setting (SPEC 7: 6)
  contact_region: contact_body     # text, not empty: the sensor mesh region whose load the load
                                   #   cell reads (the 10 mm contact body, SPEC 7)
  seed: 20000                      # -, whole number in [0, 2^64 - 1]: seed of the noise generators
                                   #   (ours); the same seed gives the same samples
