# SE1b: learning to grasp without automatic palm orientation (the wrist is learned)
# (Oztop, Bradley & Arbib 2004, "Simulation experiments"; Appendix 3, "Parameters for SE1b").
#
# [A3]  the value of the paper's SE1b table (Appendix 3).
# [ex]  not in the table: the Appendix 3 example value (eqs. 24-29), i.e. the default.
# ours  the paper leaves it open. Scene values are ours; see docs/decisions.md.

# Layer sizes [A3]. The Wrist Rotation layer is present, so autoPalm is off.
hand_rotBANK_code_len		11
hand_rotPITCH_code_len		11
hand_rotHEADING_code_len	6
hand_locMER_code_len		6
hand_locPAR_code_len		6
hand_locRAD_code_len		1

# Learning session [A3]. MAXREACH N/A: one object, one input condition.
MAXREACH		N/A
MAXROTATE		55
MAXBABBLE		10000
Reach2Target		INDEX0
# weightSave [ex] 4500.

# Grasp stability and exploration [A3].
costThreshold ($E_{threshold}$)	0.75
palmThreshold			125
negReinforcement (rs_{neg})	-0.1
Randomness (α)			0.95

# Scene: ours; see docs/decisions.md. Fig. 4 shows separate sessions with a cube, a sphere
# and a cylinder: override objectType to run the others (objectSize follows the type).
objectType	sphere
objectSize	132			# circumradius, the original simulator's
objectLoc	PAR -20  MER 0  RAD 1100	# in front of and below the shoulder
table		none
