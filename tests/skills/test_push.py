"""Push: the expert's QP, the diffusion policy, the training path and the shipped checkpoint."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import torch

from mosaic_spec.errors import CheckpointError
from mosaic_spec.learning.push.expert import ContactAngleMpc, ExpertConfig, ScriptedExpert
from mosaic_spec.learning.push.policy import (
    DiffusionPolicy,
    PolicyConfig,
    load_policy,
    save_policy,
)
from mosaic_spec.learning.push.train import build_samples
from mosaic_spec.skills.push._private import face_yaw, jaw_faces

REPO = Path(__file__).resolve().parents[2]
TINY = PolicyConfig(hidden=32, blocks=1, step_embedding=16)


def _obs(plate, target, pusher, yaw=0.0):
    return np.array([*plate, math.cos(yaw), math.sin(yaw), *target, 1.0, 0.0, *pusher])


# -- the pusher's faces ---------------------------------------------------------------------


def test_square_jaws_turn_a_quarter_at_most_and_oblong_jaws_point_their_long_axis():
    plate, pusher = np.array([0.8, 0.1]), np.array([0.6, 0.1])  # the plate lies along +x
    # Square closed jaws (the shipped ur10e gripper's, 3 x 3 cm, to rounding): every quarter
    # turn is the same face, so the yaw nearest the wrist's is kept.
    period, offset = jaw_faces(0.01500000000000002, 0.015000000000000055)
    assert (period, offset) == (math.pi / 2, 0.0)
    assert face_yaw(pusher, plate, 1.4, period_rad=period, offset_rad=offset) == \
        pytest.approx(math.pi / 2)
    # Oblong jaws (the Panda's: 2.2 cm across, 5.2 cm along the closing axis): a half turn
    # repeats, and the closing axis (tool y, the larger extent the contact distance uses)
    # points at the plate, whatever yaw the wrist is at.
    period, offset = jaw_faces(0.011, 0.026)
    assert (period, offset) == (math.pi, math.pi / 2)
    for near in (0.0, 1.4, -2.0):
        yaw = face_yaw(pusher, plate, near, period_rad=period, offset_rad=offset)
        tool_y = np.array([-math.sin(yaw), math.cos(yaw)])
        assert abs(tool_y @ np.array([1.0, 0.0])) == pytest.approx(1.0)
        assert abs(math.remainder(yaw - near, 2 * math.pi)) <= math.pi / 2 + 1e-9


# -- the expert -----------------------------------------------------------------------------


def test_contact_angle_qp_steers_back_within_its_bound():
    config = ExpertConfig()
    mpc = ContactAngleMpc(config)
    speed = 0.05
    left, right = mpc.solve(0.3, speed, 0.1), mpc.solve(-0.3, speed, 0.1)
    assert left.shape == (config.horizon,)
    assert left[0] < 0 < right[0]
    np.testing.assert_allclose(left, -right, atol=1e-5)
    assert np.all(np.abs(left) <= config.max_turn_per_m * speed + 1e-6)
    np.testing.assert_allclose(mpc.solve(0.0, speed, 0.1), 0.0, atol=1e-6)


# The shipped plate's radius plus the closed jaws' half width (the skill reads both from the
# scene and the robot, PushExecutor.contact_distance).
_CONTACT_M = 0.12 + 0.015


def test_expert_pushes_towards_the_target_in_small_steps():
    expert = ScriptedExpert(contact_distance_m=_CONTACT_M)
    plate, target = np.array([0.7, 0.0]), np.array([0.9, 0.0])
    pusher = plate - np.array([0.134, 0.0])
    obs = _obs(plate, target, pusher)
    point = expert.act(np.vstack([obs, obs]))
    assert point.shape == (1, 2)
    step = point[0] - pusher
    assert step[0] > 0 and abs(step[1]) < 1e-3
    assert np.linalg.norm(step) <= expert.config.max_step_m + 1e-9


def test_expert_reapproaches_from_behind_when_the_target_is_behind_the_push():
    expert = ScriptedExpert(contact_distance_m=_CONTACT_M)
    plate, target = np.array([0.7, 0.0]), np.array([0.5, 0.0])
    obs = _obs(plate, target, plate - np.array([0.134, 0.0]))
    point = expert.act(np.vstack([obs, obs]))[0]
    expected = plate + (expert.contact_distance_m + expert.config.approach_gap_m) * np.array(
        [1.0, 0.0])
    np.testing.assert_allclose(point, expected, atol=1e-9)


# -- the policy -----------------------------------------------------------------------------


def _fitted_policy(config: PolicyConfig = TINY) -> DiffusionPolicy:
    torch.manual_seed(0)
    policy = DiffusionPolicy(config)
    policy.normalizer.fit(torch.randn(64, 10), torch.randn(64, config.action_horizon, 2))
    return policy.eval()


def _history(n: int, rng: np.random.Generator) -> np.ndarray:
    out = []
    for _ in range(n):
        plate = rng.uniform([0.5, -0.3], [1.0, 0.3])
        target = plate + rng.uniform(-0.3, 0.3, 2)
        a = rng.uniform(-math.pi, math.pi)
        pusher = plate - 0.14 * np.array([math.cos(a), math.sin(a)])
        o = _obs(plate, target, pusher)
        out.append(np.vstack([o, o]))
    return np.array(out)


def test_ddim_sampling_shape_and_determinism():
    policy = _fitted_policy()
    obs = _history(3, np.random.default_rng(0))
    a = policy.predict_action(obs, torch.Generator().manual_seed(7))["action"]
    b = policy.predict_action(obs, torch.Generator().manual_seed(7))["action"]
    c = policy.predict_action(obs, torch.Generator().manual_seed(8))["action"]
    assert a.shape == (3, TINY.action_horizon, 2)
    assert torch.equal(a, b)
    assert not torch.allclose(a, c)
    single = policy.predict_action(obs[0], torch.Generator().manual_seed(7))["action"]
    assert single.shape == (1, TINY.action_horizon, 2)


def test_policy_is_equivariant_to_moving_and_turning_the_scene():
    policy = _fitted_policy()
    obs = _history(2, np.random.default_rng(1))
    angle, shift = 0.7, np.array([0.1, -0.2])
    R = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    moved = obs.copy()
    for i in (0, 4, 8):
        moved[..., i:i + 2] = obs[..., i:i + 2] @ R.T + shift
    for i in (2, 6):
        yaw = np.arctan2(obs[..., i + 1], obs[..., i]) + angle
        moved[..., i], moved[..., i + 1] = np.cos(yaw), np.sin(yaw)
    a = policy.predict_action(obs, torch.Generator().manual_seed(3))["action"].numpy()
    b = policy.predict_action(moved, torch.Generator().manual_seed(3))["action"].numpy()
    np.testing.assert_allclose(a @ R.T + shift, b, atol=1e-4)


def test_checkpoint_loads_with_weights_only(tmp_path):
    policy = _fitted_policy()
    path = tmp_path / "p.pt"
    save_policy(policy, path, {"data_sha256": "abc"})
    raw = torch.load(path, weights_only=True)
    assert raw["config"]["hidden"] == TINY.hidden and raw["extra"]["data_sha256"] == "abc"
    loaded = load_policy(path)
    obs = _history(1, np.random.default_rng(2))
    assert torch.equal(policy.predict_action(obs, torch.Generator().manual_seed(1))["action"],
                       loaded.predict_action(obs, torch.Generator().manual_seed(1))["action"])
    assert torch.equal(loaded.normalizer.feature_std, policy.normalizer.feature_std)


def test_load_policy_rejects_other_files(tmp_path):
    path = tmp_path / "other.pt"
    torch.save({"weights": torch.zeros(2)}, path)
    with pytest.raises(CheckpointError, match="not a push-policy checkpoint"):
        load_policy(path)


def test_samples_pair_each_tick_with_its_history_and_future():
    obs = np.arange(5 * 10, dtype=np.float32).reshape(5, 10)
    actions = np.arange(5 * 2, dtype=np.float32).reshape(5, 2)
    arrays = {"obs": obs, "actions": actions, "episode_ends": np.array([2, 5])}
    hist, chunks = build_samples(arrays, PolicyConfig(action_horizon=3))
    assert hist.shape == (5, 2, 10) and chunks.shape == (5, 3, 2)
    np.testing.assert_array_equal(hist[0, 0], obs[0])  # first tick: its own history
    np.testing.assert_array_equal(hist[3, 0], obs[2])  # second episode starts afresh
    np.testing.assert_array_equal(hist[4], obs[3:5])
    np.testing.assert_array_equal(chunks[0], actions[[0, 1, 1]])  # padded with the last
    np.testing.assert_array_equal(chunks[2], actions[2:5])


# -- the training path (tiny generated dataset) -------------------------------------------


@pytest.mark.slow
def test_tiny_generated_dataset_trains_and_resumes(tmp_path):
    from mosaic_spec.learning.push.dataset import (
        DatasetConfig,
        PairDistribution,
        arrays_hash,
        generate,
        load_dataset,
    )
    from mosaic_spec.learning.push.train import TrainConfig, TrainPushOptions, train_push

    data = DatasetConfig(task=str(REPO / "tasks/plate_transport.yaml"), episodes=2, seed=3,
                         pairs=PairDistribution(min_distance_m=0.05, max_distance_m=0.08))

    def stop_after_first(done: int, total: int, note: str) -> None:
        if done == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate(data, tmp_path / "resumed", progress=stop_after_first, flush_every=1)
    partial = json.loads((tmp_path / "resumed/push_demos.partial.json").read_text())
    assert partial["next_episode"] == 1
    resumed = generate(data, tmp_path / "resumed")
    fresh = generate(data, tmp_path / "fresh")
    (a, meta), (b, _) = load_dataset(resumed), load_dataset(fresh)
    assert meta["kept"] == 2 and arrays_hash(a) == arrays_hash(b) == meta["sha256"]

    options = TrainPushOptions(
        data=data, train=TrainConfig(steps=30, batch_size=16, warmup_steps=5, policy=TINY),
        data_dir=tmp_path / "fresh", checkpoint=tmp_path / "skills/push_policy.pt",
        eval_pairs=0)
    metadata = train_push(options)
    written = json.loads((tmp_path / "skills/push_policy.json").read_text())
    assert written["data"]["sha256"] == meta["sha256"] == metadata["data"]["sha256"]
    assert set(written["normalizer"]) == {"feature_mean", "feature_std", "action_mean",
                                          "action_std"}
    assert math.isfinite(written["figures"]["train_loss_final"])
    policy = load_policy(tmp_path / "skills/push_policy.pt")
    assert policy.config == TINY


# -- the skill ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def skill(skill_context):
    from mosaic_spec.skills.push.skill import Push, PushParams

    return Push("push", skill_context, PushParams(), ("generator", "connector"))


def test_push_refuses_a_held_plate(skill, plate_scene):
    from mosaic_spec.reasons import Reason

    start = plate_scene.start_state().replace(grasped="plate")
    result = skill.connect(start, plate_scene.start_state(), {}, np.random.default_rng(0))
    assert not result.ok and result.reason is Reason.NOT_APPLICABLE
    assert "holds 'plate'" in result.message


def test_push_refuses_a_target_off_the_table(skill, plate_scene):
    from mosaic_spec.reasons import Reason

    start = plate_scene.start_state()
    X = np.array(start.X_WO["plate"])
    X[1] = 0.7
    result = skill.connect(start, start.with_objects(plate=X), {}, np.random.default_rng(0))
    assert result.reason is Reason.NOT_APPLICABLE and "off the table" in result.message


def test_push_refuses_a_condition_no_table_pose_satisfies(skill, plate_scene, plate_task):
    from mosaic_spec.reasons import Reason
    from mosaic_spec.spec.compile_conditions import compile_condition
    from mosaic_spec.spec.conditions import ObjectInRegion

    in_bin = compile_condition(ObjectInRegion.model_validate(
        {"object_in_region": {"object": "plate", "region": "bin_interior"}}),
        plate_scene.geometry)
    result = skill.connect(plate_scene.start_state(), in_bin, {}, np.random.default_rng(0))
    assert result.reason is Reason.NOT_APPLICABLE
    assert "satisfies 'plate in bin_interior'" in result.message


@pytest.mark.slow
def test_shipped_checkpoint_pushes_the_plate_at_least_halfway(skill, plate_scene):
    start = plate_scene.start_state()
    X = np.array(start.X_WO["plate"])
    X[:2] += [0.05, 0.2]
    target = start.with_objects(plate=X)
    before = float(np.linalg.norm(X[:2] - start.X_WO["plate"][:2]))
    result = skill.connect(start, target, {}, np.random.default_rng(0))
    assert result.end is not None, result.message
    after = float(np.linalg.norm(result.end.X_WO["plate"][:2] - X[:2]))
    assert after <= 0.5 * before, result.message
    assert result.reason is None or result.reason.value == "target_missed", result.message


@pytest.mark.slow
def test_push_generator_returns_the_island_where_the_plate_ended(skill_context, plate_scene):
    from mosaic_spec.skills.push.skill import Push, PushParams

    push = Push("push", skill_context, PushParams(policy="scripted"), ("generator",))
    result = push.generate(None, {"u": 0.5, "v": 0.85, "yaw": 0.0}, np.random.default_rng(1))
    assert result.ok, result.message
    assert result.trajectory is not None and result.end is not None
    goal = np.array([result.theta["target_x"], result.theta["target_y"]])
    assert np.linalg.norm(result.end.X_WO["plate"][:2] - goal) < 0.03


@pytest.mark.slow
def test_push_misses_the_target_when_the_step_budget_runs_out(skill_context, plate_scene):
    from mosaic_spec.reasons import Reason
    from mosaic_spec.skills.push.skill import Push, PushParams

    push = Push("push", skill_context, PushParams(policy="scripted", max_ticks=3),
                ("connector",))
    start = plate_scene.start_state()
    X = np.array(start.X_WO["plate"])
    X[1] -= 0.25
    result = push.connect(start, start.with_objects(plate=X), {}, np.random.default_rng(2))
    assert result.reason is Reason.TARGET_MISSED, result.message
    assert "3 ticks of 3" in result.message


def test_cli_defaults_match_the_library():
    import inspect

    from mosaic_spec.cli.learn import eval_command, train_command
    from mosaic_spec.learning import EvalRequest, TrainRequest, learning_of, trainable_skills
    from mosaic_spec.learning.push import PushLearning
    from mosaic_spec.learning.push.dataset import DatasetConfig
    from mosaic_spec.learning.push.evaluate import EvalConfig
    from mosaic_spec.learning.push.train import TrainConfig, TrainPushOptions

    # The commands' defaults are the requests'; the push pipeline's are the library's.
    train = inspect.signature(train_command).parameters
    assert train["episodes"].default == TrainRequest().episodes == DatasetConfig().episodes
    assert train["steps"].default == TrainRequest().steps == TrainConfig().steps
    assert train["eval_pairs"].default == TrainRequest().eval_pairs \
        == TrainPushOptions().eval_pairs
    assert PushLearning.data_dir == TrainPushOptions().data_dir
    assert PushLearning.checkpoint == TrainPushOptions().checkpoint
    evaluate = inspect.signature(eval_command).parameters
    assert evaluate["pairs"].default == EvalRequest().pairs == EvalConfig().pairs
    assert evaluate["approach"].default == EvalRequest().approach == EvalConfig().approach
    # Found through the registry: push declares its pipeline, the others none.
    assert trainable_skills() == ["push"]
    assert isinstance(learning_of("push"), PushLearning)


def test_a_skill_without_a_pipeline_is_a_usage_error_naming_the_trainable_ones():
    from typer.testing import CliRunner

    from mosaic_spec.cli import app

    result = CliRunner().invoke(app, ["train", "transport"])
    assert result.exit_code == 2
    assert "no learning pipeline" in result.output and "push" in result.output


def test_importing_the_policy_loads_no_drake():
    import subprocess
    import sys

    code = "import sys, mosaic_spec.learning.push.policy; print('pydrake' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=REPO, env={**__import__("os").environ, "PYTHONPATH": str(REPO)})
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"


# -- the command line -----------------------------------------------------------------------


def test_eval_push_without_a_checkpoint_is_a_usage_error(tmp_path):
    from typer.testing import CliRunner

    from mosaic_spec.cli import app

    result = CliRunner().invoke(app, ["eval", "push", "--checkpoint", str(tmp_path / "no.pt")])
    assert result.exit_code == 2
    assert "mosaic train push" in result.output


@pytest.mark.slow
def test_eval_push_reports_json_for_the_scripted_expert():
    from typer.testing import CliRunner

    from mosaic_spec.cli import app

    result = CliRunner().invoke(app, ["eval", "push", "--pairs", "1", "--policy", "scripted",
                                      "--format", "json", "--task",
                                      str(REPO / "tasks/plate_transport.yaml")])
    assert result.exit_code == 0, result.output
    metrics = json.loads(result.stdout)
    assert metrics["policy"] == "scripted" and metrics["pairs"] == 1
    assert metrics["success_rate"] == 1.0
    assert "axisymmetric" in metrics["criterion"]
    assert metrics["inference_ms_per_chunk"]["calls"] > 0
