"""Ping modes: one table from a mode's name to its pipeline.

Each row says how the mode synthesises, at what rate its beams come out, whether they are
demodulated, how they are beamformed, and what the detectors receive; ``half_beams`` is the
pipeline itself (in ping.elements or ping.eq2). Nothing else in sonarsim switches on the mode's
name: the ping, its config and the scenario read this table.

=========  ========================  ==========================  ==================  ========
mode       synthesis                 demodulation                beamformer          beams
=========  ========================  ==========================  ==================  ========
signal     element signals at RF     none                        delay-and-sum       real RF
iq         element signals in        none (born in baseband)     IQ delay-and-sum    complex
           complex baseband
beam       eq. 2 beams at RF         none                        none (eq. 2)        real RF
baseband   eq. 2 in complex baseband none (born in baseband)     none (eq. 2)        complex
=========  ========================  ==========================  ==================  ========

Real RF beams reach the detectors demodulated to complex baseband at sample_rate / D, D = one
carrier period (``baseband.demodulate``: mixing, Kaiser FIR, decimation; no FFT); complex
beams go as they are. Mode "signal" with the paper's peak detector has a faster
path (``fast_peak``): one full-array beamformer and the fused envelope/peak kernel, whose
peak is searched at the full rate.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import Protocol

from sonarsim.ping.elements import element_half_beams, peak_ping
from sonarsim.ping.eq2 import eq2_half_beams


class RateSettings(Protocol):
    """What a mode reads of the ping's configuration to give its rates (a PingConfig has it).

    Attributes
    ----------
    sample_rate : float
        The RF sample rate, Hz.
    baseband_rate : float
        The complex sample rate of the eq. 2 baseband mode, Hz.
    decimation : int
        RF samples per baseband sample of mode "iq".
    """

    sample_rate: float
    baseband_rate: float
    decimation: int


@dataclass(frozen=True)
class PingMode:
    """One row of the table.

    Attributes
    ----------
    name : str
        The mode's name ("signal", "iq", "beam" or "baseband").
    synthesis : str
        What the pipeline synthesises (for people).
    demodulation : str
        How the pipeline demodulates (for people).
    beamformer : str
        How the pipeline beamforms (for people).
    complex_beams : bool
        The beams are complex baseband (no Hilbert transform needed).
    baseband_rate : bool
        The beams come out at ``baseband_rate`` (else at ``sample_rate``).
    element_level : bool
        Element signals are synthesised (range gating applies).
    half_beams : callable
        ``half_beams(scatterers, vehicle_x, vehicle_z, *, config, acquisition, rng)`` ->
        (left, right, offset): half-array beams, shape (A, m) each, from window sample
        ``offset`` on (the window's other samples are zero: no echo reaches them).
    fast_peak : callable or None
        The whole ping for the peak detector -> (triplets, envelopes, start time s, envelope
        rate Hz); None (the default) where the mode has no such path.
    """

    name: str
    synthesis: str
    demodulation: str
    beamformer: str
    complex_beams: bool
    baseband_rate: bool
    element_level: bool
    half_beams: object
    fast_peak: object = None

    def rate(self, config: RateSettings) -> float:
        """Sample rate of this mode's beams, Hz.

        Parameters
        ----------
        config : RateSettings
            The ping's configuration (a PingConfig: its sample_rate, decimation and
            baseband_rate, Hz).

        Returns
        -------
        float
            Sample rate of this mode's beams, Hz.
        """
        if not self.baseband_rate:
            return config.sample_rate
        if self.element_level:  # decimated from the RF samples: an integer ratio
            return config.sample_rate / config.decimation
        return config.baseband_rate

    def rf_per_sample(self, config: RateSettings) -> int:
        """RF samples per beam sample (the decimation of mode "iq", else 1).

        Parameters
        ----------
        config : RateSettings
            The ping's configuration (a PingConfig: its decimation).

        Returns
        -------
        int
            RF samples per beam sample.
        """
        return config.decimation if self.element_level and self.baseband_rate else 1


MODE_TABLE = {
    mode.name: mode
    for mode in (
        PingMode(
            name="signal",
            synthesis="element signals at RF",
            demodulation="none",
            beamformer="delay-and-sum (Lagrange fractional delays)",
            complex_beams=False,
            baseband_rate=False,
            element_level=True,
            half_beams=partial(element_half_beams, baseband=False),
            fast_peak=peak_ping,
        ),
        PingMode(
            name="iq",
            synthesis="element signals in complex baseband (direct, at sample_rate / D)",
            demodulation="none (born in baseband)",
            beamformer="delay-and-sum of complex baseband with phase-corrected delays",
            complex_beams=True,
            baseband_rate=True,
            element_level=True,
            half_beams=partial(element_half_beams, baseband=True),
        ),
        PingMode(
            name="beam",
            synthesis="eq. 2 beams at RF",
            demodulation="none",
            beamformer="none (eq. 2 is the beam)",
            complex_beams=False,
            baseband_rate=False,
            element_level=False,
            half_beams=partial(eq2_half_beams, baseband=False),
        ),
        PingMode(
            name="baseband",
            synthesis="eq. 2 beams in complex baseband",
            demodulation="none (synthesised at baseband_rate)",
            beamformer="none (eq. 2 is the beam)",
            complex_beams=True,
            baseband_rate=True,
            element_level=False,
            half_beams=partial(eq2_half_beams, baseband=True),
        ),
    )
}
MODES = tuple(MODE_TABLE)
