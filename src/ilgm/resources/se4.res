# SE4: generalization to different target locations
# (Oztop, Bradley & Arbib 2004, "Simulation experiments"; Appendix 3, "Parameters for SE4").
#
# [A3]  the value of the paper's SE4 table (Appendix 3).
# [ex]  not in the table: the Appendix 3 example value (eqs. 24-29), i.e. the default.
# [txt] the paper's text.
# [orig] the original simulator's resource file (not the paper).
# ours  the paper leaves it open. Scene values are ours; see docs/decisions.md.

# Layer sizes [A3].
hand_rotBANK_code_len		10
hand_rotPITCH_code_len		7
hand_rotHEADING_code_len	5
hand_locMER_code_len		10
hand_locPAR_code_len		10
hand_locRAD_code_len		1

# Learning session [A3]. An input condition is one object location on the grid.
MAXREACH		10
MAXROTATE		30
MAXBABBLE		10000
Reach2Target		MIDDLE0
# weightSave [ex] 4500.

# Grasp stability and exploration [A3]. Randomness 1: every plan during training is drawn
# uniformly; learning still accumulates the reward-weighted histogram in the weights, and
# testing draws from the learned distribution.
costThreshold ($E_{threshold}$)	0.75
palmThreshold			128
negReinforcement (rs_{neg})	-0.1
Randomness (α)			1.0

# Affordance [txt]: "The location was encoded using 100 (10x10) units in the Affordance (A)
# layer ... a point on a (shoulder centered) sphere patch"; the training locations are the
# grid nodes (Fig. 13a). The patch's extent [orig] (minPAR/maxPAR/minMER/maxMER -45..45);
# its radius is ours.
affordance		location
obj_locPAR_code_len	10
obj_locMER_code_len	10
gridPARmin		-45
gridPARmax		45
gridMERmin		-45
gridMERmax		45
gridRAD			auto		# 1100, or the simulator's 1300 with se4Coding = nearest (profile original)

# Scene: ours; see docs/decisions.md. The object's location comes from the grid; objectLoc
# is only its place outside training (e.g. a demo).
objectType	sphere			# "the target dodecahedron"
objectSize	132
objectLoc	PAR 0  MER 0  RAD 1100
table		none
