# SE3: dowel grasping, the affordance-off (SE3a) and affordance-on (SE3b) cases
# (Oztop, Bradley & Arbib 2004, "Simulation experiments"; Appendix 3, "Parameters for SE3").
# Used by SE3a and SE3b: the sub-experiment sets `affordance` (load "se3a" / "se3b").
#
# [A3]  the value of the paper's SE3 table (Appendix 3).
# [ex]  not in the table: the Appendix 3 example value (eqs. 24-29), i.e. the default.
# [txt] the paper's text.
# ours  the paper leaves it open. Scene values are ours; see docs/decisions.md.

# Layer sizes [A3].
hand_rotBANK_code_len		12
hand_rotPITCH_code_len		7
hand_rotHEADING_code_len	1
hand_locMER_code_len		5
hand_locPAR_code_len		5
hand_locRAD_code_len		5

# Learning session [A3]. One reach per input condition (a dowel orientation), 25 wrist
# rotations per reach.
MAXREACH		1
MAXROTATE		25
MAXBABBLE		20000
Reach2Target		MIDDLE0
# weightSave [ex] 4500.

# Grasp stability and exploration [A3].
costThreshold ($E_{threshold}$)	0.85
palmThreshold			150
negReinforcement (rs_{neg})	-0.1
Randomness (α)			0.95

# Object axis orientation range [ex] (eq. 24; "only used in SE3").
minTILT		0
maxTILT		90

# Affordance [txt]: "The Affordance (A) layer was modeled with 10 units encoding the
# orientation of the cylinder"; in SE3a "each unit in A was set to 1".
affordance		tilt_off	# SE3a; SE3b sets "tilt"
obj_tilt_code_len	10

# Scene: the three orientations of Fig. 7 [txt] (horizontal, diagonal, vertical); the rest
# is ours, see docs/decisions.md.
objectType	cylinder		# the dowel
objectSize	100			# radius, the original simulator's bar
objectLength	700
objectTILT	0 45 90
objectLoc	PAR -20  MER 0  RAD 1100
table		none
