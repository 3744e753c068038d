"""PyMUST's parameter structure for the sonar's array (see pymust_bench.py)."""

import numpy as np
import pymust


def sonar_param(data):
    param = pymust.utils.Param()
    param.fc = float(data["carrier"])
    param.pitch = float(np.mean(np.diff(data["element_x"])))
    param.width = 1e-4  # nearly omnidirectional elements, as our point receivers
    param.Nelements = int(data["element_x"].size)
    param.bandwidth = 20.0  # % (100 kHz at 500 kHz)
    param.c = float(data["sound_speed"])
    param.fs = float(data["sample_rate"])
    param.radius = float("inf")  # a linear array
    # transmit with the two central elements only: nearly omnidirectional, centred on the
    # array, as our point source (all 40 would form a transmit beam towards broadside)
    apodization = np.zeros(param.Nelements)
    apodization[param.Nelements // 2 - 1 : param.Nelements // 2 + 1] = 1.0
    param.TXapodization = apodization
    return param


def quiet_options():
    options = pymust.utils.Options()
    options.WaitBar = False
    options.ParPool = False
    return options
