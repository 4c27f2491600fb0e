"""Errors raise ChainaccError (a ValueError) with the command line's one-line messages; nothing
panics across the boundary, whatever the arguments."""

import subprocess

import numpy as np
import pytest

import chainacc
from common import ALLOWED, ROOT, RRR, cli_binary

PUMA = ROOT / "robots" / "puma560.urdf"
UR_XACRO = ROOT / "tests" / "data" / "xacro" / "ur_description" / "urdf" / "ur.urdf.xacro"
NO_INERTIALS = ROOT / "tests" / "data" / "mimic" / "two_joints.urdf"

MIXED = """<robot name="rt">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="turn" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
</robot>
"""


@pytest.fixture
def mixed(tmp_path):
    path = tmp_path / "rt.urdf"
    path.write_text(MIXED)
    return path


@pytest.fixture
def bad_config(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("robt: {}\n")
    return path


def raised(call):
    with pytest.raises(chainacc.ChainaccError) as info:
        call()
    assert "\n" not in str(info.value)
    return info.value


def cases(mixed, bad_config):
    """(Python call, the same request on the command line, the message both give)."""
    return [
        (
            lambda: chainacc.Chain.from_urdf("/nonexistent/robot.urdf"),
            ["info", "/nonexistent/robot.urdf"],
            "/nonexistent/robot.urdf: No such file or directory (os error 2)",
        ),
        (
            lambda: chainacc.Chain.from_urdf(RRR, tip="nope"),
            ["info", str(RRR), "--tip", "nope"],
            f"{RRR}: no link named 'nope'; the links are: base_link, link1, link2, link3, tool_point",
        ),
        (
            lambda: chainacc.Chain.from_urdf(RRR).ik([5, 5, 5]),
            ["ik", str(RRR), "--target", "5,5,5"],
            "inverse kinematics did not converge: residual 6.397e0 after 100 iterations from 192 "
            "start(s) (target (5, 5, 5) m); is the target reachable?",
        ),
        (
            lambda: chainacc.Chain.from_urdf(RRR).tolerances([0, 0, 0], {"x": 7.5e-3, "y": -1e-3, "z": 12.5e-3}),
            ["tolerance", str(RRR), "--joints", "0,0,0", "--allowed", "7.5mm,-1mm,12.5mm"],
            "allowed error along y must be a positive number of metres, got -0.001",
        ),
        (
            lambda: chainacc.analyze(bad_config),
            ["analyze", str(bad_config), "--out", str(bad_config.parent / "out")],
            f"{bad_config}:1:1: unknown field `robt`, expected one of `robot`, `display`, `allowed`, "
            "`methods`, `joint_scale`, `certify`, `allocation`, `monte_carlo`, `geometric_errors`, `points`, "
            "`trajectories`, `dynamics`; did you mean `robot`?",
        ),
        (
            lambda: chainacc.Chain.from_urdf(mixed).tolerances([0, 0], {"x": 1e-3, "y": 1e-3, "z": 1e-3}),
            ["tolerance", str(mixed), "--joints", "0,0", "--allowed", "1mm,1mm,1mm"],
            "chain R-T mixes revolute and prismatic joints: equal errors would add rad and m; give one "
            "scale factor per joint (2 of them: `--scale c1,c2,...` on the command line, "
            "`joint_scale: [c1, c2, ...]` in a config) or use equal effects (`--method equal-effects` "
            "on the command line, `methods: [equal-effects]` in a config)",
        ),
        (
            lambda: chainacc.Chain.from_urdf(mixed).tolerances([0, 0], {"x": 1e-3, "y": 1e-3, "z": 1e-3}, scales=[1]),
            ["tolerance", str(mixed), "--joints", "0,0", "--allowed", "1mm,1mm,1mm", "--scale", "1"],
            "joint_scale has 1 values for 2 joints",
        ),
    ] + model_cases(bad_config.parent)


def model_cases(tmp):
    """The cases of errors, dynamics and xacro args."""
    bad_unit = tmp / "bad_unit.yaml"
    bad_unit.write_text("joint2.origin.z: 1 deg\n")
    bad_link = tmp / "bad_link.yaml"
    bad_link.write_text("link9.mass: 1%\n")
    q6 = [0.0] * 6
    return [
        (
            lambda: chainacc.Chain.from_urdf(RRR).errors([0, 0, 0], bad_unit),
            ["errors", str(RRR), "--joints", "0,0,0", "--params", str(bad_unit)],
            f"{bad_unit}:1: joint2.origin.z: '1 deg' is not a length",
        ),
        (
            lambda: chainacc.Chain.from_urdf(RRR).errors([0, 0, 0], "/nonexistent/params.yaml"),
            ["errors", str(RRR), "--joints", "0,0,0", "--params", "/nonexistent/params.yaml"],
            "/nonexistent/params.yaml: No such file or directory (os error 2)",
        ),
        (
            lambda: chainacc.Chain.from_urdf(PUMA).dynamics(q6, params=bad_link),
            ["dynamics", str(PUMA), "--joints", "0,0,0,0,0,0", "--params", str(bad_link)],
            f"{bad_link}:1: parameter 'link9.mass': no link 'link9' moves with the chain base_link -> "
            "flange (links fixed to the base do not move); did you mean 'link1.mass'?",
        ),
        (
            lambda: chainacc.Chain.from_urdf(NO_INERTIALS).dynamics([0]),
            ["dynamics", str(NO_INERTIALS), "--joints", "0"],
            f"{NO_INERTIALS}: robot 'bad': the body moved by joint 'joint1' (links 'link1') has no mass "
            "and no inertia: none of its links has an <inertial>, which dynamics needs",
        ),
        (
            lambda: chainacc.Chain.from_urdf(RRR, xacro_args={"ur_type": "ur5e"}),
            ["info", str(RRR), "ur_type:=ur5e"],
            f"{RRR}: xacro arg ur_type:=... given, but this is plain URDF, not xacro",
        ),
        (
            lambda: chainacc.Chain.from_urdf(UR_XACRO, xacro_args={"ur_type": "ur5e"}),
            ["info", str(UR_XACRO), "ur_type:=ur5e"],
            f"{UR_XACRO}:2: undefined arg 'name' in '$(arg name)'; give name:=VALUE (note: arg "
            "'ur_type' is given but the document neither declares nor reads it)",
        ),
    ]


def test_library_errors_carry_the_cli_message(mixed, bad_config):
    binary = cli_binary()
    for call, argv, message in cases(mixed, bad_config):
        assert str(raised(call)) == message
        if binary:
            run = subprocess.run([binary, *argv], capture_output=True, text=True)
            assert run.returncode != 0
            assert run.stderr.strip() == f"chainacc: error: {message}", argv


def test_the_cli_was_compared_in_ci():
    """CI builds the binary first (cargo test --release) and names it in CHAINACC_BIN."""
    import os

    if os.environ.get("CI") and not cli_binary():
        pytest.fail("CI=true but no chainacc binary to compare the messages with")


def test_exception_classes(tmp_path):
    e = raised(lambda: chainacc.Chain.from_urdf(tmp_path / "missing.urdf"))
    assert isinstance(e, chainacc.ChainaccFileError) and isinstance(e, OSError) and isinstance(e, ValueError)
    assert e.errno == 2
    assert issubclass(chainacc.ChainaccError, ValueError)
    assert issubclass(chainacc.IkNotConvergedError, chainacc.ChainaccError)
    e = raised(lambda: chainacc.Chain.from_urdf(RRR).ik([5, 5, 5]))
    assert isinstance(e, chainacc.IkNotConvergedError)
    assert abs(e.residual - 6.397) < 1e-3 and e.iterations == 100 and e.starts == 192
    # A seed that fails falls back to the multi-start search (issue 9: prefer a solution inside
    # the limits), so the error reports the search's starts.
    e = raised(lambda: chainacc.Chain.from_urdf(RRR).ik([5, 5, 5], seed=[0, 0, 0]))
    assert isinstance(e, chainacc.IkNotConvergedError) and e.starts == 192
    assert chainacc.ChainaccError.__module__ == "chainacc"
    assert chainacc.ChainaccFileError.__module__ == "chainacc"


def test_argument_errors_name_the_argument(rrr):
    messages = [
        (lambda: rrr.fk([1, 2]), "q: 2 values given for a chain of 3 joints (joint1, joint2, joint3)"),
        (lambda: rrr.fk([0, np.inf, 0]), "q: joint 'joint2': value inf is not finite"),
        (lambda: rrr.fk([[0, 0, 0]]), "q: expected a 1-d sequence of numbers, got an array of shape (1, 3)"),
        (lambda: rrr.jacobian([0, 0, 0], "bdy"), "kind: unknown kind 'bdy'; expected one of space, body, point, tool; did you mean 'body'?"),
        (lambda: rrr.tolerances([0, 0, 0], ALLOWED, "equal-error"), "method: unknown method 'equal-error'; expected one of equal-errors, equal-effects; did you mean 'equal-errors'?"),
        (lambda: rrr.tolerances([0, 0, 0], {"w": 1e-3}), "allowed: unknown row 'w'; the rows are x, y, z (m) and rx, ry, rz (rad)"),
        (lambda: rrr.tolerances([0, 0, 0], {"rxx": 1e-3}), "allowed: unknown row 'rxx'; the rows are x, y, z (m) and rx, ry, rz (rad); did you mean 'rx'?"),
        (lambda: rrr.tolerances([0, 0, 0], {}), "no allowed error given: limit at least one of x, y, z, rx, ry, rz"),
        (lambda: rrr.tolerances([0, 0, 0], {"x": "big"}), "allowed.x: expected a number (m), got big"),
        (lambda: rrr.tolerances([0, 0, 0], [1e-3]), 'allowed: expected a dict of allowed errors such as {"x": 0.0075, "rz": 0.001} (m for x, y, z; rad for rx, ry, rz)'),
        (lambda: rrr.corner_table([0, 0, 0], -1.0, "z", 1e-3), "dq: joint errors must be finite and >= 0, got -1"),
        (lambda: rrr.corner_table([0, 0, 0], 1e-3, "q", 1e-3), "row: unknown row 'q'; expected one of x, y, z, rx, ry, rz"),
        (lambda: rrr.corner_table([0, 0, 0], 1e-3, "z", 0.0), "allowed: the allowed error of z must be a positive number of metres, got 0"),
        (lambda: rrr.certify([0, 0, 0], [1, 0, 1], ALLOWED), "shape for joint 'joint2' must be positive and finite, got 0"),
        (lambda: rrr.ik([0, 0]), "target: expected a point (x, y, z) or a (4, 4) pose, got an array of shape (2,)"),
        (lambda: rrr.ik([0, np.nan, 0]), "target: value NaN is not finite"),
        (lambda: rrr.ik(np.eye(4) * 2), "target: the bottom row of a (4, 4) pose must be 0, 0, 0, 1, got [0.0, 0.0, 0.0, 2.0]"),
        (lambda: rrr.ik(np.diag([1.0, 2.0, 1.0, 1.0])), "target: the upper-left 3 x 3 block of a (4, 4) pose must be a rotation matrix (orthonormal, determinant +1)"),
        (lambda: rrr.ik([0, 1, 1.5], seed=[0, 0, 0], all=True), "ik: seed goes with all=False; every branch (all=True) comes from a deterministic multi-start"),
        (lambda: chainacc.Chain.from_urdf(RRR, tool=[1, 2, 3, 4]), "tool takes x,y,z or x,y,z,roll,pitch,yaw, got 4 values"),
        (lambda: chainacc.Chain.from_urdf(RRR, tool=[0, 0, np.nan]), "tool: value NaN is not finite"),
        (lambda: rrr.errors([0, 0, 0], {"joint2.orgin.z": 1e-3}), "params: unknown error parameter 'joint2.orgin.z'; did you mean 'joint2.origin.z'?"),
        (lambda: rrr.errors([0, 0, 0], {"joint2.origin.z": {"sigma": "-1 mm"}}), "params: joint2.origin.z: sigma must be >= 0, got -0.001"),
        (lambda: rrr.errors([0, 0, 0], {}), "params: no error parameters: write one per line, like `joint2.origin.z: 0.5 mm`"),
        (lambda: rrr.errors([0, 0, 0], [1, 2]), 'params: expected a dict of parameter errors (name -> a number in SI units, a string with a unit such as "0.5 mm", or {"sigma": ...}) or the path of a YAML parameter file'),
        (lambda: rrr.errors([0, 0, 0], {"joint2.origin.z": 1e-3}, measured=[1, 2]), "measured: give dx,dy,dz or dx,dy,dz,drx,dry,drz, got 2 values"),
        (lambda: rrr.errors([0, 0], {"joint2.origin.z": 1e-3}), "q: 2 values given for a chain of 3 joints (joint1, joint2, joint3)"),
        (lambda: chainacc.Chain.from_urdf(PUMA).dynamics([0] * 6, gravity=[0, 1]), "gravity takes gx,gy,gz (m/s^2, base frame), got 2 values"),
        (lambda: chainacc.Chain.from_urdf(PUMA).dynamics([0] * 6, qd=[0] * 5), "qd: 5 values given for a chain of 6 joints (joint1, joint2, joint3, joint4, joint5, joint6)"),
        (lambda: chainacc.Chain.from_urdf(PUMA).dynamics([0] * 6, params={"link3.mass": "1 m"}), "params: link3.mass: unit 'm' in '1 m' is not one of kg, g (or a relative error such as 1%)"),
        (lambda: chainacc.Chain.from_urdf(RRR, xacro_args=["ur_type"]), 'xacro_args: expected a dict NAME -> VALUE, e.g. {"ur_type": "ur5e"}'),
        (lambda: chainacc.Chain.from_urdf(RRR, package_paths={"": "x"}), "package_paths: a name is empty"),
    ]
    for call, message in messages:
        assert str(raised(call)) == message


JUNK = [None, "abc", [], [[]], [1.0], [np.nan] * 3, [1e308] * 3, [-1e308, 0, 1e308], {"x": 1}, object(), np.zeros((2, 2)), 3.0, [1, "a", 2], np.array(["a", "b", "c"])]


def test_junk_never_panics(rrr):
    """Every call with junk in every argument raises a ChainaccError or a TypeError, never a
    PanicException (a BaseException) nor a crash."""
    puma = chainacc.Chain.from_urdf(PUMA)
    calls = [
        lambda a: rrr.fk(a),
        lambda a: rrr.jacobian(a, "tool"),
        lambda a: rrr.jacobian([0, 0, 0], a),
        lambda a: rrr.ik(a),
        lambda a: rrr.ik([0, 1, 1.5], seed=a),
        lambda a: rrr.tolerances(a, ALLOWED),
        lambda a: rrr.tolerances([0, 0, 0], a),
        lambda a: rrr.tolerances([0, 0, 0], ALLOWED, scales=a),
        lambda a: rrr.certify([0.1, 0.2, 0.3], a, ALLOWED),
        lambda a: rrr.corner_table([0, 0, 0], a, "z", 1e-3),
        lambda a: rrr.corner_table([0, 0, 0], 1e-3, "z", a),
        lambda a: rrr.fk_batch(a),
        lambda a: rrr.jacobian_batch(a),
        lambda a: rrr.tolerances_batch(a, ALLOWED),
        lambda a: chainacc.Chain.from_urdf(RRR, tool=a),
        lambda a: chainacc.Chain.from_urdf(a),
        lambda a: chainacc.analyze(a),
        lambda a: rrr.errors(a, {"joint2.origin.z": 1e-3}),
        lambda a: rrr.errors([0, 0, 0], a),
        lambda a: rrr.errors([0, 0, 0], {"joint2.origin.z": a}),
        lambda a: rrr.errors([0, 0, 0], {"joint2.origin.z": 1e-3}, allowed=a),
        lambda a: rrr.errors([0, 0, 0], {"joint2.origin.z": 1e-3}, measured=a),
        lambda a: rrr.errors([0, 0, 0], {"joint2.origin.z": 1e-3}, probability=a),
        lambda a: puma.dynamics(a),
        lambda a: puma.dynamics([0] * 6, qd=a),
        lambda a: puma.dynamics([0] * 6, gravity=a),
        lambda a: puma.dynamics([0] * 6, params=a),
        lambda a: puma.dynamics([0] * 6, params={"link3.mass": a}),
        lambda a: chainacc.Chain.from_urdf(RRR, xacro_args=a),
        lambda a: chainacc.Chain.from_urdf(UR_XACRO, xacro_args={"ur_type": a}, package_paths=a),
    ]
    for k, call in enumerate(calls):
        for junk in JUNK:
            try:
                call(junk)
            except (chainacc.ChainaccError, TypeError):
                pass
            except BaseException as e:  # a PanicException is a BaseException
                pytest.fail(f"call {k} with {junk!r}: {type(e).__name__}: {e}")
