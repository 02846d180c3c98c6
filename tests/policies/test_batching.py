"""A saved policy's action of a row does not depend on how the rows are batched (bit for bit)."""

import numpy as np
import pytest

from biped_slope_env.training.saved_policy import PREDICT_BLOCK, SavedPolicy


@pytest.mark.parametrize("model", ["models/residual", "models/fast"])
def test_actions_do_not_depend_on_the_batch(model):
    policy = SavedPolicy(model)
    dim = policy.model.observation_space.shape[0]
    obs = np.random.default_rng(0).uniform(-1, 1, (2 * PREDICT_BLOCK + 3, dim)) * 5.0
    batch = policy.predict(obs)[0]
    alone = np.stack([policy.predict(o)[0] for o in obs])
    split = np.concatenate([policy.predict(obs[:5])[0], policy.predict(obs[5:])[0]])
    shuffled = policy.predict(obs[::-1])[0][::-1]
    for other in (alone, split, shuffled):
        np.testing.assert_array_equal(batch, other)
    assert batch.shape == (len(obs), policy.model.action_space.shape[0])
    assert policy.predict(obs[0])[0].shape == policy.model.action_space.shape
