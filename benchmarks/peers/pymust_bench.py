"""PyMUST on the sonar's array: simus (echo synthesis) and dasmtx (delay-and-sum matrix).

PyMUST is a medical-ultrasound simulator: x along the array, z depth (downward), a
transmission by all elements with the given delays (here all zero: a plane wave straight
down), element directivity from the element width (here 0.1 mm of the 1.5 mm pitch: nearly
omnidirectional, as our point elements). Its fractional bandwidth is the pulse-echo -6 dB
band: ours, 100 kHz of 500 kHz = 20 %.

Inputs (npz): scatter_x, scatter_z (m, depth positive), sample_rate, sound_speed, carrier,
element_x (to check the pitch), angles, pixel_ranges (m: the dasmtx grid along each beam,
reduced size: the DAS matrix holds 2 nonzeros per pixel and element), n_samples, repeats.
Outputs (npz): simus_seconds, rf (N, L) of the first run, dasmtx_seconds (building M),
apply_seconds (M @ rf), index (A,): per beam, the pixel of the envelope maximum along it.
"""

import numpy as np
import pymust
from peer_io import arguments, load, median_seconds, save
from scipy.signal import hilbert

source, target = arguments()
data = load(source)
fs, c, f0 = float(data["sample_rate"]), float(data["sound_speed"]), float(data["carrier"])
pitch = float(np.mean(np.diff(data["element_x"])))
param = pymust.utils.Param()
param.fc = f0
param.pitch = pitch
param.width = 1e-4
param.Nelements = int(data["element_x"].size)
param.bandwidth = 20.0
param.c = c
param.fs = fs
param.radius = float("inf")
tx_delays = np.zeros((1, param.Nelements))
x, z = data["scatter_x"], data["scatter_z"]
rc = np.ones_like(x)
repeats = int(data["repeats"])


def simulate():
    options = pymust.utils.Options()
    options.WaitBar = False
    options.ParPool = False
    return pymust.simus(x, z, rc, tx_delays, param, options)[0]


simus_seconds, rf = median_seconds(simulate, repeats)
n = int(data["n_samples"])
rf = np.pad(rf, ((0, max(0, n - rf.shape[0])), (0, 0)))[:n]
angles, ranges = data["angles"], data["pixel_ranges"]
pixel_x = ranges[None, :] * np.sin(angles)[:, None]
pixel_z = ranges[None, :] * np.cos(angles)[:, None]
build_seconds, matrix = median_seconds(
    lambda: pymust.dasmtx(np.array(rf.shape), pixel_x, pixel_z, tx_delays, param), repeats
)
apply_seconds, image = median_seconds(
    lambda: (matrix @ rf.flatten(order="F")).reshape(pixel_x.shape, order="F"), repeats
)
index = np.argmax(np.abs(hilbert(image, axis=1)), axis=1)
save(
    target,
    simus_seconds=simus_seconds,
    rf=rf,
    dasmtx_seconds=build_seconds,
    apply_seconds=apply_seconds,
    index=index,
    nnz=matrix.nnz,
    version="0.1.9",
)
