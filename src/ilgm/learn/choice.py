"""The test-time choice of a layer's unit (switch testChoice): ``sample`` draws from the
layer's distribution (D7, in the compiled kernels), ``fires`` is the original simulator's
"fires first" (Motor.pick_my_PDF), here, and ``argmax`` the most probable unit (issue 31)."""

from __future__ import annotations

import numpy as np

from ilgm.config.profiles import switch_choices

__all__ = ["FIRE_ROUNDS", "FIRE_THRESHOLD", "TEST_CHOICES", "TIE", "fire_first", "most_probable"]

# Test-time choice (switch testChoice): "sample" the layer's distribution (D7), or "fires" as
# the original simulator's Motor.pick_my_PDF: each unit fires with probability
# p / p_max - FIRE_THRESHOLD (its PDFthreshold, 0.2 in KolParameters.res), the winner drawn
# uniformly among those that fired; up to FIRE_ROUNDS rounds, then a uniform pick.
TEST_CHOICES = switch_choices("testChoice")
FIRE_THRESHOLD: float = 0.2
FIRE_ROUNDS: int = 5


def fire_first(p: np.ndarray, threshold: float, rng: np.random.Generator) -> int:
    """'Fires first' (switch testChoice = fires): each unit fires with probability
    p / max(p) - ``threshold``; the winner is drawn uniformly among those that fired. A
    round without any firing is repeated, up to FIRE_ROUNDS rounds; then a uniform pick
    (as Motor.pick_my_PDF, which draws each fired unit a random rate and keeps the
    highest: a uniform draw among them)."""
    p_max = float(p.max())
    if not p_max > 1e-40:
        return int(rng.integers(p.size))
    above = p / p_max - threshold
    for _ in range(FIRE_ROUNDS):
        fired = np.flatnonzero(rng.random(p.size) < above)
        if fired.size:
            return int(fired[rng.integers(fired.size)])
    return int(rng.integers(p.size))


# Units within this relative distance of the largest probability tie (argmax): equal weights
# give equal probabilities up to the last bits of a sum taken in another order.
TIE: float = 1e-12


def most_probable(p: np.ndarray, rng: np.random.Generator) -> int:
    """The most probable unit (switch testChoice = argmax): the limit of 'fires first' as its
    threshold goes to 1 and of a softmax as its temperature goes to 0, the greedy choice by
    which a learned distribution's best plan is judged. Ties (an untrained layer is all ties)
    are broken by one uniform draw, taken whether or not there is a tie, so the generator
    moves the same way every time."""
    u = rng.random()
    ties = np.flatnonzero(p >= float(p.max()) * (1.0 - TIE))
    return int(ties[min(int(u * ties.size), ties.size - 1)])
