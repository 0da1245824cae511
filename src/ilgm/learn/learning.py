"""Step 11 of the LG module: the weights learn from a reward (eq. 16, D3, D4), as a base of
``Learner``.

Two aggregates (switch rewardAggregate): eq. 16's sum, W += eta rs (target code)(source
code)^T, in the compiled kernels; or the mean, each weight the credit-weighted mean of
eta rs over the trials it took part in (``ilgm.learn.weights.mean_update``), which tends to
the unit's expected reward instead of growing with how often it was tried (issue 31).
"""

from __future__ import annotations

import numpy as np

from ilgm.config.profiles import switch_choices

from .weights import WeightState, mean_update

__all__ = ["HP_UPDATES", "Learning"]

HP_UPDATES = switch_choices("hpUpdate")


class Learning(WeightState):
    """Step 11 over the state a ``Learner`` sets up: the weights W_xy (and, with
    rewardAggregate mean, their counts N_xy and initial values ``_W0``), the rates eta_xy,
    the last plan's codes (``_a``, ``_v_code``, ``_h_code``, ``_r_code``) and ``_pending``."""

    _hp_update = "attempt"

    @property
    def hand_position_update(self) -> str:
        """When W_AH learns (switch hpUpdate): "attempt", in every ``learn`` (eq. 16), or
        "reach", only in ``learn_reach_hand_position``, which the session calls once per
        reach with the largest reward of its wrist attempts (the 2002 author's proposal,
        uscbp/mns temp/readme, Kol3.16)."""
        return self._hp_update

    @hand_position_update.setter
    def hand_position_update(self, value: str) -> None:
        if value not in HP_UPDATES:
            raise ValueError(f"hand_position_update must be one of {HP_UPDATES}, got {value!r}")
        self._hp_update = value

    # -- Step 11: learning -----------------------------------------------------------------
    def _check_pending(self) -> None:
        if not self._pending:
            if self._reach is None:
                raise RuntimeError("learn(rs) needs a plan: call plan (or plan_reach) first")
            if self._R is not None and self._r_code is None:
                raise RuntimeError("learn(rs) needs a wrist rotation: call plan_rotation first")
            raise RuntimeError("this plan was already learned from: plan again before learn")

    def learn(self, rs: float, repeats: int = 1) -> None:
        """Eq. 16 (+ W_AR, D3) with the population codes of the last plan and reward ``rs``.

        W_AV += eta_AV rs V A^T, W_AH += eta_AH rs H A^T, W_VR += eta_VR rs R V^T,
        W_HR += eta_HR rs R H^T, W_AR += eta_AR rs R A^T: (target code)(source code)^T.
        ``repeats``: the update applied that many times in a row (the original simulator
        reinforced an attempt that touched the object about 30 times: switch contactRepeats).
        Each plan (each wrist attempt when R exists) may be learned from once.
        """
        self._check_pending()
        if int(repeats) != repeats or repeats < 1:
            raise ValueError(f"repeats must be a positive integer, got {repeats}")
        rs = float(rs)
        a, v, h = self._a, self._v_code, self._h_code
        if self.reward_aggregate == "mean":
            for _ in range(int(repeats)):
                self._learn_mean(rs)
            self._pending = False
            return
        # hpUpdate = reach: W_AH waits for the reach's end (a zero rate adds exactly 0)
        rate_h = self.eta_AH * rs if self._hp_update == "attempt" else 0.0
        for _ in range(int(repeats)):
            self._k.learn_reach(self.W_AV, self.W_AH, a, v, h, self.eta_AV * rs, rate_h)
            if self._R is not None:
                self._k.learn_rotation(
                    self.W_VR,
                    self.W_HR,
                    self.W_AR,
                    a,
                    v,
                    h,
                    self._r_code,
                    self.eta_VR * rs,
                    self.eta_HR * rs,
                    self.eta_AR * rs,
                )
        self._pending = False

    def _learn_mean(self, rs: float) -> None:
        """rewardAggregate = mean: each matrix of eq. 16 moves toward eta rs by its credit
        (``ilgm.learn.weights.mean_update``); W_AH not with hpUpdate = reach (it learns at the
        reach's end: a zero-reward update would count as a trial here, unlike the sum's)."""
        a, v, h, r = self._a, self._v_code, self._h_code, self._r_code
        updates = [("W_AV", self.eta_AV, v, a)]
        if self._hp_update == "attempt":
            updates.append(("W_AH", self.eta_AH, h, a))
        if self._R is not None:
            updates += [("W_VR", self.eta_VR, r, v), ("W_HR", self.eta_HR, r, h)]
            updates.append(("W_AR", self.eta_AR, r, a))
        for name, eta, y, x in updates:
            self._update(name, eta * rs, y, x)

    def _update(self, name: str, k: float, y: np.ndarray, x: np.ndarray) -> None:
        """W_xy += k y x^T (eq. 16's sum), or the mean's step toward k (rewardAggregate)."""
        W = getattr(self, name)
        if self.reward_aggregate == "mean":
            mean_update(W, self._W0[name], getattr(self, "N" + name[1:]), k, y, x)
        else:
            W += np.multiply.outer(k * y, x)

    def learn_hand_position(self, rs: float) -> None:
        """W_AH += eta_AH rs H A^T alone, for the last plan (no other matrix changes): the
        original simulator's punishment of a via point it could not reach
        (Object3d.chmod REACH1FAIL -> Motor.reinforceOff; switch viaMiss = abort). The plan
        counts as learned from."""
        self._check_pending()
        self._update("W_AH", self.eta_AH * float(rs), self._h_code, self._a)
        self._pending = False

    def learn_reach_hand_position(self, rs: float) -> None:
        """W_AH += eta_AH rs H A^T for the current reach's Hand Position choice, whatever its
        attempts' state (hpUpdate = reach: ``rs`` the largest reward of the reach's
        attempts, given once the reach is over)."""
        if self._reach is None:
            raise RuntimeError("learn_reach_hand_position needs a reach: call plan_reach first")
        self._update("W_AH", self.eta_AH * float(rs), self._h_code, self._a)
