"""The deterministic action of a saved MLP policy, computed the same on every x86-64 (and any IEEE-754) CPU.

PyTorch's CPU forward picks its kernels at run time: the matrix products (MKL or oneDNN) and ``tanh``
(ATen's vectorised kernels) take an AVX-512, AVX2 or baseline path by what the processor has, and each
path rounds differently in the last bits. A learned policy amplifies those bits over an episode: the
same model, env and seed walked 2-47 % farther or shorter on another CPU model. :class:`FixedOrderActor`
evaluates the same network in float64 NumPy as a fixed sequence of exactly rounded IEEE-754 operations,
which every CPU computes to the same bits whatever its vector width:

- each layer ``y = sum_k x_k W_k + b`` as elementwise products summed over ``k`` in order
  (:func:`biped_slope_env.sim.fixed_order.matmul`), then the bias;
- ``tanh`` entry by entry through the C library (:func:`math.tanh`): NumPy's own ``tanh`` is
  dispatched by CPU feature as well;
- the critic-only mask (:class:`~biped_slope_env.training.asymmetric.MaskedFlattenExtractor`) and the
  final clip to the action bounds, as SB3's ``predict`` does.

It is the network's value with less rounding than torch's float32 forward (on the shipped models the
two differ by at most 4.2e-7 in an action entry), so a run with it is not bitwise SB3's
``model.predict``; every job uses it for deterministic actions
(:class:`~biped_slope_env.training.saved_policy.SavedPolicy`).
"""

from __future__ import annotations

import math

import numpy as np

from biped_slope_env.sim import fixed_order

_tanh = np.frompyfunc(math.tanh, 1, 1)


def _tanh64(x: np.ndarray) -> np.ndarray:
    return _tanh(x).astype(np.float64)


def _relu64(x: np.ndarray) -> np.ndarray:
    return np.maximum(x, 0.0)


ACTIVATIONS = {"Tanh": _tanh64, "ReLU": _relu64}


def linear(x: np.ndarray, weight_t: np.ndarray, bias: np.ndarray) -> np.ndarray:
    """``x @ weight_t + bias`` for rows ``x`` (n, k) and ``weight_t`` (k, m), summed over k in order."""
    return fixed_order.matmul(x, weight_t) + bias


class FixedOrderActor:
    """The mean action of an SB3 ``ActorCriticPolicy`` with a flat (optionally masked) MLP actor on a Box
    action space, clipped to its bounds (module docstring). ``ValueError`` for any other policy."""

    def __init__(self, policy):
        if getattr(policy, "squash_output", False):
            raise ValueError("a squashed-output policy is not supported by the fixed-order forward")
        mask = getattr(policy.pi_features_extractor, "mask", None)
        self.mask = None if mask is None else mask.detach().cpu().numpy().astype(np.float64)
        self.layers: list[tuple[np.ndarray, np.ndarray] | object] = []
        for module in [*policy.mlp_extractor.policy_net, policy.action_net]:
            if type(module).__name__ == "Linear":  # torch.nn.Linear (torch itself is not imported here)
                w = module.weight.detach().cpu().numpy().astype(np.float64)
                b = module.bias.detach().cpu().numpy().astype(np.float64)
                self.layers.append((np.ascontiguousarray(w.T), b))
            elif type(module).__name__ in ACTIVATIONS:
                self.layers.append(ACTIVATIONS[type(module).__name__])
            else:
                raise ValueError(f"layer {type(module).__name__} is not supported by the fixed-order forward")
        space = policy.action_space
        self.low, self.high = np.asarray(space.low, np.float32), np.asarray(space.high, np.float32)

    def __call__(self, rows: np.ndarray) -> np.ndarray:
        """The actions (n, action_dim) float32 of normalised observations ``rows`` (n, obs_dim)."""
        x = np.asarray(rows, dtype=np.float64).reshape(len(rows), -1)
        if self.mask is not None:
            x = x * self.mask
        for layer in self.layers:
            x = linear(x, *layer) if isinstance(layer, tuple) else layer(x)
        return np.clip(x.astype(np.float32), self.low, self.high)
