"""The batched calls give the single calls' numbers, in the documented shapes, and release the GIL."""

import threading
import time

import numpy as np
import pytest

import chainacc
from common import ALLOWED


def random_q(chain, m, seed=1):
    rng = np.random.default_rng(seed)
    lim = np.clip(chain.limits, -np.pi, np.pi)
    return rng.uniform(lim[:, 0], lim[:, 1], size=(m, chain.dof))


@pytest.mark.parametrize("robot", ["rrr", "ur5"])
def test_batch_equals_single_calls(robot, request):
    chain = request.getfixturevalue(robot)
    Q = random_q(chain, 40)
    # Poses, tool and tool-point Jacobians come from the library's batch path (the fused kernels),
    # the single calls from the general kernel: equal to rounding. Space and body Jacobians are the
    # general kernel's in both.
    T = chain.fk_batch(Q)
    assert T.shape == (40, 4, 4) and T.dtype == np.float64
    for i, q in enumerate(Q):
        np.testing.assert_allclose(T[i], chain.fk(q), rtol=1e-14, atol=1e-14)
    for kind, rows in [("space", 6), ("body", 6), ("point", 3), ("tool", 6)]:
        J = chain.jacobian_batch(Q, kind)
        assert J.shape == (40, rows, chain.dof)
        for i, q in enumerate(Q):
            if kind in ("space", "body"):
                np.testing.assert_array_equal(J[i], chain.jacobian(q, kind))
            else:
                np.testing.assert_allclose(J[i], chain.jacobian(q, kind), rtol=1e-14, atol=1e-14)
    np.testing.assert_array_equal(chain.jacobian_batch(Q), chain.jacobian_batch(Q, "space"))
    allowed = {"x": 1e-3, "y": 1e-3, "z": 2e-3, "rz": 1e-3}
    for method in ["equal-errors", "equal-effects"]:
        D = chain.tolerances_batch(Q, allowed, method)
        assert D.shape == (40, chain.dof)
        for i, q in enumerate(Q):
            single = [np.nan if v is None else v for v in chain.tolerances(q, allowed, method).combined]
            # A ratio of sums of Jacobian entries (equal effects: of one small entry), so a
            # rounding-level difference of an entry shows relative to that entry.
            np.testing.assert_allclose(D[i], single, rtol=1e-12, atol=0)


def test_unconstrained_is_nan(rrr, q0):
    D = rrr.tolerances_batch(np.array([q0, q0]), {"z": ALLOWED["z"]}, method="equal-effects")
    assert np.isnan(D[:, 0]).all() and (D[:, 1:] > 0).all()


def test_scales_and_lists(rrr, q0):
    Q = [list(q0), list(q0)]
    D = rrr.tolerances_batch(Q, ALLOWED, scales=[1.0, 2.0, 1.0])
    single = rrr.tolerances(q0, ALLOWED, scales=[1.0, 2.0, 1.0]).combined
    np.testing.assert_allclose(D[1], single, rtol=1e-14, atol=0)
    assert abs(D[0, 1] / D[0, 0] - 2.0) < 1e-12


def test_empty_batch(rrr):
    assert rrr.fk_batch(np.zeros((0, 3))).shape == (0, 4, 4)
    assert rrr.jacobian_batch(np.zeros((0, 3)), "point").shape == (0, 3, 3)
    assert rrr.tolerances_batch(np.zeros((0, 3)), ALLOWED).shape == (0, 3)


def test_non_contiguous_and_integer_input(rrr):
    Q = random_q(rrr, 10)
    wide = np.zeros((10, 6))
    wide[:, ::2] = Q
    np.testing.assert_array_equal(rrr.fk_batch(wide[:, ::2]), rrr.fk_batch(Q))
    np.testing.assert_array_equal(rrr.fk_batch(np.zeros((2, 3), dtype=int)), rrr.fk_batch(np.zeros((2, 3))))


def test_batch_errors_name_the_row(rrr):
    Q = np.zeros((4, 3))
    Q[2, 1] = np.nan
    with pytest.raises(chainacc.ChainaccError, match=r"^Q\[2\]: joint 'joint2': value NaN is not finite$"):
        rrr.fk_batch(Q)
    with pytest.raises(chainacc.ChainaccError, match=r"^Q: expected an array of shape \(m, 3\), one row of joint values per configuration, got shape \(3,\)$"):
        rrr.jacobian_batch(np.zeros(3))
    with pytest.raises(chainacc.ChainaccError, match=r"shape \(4, 2\)"):
        rrr.tolerances_batch(np.zeros((4, 2)), ALLOWED)


def test_batch_releases_the_gil(ur5):
    """While a batch runs in another thread, this thread keeps running Python code."""
    allowed = {"x": 1e-3, "y": 1e-3, "z": 1e-3}
    start = time.perf_counter()
    ur5.tolerances_batch(random_q(ur5, 20000), allowed)
    per_row = (time.perf_counter() - start) / 20000
    Q = random_q(ur5, int(min(2e6, 0.5 / per_row)))  # about half a second
    span = {}

    def work():
        span["start"] = time.perf_counter()
        ur5.tolerances_batch(Q, allowed)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    took = span["end"] - span["start"]
    inside = [t for t in ticks if span["start"] + 0.1 * took < t < span["end"] - 0.1 * took]
    assert took > 0.1, f"the batch is too short to tell ({took:.3f} s)"
    assert len(inside) >= 10, f"{len(inside)} ticks while the batch ran for {took:.3f} s"
