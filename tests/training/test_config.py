"""Training configs: the shipped files load; unknown keys and wrong types fail naming the key; overrides."""

from pathlib import Path

import pytest
import yaml

from biped_slope_env.training.config import (
    DEFAULTS,
    ConfigError,
    apply_overrides,
    dump_config,
    load_config,
    merge,
    parse_override,
    validate,
)

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def _write(tmp_path, text: str) -> Path:
    p = tmp_path / "c.yaml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    "name",
    [
        "smoke.yaml",
        "ppo_scratch.yaml",
        "ppo_residual.yaml",
        "ppo_residual_rand.yaml",
        "ppo_loco.yaml",
        "ppo_loco_wide.yaml",
        "ppo_loco_cross.yaml",
        "ppo_loco_governor25.yaml",
        "ppo_loco_governor25_2ms.yaml",
        "ppo_loco_governor25_gamma.yaml",
        "ppo_loco_governor25_kl.yaml",
        "ppo_loco_governor25_kl_polish.yaml",
        "ppo_loco_steep25.yaml",
        "ppo_loco_ramps25.yaml",
        "ppo_loco_ramps25_gentle.yaml",
        "ppo_loco_v2_scratch.yaml",
        "ppo_loco_v2_wide.yaml",
    ],
)
def test_shipped_configs_load(name):
    cfg = load_config(CONFIGS / name)
    assert set(cfg) - {"init_from"} == set(DEFAULTS)
    assert cfg["n_envs"] >= 1 and cfg["n_timesteps"] >= 1


def test_the_2ms_config_is_governor25_on_the_cheaper_physics():
    """configs/ppo_loco_governor25_2ms.yaml changes the physics alone (2 ms x 5, the same 10 ms control)."""
    base = yaml.safe_load((CONFIGS / "ppo_loco_governor25.yaml").read_text())
    fast = yaml.safe_load((CONFIGS / "ppo_loco_governor25_2ms.yaml").read_text())
    assert fast["env_kwargs"].pop("timestep") == 0.002 and fast["env_kwargs"].pop("frame_skip") == 5
    assert fast == base


def test_the_gamma_config_is_governor25_with_the_longer_horizon():
    """configs/ppo_loco_governor25_gamma.yaml changes the discount alone (0.99 -> 0.995: 1 s -> 2 s)."""
    base = yaml.safe_load((CONFIGS / "ppo_loco_governor25.yaml").read_text())
    long = yaml.safe_load((CONFIGS / "ppo_loco_governor25_gamma.yaml").read_text())
    assert base["hyperparameters"].pop("gamma") == 0.99 and long["hyperparameters"].pop("gamma") == 0.995
    assert long == base


def test_the_kl_config_is_governor25_with_a_kl_target():
    """configs/ppo_loco_governor25_kl.yaml adds PPO's target_kl (0.02) and changes nothing else."""
    base = yaml.safe_load((CONFIGS / "ppo_loco_governor25.yaml").read_text())
    kl = yaml.safe_load((CONFIGS / "ppo_loco_governor25_kl.yaml").read_text())
    assert kl["hyperparameters"].pop("target_kl") == 0.02 and "target_kl" not in base["hyperparameters"]
    assert kl == base


def test_the_polish_config_is_the_kl_config_from_models_dynamic():
    """configs/ppo_loco_governor25_kl_polish.yaml: the kl config, started from models/dynamic itself."""
    kl = yaml.safe_load((CONFIGS / "ppo_loco_governor25_kl.yaml").read_text())
    polish = yaml.safe_load((CONFIGS / "ppo_loco_governor25_kl_polish.yaml").read_text())
    assert polish.pop("init_from") == "models/dynamic" and kl.pop("init_from") == "models/dynamic_cross/seed1"
    assert polish == kl


def test_the_steep_config_is_governor25_on_steeper_slopes_from_models_dynamic():
    """configs/ppo_loco_steep25.yaml: governor25's recipe from models/dynamic, slopes to 25 deg."""
    base = yaml.safe_load((CONFIGS / "ppo_loco_governor25.yaml").read_text())
    steep = yaml.safe_load((CONFIGS / "ppo_loco_steep25.yaml").read_text())
    assert (
        steep.pop("init_from") == "models/dynamic" and base.pop("init_from") == "models/dynamic_cross/seed1"
    )
    assert (
        steep["curriculum"].pop("slope_max_deg") == 25.0 and base["curriculum"].pop("slope_max_deg") == 15.0
    )
    assert steep == base


def test_the_ramps_config_is_steep25_on_ramps_with_the_descent_governor_and_the_kl_target():
    """configs/ppo_loco_ramps25.yaml: steep25 on ramps, the command governed on descents, PPO's KL target."""
    steep = yaml.safe_load((CONFIGS / "ppo_loco_steep25.yaml").read_text())
    ramps = yaml.safe_load((CONFIGS / "ppo_loco_ramps25.yaml").read_text())
    kw = ramps["env_kwargs"]
    assert kw.pop("terrain") == "ramps" and kw.pop("ramp_length_m") == [0.3, 1.0]
    assert kw.pop("descent_governor_w") == 2.65
    assert ramps["hyperparameters"].pop("target_kl") == 0.02
    assert ramps == steep


def test_the_gentle_ramps_config_is_ramps25_with_a_curriculum_from_gentle_ramps():
    """configs/ppo_loco_ramps25_gentle.yaml: ramps25 with 8 levels from +-2.5 deg (5 from +-10)."""
    ramps = yaml.safe_load((CONFIGS / "ppo_loco_ramps25.yaml").read_text())
    gentle = yaml.safe_load((CONFIGS / "ppo_loco_ramps25_gentle.yaml").read_text())
    for cfg, levels, start in ((ramps, 5, 10.0), (gentle, 8, 2.5)):
        assert cfg["curriculum"].pop("levels") == levels and cfg["curriculum"].pop("slope_start_deg") == start
    assert gentle == ramps


def test_the_wide_config_is_the_one_stage_config_with_wider_nets():
    """configs/ppo_loco_v2_wide.yaml is ppo_loco_v2_scratch.yaml with 256 x 256 nets (actor and critic)."""
    one = yaml.safe_load((CONFIGS / "ppo_loco_v2_scratch.yaml").read_text())
    wide = yaml.safe_load((CONFIGS / "ppo_loco_v2_wide.yaml").read_text())
    assert one["policy_kwargs"].pop("net_arch") == {"pi": [64, 64], "vf": [128, 128]}
    assert wide["policy_kwargs"].pop("net_arch") == {"pi": [256, 256], "vf": [256, 256]}
    assert wide == one


def test_residual_and_scratch_share_budget_and_ppo_settings():
    res = yaml.safe_load((CONFIGS / "ppo_residual.yaml").read_text())
    scr = yaml.safe_load((CONFIGS / "ppo_scratch.yaml").read_text())
    assert res["env_id"] == "BipedSlopeResidual-v0" and scr["env_id"] == "BipedSlope-v0"
    for key in ("n_timesteps", "n_envs", "curriculum", "max_episode_steps", "seed"):
        assert res[key] == scr[key], key
    # The same PPO settings but the discount: the residual's 0.995 (a 2 s horizon) keeps it from trading
    # falls a few seconds ahead for speed; both configs say so in their header.
    res_hp, scr_hp = dict(res["hyperparameters"]), dict(scr["hyperparameters"])
    assert res_hp.pop("gamma") == 0.995 and scr_hp.pop("gamma") == 0.99
    assert res_hp == scr_hp
    assert res["zero_init_actor"] is True and res["policy_kwargs"]["log_std_init"] <= -1.0


def test_randomised_residual_differs_from_the_residual_only_by_randomisation():
    res = yaml.safe_load((CONFIGS / "ppo_residual.yaml").read_text())
    rand = yaml.safe_load((CONFIGS / "ppo_residual_rand.yaml").read_text())
    assert rand["env_kwargs"].pop("randomization") == "default"
    assert rand == res


@pytest.mark.parametrize(
    "text,key",
    [
        ("n_envz: 2\n", "n_envz"),
        ("hyperparameters:\n  lerning_rate: 0.001\n", "hyperparameters.lerning_rate"),
        ("policy_kwargs:\n  net_arch: {pi: [8], vf: [8], qf: [8]}\n", "policy_kwargs.net_arch.qf"),
        ("curriculum:\n  enable: true\n", "curriculum.enable"),
        ("env_kwargs:\n  slope_rnage_deg: [-5, 5]\n", "env_kwargs.slope_rnage_deg"),
        ("env_id: BipedSlope-v0\nenv_kwargs:\n  residual_scale: 0.3\n", "env_kwargs.residual_scale"),
        ("env_kwargs:\n  render_mode: human\n", "env_kwargs.render_mode"),
    ],
)
def test_unknown_key_is_named(tmp_path, text, key):
    with pytest.raises(ConfigError, match=f"'{key}'.*unknown"):
        load_config(_write(tmp_path, text))


@pytest.mark.parametrize(
    "text,key",
    [
        ("n_timesteps: 1e6\n", "n_timesteps"),  # YAML reads 1e6 (no dot) as a string
        ("n_envs: 2.5\n", "n_envs"),
        ("n_envs: true\n", "n_envs"),
        ("seed: -1\n", "seed"),
        ("hyperparameters:\n  n_steps: '64'\n", "hyperparameters.n_steps"),
        ("hyperparameters:\n  gamma: 1.5\n", "hyperparameters.gamma"),
        ("hyperparameters:\n  learning_rate: fast\n", "hyperparameters.learning_rate"),
        ("hyperparameters:\n  target_kl: -0.1\n", "hyperparameters.target_kl"),
        ("policy_kwargs:\n  net_arch: [64, x]\n", "policy_kwargs.net_arch"),
        ("policy_kwargs:\n  activation_fn: sigmoid\n", "policy_kwargs.activation_fn"),
        ("zero_init_actor: 1\n", "zero_init_actor"),
        ("vec_env: threads\n", "vec_env"),
        ("curriculum:\n  success_threshold: 0\n", "curriculum.success_threshold"),
        ("curriculum: [1, 2]\n", "curriculum"),
        ("hyperparameters: 3\n", "hyperparameters"),
    ],
)
def test_wrong_type_is_named(tmp_path, text, key):
    with pytest.raises(ConfigError, match=f"config key '{key}'"):
        load_config(_write(tmp_path, "env_id: BipedSlope-v0\n" + text))


def test_bad_env_kwarg_value_is_named_by_the_env(tmp_path):
    text = "env_id: BipedSlope-v0\nenv_kwargs:\n  slope_range_deg: [10, -10]\n"
    with pytest.raises(ConfigError, match="env_kwargs.*slope_range_deg"):
        load_config(_write(tmp_path, text))


def test_cross_key_checks(tmp_path):
    text = "env_id: BipedSlope-v0\nn_envs: 1\nhyperparameters:\n  n_steps: 16\n  batch_size: 64\n"
    with pytest.raises(ConfigError, match="batch_size"):
        load_config(_write(tmp_path, text))
    text = "env_id: BipedSlope-v0\ncurriculum:\n  slope_start_deg: 20\n  slope_max_deg: 10\n"
    with pytest.raises(ConfigError, match="curriculum.slope_start_deg"):
        load_config(_write(tmp_path, text))
    with pytest.raises(ConfigError, match="'init_from'.*not a saved model folder.*model.zip"):
        load_config(_write(tmp_path, f"env_id: BipedSlope-v0\ninit_from: {tmp_path}\n"))
    with pytest.raises(ConfigError, match="'init_from' and 'zero_init_actor'"):
        load_config(
            _write(tmp_path, "env_id: BipedSlope-v0\ninit_from: models/residual\nzero_init_actor: true\n")
        )


def test_not_a_mapping_and_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="mapping"):
        load_config(_write(tmp_path, "- 1\n- 2\n"))
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "nope.yaml")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_config(_write(tmp_path, "a: [1, 2\n"))


def test_overrides_parse_and_apply():
    lr = parse_override("hyperparameters.learning_rate=1e-4")
    assert lr == (["hyperparameters", "learning_rate"], 1e-4)
    assert parse_override("n_timesteps=2e5") == (["n_timesteps"], 2e5)
    assert parse_override("curriculum.enabled=true") == (["curriculum", "enabled"], True)
    ranges = parse_override("env_kwargs.slope_range_deg=[-3, 3]")
    assert ranges == (["env_kwargs", "slope_range_deg"], [-3, 3])
    assert parse_override("device=cpu") == (["device"], "cpu")
    cfg = load_config(
        CONFIGS / "smoke.yaml",
        ["n_timesteps=2e3", "hyperparameters.n_epochs=3", "env_kwargs.residual_scale=0.1", "seed=5"],
    )
    assert cfg["n_timesteps"] == 2000 and isinstance(cfg["n_timesteps"], int)
    assert cfg["hyperparameters"]["n_epochs"] == 3
    assert cfg["env_kwargs"]["residual_scale"] == 0.1 and cfg["seed"] == 5
    # The other keys of a section survive an override of one of them.
    assert cfg["hyperparameters"]["n_steps"] == 64


@pytest.mark.parametrize(
    "override,match",
    [
        ("hyperparameters.lr=0.1", "'hyperparameters.lr'"),
        ("nope.x=1", "'nope'"),
        ("seed.x=1", "'seed' is not a mapping"),
        ("seed", "dotted.key=value"),
        ("seed=[1", "cannot read"),
        ("n_envs=two", "'n_envs'"),
    ],
)
def test_bad_overrides_are_named(override, match):
    with pytest.raises(ConfigError, match=match):
        load_config(CONFIGS / "smoke.yaml", [override])


def test_resolved_config_round_trips():
    cfg = load_config(CONFIGS / "smoke.yaml")
    again = validate(merge(DEFAULTS, yaml.safe_load(dump_config(cfg))))
    assert again == cfg
    assert apply_overrides(cfg, []) == cfg


def test_learning_rate_schedule_string():
    cfg = load_config(CONFIGS / "smoke.yaml", ["hyperparameters.learning_rate=lin_3e-4"])
    assert cfg["hyperparameters"]["learning_rate"] == "lin_3e-4"
    with pytest.raises(ConfigError, match="learning_rate"):
        load_config(CONFIGS / "smoke.yaml", ["hyperparameters.learning_rate=lin_x"])


def test_typed_config_is_the_schema():
    from biped_slope_env.training.config import TrainConfig

    cfg = TrainConfig.load(CONFIGS / "ppo_gait.yaml", ["hyperparameters.n_epochs=3"])
    assert cfg.env_id == "BipedSlopeGait-v0" and cfg.hyperparameters.n_epochs == 3
    assert cfg.policy_kwargs.critic_only == ["slope", "randomization", "temperature"]
    assert cfg.to_dict() == load_config(CONFIGS / "ppo_gait.yaml", ["hyperparameters.n_epochs=3"])
    assert TrainConfig().to_dict() == DEFAULTS
    assert TrainConfig.from_dict(cfg.to_dict()) == cfg
    with pytest.raises(ConfigError, match="config key 'curriculum.levels'"):
        TrainConfig.from_dict({"env_id": "BipedSlope-v0", "curriculum": {"levels": 0}})


@pytest.mark.parametrize("path", sorted(CONFIGS.glob("ppo_*.yaml")), ids=lambda p: p.name)
def test_every_training_config_validates_and_makes_its_env(path):
    import gymnasium as gym

    import biped_slope_env  # noqa: F401  (registers the ids)

    cfg = load_config(path)
    env = gym.make(cfg["env_id"], **cfg["env_kwargs"])
    env.reset(seed=0)
    env.close()
