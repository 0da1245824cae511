# SE1a: learning to grasp with automatic palm orientation
# (Oztop, Bradley & Arbib 2004, "Simulation experiments"; Appendix 3, "Parameters for SE1a").
#
# [A3]  the value of the paper's SE1a table (Appendix 3).
# [ex]  not in the table: the Appendix 3 example value (eqs. 24-29), i.e. the default.
# ours  the paper leaves it open. Scene values are ours; see docs/decisions.md.

# Layer sizes [A3]. No Wrist Rotation layer: the automatic palm orientation of Appendix 2
# (eqs. 21-23) drives the wrist; autoPalm follows (on, since these are N/A).
hand_rotBANK_code_len		N/A
hand_rotPITCH_code_len		N/A
hand_rotHEADING_code_len	N/A
# The text says "726 units (a grid of 11 x 11 x 7)"; the table says 10 x 10 x 10, and the
# table wins (DESIGN D6; docs/decisions.md).
hand_locMER_code_len		10
hand_locPAR_code_len		10
hand_locRAD_code_len		10

# Learning session [A3]: one fixed object and no Wrist Rotation layer, so no inner loops.
MAXREACH		N/A
MAXROTATE		N/A
MAXBABBLE		1000
Reach2Target		INDEX0
# weightSave [ex] 4500 > MAXBABBLE: only the final weights are saved.

# Grasp stability and exploration [A3].
costThreshold ($E_{threshold}$)	0.75
palmThreshold			125
negReinforcement (rs_{neg})	-0.1
Randomness (α)			0.85

# Scene: ours; see docs/decisions.md.
objectType	sphere			# a dodecahedron (Results, SE1a)
objectSize	132			# circumradius, the original simulator's
# Fig. 3a: the object elevated in front of the arm. Fig. 3b moves it to the lower left:
# load "se1a_left" (objectLoc PAR -45 MER -35 RAD 1100) or override objectLoc.
objectLoc	PAR 10  MER 0  RAD 1200
table		none			# suspended in space
