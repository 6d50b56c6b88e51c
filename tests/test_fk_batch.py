"""Batched tool poses `robot.fk(Q)` on serial chains: the large outputs written by streaming stores.

A batch of 62,500 poses (8 MB) or more is written past the cache (`fk_batch::Stores::Streaming`),
whole 64-byte lines at a time, the partial lines at the ends of each worker's rows by plain
stores; smaller ones by plain stores. The values do not depend on which: each row is the same
sequence of operations whatever the batch size, the output's alignment or the thread split, and
agrees with the single call to round-off. The kernel checks the angles' range as it reads them
(|q| < 1e5, else the row goes the general way, or a non-finite value is refused by name).
"""
from __future__ import annotations

import numpy as np
import pytest

import robodyn as rd
from test_urdf_fast import rpy_chain_urdf

BIG = 70_003  # above the streaming threshold (62,500 poses), not a multiple of 4 or 8


def robots():
    return {"puma560": rd.models.puma560(), "panda": rd.models.get("panda"), "ur5": rd.models.get("ur5"),
            "rpy chain": rd.Robot.from_urdf(rpy_chain_urdf(3, "gpiucg"))}


@pytest.fixture(scope="module", params=sorted(robots()))
def robot(request):
    return robots()[request.param]


def test_large_batches_equal_small_ones_bit_for_bit(robot):
    Q = robot.random_q(BIG, rng=5) * 0.9
    big = robot.fk(Q)
    assert big.shape == (BIG, 4, 4) and big.flags.c_contiguous
    # the first 4096 rows alone (plain stores), and a middle stretch that starts on a block of 4
    np.testing.assert_array_equal(big[:4096], robot.fk(Q[:4096]))
    np.testing.assert_array_equal(big[40_000:41_000], robot.fk(Q[40_000:41_000]))
    # every row a rigid transform, and rows agree with single calls to round-off
    assert np.all(big[:, 3] == [0.0, 0.0, 0.0, 1.0])
    R = big[:, :3, :3]
    assert np.abs(R @ R.transpose(0, 2, 1) - np.eye(3)).max() < 1e-14
    for k in (0, 1, 4095, 4096, 8191, 8192, 33_333, BIG - 5, BIG - 1):
        assert np.abs(big[k] - robot.fk(Q[k])).max() < 1e-12, k


@pytest.mark.parametrize("shift", range(8))
def test_out_at_every_alignment_gets_the_same_poses(shift):
    # out= placed `shift` float64 values after a 64-byte line (numpy itself aligns to 16 bytes):
    # the streaming stores cut whole lines, nothing before or after the output is written
    robot = rd.models.get("panda")
    Q = robot.random_q(BIG, rng=6)
    want = robot.fk(Q)
    raw = np.full(BIG * 16 + 32, 7.0)
    start = (-(raw.ctypes.data // 8) % 8 + shift) % 8 + 8
    out = raw[start:start + BIG * 16].reshape(BIG, 4, 4)
    assert (out.ctypes.data % 64) // 8 == shift
    got = robot.fk(Q, out=out)
    assert got is out
    np.testing.assert_array_equal(out, want)
    assert np.all(raw[:start] == 7.0) and np.all(raw[start + BIG * 16:] == 7.0)


def test_large_angles_and_bad_values_in_a_large_batch():
    robot = rd.models.get("ur5")
    Q = robot.random_q(BIG, rng=7)
    # beyond the lane sin/cos's range: those rows go the general way, the answer is still right
    Q[12_345, 2] = 3e5
    Q[BIG - 2, 0] = -2e6
    T = robot.fk(Q)
    for k in (12_345, BIG - 2):
        assert np.abs(T[k] - robot.fk(Q[k])).max() < 1e-9
    # the other rows as without them (the rows near a bad one may go the general way too:
    # the same poses to round-off)
    ok = np.ones(BIG, bool)
    ok[[12_345, BIG - 2]] = False
    assert np.abs(T[ok] - robot.fk(Q[ok])).max() < 1e-12
    # a non-finite value is refused by name and row, into a fresh answer or an out= (left NaN)
    Q[50_001, 4] = np.nan
    with pytest.raises(rd.NonFiniteError, match=r"q5 is NaN in row 50001"):
        robot.fk(Q)
    out = np.zeros((BIG, 4, 4))
    with pytest.raises(rd.NonFiniteError):
        robot.fk(Q, out=out)
    assert np.isnan(out).all()
