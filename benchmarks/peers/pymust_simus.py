"""PyMUST's simus timed on random scatterers (echo synthesis at equal size).

Inputs (npz): scatter_x, scatter_z (m, depth positive), sample_rate, sound_speed, carrier,
element_x, repeats. Outputs: seconds (median), n_samples (simus' record, from emission to the
deepest echo).
"""

import numpy as np
import pymust
from peer_io import arguments, load, median_seconds, save
from pymust_param import quiet_options, sonar_param

source, target = arguments()
data = load(source)
param = sonar_param(data)
x, z = data["scatter_x"], data["scatter_z"]
delays = np.zeros((1, param.Nelements))


def simulate():
    return pymust.simus(x, z, np.ones_like(x), delays, param, quiet_options())[0]


seconds, rf = median_seconds(simulate, int(data["repeats"]))
save(target, seconds=seconds, n_samples=rf.shape[0])
