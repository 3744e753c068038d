"""Pings, detectors, profiles, range images and mosaics, and imaging in the loop."""

import math

import numpy as np
import pytest

import sonarsim
from sonarsim.acoustics.detection import detect, envelope_filter
from sonarsim.ping.chain import PingConfig, analytic_halves, half_beams, ping
from sonarsim.products.profile import grid_profile
from sonarsim.products.range_image import ImageGrid, Mosaic, scan_convert, to_png
from sonarsim.seabed.scatterers import seabed_scatterers

ARRAY = sonarsim.acoustics.LineArray()


def v_seabed(x):
    return 2.5 * np.abs(x)


def axis_range(angle, q, line=30.0):
    """Range along a beam from (q, line) to the right slope z = 2.5 x (closed form)."""
    return (line - 2.5 * q) / (np.cos(angle) + 2.5 * np.sin(angle))


def test_signal_level_and_eq2_beams_agree_for_far_field_scatterers():
    """Measure: relative RMS difference of the full-array beams over the ping. Eq. 2 is the
    narrowband limit, so the agreement tightens as the pulse's bandwidth shrinks."""
    scatterers = seabed_scatterers(
        (-3, 3), lambda x: np.full_like(x, 5.0), spacing=1.5e-3, rng=np.random.default_rng(3)
    )
    differences = []
    for bandwidth in (100e3, 20e3):
        beams = {}
        for mode in ("signal", "beam"):
            config = PingConfig(
                mode=mode,
                noise_level=0.0,
                angles_deg=(-30, 30, 2.0),
                min_range=24,
                max_range=27,
                bandwidth=bandwidth,
            )
            left, right, _ = half_beams(scatterers, 0.3, 30.0, config=config, array=ARRAY, rng=None)
            beams[mode] = left + right
        d = beams["signal"] - beams["beam"]
        differences.append(math.sqrt(np.sum(d**2) / np.sum(beams["beam"] ** 2)))
    assert differences[0] < 0.25  # 20 % fractional bandwidth
    assert differences[1] < 0.06  # 4 %: close to the narrowband eq. 2
    assert differences[1] < differences[0] / 2


def test_baseband_envelopes_match_rf_envelopes(right_slope):
    rf = PingConfig(
        mode="beam", noise_level=0.0, angles_deg=(0, 10, 5.0), min_range=15, max_range=20
    )
    bb = PingConfig(
        mode="baseband", noise_level=0.0, angles_deg=(0, 10, 5.0), min_range=15, max_range=20
    )
    (rl, rr), start, rate = analytic_halves(
        right_slope, 5.0, 30.0, config=rf, array=ARRAY, rng=None
    )
    (bl, br), bstart, brate = analytic_halves(
        right_slope, 5.0, 30.0, config=bb, array=ARRAY, rng=None
    )
    # the RF beams reach the detectors demodulated at fs / 10: the baseband mode's rate
    assert start == bstart and rate == brate == rf.sample_rate / 10
    assert rl.shape == bl.shape
    # away from the window's ends by the demodulation filter's half length (18 RF samples):
    # an echo cut by the gate's edge is filtered against the zeros beyond it
    edge = -(-(len(envelope_filter(rf.sample_rate, ARRAY.frequency)) // 2) // 10)
    rf_env, bb_env = (np.abs(a + b)[:, edge:-edge] for a, b in ((rl, rr), (bl, br)))
    scale = rf_env.max()
    assert np.max(np.abs(rf_env - bb_env)) < 0.02 * scale


@pytest.mark.parametrize("mode", ["signal", "baseband"])
def test_phase_detector_finds_the_axis_range_on_a_slope(right_slope, mode):
    config = PingConfig(
        mode=mode,
        noise_level=0.0,
        angles_deg=(-5, 15, 5.0),
        min_range=12,
        max_range=22,
        detector="phase",
    )
    result = ping(right_slope, 5.0, 30.0, config=config, array=ARRAY)
    truth = axis_range(config.angles, 5.0)
    valid = result.triplets.valid
    assert valid.sum() >= 3
    assert np.max(np.abs(result.triplets.range[valid] - truth[valid])) < 0.05
    # the paper's detector is off by the speckle within the beam footprint on the slope
    peak = detect(
        None,
        envelopes=result.envelopes,
        angles=config.angles,
        sample_rate=result.sample_rate,
        medium=result,  # the ping knows the medium it travelled in
        start_time=result.start_time,
        detector="peak",
    )
    assert np.mean(np.abs(peak.range - truth)) > np.mean(
        np.abs(result.triplets.range[valid] - truth[valid])
    )


def test_noisy_ping_needs_rng_and_odd_arrays_only_refuse_the_phase_detector(right_slope):
    with pytest.raises(sonarsim.SonarsimInputError, match="rng"):
        ping(right_slope, 5.0, 30.0, config=PingConfig(mode="baseband"))
    with pytest.raises(sonarsim.SonarsimInputError, match="phase.*even"):
        ping(
            right_slope,
            5.0,
            30.0,
            config=PingConfig(mode="baseband", detector="phase", noise_level=0.0),
            array=sonarsim.acoustics.LineArray(n_elements=41),
        )
    with pytest.raises(sonarsim.SonarsimInputError, match="detector='phase' needs"):
        detect(
            np.ones((2, 10)),
            angles=[0.0, 0.1],
            sample_rate=1e6,
            sound_speed=1500.0,
            detector="phase",
        )
    with pytest.raises(sonarsim.SonarsimInputError, match="mode"):
        PingConfig(mode="optical")


@pytest.mark.parametrize("mode", ["signal", "iq", "beam", "baseband"])
def test_an_odd_array_images_a_point_with_the_amplitude_detectors(mode, rng):
    """41 elements (no split aperture: 20 on the left, 21 on the right), one scatterer at
    range r and angle phi from geometry: the strongest beam is the nearest 1-deg beam, its
    range within the 7.5 mm resolution, for the peak and centroid detectors in every mode;
    with noise the half-beams carry sigma_e sqrt(20) and sigma_e sqrt(21)."""
    array = sonarsim.acoustics.LineArray(n_elements=41)
    r, phi = rng.uniform(8.0, 14.0), math.radians(rng.integers(-20, 21) + rng.uniform(-0.3, 0.3))
    point = (
        np.array([r * math.sin(phi)]),
        np.array([20.0 - r * math.cos(phi)]),
        np.ones(1, complex),
    )
    for detector in ("peak", "centroid"):
        config = PingConfig(
            mode=mode,
            detector=detector,
            noise_level=0.0,
            min_range=5.0,
            max_range=16.0,
            angles_deg=(-30.0, 30.0, 1.0),
        )
        triplets = ping(point, 0.0, 20.0, config=config, array=array).triplets
        best = np.argmax(triplets.strength)
        assert np.degrees(triplets.angle[best]) == pytest.approx(round(math.degrees(phi)))
        assert triplets.valid[best] and abs(triplets.range[best] - r) < 7.5e-3
    noisy = PingConfig(mode=mode, noise_level=0.5, min_range=5.0, max_range=16.0)
    assert ping(point, 0.0, 20.0, config=noisy, array=array, rng=rng).triplets.valid.any()


def test_grid_profile_medians_counts_and_spread(rng):
    x = rng.uniform(-10, 10, 5000)
    z = v_seabed(x) + rng.normal(0, 0.05, x.size)
    z[:50] += 20.0  # outliers: the median ignores them
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 41))
    assert profile.count.sum() == 5000
    assert profile.rmse(v_seabed) < 0.05
    assert np.nanmedian(profile.spread) == pytest.approx(0.05 * 0.6745, rel=0.2)  # MAD of N(0, s)
    empty = grid_profile(np.array([0.1]), np.array([0.2]), edges=np.array([-1.0, 0.0, 1.0]))
    assert empty.count.tolist() == [0, 1] and math.isnan(empty.z[0])
    assert empty.elevation_at(np.array([-5.0, 0.1]), 7.0).tolist() == [7.0, 0.2]
    with pytest.raises(sonarsim.SonarsimInputError, match="edges"):
        grid_profile(x, z, edges=np.array([1.0, 0.0]))


@pytest.mark.parametrize("apex_z, side_slope", [(0.0, 2.5), (8.0, -1.5)])
def test_profile_line_keeps_a_kink_sharp_under_biased_soundings(apex_z, side_slope, rng):
    """A V (valley, slope +-2.5) or a ridge (slope -+1.5) whose apex is sounded the way beams
    whose footprint holds both sides sound it: a few soundings within 0.6 m of the apex,
    biased 0.3-0.7 m into the inside of the kink; the sides are sounded to a centimetre. The
    profile line must meet at the apex (z from geometry: apex_z + slope |x|); the plain cell
    medians cannot."""

    def seabed(x):
        return apex_z + side_slope * np.abs(x)

    apex_x = rng.uniform(-0.1, 0.1)  # the apex is not on a cell edge by luck
    sides = rng.uniform(-10, 10, 3000)
    sides = sides[np.abs(sides) > 0.7]
    apex = rng.uniform(-0.6, 0.6, 25)
    x = np.concatenate((sides, apex)) + apex_x
    z = seabed(x - apex_x) + rng.normal(0, 0.01, x.size)
    z[sides.size :] += np.sign(side_slope) * rng.uniform(0.3, 0.7, apex.size)  # inside the kink
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))

    def truth(t):
        return seabed(t - apex_x)

    kink_x, kink_z = profile.kinks
    assert kink_x.size == 1
    assert abs(kink_x[0] - apex_x) < 0.03 and abs(kink_z[0] - apex_z) < 0.05
    assert profile.rmse(truth) < 0.02
    assert profile.cell_medians_rmse(truth) > 0.05
    at = np.array([apex_x, apex_x - 0.3, apex_x + 0.45])
    np.testing.assert_allclose(profile.elevation_at(at, np.nan), truth(at), atol=0.06)


def _polyline_rmse(profile, truth):
    """RMSE of the plain polyline through the filled cells' medians at the cell centres
    between its ends (numpy.interp: the baseline a profile line must never lose to)."""
    filled = profile.count > 0
    centres = 0.5 * (profile.edges[1:] + profile.edges[:-1])
    x = profile.x[filled]
    scored = centres[(centres >= x[0]) & (centres <= x[-1])]
    return float(np.sqrt(np.mean((np.interp(scored, x, profile.z[filled]) - truth(scored)) ** 2)))


def test_profile_line_puts_no_vertex_below_a_w_ridge(rng):
    """A W (apexes 1 m apart, a 1.25 m ridge between, walls of slope 2.5) whose middle 2.2 m
    is sounded the way footprints that hold several walls sound it: few soundings, each off
    by up to 0.7 m either way; the outer walls to a centimetre. The outer walls' lines meet
    2.5 m below the ridge: that is no vertex, and the profile line is no worse than the plain
    medians (before: a vertex at the ridge's x, 2.5 m low)."""

    def seabed(x):
        return 2.5 * np.abs(np.abs(x) - 0.5)

    walls = rng.uniform(-10, 10, 3000)
    walls = walls[np.abs(walls) > 1.1]
    middle = rng.uniform(-1.1, 1.1, 90)
    x = np.concatenate((walls, middle))
    z = seabed(x) + rng.normal(0, 0.01, x.size)
    z[walls.size :] += rng.uniform(-0.7, 0.7, middle.size)
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    assert profile.kinks[0].size == 0
    assert profile.rmse(seabed) <= _polyline_rmse(profile, seabed) + 1e-12
    outer_meet = -1.25  # the outer walls z = 2.5 |x| - 1.25 meet at x = 0
    assert np.all(profile.elevation_at(np.linspace(-0.4, 0.4, 9), np.nan) > outer_meet + 1.0)


def test_profile_line_finds_a_kink_past_one_stray_cell_on_a_wall(rng):
    """An off-centre V (apex at x = 0.37) whose apex is sounded with biased soundings, and one
    cell of a wall 1.75 m from the apex whose soundings are all 14 cm high (a sidelobe
    image): the wall is still one line, the kink is found within 3 cm of the apex (before:
    the stray cell made the wall "bent" and the kink was missed, 0.10 m RMSE)."""
    apex = 0.37

    def seabed(x):
        return 2.5 * np.abs(x - apex)

    walls = rng.uniform(-10, 10, 3000)
    walls = walls[np.abs(walls - apex) > 0.7]
    middle = rng.uniform(apex - 0.6, apex + 0.6, 25)
    x = np.concatenate((walls, middle))
    z = seabed(x) + rng.normal(0, 0.005, x.size)
    z[walls.size :] += rng.uniform(0.3, 0.7, middle.size)
    stray = (x >= 2.0) & (x < 2.25)  # one 0.25 m cell, 1.63-1.88 m from the apex
    z[stray] += 0.14
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    kink_x, kink_z = profile.kinks
    assert kink_x.size == 1 and abs(kink_x[0] - apex) < 0.03 and abs(kink_z[0]) < 0.05
    assert profile.rmse(seabed) < _polyline_rmse(profile, seabed)


@pytest.mark.parametrize("height", [0.5, 2.0, -1.0])
def test_profile_line_stands_a_step_upright(height, rng):
    """A step of ``height`` (vertical over 5 cm) 40-60 % into a 0.25 m cell, flat either side,
    sounded evenly: that cell holds soundings of both levels. The profile line stands the
    step within 5 cm of the truth and is within 2 cm of the seabed everywhere more than 6 cm
    from it, where the plain medians' chord across the step's cell is off by a fifth of the
    height or more. (A step further from the cell's middle leaves most of the cell's
    soundings on one level: the cell may be trusted, and then the medians stand.)"""
    edges = np.linspace(-10, 10, 81)
    cell = rng.integers(28, 52)
    at = edges[cell] + rng.uniform(0.4, 0.6) * 0.25 - 0.025  # the step's middle in the cell

    def seabed(x):
        return 5.0 + height * np.clip((np.asarray(x) - at) / 0.05, 0.0, 1.0)

    x = rng.uniform(-10, 10, 3000)
    z = seabed(x) + rng.normal(0, 0.005, x.size)
    profile = grid_profile(x, z, edges=edges)
    kink_x, kink_z = profile.kinks
    assert kink_x.size == 2 and np.all(np.abs(kink_x - (at + 0.025)) < 0.05)
    assert sorted(kink_z) == pytest.approx(sorted([5.0, 5.0 + height]), abs=0.02)
    probe = np.linspace(-5.0, 5.0, 2001)
    probe = probe[np.abs(probe - (at + 0.025)) > 0.06]
    assert np.max(np.abs(profile.elevation_at(probe, np.nan) - seabed(probe))) <= 0.02
    filled = profile.count > 0
    chord = np.interp(probe, profile.x[filled], profile.z[filled])
    assert np.max(np.abs(chord - seabed(probe))) >= 0.2 * abs(height)


def test_profile_line_keeps_a_bump_between_parallel_sides(rng):
    """A slope of 0.12 with a 1 m bump (Gaussian, sd 0.5 m) whose top 1.8 m is sounded
    sparsely and 10 cm noisy (untrusted cells): the sides either side are one line, parallel;
    a flank's median can meet one of them, but the bump above both lines is no step: no
    vertex, and the line no worse than the medians (before: 40 of 200 such seabeds got a step
    that dropped the bump; a user's stepped profile lost its bump that way, RMSE 0.18 m)."""
    x0 = rng.uniform(-3.0, 3.0)

    def seabed(x):
        return 0.12 * np.asarray(x) + np.exp(-0.5 * ((np.asarray(x) - x0) / 0.5) ** 2)

    dense = rng.uniform(-10, 10, 3000)
    dense = dense[np.abs(dense - x0) > 0.9]
    sparse = rng.uniform(x0 - 0.9, x0 + 0.9, 20)
    x = np.concatenate((dense, sparse))
    z = seabed(x) + rng.normal(0, 0.005, x.size)
    z[dense.size :] += rng.normal(0, 0.1, sparse.size)
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    assert profile.kinks[0].size == 0
    assert profile.rmse(seabed) <= _polyline_rmse(profile, seabed) + 1e-12


def test_profile_line_leaves_out_a_lone_sounding_off_its_neighbours(rng):
    """A slope sounded everywhere but two cells, one holding a single sounding 0.3 m off the
    seabed, the other a single one on it: the first is left out of the line (it has no spread
    to judge it by, and its neighbours disagree), the second kept."""

    def seabed(x):
        return 5.0 + 0.3 * np.asarray(x)

    x = rng.uniform(-10, 10, 3000)
    x = x[~((x >= 1.0) & (x < 1.25)) & ~((x >= -2.0) & (x < -1.75))]
    x = np.concatenate((x, [1.1, -1.9]))
    z = seabed(x) + rng.normal(0, 0.005, x.size)
    z[-2] += 0.3
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    xs, zs = profile.nodes
    assert not np.any(np.isclose(xs, 1.1)) and np.any(np.isclose(xs, -1.9))
    assert abs(profile.elevation_at(1.1, np.nan) - seabed(1.1)) < 0.01
    assert profile.rmse(seabed) < _polyline_rmse(profile, seabed)


def test_profile_line_keeps_a_trench_wall_a_wall(rng):
    """A trench 1 m deep with 45 deg walls 1 m wide, whose corner cells are sounded 2-5 cm
    off (as footprints across an obtuse corner sound them): parallel flats either side of a
    wall, but no cell holds both levels: no step is stood up, and the line is no worse than
    the medians (before the mixed-cell rule: a step 0.25 m into the wall, RMSE 0.087 m
    against 0.045 m)."""

    def seabed(x):
        return 5.0 - np.clip(1.5 - np.abs(np.asarray(x)), 0.0, 1.0)

    x = rng.uniform(-10, 10, 2000)
    z = seabed(x) + rng.normal(0, 0.005, x.size)
    for corner in (-1.5, -0.5, 0.5, 1.5):
        near = np.abs(x - corner) < 0.2
        z[near] += rng.choice([-1.0, 1.0]) * rng.uniform(0.02, 0.05)
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    assert profile.kinks[0].size == 0
    assert profile.rmse(seabed) <= _polyline_rmse(profile, seabed) + 1e-12


def test_profile_line_stands_no_step_across_a_sloping_wall(rng):
    """A trench's wall (slope 1, 1 m wide) between flats at 4 and 5 m, each of its four
    0.25 m cells sounded by three soundings 5 cm noisy (untrusted): the corner cells at the
    flats' levels (as footprints over an obtuse corner sound them), the two middle ones on the
    wall. The flats are parallel and their last and first cells 3 cells apart, but two medians
    stand between the levels: a slope, no step (before: a step at the first corner that
    dropped the wall, 0.13 m RMSE on one scatterer draw of the benchmark's trench)."""

    def seabed(x):
        return 4.0 + np.clip(np.asarray(x) - 0.5, 0.0, 1.0)

    flats = rng.uniform(-10, 10, 3000)
    flats = flats[(flats < 0.5) | (flats >= 1.5)]
    wall = np.concatenate([rng.uniform(lo, lo + 0.25, 3) for lo in (0.5, 0.75, 1.0, 1.25)])
    x = np.concatenate((flats, wall))
    z = seabed(x) + rng.normal(0, 0.005, x.size)
    z[flats.size :] += rng.normal(0, 0.05, wall.size)
    z[flats.size : flats.size + 3] = 4.0 + rng.normal(0, 0.05, 3)  # the lower corner's cell
    z[-3:] = 5.0 + rng.normal(0, 0.05, 3)  # the upper corner's cell
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    assert not np.any(profile.trusted[42:46])  # the wall's cells [0.5, 1.5)
    assert profile.kinks[0].size == 0
    assert profile.rmse(seabed) <= _polyline_rmse(profile, seabed) + 1e-12
    assert abs(profile.elevation_at(1.0, np.nan) - 4.5) < 0.15  # a step puts 4 or 5 m there


def test_profile_line_outvotes_one_wide_cell_between_trusted_ones(rng):
    """A slope z = 5 + 0.3 x sounded densely but for one cell holding four soundings, two on
    the seabed and two 0.6 m below it (its median 0.3 m low, its spread wide: untrusted):
    the line runs along the chord of its trusted neighbours, within 1 cm of the seabed.
    Where the seabed bends there (a ridge whose slope turns from +0.4 to -0.4, too gentle for
    a kink), a median 10 cm off the chord but on the seabed is kept: the chord across the
    bend is that far off itself."""

    def slope(x):
        return 5.0 + 0.3 * np.asarray(x)

    x = rng.uniform(-10, 10, 3000)
    x = x[~((x >= 1.0) & (x < 1.25))]
    cell = rng.uniform(1.0, 1.25, 4)
    x = np.concatenate((x, cell))
    z = slope(x) + rng.normal(0, 0.005, x.size)
    z[-2:] -= 0.6
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    assert not profile.trusted[44] and profile.trusted[43] and profile.trusted[45]
    assert abs(profile.elevation_at(1.125, np.nan) - slope(1.125)) < 0.01
    assert profile.rmse(slope) < _polyline_rmse(profile, slope)

    def ridge(x):
        return 5.0 - 0.4 * np.abs(np.asarray(x) - 1.125)

    x = rng.uniform(-10, 10, 3000)
    x = x[~((x >= 1.0) & (x < 1.25))]
    x = np.concatenate((x, [1.01, 1.06, 1.19, 1.24, 1.125]))
    z = ridge(x) + rng.normal(0, 0.005, x.size)
    z[-5:-1] += np.array([-0.2, 0.15, 0.15, -0.2])  # wide, median on the ridge's top
    z[-1] = ridge(1.125)
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    assert not profile.trusted[44]
    chord = np.interp(profile.x[44], profile.x[[43, 45]], profile.z[[43, 45]])
    assert abs(profile.z[44] - chord) > 0.05  # off the chord by more than the tolerance
    assert np.any(np.isclose(profile.nodes[0], profile.x[44]))  # yet kept
    assert profile.rmse(ridge) <= _polyline_rmse(profile, ridge) + 1e-12


def test_profile_line_of_a_smooth_seabed_has_no_kinks(rng):
    """A sine (amplitude 1 m, 10 m long) sounded everywhere but a 1 m gap: no kink vertex, and
    a chord across the gap."""

    def seabed(x):
        return 5.0 + np.sin(2 * np.pi * x / 10.0)

    x = rng.uniform(-10, 10, 4000)
    gap_start = rng.uniform(-5, 4)
    x = x[(x < gap_start) | (x > gap_start + 1.0)]
    z = seabed(x) + rng.normal(0, 0.01, x.size)
    profile = grid_profile(x, z, edges=np.linspace(-10, 10, 81))
    assert profile.kinks[0].size == 0
    assert profile.rmse(seabed) < 0.02
    # across the gap the line is a chord: off by at most max|z''| g^2 / 8, g <= 1.5 m between
    # the medians either side
    inside_gap = np.linspace(gap_start, gap_start + 1.0, 50)
    chord_bound = (2 * np.pi / 10.0) ** 2 * 1.5**2 / 8 + 0.01
    error = profile.elevation_at(inside_gap, np.nan) - seabed(inside_gap)
    assert np.max(np.abs(error)) < chord_bound


def test_profile_holds_a_sounded_end_cell_to_its_edge(rng):
    """Between the first filled cell's median and its outer edge the estimate follows the
    seabed, not the prior: soundings on the slope z = 10 - 2.5 (x + 4) fill [-4, -2], and at
    x = -3.99 the estimate must be about 10 m, not the prior's 0 m."""
    edges = np.linspace(-4.0, 0.0, 41)  # 10 cm cells
    x = rng.uniform(-4.0, -2.0, 400)  # the cells right of -2 stay empty
    z = 10.0 - 2.5 * (x + 4.0) + rng.normal(0, 0.01, x.size)
    profile = grid_profile(x, z, edges=edges)
    first, last = profile.x[profile.count > 0][[0, -1]]
    assert first > -4.0 and last < -2.0
    inner = np.array([-3.999, -3.99, first])
    np.testing.assert_allclose(
        profile.elevation_at(inner, 0.0), 10.0 - 2.5 * (inner + 4.0), atol=0.02
    )
    # empty cells beyond the sounded span, and points outside the cells, get the prior
    assert profile.elevation_at(np.array([-1.0, -0.05, 0.5, -4.5]), 0.0).tolist() == [0.0] * 4
    # the far end too, up to and including the last edge (the domain's last point lies on it:
    # it got the prior's 0 m, and on the V its true coverage was 0.889 C*)
    mirrored = grid_profile(-x, z, edges=-edges[::-1])
    far = np.array([4.0, 3.99, 3.999])
    np.testing.assert_allclose(mirrored.elevation_at(far, 0.0), 10.0 - 2.5 * (4.0 - far), atol=0.02)


def test_scan_conversion_puts_a_point_echo_at_its_position():
    angles = np.radians(np.arange(-45, 46, 1.0))
    ranges = np.linspace(5, 25, 4001)
    envelopes = np.zeros((angles.size, ranges.size))
    a, n = 60, 2000  # +15 deg, 15 m
    envelopes[a - 1 : a + 2, n - 20 : n + 21] = 1.0
    grid = ImageGrid.covering((-20, 20), (-26, -3), 0.05)
    image, weight = scan_convert(envelopes, angles=angles, ranges=ranges, grid=grid)
    row, col = np.unravel_index(np.argmax(image), image.shape)
    expected = (15 * math.sin(angles[a]), -15 * math.cos(angles[a]))
    assert abs(grid.x[col] - expected[0]) < 0.3 and abs(grid.z[row] - expected[1]) < 0.3
    assert weight[grid.z.searchsorted(-1.0) - 1, 0] == 0.0  # outside the fan
    assert weight[np.searchsorted(grid.z, -10.0), np.searchsorted(grid.x, 0.0)] == 1.0


def test_scan_conversion_maps_every_pixel_to_its_range_and_angle():
    """Envelopes equal to the range (or to the angle) are linear in the sample index, which
    pooling and bilinear resampling both keep exactly: every pixel inside the fan must then
    hold its own hypot(x, z) (or atan2(x, -z)), from geometry written here. A row or column
    off by one (0.05 m) moves the range by up to 0.05 m and the angle by > 0.1 deg."""
    angles = np.radians(np.arange(-45, 46, 1.0))
    ranges = np.linspace(5, 25, 4001)
    grid = ImageGrid.covering((-15, 15), (-24, -6), 0.05)
    gx, gz = np.meshgrid(grid.x, grid.z)
    pixel_range, pixel_angle = np.hypot(gx, gz), np.arctan2(gx, -gz)
    inside = (pixel_range > 5.2) & (pixel_range < 24.8) & (np.abs(pixel_angle) < np.radians(44))
    assert inside.sum() > 50_000
    by_range = np.broadcast_to(ranges, (angles.size, ranges.size))
    image, weight = scan_convert(by_range, angles=angles, ranges=ranges, grid=grid)
    assert np.all(weight[inside] == 1.0)
    np.testing.assert_allclose(image[inside], pixel_range[inside], atol=2e-4)
    by_angle = np.broadcast_to(np.degrees(angles)[:, None], (angles.size, ranges.size))
    image, _ = scan_convert(by_angle, angles=angles, ranges=ranges, grid=grid)
    np.testing.assert_allclose(image[inside], np.degrees(pixel_angle[inside]), atol=1e-3)


def test_mosaic_blends_overlapping_images_by_weight(tmp_path):
    local = ImageGrid.covering((-1, 1), (-1, 1), 0.1)
    world = ImageGrid.covering((-5, 5), (-5, 5), 0.1)
    mosaic = Mosaic(world)
    ones = np.ones((local.height, local.width), dtype=np.float32)
    mosaic.add(ones * 2.0, ones, local_grid=local, vehicle_x=0.0, vehicle_z=0.0)
    mosaic.add(ones * 4.0, ones, local_grid=local, vehicle_x=0.5, vehicle_z=0.0)
    image = mosaic.image()
    at = (np.searchsorted(world.z, 0.0), np.searchsorted(world.x, 0.25))
    assert image[at] == pytest.approx(3.0, rel=1e-5)  # the overlap: the mean
    assert image[np.searchsorted(world.z, 0.0), np.searchsorted(world.x, -0.75)] == (
        pytest.approx(2.0)
    )
    assert np.isnan(image[0, 0])
    assert to_png(tmp_path / "m.png", image).read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_imaging_in_the_loop_covers_and_estimates_the_seabed(tmp_path):
    scenario = sonarsim.parse_scenario("""
name = "loop"
[seabed]
length = 6.0
n_points = 601
[fleet]
initial_positions = [-1.0, 1.2]
line_height = 16.0
[simulation]
duration = 300.0
[imaging]
enabled = true
angles_deg = [-40.0, 40.0, 4.0]
ping_interval = 2.0
scatterer_spacing = 0.01
max_range = 18.0
""")
    result = sonarsim.run_mission(scenario, seed=0)
    assert result.time_to_cover is not None and result.error[-1] == 0.0
    imaging = result.imaging
    assert imaging.ping_time.size == 2 * (int(result.time_to_cover // 2.0) + 1)
    off_apex = (imaging.profile.count > 0) & (np.abs(imaging.profile.x) > 0.75)
    error = imaging.profile.z[off_apex] - v_seabed(imaging.profile.x[off_apex])
    assert np.sqrt(np.mean(error**2)) < 0.1
    assert np.isfinite(imaging.mosaic).mean() > 0.3
    path = sonarsim.write_run(tmp_path / "loop.h5", result)
    back = sonarsim.open_run(path)
    np.testing.assert_array_equal(back.imaging.mosaic, imaging.mosaic)
    np.testing.assert_array_equal(back.imaging.sounding_z, imaging.sounding_z)
    assert back.imaging.profile_rmse == imaging.profile_rmse
    from sonarsim.plots import write_figures

    names = {p.name for p in write_figures(tmp_path, result)}
    assert {"fig8_profile.png", "mosaic.png"} <= names


@pytest.mark.slow
def test_imaging_group_opens_in_xarray(tmp_path):
    import xarray

    scenario = sonarsim.parse_scenario("""
[seabed]
length = 4.0
n_points = 201
[fleet]
initial_positions = [0.5]
n_vehicles = 1
line_height = 12.0
[simulation]
duration = 4.0
time_step = 0.05
[imaging]
enabled = true
angles_deg = [-30.0, 30.0, 5.0]
ping_interval = 1.0
scatterer_spacing = 0.01
max_range = 14.0
store_envelopes = true
""")
    result = sonarsim.run_mission(scenario)
    assert result.imaging.envelopes.shape[:2] == (5, 13)  # 5 pings x 13 beams
    path = sonarsim.write_run(tmp_path / "run.h5", result)
    with xarray.open_dataset(path, engine="h5netcdf", group="imaging") as ds:
        assert ds["ping_range"].dims == ("ping", "beam")
        assert ds["mosaic"].dims == ("mosaic_z", "mosaic_x")
        np.testing.assert_allclose(ds["beam"].values, np.radians(np.arange(-30, 31, 5.0)))
        np.testing.assert_array_equal(ds["ping_range"].values, result.imaging.ping_range)
        assert ds["envelopes"].dims == ("ping", "beam", "range")
        assert ds["range"].attrs["units"] == "m"
    back = sonarsim.open_run(path).imaging
    for name in (
        "ping_range",
        "ping_strength",
        "beam_angle",
        "true_coverage",
        "sounding_x",
        "envelopes",
        "envelope_range",
    ):
        np.testing.assert_array_equal(getattr(back, name), getattr(result.imaging, name))


def test_no_kink_vertex_from_a_side_that_holds_another_corner():
    """A terrace: flat, a 2:1 rise of 2 m, flat again. The rise's cells are noisy (untrusted),
    so both corners lie in one gap and the right side's cells straddle the second corner: no
    straight wall there, so no vertex may be put (it had been, 0.4 m off the corner, and the
    line was then 0.56 m above the seabed). Truth written here from the vertices."""
    vertices = np.array([[100.0, 4.0], [103.0, 4.0], [105.0, 8.0], [112.0, 8.0]])

    def truth(x):
        return np.interp(x, vertices[:, 0], vertices[:, 1])

    rng = np.random.default_rng(12)
    x = rng.uniform(100.0, 112.0, 2400)
    sigma = np.where((x > 102.7) & (x < 104.1), 0.04, 0.002)
    z = truth(x) + rng.normal(0.0, 1.0, x.size) * sigma
    profile = grid_profile(x, z, edges=np.linspace(100.0, 112.0, 49))
    kink_x, _ = profile.kinks
    corners = vertices[1:3, 0]
    for k in kink_x:  # any vertex it puts is at a true corner
        assert np.min(np.abs(corners - k)) < 0.1, kink_x
    assert profile.rmse(truth) <= profile.cell_medians_rmse(truth) + 0.01
    at = np.linspace(100.2, 111.8, 500)
    assert np.max(np.abs(profile.elevation_at(at, np.nan) - truth(at))) < 0.2
