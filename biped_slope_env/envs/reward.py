"""The terms of an env's reward, each declared once: its name, its weight (a World field), what it is,
gain or cost.

An env class lists the terms it adds in ``REWARD_TERMS`` and computes each in one small method,
``reward_<name>(w)``, w the weight (its World field); :func:`compile_terms` looks them up once at
``__init__`` and :func:`total` (the env's ``_get_rew``) sums them: each class's gains minus its costs, in
order, added to the reward of the class it extends (BipedSlope-v0's terms first). Every term computed is
reported in ``info`` as ``reward_<name>``; an ``optional`` term is computed only when its weight is not 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class RewardTerm:
    name: str
    """``info["reward_<name>"]``, computed by the env's method ``reward_<name>(w)``."""
    weight: str
    """The World field of its weight w."""
    meaning: str
    """What it is (its formula, as the env's docstring gives it)."""
    cost: bool = False
    """Subtracted from the reward (else added)."""
    optional: bool = False
    """Computed and reported only when its weight is not 0 (else every step)."""

    @property
    def key(self) -> str:
        return "reward_" + self.name


def reward_terms(cls: type) -> tuple[RewardTerm, ...]:
    """Every term of an env class, its bases' first."""
    return tuple(t for level in _levels(cls) for t in level)


def compile_terms(env: Any, world: Any) -> tuple[tuple[float, tuple[tuple[str, bool, Any, float], ...]], ...]:
    """Per class that adds terms (bases first): (the sum's start, ((info key, gain, method, weight), ...))
    for the terms computed with ``world``; the method unbound, ``method(env, w)`` (an env restored from a
    pickle takes over the ``__dict__`` of a new one: nothing in it may be bound to that one). The first
    sum starts at -0.0 (x + -0.0 is x, to the sign of a zero), each later one at 0.0 (a sum of its own,
    added to the reward so far)."""
    groups = []
    for level in _levels(type(env)):
        active = tuple(
            (t.key, not t.cost, getattr(type(env), t.key), float(getattr(world, t.weight)))
            for t in level
            if not (t.optional and getattr(world, t.weight) == 0)
        )
        groups.append((0.0 if groups else -0.0, active))
    return tuple(groups)


def total(env: Any, groups: Any) -> tuple[float, dict[str, float]]:
    """The reward of one step and its terms by info key, from :func:`compile_terms`'s ``groups``: each
    class's gains minus its costs, added to the reward of the class it extends."""
    terms = {}
    reward = None
    for start, group in groups:
        acc = start
        for key, gain, term, w in group:
            v = term(env, w)
            terms[key] = v
            acc = acc + v if gain else acc - v
        reward = acc if reward is None else reward + acc
    return reward, terms


def _levels(cls: type) -> list[tuple[RewardTerm, ...]]:
    return [vars(c)["REWARD_TERMS"] for c in reversed(cls.__mro__) if "REWARD_TERMS" in vars(c)]


__all__ = ["RewardTerm", "compile_terms", "reward_terms", "total"]
