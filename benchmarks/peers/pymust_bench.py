"""PyMUST on the sonar's array: simus (echo synthesis) and dasmtx (delay-and-sum matrix).

PyMUST is a medical-ultrasound simulator: x along the array, z depth (downward), a
transmission by the elements with the given delays (here zero) and apodization (here the two
central elements: a nearly omnidirectional source at the array centre, as ours), element
directivity from the element width (here 0.1 mm of the 1.5 mm pitch: nearly omnidirectional,
as our point elements). Its fractional bandwidth is the pulse-echo -6 dB
band: ours, 100 kHz of 500 kHz = 20 %.

Inputs (npz): scatter_x, scatter_z (m, depth positive), sample_rate, sound_speed, carrier,
element_x (for the pitch), angles, pixel_ranges (m: the dasmtx grid along each beam, reduced
size: the DAS matrix holds 2 nonzeros per pixel and element), first_sample and n_samples (the
window of simus' record, which starts at emission, that is beamformed), repeats.
Outputs (npz): simus_seconds, rf (n_samples, L): the window, dasmtx_seconds (building M, with
param.t0 at the window's start), apply_seconds (M @ rf), index (A,): per beam, the pixel of
the envelope maximum along it, nnz (M's nonzeros).
"""

import numpy as np
import pymust
from peer_io import arguments, load, median_seconds, save
from pymust_param import quiet_options, sonar_param
from scipy.signal import hilbert

source, target = arguments()
data = load(source)
fs, c, f0 = float(data["sample_rate"]), float(data["sound_speed"]), float(data["carrier"])
param = sonar_param(data)
tx_delays = np.zeros((1, param.Nelements))
x, z = data["scatter_x"], data["scatter_z"]
rc = np.ones_like(x)
repeats = int(data["repeats"])


def simulate():
    return pymust.simus(x, z, rc, tx_delays, param, quiet_options())[0]


simus_seconds, rf = median_seconds(simulate, repeats)
first, n = int(data["first_sample"]), int(data["n_samples"])
rf = np.pad(rf, ((0, max(0, first + n - rf.shape[0])), (0, 0)))[first : first + n]
param.t0 = np.array([[first / fs]])  # dasmtx wants an array
angles, ranges = data["angles"], data["pixel_ranges"]
pixel_x = ranges[None, :] * np.sin(angles)[:, None]
pixel_z = ranges[None, :] * np.cos(angles)[:, None]
# dasmtx infers the transmit wave from the delays: |x_l| / c is a diverging wave from a
# virtual source at the array centre, the wave the two central elements send
virtual_source = (np.abs(data["element_x"]) / c)[None, :]
build_seconds, matrix = median_seconds(
    lambda: pymust.dasmtx(np.array(rf.shape), pixel_x, pixel_z, virtual_source, param), repeats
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
