# The 2002 simulator's own BABBLE set-up (uscbp/mns @ e8e5c16: KolParameters.res, HV.java,
# Motor.java, Object3d.java; see README.md here), written as our resource file for the
# `original` profile. Where ours cannot say the same, the nearest we have (README.md, "What
# differs in the set-up").
profile			original
# Layers: hand offset 7 x 7 x 1 (the radius fixed at 400 by hpRanges = simulator), wrist
# 9 (bank) x 9 (pitch) x 1 (heading never applied).
hand_rotBANK_code_len		9
hand_rotPITCH_code_len		9
hand_rotHEADING_code_len	1
hand_locMER_code_len		7
hand_locPAR_code_len		7
hand_locRAD_code_len		1
MAXREACH		30
MAXROTATE		25
MAXBABBLE		1000
Reach2Target		MIDDLE0
costThreshold		0.75
palmThreshold		150
negReinforcement	-0.05
# rotRandomness = offRandomness = 1: every plan drawn uniformly.
Randomness		1
minTILT			0
maxTILT			90
affordance		tilt
obj_tilt_code_len	3
# The bar: a hexagonal prism of circumradius 100 and length 698 (Segment.setupSolid(6, 100)),
# flat faces up and down at tilt 0.
objectType		cylinder
objectSize		100
objectLength		698
cylinderSection		hexagonal
objectTILT		0 45 90
# HV.updateScrollValues: PAR -20, MER 0, RAD maxRAD = 1300 from the shoulder.
objectLoc		PAR -20  MER 0  RAD 1300
table			none
