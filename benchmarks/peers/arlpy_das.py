"""arlpy.bf.delay_and_sum on the DAS reference input.

arlpy rounds each steering delay to whole samples (np.roll) and trims the samples the rolls
wrapped around, the first ``left`` of them: the script reports peak indices in the time base
of the untrimmed record. Steering delays from arlpy.bf.steering_plane_wave (its angle
convention matches ours; the suite's agreement check would show a mirrored fan).
"""

import arlpy
import numpy as np
from arlpy import bf
from peer_io import arguments, load, median_seconds, peaks, save

source, target = arguments()
data = load(source)
signals = data["signals"]
fs, c = float(data["sample_rate"]), float(data["sound_speed"])
delays = bf.steering_plane_wave(data["element_x"], c, data["angles"])
# the samples arlpy trims from the front: the largest advance of any channel
left = max(0, int(np.max(-np.rint(delays * fs))))


def run():
    return bf.delay_and_sum(signals, fs, delays)


seconds, beams = median_seconds(run, int(data["repeats"]))
index, value = peaks(beams)
version = getattr(arlpy, "__version__", "1.9.3")
save(target, seconds=seconds, index=index + left, value=value, version=version)
