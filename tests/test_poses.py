"""Planar poses (:mod:`motioncone.poses`): SE(2) composition, relative poses, angle wrapping.

Pinned here, as properties of the group SE(2) and against rotation matrices built in the
test (not by the module):

* ``compose(a, b)`` is the product ``a * b`` (the homogeneous 3x3 matrices multiplied),
  associative, with ``(0, 0, 0)`` as identity; its yaw is the sum, not wrapped;
* ``relative_pose(a, c) = a^-1 * c`` undoes ``compose``: ``compose(a, relative_pose(a, c))``
  is ``c`` (yaw modulo 2 pi) and ``relative_pose(a, compose(a, b))`` is ``b`` with its
  yaw wrapped;
* the relative yaw is always wrapped into ``[-pi, pi)``, also for yaws many turns past
  +-pi and for frames whose yaws differ by nearly a turn;
* ``wrap_angle`` lands in ``[-pi, pi)``, is 2 pi-periodic, keeps angles already there,
  keeps a float a float and an array an array, and broadcasts.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from motioncone.poses import QUARTER_TURN, compose, relative_pose, wrap_angle

finite = dict(allow_nan=False, allow_infinity=False)
#: positions in metres (a few kilometres at most, so a metre is not lost to rounding)
coord = st.floats(-1e3, 1e3, **finite)
#: yaws of any size up to 100 turns either way
yaw = st.floats(-200 * np.pi, 200 * np.pi, **finite)
#: yaws within one turn of +-pi, where a missing or off-by-one wrap shows
near_pi = st.floats(np.pi - 0.5, np.pi + 0.5, **finite) | st.floats(-np.pi - 0.5,
                                                                      -np.pi + 0.5, **finite)
pose = st.tuples(coord, coord, yaw).map(lambda p: np.array(p, float))

TWO_PI = 2.0 * np.pi


def matrix(p) -> np.ndarray:
    """The homogeneous matrix of the pose ``p``: rotation by p[2], then translation."""
    c, s = np.cos(p[2]), np.sin(p[2])
    return np.array([[c, -s, p[0]], [s, c, p[1]], [0.0, 0.0, 1.0]])


def angle_gap(a, b) -> float:
    """The distance of two angles on the circle, radians (in [0, pi])."""
    d = np.abs(np.remainder(np.asarray(a) - np.asarray(b), TWO_PI))
    return float(np.max(np.minimum(d, TWO_PI - d)))


def close_pose(p, q, scale=1.0):
    """Positions within 1e-9 relative to ``scale``, yaws equal on the circle."""
    np.testing.assert_allclose(p[..., :2], q[..., :2], rtol=0, atol=1e-9 * max(scale, 1.0))
    assert angle_gap(p[..., 2], q[..., 2]) < 1e-9


def in_range(yaws) -> bool:
    yaws = np.asarray(yaws)
    return bool(np.all((yaws >= -np.pi) & (yaws < np.pi)))


@given(pose, pose)
def test_compose_is_the_product_of_homogeneous_matrices(a, b):
    c = compose(a, b)
    m = matrix(a) @ matrix(b)
    np.testing.assert_allclose(c[:2], m[:2, 2], rtol=0, atol=1e-9 * 4e3)
    np.testing.assert_allclose([np.cos(c[2]), np.sin(c[2])], [m[0, 0], m[1, 0]], atol=1e-9)
    assert c[2] == a[2] + b[2]  # the yaw is the sum, not wrapped


@given(pose, pose, pose)
def test_compose_is_associative(a, b, c):
    close_pose(compose(compose(a, b), c), compose(a, compose(b, c)), scale=1e4)


@given(pose)
def test_zero_pose_is_the_identity(a):
    zero = np.zeros(3)
    np.testing.assert_array_equal(compose(a, zero), a)
    np.testing.assert_allclose(compose(zero, a), a, rtol=0, atol=0)
    close_pose(relative_pose(a, a), zero)
    assert relative_pose(a, a)[2] == 0.0


@given(pose, pose)
def test_relative_pose_is_the_inverse_times_the_pose(a, c):
    r = relative_pose(a, c)
    m = np.linalg.inv(matrix(a)) @ matrix(c)
    np.testing.assert_allclose(r[:2], m[:2, 2], rtol=0, atol=1e-9 * 4e3)
    assert angle_gap(r[2], np.arctan2(m[1, 0], m[0, 0])) < 1e-9
    assert in_range(r[2])


@given(pose, pose)
def test_compose_undoes_relative_pose(a, c):
    back = compose(a, relative_pose(a, c))
    close_pose(back, c, scale=4e3)


@given(pose, pose)
def test_relative_pose_undoes_compose_with_the_yaw_wrapped(a, b):
    r = relative_pose(a, compose(a, b))
    close_pose(r, b, scale=4e3)
    assert in_range(r[2])


@given(coord, coord, yaw, coord, coord, yaw)
def test_relative_yaw_is_wrapped_however_far_past_a_half_turn(x0, y0, t0, x1, y1, t1):
    r = relative_pose(np.array([x0, y0, t0]), np.array([x1, y1, t1]))
    assert in_range(r[2])
    assert angle_gap(r[2], t1 - t0) < 1e-9


@given(near_pi, near_pi)
def test_relative_yaw_of_frames_nearly_a_turn_apart(t0, t1):
    """Yaws near +pi and -pi: their difference is near 0 or near +-2 pi before wrapping."""
    a, c = np.array([0.0, 0.0, t0]), np.array([0.0, 0.0, -t1])
    r = relative_pose(a, c)
    assert in_range(r[2])
    assert angle_gap(r[2], -t1 - t0) < 1e-12


def test_relative_yaw_examples_past_a_half_turn():
    """Worked cases: a frame at +170 deg seen from -170 deg is at -20 deg, not +340 deg."""
    deg = np.pi / 180
    cases = [(-170, 170, -20), (170, -170, 20), (0, 270, -90), (0, -270, 90), (0, 180, -180),
             (90, 90 + 3 * 360 + 10, 10), (-720, 725, 5)]
    for t0, t1, expected in cases:
        r = relative_pose(np.array([1.0, 2.0, t0 * deg]), np.array([1.0, 2.0, t1 * deg]))
        assert r[2] == pytest.approx(expected * deg, abs=1e-12), (t0, t1)
        np.testing.assert_allclose(r[:2], 0.0, atol=1e-12)


def test_relative_pose_broadcasts_and_wraps_every_row():
    a = np.array([0.0, 0.0, 3.0])
    c = np.stack([np.zeros(5), np.zeros(5), np.array([-3.0, -1.0, 0.0, 3.0, 9.0])], -1)
    r = relative_pose(a, c)
    assert r.shape == (5, 3)
    assert in_range(r[:, 2])
    np.testing.assert_allclose(r[:, 2], wrap_angle(c[:, 2] - 3.0), atol=0)
    assert r[0, 2] == pytest.approx(TWO_PI - 6.0)


@given(yaw)
def test_wrap_angle_range_and_representative(t):
    w = wrap_angle(t)
    assert isinstance(w, float)
    assert -np.pi <= w < np.pi
    assert angle_gap(w, t) < 1e-9


@given(st.floats(-3.14, 3.14, **finite), st.integers(-50, 50))
def test_wrap_angle_is_two_pi_periodic(t, n):
    assert wrap_angle(t) == pytest.approx(t, abs=1e-15)  # already in range: unchanged
    assert wrap_angle(t + n * TWO_PI) == pytest.approx(t, abs=1e-13 * max(1, abs(n)))


@given(yaw, st.integers(-50, 50))
def test_wrap_angle_of_any_angle_is_two_pi_periodic(t, n):
    w, shifted = wrap_angle(t), wrap_angle(t + n * TWO_PI)
    assert in_range(shifted)
    assert angle_gap(w, shifted) < 1e-12 * (1 + abs(t) + abs(n) * TWO_PI)


def test_wrap_angle_at_the_ends_of_its_range():
    assert wrap_angle(-np.pi) == -np.pi
    assert wrap_angle(np.pi) == -np.pi  # pi is outside [-pi, pi)
    assert wrap_angle(3 * QUARTER_TURN) == pytest.approx(-QUARTER_TURN)
    assert wrap_angle(0.0) == 0.0


@given(arrays(float, st.integers(1, 8), elements=yaw))
def test_wrap_angle_keeps_arrays_arrays(t):
    w = wrap_angle(t)
    assert isinstance(w, np.ndarray) and w.shape == t.shape
    assert in_range(w)
    assert angle_gap(w, t) < 1e-9
    assert isinstance(wrap_angle(np.float64(7.0)), float)  # a NumPy scalar is a float too


def test_quarter_turn():
    assert QUARTER_TURN == np.pi / 2


def test_batches_keep_the_pose_axis_last():
    a = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, QUARTER_TURN]])
    b = np.array([1.0, 0.0, 4.0])
    c = compose(a, b)
    assert c.shape == (2, 3)
    np.testing.assert_allclose(c, [[1.0, 0.0, 4.0], [1.0, 3.0, QUARTER_TURN + 4.0]], atol=1e-12)
    r = relative_pose(a, c)
    assert r.shape == (2, 3)
    np.testing.assert_allclose(r, np.broadcast_to([1.0, 0.0, 4.0 - TWO_PI], (2, 3)), atol=1e-12)


def test_wrap_angle_of_a_list_is_an_array():
    w = wrap_angle([1.0, 7.0])
    assert isinstance(w, np.ndarray)
    np.testing.assert_allclose(w, [1.0, 7.0 - TWO_PI], atol=1e-15)
