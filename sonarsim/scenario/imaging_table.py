"""The [imaging] table of a scenario file: imaging in the loop, each key declared once (see
scenario.schema); its defaults are PingConfig's where the two share a parameter."""

from dataclasses import dataclass

from sonarsim.acoustics.detection import DETECTORS
from sonarsim.ping.chain import PingConfig
from sonarsim.ping.modes import MODES
from sonarsim.products.profile import DEPTH_MARGIN
from sonarsim.scenario.schema import Bound, field_default, key


def _ping(name):
    return field_default(PingConfig, name)


def key_value(dotted: str) -> Bound:
    """A bound that is the value of another key, validated before.

    Parameters
    ----------
    dotted : str
        The other key, "table.key" (validated before this one).

    Returns
    -------
    Bound
        The bound, its text the key's name.
    """
    return Bound(dotted, lambda known: known[dotted])


@dataclass(frozen=True)
class ImagingConfig:
    """Imaging in the loop (none of it is in the paper). Defaults favour speed for closed-loop
    missions: complex-baseband eq. 2 beams, 2 deg steps, scatterers every 5 mm (still >= 1.5
    per range-resolution cell); the split-aperture detector; the paper's sensor noise.

    Attributes
    ----------
    enabled : bool
        false: the controller knows the seabed (paper); true: only its soundings (default false;
        true or false).
    mode : str
        signal, iq: element signals; beam, baseband: eq. 2 (a lone ping defaults to signal; missions
        to baseband, fast in the loop) (default "baseband"; one of signal, iq, beam, baseband).
    detector : str
        Range per beam: peak (paper), centroid, phase (a lone ping defaults to peak; missions to
        phase, cm-level profiles) (default "phase"; one of peak, centroid, phase).
    noise_level : float
        Noise sigma / RMS seabed echo (a fraction; default 0.5; a finite number >= 0 and <= 100).
    angles_deg : tuple of (float, float, float)
        Steering angles (a lone ping steps 1 deg; missions 2 deg, enough for 0.25 m cells) (deg;
        default [-45, 45, 2]; -89 <= start <= stop <= 89, 0 < step <= 90, at most 2000 beams).
    min_range : float
        Echo gate start (m; default 2; a finite number > 0).
    max_range : float
        Echo gate end (m; default 35; a finite number > imaging.min_range and <= 1,000).
    bandwidth : float
        Pulse bandwidth B (Hz; default 100000; a finite number > 0 and <= 1.9 sensor.frequency).
    sample_rate : float
        RF sampling rate (signal, iq) (Hz; default 5e+06; a finite number > 2 (sensor.frequency +
        imaging.bandwidth) and <= 1,000,000,000).
    baseband_rate : float
        Complex baseband rate (Hz; default 500000; a finite number > imaging.bandwidth and <=
        1,000,000,000).
    ping_interval : float
        Time between pings (s; default 1; a finite number >= simulation.time_step and <= 1,000,000).
    scatterer_spacing : float
        Seabed scatterer spacing (m; default 0.005; a finite number >= 0.0001 and <= 1).
    cell_size : float
        Profile cell width (m; default 0.25; a finite number >= 0.001 and <= 100).
    conservative_credit : bool
        Credit each point the least rate over its plausible depths (false: the estimate's) (default
        true; true or false).
    depth_margin : float
        Least depth uncertainty credited against (with the profile's spread and kinks) (m; default
        0.02; a finite number >= 0 and <= 10).
    prior_elevation : float
        Seabed assumed where no sounding yet (m; default 0; a finite number).
    mosaic_resolution : float
        Mosaic pixel size (m; default 0.05; a finite number >= 0.001 and <= 10).
    store_envelopes : bool
        Keep every ping's beam envelopes in the run file (default false; true or false).
    range_gating : bool
        signal, iq: process only samples where echoes arrive (default true; true or false).
    """

    enabled: bool = key(
        False,
        kind="boolean",
        doc="false: the controller knows the seabed (paper); true: only its soundings",
    )
    mode: str = key(
        "baseband",
        kind="choice",
        choices=MODES,
        doc="signal, iq: element signals; beam, baseband: eq. 2 (a lone ping defaults to signal; "
        "missions to baseband, fast in the loop)",
    )
    detector: str = key(
        "phase",
        kind="choice",
        choices=DETECTORS,
        doc="range per beam: peak (paper), centroid, phase (a lone ping defaults to peak; missions "
        "to phase, cm-level profiles)",
    )
    noise_level: float = key(
        _ping("noise_level"),
        kind="real",
        low=0.0,
        high=100.0,
        doc="noise sigma / RMS seabed echo",
    )
    angles_deg: tuple = key(
        (-45.0, 45.0, 2.0), kind="custom", unit="deg", type_text="[start, stop, step]",
        rule="-89 <= start <= stop <= 89, 0 < step <= 90, at most 2000 beams",
        doc="steering angles (a lone ping steps 1 deg; missions 2 deg, enough for 0.25 m cells)",
    )  # fmt: skip
    min_range: float = key(
        _ping("min_range"),
        kind="real",
        unit="m",
        low=0.0,
        low_open=True,
        doc="echo gate start",
    )
    max_range: float = key(
        _ping("max_range"), kind="real", unit="m", low=key_value("imaging.min_range"),
        low_open=True, high=1000.0, doc="echo gate end",
    )  # fmt: skip
    bandwidth: float = key(
        _ping("bandwidth"), kind="real", unit="Hz", low=0.0, low_open=True,
        high=Bound("1.9 sensor.frequency", lambda known: 1.9 * known["sensor.frequency"]),
        doc="pulse bandwidth B",
    )  # fmt: skip
    sample_rate: float = key(
        _ping("sample_rate"), kind="real", unit="Hz", low_open=True, high=1e9,
        low=Bound("2 (sensor.frequency + imaging.bandwidth)",
                  lambda k: 2 * (k["sensor.frequency"] + k["imaging.bandwidth"])),
        doc="RF sampling rate (signal, iq)",
    )  # fmt: skip
    baseband_rate: float = key(
        _ping("baseband_rate"), kind="real", unit="Hz", low_open=True, high=1e9,
        low=key_value("imaging.bandwidth"), doc="complex baseband rate",
    )  # fmt: skip
    ping_interval: float = key(
        1.0, kind="real", unit="s", high=1e6,
        low=key_value("simulation.time_step"), doc="time between pings",
    )  # fmt: skip
    scatterer_spacing: float = key(
        0.005, kind="real", unit="m", low=1e-4, high=1.0, doc="seabed scatterer spacing"
    )
    cell_size: float = key(
        0.25, kind="real", unit="m", low=1e-3, high=100.0, doc="profile cell width"
    )
    conservative_credit: bool = key(
        True,
        kind="boolean",
        doc="credit each point the least rate over its plausible depths (false: the estimate's)",
    )
    depth_margin: float = key(
        DEPTH_MARGIN,
        kind="real",
        unit="m",
        low=0.0,
        high=10.0,
        doc="least depth uncertainty credited against (with the profile's spread and kinks)",
    )
    prior_elevation: float = key(
        0.0, kind="real", unit="m", doc="seabed assumed where no sounding yet"
    )
    mosaic_resolution: float = key(
        0.05, kind="real", unit="m", low=1e-3, high=10.0, doc="mosaic pixel size"
    )
    store_envelopes: bool = key(
        False, kind="boolean", doc="keep every ping's beam envelopes in the run file"
    )
    range_gating: bool = key(
        _ping("range_gating"),
        kind="boolean",
        doc="signal, iq: process only samples where echoes arrive",
    )

    def ping_config(self) -> PingConfig:
        """The PingConfig of each ping.

        Returns
        -------
        PingConfig
            This table's mode, rates (Hz), bandwidth (Hz), steering angles (deg), range gate
            (m), noise level, detector and range gating.
        """
        return PingConfig(
            mode=self.mode,
            sample_rate=self.sample_rate,
            bandwidth=self.bandwidth,
            angles_deg=self.angles_deg,
            min_range=self.min_range,
            max_range=self.max_range,
            noise_level=self.noise_level,
            detector=self.detector,
            baseband_rate=self.baseband_rate,
            range_gating=self.range_gating,
        )
