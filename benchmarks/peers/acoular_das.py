"""acoular's time-domain beamformer (BeamformerTime) on the DAS reference input.

The grid is an arc of one point per steering angle at range ``focus_range`` from the array
centre (x = R sin theta, depth R cos theta; acoular's z axis is our depth). BeamformerTime's
output sample n is the time a source on the grid point emitted; our plane-wave beams refer
to the arrival at the array centre, R / c later. acoular reads each output R / c after it, so
the record gets that many leading zeros (and a few trailing ones, for the last outputs); the
script reports peak indices in the time base of the unpadded record.
"""

import acoular  # before NumPy: acoular then keeps numba's parallel execution
import numpy as np
from peer_io import arguments, load, median_seconds, peaks, save

source, target = arguments()
data = load(source)
signals = data["signals"]  # (L, N)
fs, c = float(data["sample_rate"]), float(data["sound_speed"])
angles, radius = data["angles"], float(data["focus_range"])
acoular.config.global_caching = "none"
mics = acoular.MicGeom(pos_total=np.vstack([data["element_x"], np.zeros((2, signals.shape[0]))]))
grid = acoular.ImportGrid(
    pos=np.vstack([radius * np.sin(angles), np.zeros_like(angles), radius * np.cos(angles)])
)
steer = acoular.SteeringVector(grid=grid, mics=mics, env=acoular.Environment(c=c))
lead = int(np.ceil(radius / c * fs)) + 200
padded = np.pad(signals, ((0, 0), (lead, 400)))
samples = acoular.TimeSamples(data=np.ascontiguousarray(padded.T), sample_freq=fs)
beamformer = acoular.BeamformerTime(source=samples, steer=steer)


def run():
    return np.concatenate(list(beamformer.result(num=4096)), axis=0).T  # (A, N')


seconds, beams = median_seconds(run, int(data["repeats"]))
index, value = peaks(beams)
# output n: emitted at n / fs, at the array centre at n + R / c fs of the padded record
index = index + radius / c * fs - lead
save(target, seconds=seconds, index=index, value=value, version=acoular.__version__)
