"""One sharing rule (issue 20): Python's tolerances and tolerances_batch give the command line's
allowed joint errors (`chainacc tolerance --joints ... --json`) and its near-singular verdict, for
equal errors and equal effects, at the paper's P0 and near the stretched arm of the R-R-R
(condition number about 5e4). The library, `analyze` and `map` are compared with the same command
in tests/it/one_sharing_rule.rs."""

import json
import math
import os
import subprocess

import numpy as np
import pytest

import chainacc
from common import ALLOWED, RRR, cli_binary

ALLOWED_ARG = f"{ALLOWED['x']},{ALLOWED['y']},{ALLOWED['z']}"

# The stretched arm is q3 = -atan2(p3, p2) with P = (0.15, 0.6, 0.4) m in frame 3; 1e-4 rad away
# from it the condition number of the tool-point Jacobian is about 5e4.
NEAR_SINGULAR = [0.3, 0.5, -math.atan2(0.4, 0.6) + 1e-4]


def cli(binary, q, method):
    argv = [binary, "tolerance", str(RRR), "--joints", ",".join(repr(float(v)) for v in q)]
    argv += ["--allowed", ALLOWED_ARG, "--method", method, "--json"]
    run = subprocess.run(argv, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)["solutions"][0]


def same(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        if y is None:
            assert x is None or math.isnan(x), (a, b)
        else:
            assert x == pytest.approx(y, rel=1e-12, abs=0), (a, b)


@pytest.mark.parametrize("method", ["equal-errors", "equal-effects"])
def test_python_and_the_cli_share_one_rule(rrr, q0, method):
    binary = cli_binary()
    if binary is None:
        if os.environ.get("CI"):
            pytest.fail("CI=true but no chainacc binary to compare with")
        pytest.skip("no chainacc binary (set CHAINACC_BIN)")
    configurations = [("P0", list(q0), False), ("near singular", NEAR_SINGULAR, True)]
    for name, q, near in configurations:
        c = cli(binary, q, method)
        assert c["conditioning"]["near_singular"] is near, name
        t = rrr.tolerances(q, ALLOWED, method=method)
        assert t.conditioning["near_singular"] is near, name
        assert t.conditioning["rank"] == c["conditioning"]["rank"] == 3, name
        same(t.combined, c["all_axes"])
        batch = rrr.tolerances_batch(np.array([q]), ALLOWED, method=method)
        same(list(batch[0]), c["all_axes"])
