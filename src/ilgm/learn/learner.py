"""The learning-to-grasp (LG) module: grasp parameter generation and learning (Steps 1-11).

The learner knows nothing of geometry. It sees an affordance vector A (Step 0) and a scalar
reward rs (Step 10) and emits plan values v, h, r (Steps 1-8), then adapts its weights with
eq. 16 (Step 11). State: the weight matrices W_AV, W_AH, W_VR, W_HR, W_AR. W_xy maps layer x
to layer y and has shape (N_y, N_x), so ``W_xy @ x`` is y's net input (stored column-major
for the compiled kernels; ``get_state`` returns C-ordered copies).

The paper's loop (DESIGN D8) makes MAXROTATE grasp attempts per reach: ``plan_reach`` picks
v* and h* (Steps 1-3), ``plan_rotation`` picks r* for them (Steps 4-8), and ``learn`` after
each attempt updates every matrix with the current codes. ``plan`` does both. The weights'
initial values, the arithmetic backends and the weights as state (get_state, save) are in
``ilgm.learn.weights``, the test-time choices "fires first" and argmax in ``ilgm.learn.choice``.
The learner's levers (issue 31) are switches: layerActivation (eq. 7 or footnote 1's softmax),
rewardAggregate (eq. 16's sum or a mean), testChoice.
"""

from __future__ import annotations

import numpy as np

from ilgm.config.profiles import switch_choices

from .choice import FIRE_ROUNDS, FIRE_THRESHOLD, TEST_CHOICES, fire_first, most_probable
from .hand_position import AZIMUTH_RANGE, ELEVATION_RANGE, hand_position_mesh
from .layer import Layer
from .learning import Learning
from .mesh import Mesh
from .plan import LayerDistribution, Plan
from .reference import activate, normalise
from .virtual_finger import N_VIRTUAL_FINGER, virtual_finger_mesh
from .weights import (
    BACKENDS,
    INITIAL_NORMALISATIONS,
    INITIAL_WEIGHT,
    PRIOR_COUNT,
    REWARD_AGGREGATES,
    _backend,
    _initial_weights,
)
from .wrist_rotation import BANK_RANGE, HEADING_RANGE, PITCH_RANGE, wrist_rotation_mesh

__all__ = [
    "BACKENDS",
    "DEFAULT_ETA",
    "DEFAULT_SIGMA2",
    "FIRE_ROUNDS",
    "FIRE_THRESHOLD",
    "INITIAL_WEIGHT",
    "TEST_CHOICES",
    "Learner",
    "normalise",
]

# sigma^2 of eqs. 9 and 14; the paper gives no value. Why 0.25: docs/decisions.md, Learner.
DEFAULT_SIGMA2: float = 0.25
# Base learning rate eta, Appendix 3 eq. 25.
DEFAULT_ETA: float = 0.5


ACTIVATIONS = switch_choices("layerActivation")
# softmaxTemperature's default: 1 x the layer's rate, so a unit's odds rise e-fold per unit of
# reward its weights gain (docs/decisions.md, "The learner's levers").
DEFAULT_TEMPERATURE: float = 1.0


class Learner(Learning):
    """ILGM's learning-to-grasp module: layers V, H, R driven by the affordance vector A.

    Parameters (all keyword-only):
      n_affordance: length of A.
      hand_position_shape: (hand_locMER, hand_locPAR, hand_locRAD code lengths).
      radius_range: preferred radius range of H (length units); radius_single the radius
        used when H has one radius unit (default: the middle of the range).
      wrist_rotation_shape: (hand_rotBANK, hand_rotPITCH, hand_rotHEADING code lengths), or
        None (or all None) when R is absent (SE1a): plans then have r = None.
      bank_range, pitch_range, heading_range: R's preferred ranges (degrees).
      randomness: alpha of eqs. 8, 13, the probability of a uniform (exploring) pick.
      max_rotate: MAXROTATE (grasp attempts per reach); None for N/A, treated as 1.
      sigma2: sigma^2 of the population codes (eqs. 9, 14).
      eta: base learning rate (Appendix 3): eta_AR = eta_VR = eta_HR = eta,
        eta_AV = eta_AH = eta / MAXROTATE (DESIGN D4).
      n_virtual_finger: units of V (Appendix 3: 10).
      explore_virtual_finger: if True, randomness applies to V too. Default False, the
        paper's "the Virtual finger layer used the probability distribution representation
        to generate enclosure parameter (v)" (Appendix 3).
      initial_weight: initial weight before normalisation.
      initial_normalisation: "columns" (default: each source unit's outgoing weights of unit
        length, small against a reward) or "rows" (the original simulator's: each target
        unit's incoming weights of unit length).
      backend: "numba" (compiled kernels, default) or "numpy" (the plain reference).
      azimuth_range, elevation_range: H's preferred ranges (degrees; D12's full circle and
        half circle by default, the original simulator's -30..90 and -60..60 with switch
        hpRanges = simulator).
      hand_position_spread: False makes the chosen H unit's code the unit alone (no
        population spread), and hand_position_rate_scale multiplies eta_AH (the original
        simulator: False and 5; switch hpLearning = alone).
      test_choice: "sample" (D7: the distribution alone), "fires" (the simulator's
        'fires first', with fire_threshold its PDFthreshold 0.2) or "argmax" (switch testChoice).
      layer_activation: "eq7" or "softmax" at softmax_temperature x each layer's rate
        (switch layerActivation); reward_aggregate: "sum" (eq. 16) or "mean" (switch
        rewardAggregate).

    Random numbers: each ``plan_reach`` draws 4 uniforms from ``rng`` and each
    ``plan_rotation`` 2 (per layer a coin against alpha and a draw that picks the unit),
    whatever the outcome, so runs are bit-for-bit repeatable for a given Generator state.
    (A test-time 'fires' choice draws a uniform per unit and round, then one for the winner;
    'argmax' one uniform per layer.)
    """

    def __init__(
        self,
        *,
        n_affordance: int,
        hand_position_shape: tuple[int, int, int],
        radius_range: tuple[float, float],
        wrist_rotation_shape: tuple[int | None, int | None, int | None] | None,
        randomness: float,
        max_rotate: int | None,
        sigma2: float = DEFAULT_SIGMA2,
        eta: float = DEFAULT_ETA,
        n_virtual_finger: int = N_VIRTUAL_FINGER,
        radius_single: float | None = None,
        bank_range: tuple[float, float] = BANK_RANGE,
        pitch_range: tuple[float, float] = PITCH_RANGE,
        heading_range: tuple[float, float] = HEADING_RANGE,
        explore_virtual_finger: bool = False,
        initial_weight: float = INITIAL_WEIGHT,
        initial_normalisation: str = "columns",
        backend: str = "numba",
        azimuth_range: tuple[float, float] = AZIMUTH_RANGE,
        elevation_range: tuple[float, float] = ELEVATION_RANGE,
        hand_position_spread: bool = True,
        hand_position_rate_scale: float = 1.0,
        test_choice: str = "sample",
        fire_threshold: float = FIRE_THRESHOLD,
        layer_activation: str = "eq7",
        softmax_temperature: float = DEFAULT_TEMPERATURE,
        reward_aggregate: str = "sum",
    ) -> None:
        v_mesh = virtual_finger_mesh(n_virtual_finger)
        h_mesh = hand_position_mesh(
            *hand_position_shape,
            radius_range,
            radius_single=radius_single,
            azimuth_range=azimuth_range,
            elevation_range=elevation_range,
        )
        if wrist_rotation_shape is None:
            wrist_rotation_shape = (None, None, None)
        r_mesh = wrist_rotation_mesh(
            *wrist_rotation_shape,
            bank_range=bank_range,
            pitch_range=pitch_range,
            heading_range=heading_range,
        )
        self._setup(
            n_affordance=n_affordance,
            virtual_finger=v_mesh,
            hand_position=h_mesh,
            wrist_rotation=r_mesh,
            randomness=randomness,
            max_rotate=max_rotate,
            sigma2=sigma2,
            eta=eta,
            explore_virtual_finger=explore_virtual_finger,
            initial_weight=initial_weight,
            initial_normalisation=initial_normalisation,
            backend=backend,
            hand_position_spread=hand_position_spread,
            hand_position_rate_scale=hand_position_rate_scale,
            test_choice=test_choice,
            fire_threshold=fire_threshold,
            layer_activation=layer_activation,
            softmax_temperature=softmax_temperature,
            reward_aggregate=reward_aggregate,
        )

    @classmethod
    def from_meshes(
        cls,
        *,
        n_affordance: int,
        virtual_finger: Mesh,
        hand_position: Mesh,
        wrist_rotation: Mesh | None,
        randomness: float,
        max_rotate: int | None,
        sigma2: float = DEFAULT_SIGMA2,
        eta: float = DEFAULT_ETA,
        explore_virtual_finger: bool = False,
        initial_weight: float = INITIAL_WEIGHT,
        initial_normalisation: str = "columns",
        backend: str = "numba",
        hand_position_spread: bool = True,
        hand_position_rate_scale: float = 1.0,
        test_choice: str = "sample",
        fire_threshold: float = FIRE_THRESHOLD,
        layer_activation: str = "eq7",
        softmax_temperature: float = DEFAULT_TEMPERATURE,
        reward_aggregate: str = "sum",
    ) -> Learner:
        """A learner over caller-built meshes (other layer geometries than the paper's)."""
        self = cls.__new__(cls)
        self._setup(
            n_affordance=n_affordance,
            virtual_finger=virtual_finger,
            hand_position=hand_position,
            wrist_rotation=wrist_rotation,
            randomness=randomness,
            max_rotate=max_rotate,
            sigma2=sigma2,
            eta=eta,
            explore_virtual_finger=explore_virtual_finger,
            initial_weight=initial_weight,
            initial_normalisation=initial_normalisation,
            backend=backend,
            hand_position_spread=hand_position_spread,
            hand_position_rate_scale=hand_position_rate_scale,
            test_choice=test_choice,
            fire_threshold=fire_threshold,
            layer_activation=layer_activation,
            softmax_temperature=softmax_temperature,
            reward_aggregate=reward_aggregate,
        )
        return self

    def _setup(
        self,
        *,
        n_affordance: int,
        virtual_finger: Mesh,
        hand_position: Mesh,
        wrist_rotation: Mesh | None,
        randomness: float,
        max_rotate: int | None,
        sigma2: float,
        eta: float,
        explore_virtual_finger: bool,
        initial_weight: float,
        initial_normalisation: str,
        backend: str,
        hand_position_spread: bool = True,
        hand_position_rate_scale: float = 1.0,
        test_choice: str = "sample",
        fire_threshold: float = FIRE_THRESHOLD,
        layer_activation: str = "eq7",
        softmax_temperature: float = DEFAULT_TEMPERATURE,
        reward_aggregate: str = "sum",
    ) -> None:
        self._k = _backend(backend)
        self.backend = backend
        if int(n_affordance) != n_affordance or n_affordance < 1:
            raise ValueError(f"n_affordance must be a positive integer, got {n_affordance}")
        if max_rotate is not None and (int(max_rotate) != max_rotate or max_rotate < 1):
            raise ValueError(f"max_rotate must be a positive integer or None, got {max_rotate}")
        if not initial_weight > 0.0:
            raise ValueError("initial_weight must be positive")
        self.n_affordance = int(n_affordance)
        self.sigma2 = float(sigma2)
        self.eta = float(eta)
        self.max_rotate = None if max_rotate is None else int(max_rotate)
        self.randomness = randomness
        self.explore_virtual_finger = bool(explore_virtual_finger)
        self.initial_weight = float(initial_weight)
        if initial_normalisation not in INITIAL_NORMALISATIONS:
            raise ValueError(
                f"initial_normalisation must be one of {INITIAL_NORMALISATIONS}, "
                f"got {initial_normalisation!r}"
            )
        self.initial_normalisation = initial_normalisation
        if test_choice not in TEST_CHOICES:
            raise ValueError(f"test_choice must be one of {TEST_CHOICES}, got {test_choice!r}")
        self.test_choice = test_choice
        if not 0.0 <= float(fire_threshold) < 1.0:
            raise ValueError(f"fire_threshold must lie in [0, 1), got {fire_threshold}")
        self.fire_threshold = float(fire_threshold)
        if not float(hand_position_rate_scale) > 0.0:
            raise ValueError("hand_position_rate_scale must be positive")
        self.hand_position_spread = bool(hand_position_spread)
        self.hand_position_rate_scale = float(hand_position_rate_scale)
        for what, value, allowed in (
            ("layer_activation", layer_activation, ACTIVATIONS),
            ("reward_aggregate", reward_aggregate, REWARD_AGGREGATES),
        ):
            if value not in allowed:
                raise ValueError(f"{what} must be one of {allowed}, got {value!r}")
        if not float(softmax_temperature) > 0.0:
            raise ValueError("softmax_temperature must be positive")
        self.layer_activation = layer_activation
        self.softmax_temperature = float(softmax_temperature)
        self.reward_aggregate = reward_aggregate

        self._hp_update = "attempt"
        self._V = Layer(virtual_finger, self.sigma2)
        self._H = Layer(hand_position, self.sigma2, spread=self.hand_position_spread)
        self._R = None if wrist_rotation is None else Layer(wrist_rotation, self.sigma2)

        # D4: eta_AR = eta_VR = eta_HR = eta; eta_AV = eta_AH = eta / MAXROTATE (N/A -> 1).
        # The original simulator's H rate is 5 eta / MAXROTATE (Motor.createWeights: eta01;
        # switch hpLearning = alone): hand_position_rate_scale 5.
        divisor = 1 if self.max_rotate is None else self.max_rotate
        self.eta_AV = self.eta_AH = self.eta / divisor
        if self.hand_position_rate_scale != 1.0:
            self.eta_AH = self.hand_position_rate_scale * self.eta / divisor
        self.eta_VR = self.eta_HR = self.eta_AR = self.eta
        # layerActivation softmax: each layer's temperature in units of its own rate, so one
        # unit of reward on a unit (code 1, input 1) raises its odds exp(1 / T) fold whatever
        # eta is; 0 selects eq. 7 in the kernels (the arithmetic unchanged).
        soft = self.softmax_temperature if layer_activation == "softmax" else 0.0
        self._t_v, self._t_h, self._t_r = soft * self.eta_AV, soft * self.eta_AH, soft * self.eta

        self.reset_weights()

    # -- configuration ---------------------------------------------------------------------
    @property
    def randomness(self) -> float:
        """alpha of eqs. 8, 13 (probability of a uniform pick in H and R)."""
        return self._randomness

    @randomness.setter
    def randomness(self, value: float) -> None:
        value = float(value)
        if not 0.0 <= value <= 1.0:
            raise ValueError(f"randomness must lie in [0, 1], got {value}")
        self._randomness = value

    @property
    def virtual_finger(self) -> Mesh:
        """Mesh of the V layer (enclosure rate)."""
        return self._V.mesh

    @property
    def hand_position(self) -> Mesh:
        """Mesh of the H layer (azimuth, elevation, radius)."""
        return self._H.mesh

    @property
    def wrist_rotation(self) -> Mesh | None:
        """Mesh of the R layer (bank, pitch, heading), or None when R is absent."""
        return None if self._R is None else self._R.mesh

    @property
    def has_wrist_rotation(self) -> bool:
        """Whether the R layer exists (False in SE1a)."""
        return self._R is not None

    @property
    def last_plan(self) -> Plan | None:
        """The most recent plan (reach or full), or None."""
        return self._plan

    def reset_weights(self) -> None:
        """Initial weights: uniform, normalised per ``initial_normalisation`` (columns or rows)."""
        n_a, n_v, n_h = self.n_affordance, self._V.size, self._H.size
        w0, how = self.initial_weight, self.initial_normalisation
        self.W_AV = _initial_weights(n_v, n_a, w0, how)
        self.W_AH = _initial_weights(n_h, n_a, w0, how)
        if self._R is not None:
            n_r = self._R.size
            self.W_VR = _initial_weights(n_r, n_v, w0, how)
            self.W_HR = _initial_weights(n_r, n_h, w0, how)
            self.W_AR = _initial_weights(n_r, n_a, w0, how)
        else:
            self.W_VR = self.W_HR = self.W_AR = None
        # rewardAggregate = mean: the initial weights (the mean's prior) and the counts.
        self._W0: dict[str, np.ndarray] = {}
        for name in ("W_AV", "W_AH", "W_VR", "W_HR", "W_AR"):
            w = getattr(self, name)
            mean = self.reward_aggregate == "mean" and w is not None
            if mean:
                self._W0[name] = w.copy()
            count = np.full(w.shape, PRIOR_COUNT, order="F") if mean else None
            setattr(self, "N" + name[1:], count)
        self._forget_plan()

    def _forget_plan(self) -> None:
        self._a: np.ndarray | None = None
        self._v_code: np.ndarray | None = None
        self._h_code: np.ndarray | None = None
        self._r_code: np.ndarray | None = None
        self._reach: Plan | None = None
        self._plan: Plan | None = None
        self._pending = False

    # -- Steps 1-8: plan generation --------------------------------------------------------
    def _affordance(self, A: np.ndarray) -> np.ndarray:
        # A copy: the caller may reuse its buffer before learn().
        a = np.array(A, dtype=float)
        if a.shape != (self.n_affordance,):
            raise ValueError(f"A must have shape ({self.n_affordance},), got {a.shape}")
        return a

    def plan_reach(self, A: np.ndarray, rng: np.random.Generator, *, testing: bool = False) -> Plan:
        """Steps 1-3 and Step 8 for V and H: pick v*, h* for affordance ``A``.

        Returns a Plan with r = None. ``testing``: pick from the distributions alone (D7).
        Without an R layer this plan is complete and ``learn`` may follow.
        """
        a = self._affordance(A)
        if testing and self.test_choice != "sample":
            p_v = activate(self.W_AV @ a, self._t_v)
            p_h = activate(self.W_AH @ a, self._t_h)
            v_idx, h_idx = self._fire(p_v, rng), self._fire(p_h, rng)
            v_expl = h_expl = False
            v_prob, h_prob = p_v[v_idx], p_h[h_idx]
        else:
            # Steps 1-2 (eqs. 6-8, D7): V exploits unless explore_virtual_finger (Appendix 3).
            alpha = 0.0 if testing else self._randomness
            alpha_v = alpha if self.explore_virtual_finger else 0.0
            v_idx, v_expl, v_prob, h_idx, h_expl, h_prob = self._k.reach(
                self.W_AV, self.W_AH, a, alpha_v, alpha, rng.random(4), self._t_v, self._t_h
            )
        v_idx, h_idx = int(v_idx), int(h_idx)
        # Step 3 (eq. 9): the outputs become the population codes of the chosen units.
        self._a = a
        self._v_code = self._V.code(v_idx)
        self._h_code = self._H.code(h_idx)
        self._r_code = None
        # Step 8 (eq. 15) for V and H: tabulated population vectors.
        h_val = self._H.value(h_idx)
        plan = Plan(
            v_index=v_idx,
            h_index=h_idx,
            r_index=None,
            v=float(self._V.value(v_idx)[0]),
            h=(float(h_val[0]), float(h_val[1]), float(h_val[2])),
            r=None,
            v_explored=bool(v_expl),
            h_explored=bool(h_expl),
            r_explored=None,
            v_probability=float(v_prob),
            h_probability=float(h_prob),
            r_probability=None,
            testing=testing,
        )
        self._reach = plan
        self._plan = plan
        self._pending = self._R is None
        return plan

    def restore_reach(self, A: np.ndarray, plan: Plan) -> None:
        """Put the learner back inside a reach, as ``plan_reach`` left it after choosing
        ``plan`` for affordance ``A`` (a session resumed mid-reach: a new ``plan_reach`` would
        choose anew, the weights having changed since the reach began)."""
        self._a = self._affordance(A)
        self._v_code = self._V.code(plan.v_index)
        self._h_code = self._H.code(plan.h_index)
        self._r_code = None
        self._reach = plan
        self._plan = plan
        self._pending = self._R is None

    def _wrist_probability(
        self, a: np.ndarray, v_code: np.ndarray, h_code: np.ndarray
    ) -> np.ndarray:
        # Steps 4-5 (eqs. 10-12).
        return self._k.wrist_probability(
            self.W_VR, self.W_HR, self.W_AR, v_code, h_code, a, self._t_r
        )

    def plan_rotation(self, rng: np.random.Generator, *, testing: bool = False) -> Plan:
        """Steps 4-8 for R: pick r* given the current reach's v*, h* and A.

        May be called MAXROTATE times per ``plan_reach`` (D8), each followed by ``learn``.
        """
        if self._R is None:
            raise RuntimeError("this learner has no Wrist Rotation layer (R is N/A)")
        reach = self._reach
        if reach is None:
            raise RuntimeError("plan_rotation needs a reach: call plan_reach (or plan) first")
        # Steps 4-6 (eqs. 10-13).
        if testing and self.test_choice != "sample":
            p_r = self._wrist_probability(self._a, self._v_code, self._h_code)
            r_idx = self._fire(p_r, rng)
            r_expl, r_prob = False, p_r[r_idx]
        else:
            alpha = 0.0 if testing else self._randomness
            r_idx, r_expl, r_prob = self._k.rotation(
                self.W_VR,
                self.W_HR,
                self.W_AR,
                self._v_code,
                self._h_code,
                self._a,
                alpha,
                rng.random(2),
                self._t_r,
            )
        r_idx = int(r_idx)
        # Step 7 (eq. 14) and Step 8 (eq. 15).
        self._r_code = self._R.code(r_idx)
        r_val = self._R.value(r_idx)
        plan = Plan(
            v_index=reach.v_index,
            h_index=reach.h_index,
            r_index=r_idx,
            v=reach.v,
            h=reach.h,
            r=(float(r_val[0]), float(r_val[1]), float(r_val[2])),
            v_explored=reach.v_explored,
            h_explored=reach.h_explored,
            r_explored=bool(r_expl),
            v_probability=reach.v_probability,
            h_probability=reach.h_probability,
            r_probability=float(r_prob),
            testing=reach.testing or testing,
        )
        self._plan = plan
        self._pending = True
        return plan

    def _fire(self, p: np.ndarray, rng: np.random.Generator) -> int:
        """The test-time choice other than sampling: 'fires first' with this learner's
        threshold (``ilgm.learn.choice.fire_first``) or the most probable unit (argmax)."""
        if self.test_choice == "argmax":
            return most_probable(p, rng)
        return fire_first(p, self.fire_threshold, rng)

    def plan(self, A: np.ndarray, rng: np.random.Generator, *, testing: bool = False) -> Plan:
        """A full plan (Steps 1-8): ``plan_reach`` then, if R exists, ``plan_rotation``."""
        reach = self.plan_reach(A, rng, testing=testing)
        if self._R is None:
            return reach
        return self.plan_rotation(rng, testing=testing)

    # -- read-only views for figures -------------------------------------------------------
    def _distribution(self, p: np.ndarray, layer: Layer) -> LayerDistribution:
        m = layer.mesh
        return LayerDistribution(p.reshape(m.shape), m.axes, m.names)

    def virtual_finger_distribution(self, A: np.ndarray) -> LayerDistribution:
        """V's distribution (eq. 7, or the softmax) for affordance A, shaped (n_enclosure,)."""
        p = activate(self.W_AV @ self._affordance(A), self._t_v)
        return self._distribution(p, self._V)

    def hand_position_distribution(self, A: np.ndarray) -> LayerDistribution:
        """H's distribution (eq. 7, or the softmax) for A: (n_azimuth, n_elevation, n_radius)."""
        p = activate(self.W_AH @ self._affordance(A), self._t_h)
        return self._distribution(p, self._H)

    def wrist_rotation_distribution(
        self, A: np.ndarray, v_index: int, h_index: int
    ) -> LayerDistribution:
        """R's distribution (eq. 12) for A and chosen units v*, h*: (n_bank, n_pitch, n_heading)."""
        if self._R is None:
            raise RuntimeError("this learner has no Wrist Rotation layer (R is N/A)")
        p = self._wrist_probability(
            self._affordance(A), self._V.code(int(v_index)), self._H.code(int(h_index))
        )
        return self._distribution(p, self._R)

    def wrist_rotation_marginal(self, A: np.ndarray) -> LayerDistribution:
        """R's distribution for A with v*, h* drawn from V's and H's own distributions (no
        exploration, as at test time with testChoice sample): sum over v, h of
        P(v | A) P(h | A) P(r | v, h, A) (eqs. 7 and 10-12, all pairs at once)."""
        if self._R is None:
            raise RuntimeError("this learner has no Wrist Rotation layer (R is N/A)")
        a = self._affordance(A)
        p_v = activate(self.W_AV @ a, self._t_v)
        p_h = activate(self.W_AH @ a, self._t_h)
        vs, hs = np.flatnonzero(p_v), np.flatnonzero(p_h)
        codes_v = np.stack([self._V.code(int(v)) for v in vs], axis=1)
        codes_h = np.stack([self._H.code(int(h)) for h in hs], axis=1)
        r_v = _activate_columns(self.W_VR @ codes_v, self._t_r)  # (N_R, |vs|), eqs. 10-11
        r_h = _activate_columns(self.W_HR @ codes_h, self._t_r)
        r_a = _activate_columns((self.W_AR @ a)[:, None], self._t_r)[:, 0]
        # Eq. 12 for every pair (v, h) without the (|vs|, |hs|, N_R) tensor: its normaliser is
        # total[v, h] = sum_r r_v r_h r_a, and the P(v) P(h) / total weights fold into products.
        total = (r_v * r_a[:, None]).T @ r_h
        mass = np.multiply.outer(p_v[vs], p_h[hs])
        w = np.divide(mass, total, out=np.zeros_like(mass), where=total > 0.0)
        out = r_a * ((r_h @ w.T) * r_v).sum(axis=1)
        out += mass[total <= 0.0].sum() / r_a.size  # a pair with no preference: uniform
        return self._distribution(out / out.sum(), self._R)


def _activate_columns(net: np.ndarray, temperature: float) -> np.ndarray:
    """``activate`` down each column of ``net`` (eq. 7, uniform where all are rectified, or
    the softmax)."""
    if temperature > 0.0:
        e = np.exp((net - net.max(axis=0)) / temperature)
        return e / e.sum(axis=0)
    p = np.maximum(net, 0.0)
    s = p.sum(axis=0)
    return np.where(s > 0.0, p / np.where(s > 0.0, s, 1.0), 1.0 / net.shape[0])
