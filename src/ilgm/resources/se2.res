# SE2: task constraints shape infant grasping: a small cube on (SE2a) or under (SE2b) a table
# (Oztop, Bradley & Arbib 2004, "Simulation experiments"; Appendix 3, "Parameters for SE2").
# Used by SE2a and SE2b: the sub-experiment sets `table` (load "se2a" / "se2b", or override).
#
# [A3]  the value of the paper's SE2 table (Appendix 3).
# [ex]  not in the table: the Appendix 3 example value (eqs. 24-29), i.e. the default.
# ours  the paper leaves it open. Scene values are ours; see docs/decisions.md.

# Layer sizes [A3] (the same as the eq. 26-27 examples).
hand_rotBANK_code_len		9
hand_rotPITCH_code_len		9
hand_rotHEADING_code_len	1
hand_locMER_code_len		7
hand_locPAR_code_len		7
hand_locRAD_code_len		1

# Learning session [A3].
MAXREACH		1
MAXROTATE		7
MAXBABBLE		45000
Reach2Target		INDEX2
# weightSave [ex] 4500.

# Grasp stability and exploration [A3]. Randomness 1: every plan during training is drawn
# uniformly; learning still accumulates the reward-weighted histogram in the weights, and
# testing draws from the learned distribution.
costThreshold ($E_{threshold}$)	0.80
palmThreshold			150
negReinforcement (rs_{neg})	-0.05
Randomness (α)			1

# Scene: ours; see docs/decisions.md.
objectType	cube
objectSize	66			# side, the original simulator's ("a small cube")
objectLoc	PAR -25  MER 0  RAD 1100	# in front of and below the shoulder
table		below			# SE2a; SE2b sets "above"
tableGap	0			# the cube rests on (SE2a) / just touches (SE2b) the table
tableThickness	40
